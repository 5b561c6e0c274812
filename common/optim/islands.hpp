#pragma once
// The island model (docs/design.md §4), with no DDS: the population is split into K islands; each
// epoch every island runs E generations of the algorithm from its own PopulationState with the
// random stream Rng::derived(seed, island, epoch); then ring migration (the best member of island
// i replaces the worst member of island i+1); repeat until the budget is spent.
//
// Who runs an island task is an IslandRunner's business (threads here, worker processes over DDS
// in services/planner). A task's outcome depends only on the task, so the result of a run depends
// only on (problem, algorithm, budget, seed, K, E): never on threads, workers or their failures.
//
// K = 1 is NOT bit-identical to Optimizer::minimize: the start population is the same (drawn from
// Rng(seed) as minimize draws it), but every epoch then uses its own derived stream where minimize
// continues one stream. planning::plan therefore runs K = 1 through minimize.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "optim/optimizer.hpp"

namespace delta::optim {

/// Island-model settings: the one struct of them from the request to the runner (the IDL's
/// IslandSettings carries the same three numbers).
struct IslandSettings {
  int islands = 1;             ///< K, in [1, population]
  int migration_interval = 5;  ///< E, generations per epoch, in [1, 100000000]
  int max_workers = 0;         ///< W, worker processes a runner may use (0 = in-process threads)
};

/// Throws std::invalid_argument "islands: <field> must be in [lo, hi], got v" unless
/// 1 <= K <= population and E >= 1.
void check_island_settings(const IslandSettings& settings, int population);

/// Island sizes: the population split as evenly as possible (the first population % K islands get
/// one member more). Members are assigned in order: island 0 takes the first sizes[0] members.
std::vector<int> island_sizes(int population, int islands);

/// Splits a whole population into islands of the given sizes (columns in order). Per-member data
/// (x, fitness, history, aux, aux_fitness) is split by column, scalars are copied, each island's
/// best is its best member, iteration is kept; the start evaluations are shared so that they sum
/// to the whole state's (island 0 takes any that are not one per member).
std::vector<PopulationState> split_population(const PopulationState& whole,
                                              const std::vector<int>& sizes);

/// Copies member i of `from` (its x column, fitness, history columns, aux column and aux_fitness
/// where the shapes allow) over member j of `to`, and updates to's best if the member is better.
void copy_member(const PopulationState& from, int i, PopulationState& to, int j);

/// Ring migration: the best member of island i (lowest index on ties) replaces the worst member of
/// island (i + 1) % K (lowest index on ties). Every migrant and every target is chosen from the
/// islands as they were before any replacement, so the outcome does not depend on the order in
/// which the replacements are applied. No-op for K = 1.
void migrate_ring(std::vector<PopulationState>& islands);

/// Polled between generations and while a runner waits; true = stop as soon as possible.
using StopFn = std::function<bool()>;

/// One member of an island as a one-member state (x column, fitness, history columns, aux column,
/// aux_fitness where the island has them): a migrant.
PopulationState member_of(const PopulationState& island, int member);

/// Ring migration into one island: the migrant (a one-member state) replaces the island's worst
/// member (lowest index on ties), chosen before the replacement; the island's best is updated if
/// the migrant beats it. migrate_ring is this for every island with the best member of the one
/// before it.
void receive_migrant(PopulationState& island, const PopulationState& migrant);

/// What the coordinator needs of an island after an epoch when it does not hold its whole state:
/// its size, its best, its counters and its migrant (the best member, lowest index on ties).
struct IslandSummary {
  int dimension = 0;         ///< rows of x
  int members = 0;           ///< columns of x
  Eigen::VectorXd best_x;    ///< the island's best so far
  Evaluation best;           ///< its evaluation
  int iteration = 0;         ///< generations done
  std::int64_t evaluations = 0;
  PopulationState migrant;   ///< member_of(island, best_index(fitness))
};
/// The summary of a whole state.
IslandSummary summarize(const PopulationState& island);

/// An epoch of an island's past that a task replays before its own epoch (the coordinator does
/// not hold the island's state after it: a worker kept it).
struct IslandStep {
  int epoch = 0;
  int generations = 1;
  std::optional<PopulationState> immigrant;  ///< received before the epoch's generations
};

/// One island's work for one epoch: from `state`, replay the steps of `replay`, receive the
/// immigrant, run `generations` generations.
struct IslandTask {
  int island = 0;            ///< island index in [0, K)
  int epoch = 0;             ///< epoch index, >= 0
  int generations = 1;       ///< generations to run this epoch, >= 1
  int total_iterations = 1;  ///< the run's whole budget in generations (for schedules)
  std::uint64_t seed = 0;    ///< the run's seed; epoch e's stream is Rng::derived(seed, island, e)
  /// The latest whole state of the island that the coordinator holds: as the last epoch left it
  /// (replay empty) or as an earlier one did (then `replay` leads from it to this epoch).
  PopulationState state;
  std::vector<IslandStep> replay;            ///< earlier epochs to run first, in order
  std::optional<PopulationState> immigrant;  ///< the migrant received before this epoch
  /// The island at this epoch's start (after the immigrant), as the coordinator knows it: what
  /// check_outcome compares an outcome with. Empty (dimension 0) = summarize(state).
  IslandSummary start;
  /// The outcome must carry the whole state (a runner whose workers keep the islands may
  /// otherwise answer a summary only; in-process runners always carry it).
  bool need_state = true;
};

/// The task's start summary: task.start, or (when empty) the state after the immigrant; throws
/// std::logic_error for a task with replay steps and no start.
IslandSummary start_of(const IslandTask& task);

/// What one island task produces.
struct IslandOutcome {
  PopulationState state;          ///< the island after the epoch (when has_state)
  std::vector<IterationLog> log;  ///< one island-local row per generation of this epoch
  bool has_state = true;          ///< false: only `summary` (a worker kept the state)
  IslandSummary summary;          ///< of the island after the epoch (summarize(state) if has_state)
};

/// Runs one island task; the reference every IslandRunner reproduces bit for bit: the replay
/// steps (each: receive its immigrant, run its generations with its own epoch's stream; no log),
/// then the immigrant and this epoch's generations. With `stop`, this epoch may end after fewer
/// generations (outcome.state.iteration tells how many ran; the replay is never cut short). The
/// outcome always has the state and its summary.
IslandOutcome evolve_island(const Optimizer& optimizer, const Problem& problem,
                            const IslandTask& task, const StopFn& stop = {});

/// Something a runner detected and handled (a worker that died, hung or returned garbage).
/// What went wrong with an island handed to a worker.
enum class IslandFaultKind {
  none,             ///< nothing (a check that passed)
  liveliness_lost,  ///< the worker died or its endpoints went away
  deadline,         ///< no answer in time from a live worker
  malformed,        ///< an answer that is not a continuation of the task
  nan,              ///< an answer with a non-finite position
  error,            ///< the worker answered an error, or the task could not be sent
};
/// "liveliness_lost", "deadline", "malformed", "nan", "error" (the JSON and IDL spelling).
const char* to_string(IslandFaultKind k);
/// The inverse of to_string; false for an unknown name.
bool parse_fault_kind(const std::string& text, IslandFaultKind& out);

struct IslandFault {
  std::string worker;  ///< the worker concerned
  int island = -1;     ///< the island it held
  int epoch = -1;      ///< the epoch it was running
  IslandFaultKind kind = IslandFaultKind::error;
  std::string detail;  ///< what exactly was seen
  std::string action;  ///< e.g. "reassigned to worker-b", "ran in-process"
};

/// The verdict of check_outcome: kind none, or what is wrong and with which field.
struct OutcomeCheck {
  IslandFaultKind kind = IslandFaultKind::none;
  std::string detail;  ///< e.g. "x[3,7] = nan"
  bool ok() const { return kind == IslandFaultKind::none; }
};

/// Runs the island tasks of one epoch.
class IslandRunner {
 public:
  virtual ~IslandRunner() = default;
  /// Returns one outcome per task, in task order, each equal to
  /// evolve_island(optimizer, problem, task), unless `stop` turned true: then an outcome may hold
  /// fewer generations (none: the task's state, unchanged, with an empty log). Throws only when
  /// no outcome can be produced at all.
  virtual std::vector<IslandOutcome> run(const Optimizer& optimizer, const Problem& problem,
                                         const std::vector<IslandTask>& tasks,
                                         const StopFn& stop) = 0;
  /// Faults detected and handled so far (none in-process).
  virtual std::vector<IslandFault> faults() const { return {}; }
  /// Distinct worker processes that completed at least one task (0 in-process).
  virtual int workers_used() const { return 0; }
  /// True if an outcome may come back without its state (has_state false) when the task does not
  /// need it: the islands then live on the workers, the coordinator keeps the last whole state and
  /// the epochs since (IslandTask::replay). False (in-process runners): always the whole state.
  virtual bool keeps_states() const { return false; }
};

/// The in-process runner: the tasks on a pool of threads, one island per thread at a time. The
/// pool's threads live as long as the runner (started on first use), so per-thread scratch
/// (thread_local caches of the problem) stays warm from epoch to epoch; the calling thread takes
/// its share. Problem::evaluate and Optimizer::iterate are const and thread-safe (problem.hpp).
class ThreadIslandRunner final : public IslandRunner {
 public:
  /// threads in [0, 1024]; 0 = std::thread::hardware_concurrency().
  explicit ThreadIslandRunner(int threads = 0);
  ~ThreadIslandRunner() override;
  ThreadIslandRunner(const ThreadIslandRunner&) = delete;
  ThreadIslandRunner& operator=(const ThreadIslandRunner&) = delete;
  std::vector<IslandOutcome> run(const Optimizer& optimizer, const Problem& problem,
                                 const std::vector<IslandTask>& tasks, const StopFn& stop) override;
  int threads() const { return threads_; }

 private:
  struct Pool;
  int threads_;
  std::unique_ptr<Pool> pool_;
};

/// What the observer sees after every epoch (and once for the start population, epoch 0).
struct EpochReport {
  int epoch = 0;                                    ///< epochs done (0 = the start population)
  int epochs = 0;                                   ///< epochs the budget allows
  const std::vector<IterationLog>* rows = nullptr;  ///< the merged rows of this epoch
  const std::vector<IslandSummary>* islands = nullptr;  ///< the islands after the epoch
  const Eigen::VectorXd* best_x = nullptr;  ///< the best member over all islands so far
  Evaluation best;                          ///< its evaluation
  double epoch_time_s = 0;                  ///< wall time of the epoch's runner call [s]
};
/// Return false to stop after this epoch (cancel).
using EpochObserver = std::function<bool(const EpochReport&)>;

/// The longest replay a task may carry (IslandOptions::checkpoint_epochs at most this; the IDL
/// bounds IslandTask.replay by it).
constexpr int kMaxCheckpointEpochs = 64;

/// Options of an island run.
struct IslandOptions {
  IslandSettings settings;
  IslandRunner* runner = nullptr;  ///< nullptr = an in-process ThreadIslandRunner(threads)
  int threads = 0;                 ///< threads of the default runner; 0 = min(K, hardware)
  StopFn stop;                     ///< polled while an epoch runs (time limit, cancel)
  /// With a runner that keeps states: a task asks for the whole state back at least every this
  /// many epochs, which bounds what a re-run after a lost worker replays; in
  /// [1, kMaxCheckpointEpochs].
  int checkpoint_epochs = 16;
  /// IslandRunResult::final wanted: the last epoch asks for the whole states, and a run that
  /// stopped early replays, in this process, what the coordinator does not hold. false: `final`
  /// stays empty (planning needs only the best).
  bool final_states = true;
};

/// Result of an island run.
struct IslandRunResult {
  OptimResult result;                  ///< best over the islands, merged log, evaluations
  int islands = 1;                     ///< K
  int epochs = 0;                      ///< epochs run
  std::vector<PopulationState> final;  ///< the islands at the end (IslandOptions::final_states)
  std::vector<IslandFault> faults;     ///< from the runner
  int workers_used = 0;                ///< from the runner
};

/// Merges the islands' rows of one generation: iteration of the first row, summed evaluations,
/// best = min (rows order like `better`: best is the objective when feasible, the merit when not),
/// mean and feasible fraction weighted by the island sizes.
IterationLog merge_rows(const std::vector<IterationLog>& rows, const std::vector<int>& sizes);

/// The island model: initialize the whole population with Rng(seed) (as minimize does), split it
/// into K islands, then epochs of min(E, remaining) generations per island followed by ring
/// migration, until budget.iterations generations are done, the evaluation limit is reached
/// (checked after each epoch), the observer returns false or options.stop turns true. The log has
/// row 0 (the start population) and one merged row per generation. Throws std::invalid_argument
/// on bad settings or budget.
IslandRunResult minimize_islands(const Optimizer& optimizer, const Problem& problem,
                                 const Budget& budget, std::uint64_t seed,
                                 const IslandOptions& options, const EpochObserver& observer = {});

/// Checks that an outcome is a plausible continuation of its task (compared with task.start):
/// with a state, same dimension and members,
/// history/aux shapes consistent, iteration advanced by the generations (or fewer when
/// `allow_partial`), one log row per generation, evaluations not decreasing, the best not worse,
/// every position finite (x, history, aux, scalars, best_x: the algorithms clamp, so a NaN there
/// never comes from the problem) and no negative violation. Evaluations may hold NaN (a problem
/// may return it; the feasibility rule ranks it last). Returns ok(), or kind nan for a non-finite
/// position and kind malformed for anything else, with the field ("x[3,7] = nan"). Without a
/// state, the summary: iteration, log rows, evaluations, best (finite, not worse) and the
/// migrant (one member of the dimension, finite, its history and aux shaped like `shape`'s,
/// the task's state).
OutcomeCheck check_outcome(const IslandTask& task, const IslandOutcome& outcome,
                           bool allow_partial = false);

/// Re-evaluates the outcome's best_x and member `member % N` and compares them bit for bit with
/// the evaluations the outcome claims (best == evaluate(best_x) holds for every algorithm: bests
/// are only ever taken from evaluated points). Two evaluations: a cheap check of a remote result.
/// Returns "" if both match, else what differs. Without a state: the best and the migrant.
std::string spot_check(const Problem& problem, const IslandOutcome& outcome, int member);

}  // namespace delta::optim
