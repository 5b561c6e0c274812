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

/// One island's work for one epoch.
struct IslandTask {
  int island = 0;            ///< island index in [0, K)
  int epoch = 0;             ///< epoch index, >= 0
  int generations = 1;       ///< generations to run this epoch, >= 1
  int total_iterations = 1;  ///< the run's whole budget in generations (for schedules)
  std::uint64_t seed = 0;    ///< the run's seed; the stream is Rng::derived(seed, island, epoch)
  PopulationState state;     ///< the island as the last epoch left it
};

/// What one island task produces.
struct IslandOutcome {
  PopulationState state;          ///< the island after the epoch
  std::vector<IterationLog> log;  ///< one island-local row per generation run
};

/// Runs one island task; the reference every IslandRunner reproduces bit for bit. With `stop`,
/// it may end after fewer generations (outcome.state.iteration tells how many ran).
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
  const std::vector<PopulationState>* islands = nullptr;  ///< the islands after migration
  const Eigen::VectorXd* best_x = nullptr;  ///< the best member over all islands so far
  Evaluation best;                          ///< its evaluation
  double epoch_time_s = 0;                  ///< wall time of the epoch's runner call [s]
};
/// Return false to stop after this epoch (cancel).
using EpochObserver = std::function<bool(const EpochReport&)>;

/// Options of an island run.
struct IslandOptions {
  IslandSettings settings;
  IslandRunner* runner = nullptr;  ///< nullptr = an in-process ThreadIslandRunner(threads)
  int threads = 0;                 ///< threads of the default runner; 0 = min(K, hardware)
  StopFn stop;                     ///< polled while an epoch runs (time limit, cancel)
};

/// Result of an island run.
struct IslandRunResult {
  OptimResult result;                  ///< best over the islands, merged log, evaluations
  int islands = 1;                     ///< K
  int epochs = 0;                      ///< epochs run
  std::vector<PopulationState> final;  ///< the islands at the end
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

/// Checks that an outcome is a plausible continuation of its task: same dimension and members,
/// history/aux shapes consistent, iteration advanced by the generations (or fewer when
/// `allow_partial`), one log row per generation, evaluations not decreasing, the best not worse,
/// every position finite (x, history, aux, scalars, best_x: the algorithms clamp, so a NaN there
/// never comes from the problem) and no negative violation. Evaluations may hold NaN (a problem
/// may return it; the feasibility rule ranks it last). Returns ok(), or kind nan for a non-finite
/// position and kind malformed for anything else, with the field ("x[3,7] = nan").
OutcomeCheck check_outcome(const IslandTask& task, const IslandOutcome& outcome,
                           bool allow_partial = false);

/// Re-evaluates the outcome's best_x and member `member % N` and compares them bit for bit with
/// the evaluations the outcome claims (best == evaluate(best_x) holds for every algorithm: bests
/// are only ever taken from evaluated points). Two evaluations: a cheap check of a remote result.
/// Returns "" if both match, else what differs.
std::string spot_check(const Problem& problem, const IslandOutcome& outcome, int member);

}  // namespace delta::optim
