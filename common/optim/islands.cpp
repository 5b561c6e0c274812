#include "optim/islands.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "math/errors.hpp"
#include "optim/population.hpp"

namespace delta::optim {
namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// First non-finite entry of M as "name[r,c] = v", or "".
std::string non_finite(const Eigen::MatrixXd& M, const std::string& name) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      if (!std::isfinite(M(r, c)))
        return name + "[" + std::to_string(r) + "," + std::to_string(c) + "] = " + num(M(r, c));
  return {};
}

/// "" unless e's violation is negative (a problem may return NaN objectives or violations, which
/// the feasibility rule ranks last, but never a negative violation).
std::string bad_evaluation(const Evaluation& e, const std::string& name) {
  if (e.violation < 0.0) return name + ".violation = " + num(e.violation) + " < 0";
  return {};
}

/// Bitwise equality of two doubles, NaN equal to NaN.
bool same_bits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

int threads_or_hardware(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace

void check_island_settings(const IslandSettings& s, int population) {
  check_param("islands", "islands (K)", static_cast<long long>(s.islands), 1,
              std::max(1, population));
  check_param("islands", "migration_interval (E)", static_cast<long long>(s.migration_interval), 1,
              100000000);
}

std::vector<int> island_sizes(int population, int islands) {
  if (islands < 1 || population < islands)
    throw std::invalid_argument(error_message("islands.islands (K)", std::to_string(islands),
                                              "an integer in [1, " + std::to_string(population) +
                                                  "]"));
  std::vector<int> sizes(static_cast<std::size_t>(islands), population / islands);
  for (int k = 0; k < population % islands; ++k) ++sizes[static_cast<std::size_t>(k)];
  return sizes;
}

std::vector<PopulationState> split_population(const PopulationState& whole,
                                              const std::vector<int>& sizes) {
  const Eigen::Index n = whole.x.cols();
  long long total = 0;
  for (int s : sizes) total += s;
  if (total != n)
    throw std::invalid_argument("islands: sizes sum to " + std::to_string(total) + " but the " +
                                "population has " + std::to_string(n) + " members");
  std::vector<PopulationState> out;
  out.reserve(sizes.size());
  Eigen::Index start = 0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const Eigen::Index m = sizes[k];
    PopulationState s;
    s.x = whole.x.middleCols(start, m);
    s.fitness.assign(whole.fitness.begin() + start, whole.fitness.begin() + start + m);
    for (const Eigen::MatrixXd& h : whole.history)
      s.history.push_back(h.cols() == n ? Eigen::MatrixXd(h.middleCols(start, m)) : h);
    if (whole.aux.cols() == n) s.aux = whole.aux.middleCols(start, m);
    if (static_cast<Eigen::Index>(whole.aux_fitness.size()) == n)
      s.aux_fitness.assign(whole.aux_fitness.begin() + start,
                           whole.aux_fitness.begin() + start + m);
    s.scalars = whole.scalars;
    s.quasi_newton = whole.quasi_newton;
    track_best(s, s.x, s.fitness);
    s.iteration = whole.iteration;
    s.evaluations = m;
    out.push_back(std::move(s));
    start += m;
  }
  if (!out.empty()) out.front().evaluations += whole.evaluations - n;
  return out;
}

void copy_member(const PopulationState& from, int i, PopulationState& to, int j) {
  const Eigen::Index nf = from.x.cols(), nt = to.x.cols();
  to.x.col(j) = from.x.col(i);
  to.fitness[static_cast<std::size_t>(j)] = from.fitness[static_cast<std::size_t>(i)];
  for (std::size_t k = 0; k < to.history.size() && k < from.history.size(); ++k)
    if (from.history[k].cols() == nf && to.history[k].cols() == nt &&
        from.history[k].rows() == to.history[k].rows())
      to.history[k].col(j) = from.history[k].col(i);
  if (from.aux.cols() == nf && to.aux.cols() == nt && from.aux.rows() == to.aux.rows())
    to.aux.col(j) = from.aux.col(i);
  if (static_cast<Eigen::Index>(from.aux_fitness.size()) == nf &&
      static_cast<Eigen::Index>(to.aux_fitness.size()) == nt)
    to.aux_fitness[static_cast<std::size_t>(j)] = from.aux_fitness[static_cast<std::size_t>(i)];
  const Evaluation& e = from.fitness[static_cast<std::size_t>(i)];
  if (to.best_x.size() == 0 || better(e, to.best)) {
    to.best = e;
    to.best_x = from.x.col(i);
  }
}

PopulationState member_of(const PopulationState& src, int b) {
  PopulationState m;
  m.x = src.x.col(b);
  m.fitness = {src.fitness[static_cast<std::size_t>(b)]};
  for (const Eigen::MatrixXd& h : src.history)
    m.history.push_back(h.cols() == src.x.cols() ? Eigen::MatrixXd(h.col(b)) : Eigen::MatrixXd());
  if (src.aux.cols() == src.x.cols()) m.aux = src.aux.col(b);
  if (src.aux_fitness.size() == src.fitness.size())
    m.aux_fitness = {src.aux_fitness[static_cast<std::size_t>(b)]};
  return m;
}

void receive_migrant(PopulationState& island, const PopulationState& migrant) {
  copy_member(migrant, 0, island, worst_index(island.fitness));
}

IslandSummary summarize(const PopulationState& s) {
  IslandSummary m;
  m.dimension = static_cast<int>(s.x.rows());
  m.members = static_cast<int>(s.x.cols());
  m.best_x = s.best_x;
  m.best = s.best;
  m.iteration = s.iteration;
  m.evaluations = s.evaluations;
  if (s.x.cols() > 0 && !s.fitness.empty()) m.migrant = member_of(s, best_index(s.fitness));
  return m;
}

void migrate_ring(std::vector<PopulationState>& islands) {
  const std::size_t k = islands.size();
  if (k < 2) return;
  // Every migrant is taken before anything is replaced; each target is chosen in its own island
  // before its replacement: the order of the replacements cannot matter.
  std::vector<PopulationState> migrants(k);
  for (std::size_t i = 0; i < k; ++i) migrants[i] = member_of(islands[i], best_index(islands[i].fitness));
  for (std::size_t i = 0; i < k; ++i) receive_migrant(islands[(i + 1) % k], migrants[i]);
}

namespace {

/// Runs `generations` generations of epoch `epoch` on `state`; with `log`, one row each.
void run_generations(const Optimizer& optimizer, const Problem& problem, PopulationState& state,
                     const IslandTask& task, int epoch, int generations,
                     std::vector<IterationLog>* log, const StopFn& stop) {
  Rng rng = Rng::derived(task.seed, static_cast<std::uint64_t>(task.island),
                         static_cast<std::uint64_t>(epoch));
  for (int g = 0; g < generations; ++g) {
    if (stop && stop()) break;
    optimizer.iterate(state, problem, rng, task.total_iterations);
    if (log) log->push_back(make_log(state));
  }
}

}  // namespace

IslandOutcome evolve_island(const Optimizer& optimizer, const Problem& problem,
                            const IslandTask& task, const StopFn& stop) {
  IslandOutcome out;
  out.state = task.state;
  for (const IslandStep& step : task.replay) {
    if (step.immigrant) receive_migrant(out.state, *step.immigrant);
    run_generations(optimizer, problem, out.state, task, step.epoch, step.generations, nullptr, {});
  }
  if (task.immigrant) receive_migrant(out.state, *task.immigrant);
  out.log.reserve(static_cast<std::size_t>(std::max(0, task.generations)));
  run_generations(optimizer, problem, out.state, task, task.epoch, task.generations, &out.log, stop);
  out.has_state = true;
  out.summary = summarize(out.state);
  return out;
}

IslandSummary start_of(const IslandTask& task) {
  if (task.start.dimension > 0) return task.start;
  if (!task.replay.empty())
    throw std::logic_error("island task: a task with replay steps must carry its start summary");
  if (!task.immigrant) return summarize(task.state);
  PopulationState s = task.state;
  receive_migrant(s, *task.immigrant);
  return summarize(s);
}

/// Helper threads that run one job at a time: run(job, helpers) wakes `helpers` threads, each
/// calls job() once, and returns when all of them are done.
struct ThreadIslandRunner::Pool {
  explicit Pool(int n) {
    for (int i = 0; i < n; ++i) threads.emplace_back([this, i] { loop(i); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      quit = true;
    }
    wake.notify_all();
    for (auto& t : threads) t.join();
  }
  void run(const std::function<void()>& f, int helpers) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      job = &f;
      wanted = helpers;
      pending = helpers;
      ++generation;
    }
    wake.notify_all();
    f();  // the calling thread takes its share
    std::unique_lock<std::mutex> lock(mutex);
    done.wait(lock, [&] { return pending == 0; });
    job = nullptr;
  }
  void loop(int index) {
    std::uint64_t seen = 0;
    for (;;) {
      const std::function<void()>* f = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return quit || generation != seen; });
        if (quit) return;
        seen = generation;
        if (index >= wanted) continue;
        f = job;
      }
      (*f)();
      {
        std::lock_guard<std::mutex> lock(mutex);
        --pending;
      }
      done.notify_all();
    }
  }

  std::mutex mutex;
  std::condition_variable wake, done;
  const std::function<void()>* job = nullptr;
  std::uint64_t generation = 0;
  int wanted = 0, pending = 0;
  bool quit = false;
  std::vector<std::thread> threads;
};

ThreadIslandRunner::ThreadIslandRunner(int threads) : threads_(0) {
  check_param("ThreadIslandRunner", "threads", static_cast<long long>(threads), 0, 1024);
  threads_ = threads_or_hardware(threads);
}

ThreadIslandRunner::~ThreadIslandRunner() = default;

std::vector<IslandOutcome> ThreadIslandRunner::run(const Optimizer& optimizer,
                                                   const Problem& problem,
                                                   const std::vector<IslandTask>& tasks,
                                                   const StopFn& stop) {
  std::vector<IslandOutcome> out(tasks.size());
  const int n = static_cast<int>(tasks.size());
  const int t = std::max(1, std::min(threads_, n));
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const std::function<void()> work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        out[static_cast<std::size_t>(i)] =
            evolve_island(optimizer, problem, tasks[static_cast<std::size_t>(i)], stop);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  if (t == 1) {
    work();
  } else {
    if (!pool_) pool_ = std::make_unique<Pool>(threads_ - 1);
    pool_->run(work, t - 1);
  }
  if (error) std::rethrow_exception(error);
  return out;
}

IterationLog merge_rows(const std::vector<IterationLog>& rows, const std::vector<int>& sizes) {
  IterationLog m;
  if (rows.empty()) return m;
  m.iteration = rows.front().iteration;
  m.best = std::numeric_limits<double>::infinity();
  double n = 0, mean = 0, feasible = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double w = k < sizes.size() ? sizes[k] : 1.0;
    m.evaluations += rows[k].evaluations;
    if (rows[k].best < m.best) m.best = rows[k].best;
    mean += w * rows[k].mean;
    feasible += w * rows[k].feasible_fraction;
    n += w;
  }
  m.mean = mean / n;
  m.feasible_fraction = feasible / n;
  return m;
}

namespace {

/// What is wrong with an outcome's counters against the start ("" = nothing); `prefix` names
/// where they are ("" or "summary.").
std::string counters_problem(const IslandTask& task, const IslandSummary& a, int iteration,
                             std::int64_t evaluations, std::size_t rows, bool allow_partial,
                             const std::string& prefix) {
  const int ran = iteration - a.iteration;
  if (ran > task.generations || ran < 0 || (!allow_partial && ran != task.generations))
    return prefix + "iteration = " + std::to_string(iteration) + ", expected " +
           std::to_string(a.iteration + task.generations);
  if (static_cast<int>(rows) != ran)
    return "log has " + std::to_string(rows) + " rows for " + std::to_string(ran) +
           " generations";
  if (evaluations < a.evaluations)
    return prefix + "evaluations = " + std::to_string(evaluations) + " < " +
           std::to_string(a.evaluations) + " before the epoch";
  return "";
}

/// The best so far can only improve ("" = it did not get worse).
std::string best_problem(const IslandSummary& a, const Evaluation& best) {
  if (a.best_x.size() > 0 && better(a.best, best))
    return "best got worse during the epoch (objective " + num(best.objective) + ", violation " +
           num(best.violation) + " after " + num(a.best.objective) + ", " +
           num(a.best.violation) + ")";
  return "";
}

/// Shapes of a state's per-member parts against d x n, then its finiteness ("" = fine);
/// `prefix` names the fields ("" or "summary.migrant.").
std::string state_problem(const PopulationState& s, Eigen::Index d, Eigen::Index n,
                          const std::string& prefix, bool& non_finite_position) {
  for (std::size_t k = 0; k < s.history.size(); ++k)
    if (s.history[k].rows() != d || s.history[k].cols() != n)
      return prefix + "history[" + std::to_string(k) + "] is " +
             std::to_string(s.history[k].rows()) + " x " + std::to_string(s.history[k].cols()) +
             ", expected " + std::to_string(d) + " x " + std::to_string(n);
  if (s.aux.size() > 0 && s.aux.cols() != n)
    return prefix + "aux has " + std::to_string(s.aux.cols()) + " columns, expected " +
           std::to_string(n);
  if (!s.aux_fitness.empty() && static_cast<Eigen::Index>(s.aux_fitness.size()) != n)
    return prefix + "aux_fitness has " + std::to_string(s.aux_fitness.size()) +
           " values, expected " + std::to_string(n);
  std::string bad = non_finite(s.x, prefix + "x");
  for (std::size_t k = 0; bad.empty() && k < s.history.size(); ++k)
    bad = non_finite(s.history[k], prefix + "history[" + std::to_string(k) + "]");
  if (bad.empty()) bad = non_finite(s.aux, prefix + "aux");
  if (bad.empty()) bad = non_finite(s.scalars, prefix + "scalars");
  if (bad.empty() && s.quasi_newton) {
    bad = non_finite(s.quasi_newton->H, prefix + "quasi_newton.inverse_hessian");
    if (bad.empty()) bad = non_finite(s.quasi_newton->x, prefix + "quasi_newton.x");
    if (bad.empty()) bad = non_finite(s.quasi_newton->g, prefix + "quasi_newton.gradient");
  }
  if (bad.empty()) bad = non_finite(s.best_x, prefix + "best_x");
  if (!bad.empty()) {
    non_finite_position = true;
    return bad;
  }
  for (std::size_t j = 0; bad.empty() && j < s.fitness.size(); ++j)
    bad = bad_evaluation(s.fitness[j], prefix + "fitness[" + std::to_string(j) + "]");
  for (std::size_t j = 0; bad.empty() && j < s.aux_fitness.size(); ++j)
    bad = bad_evaluation(s.aux_fitness[j], prefix + "aux_fitness[" + std::to_string(j) + "]");
  return bad;
}

/// What is wrong with an outcome ("" = nothing); `non_finite_position` says it is a NaN/inf.
std::string outcome_problem(const IslandTask& task, const IslandOutcome& outcome,
                            bool allow_partial, bool& non_finite_position) {
  const IslandSummary a = start_of(task);
  const Eigen::Index d = a.dimension, n = a.members;
  if (!outcome.has_state) {
    const IslandSummary& m = outcome.summary;
    if (m.dimension != d || m.members != n)
      return "summary is of " + std::to_string(m.dimension) + " x " + std::to_string(m.members) +
             ", expected " + std::to_string(d) + " x " + std::to_string(n);
    std::string why = counters_problem(task, a, m.iteration, m.evaluations, outcome.log.size(),
                                       allow_partial, "summary.");
    if (!why.empty()) return why;
    if (m.best_x.size() != d)
      return "summary.best_x has " + std::to_string(m.best_x.size()) + " values, expected " +
             std::to_string(d);
    const PopulationState& g = m.migrant;
    if (g.x.rows() != d || g.x.cols() != 1 || g.fitness.size() != 1)
      return "summary.migrant is " + std::to_string(g.x.rows()) + " x " +
             std::to_string(g.x.cols()) + " with " + std::to_string(g.fitness.size()) +
             " evaluations, expected one member of " + std::to_string(d);
    const Eigen::Index aux_rows = task.state.aux.size() > 0 ? task.state.aux.rows() : 0;
    if (g.history.size() != task.state.history.size() ||
        (g.aux.size() > 0 ? g.aux.rows() : 0) != aux_rows ||
        g.aux_fitness.size() != (task.state.aux_fitness.empty() ? 0u : 1u))
      return "summary.migrant has " + std::to_string(g.history.size()) + " history matrices, " +
             std::to_string(g.aux.size() > 0 ? g.aux.rows() : 0) + " aux rows and " +
             std::to_string(g.aux_fitness.size()) + " aux evaluations; the island has " +
             std::to_string(task.state.history.size()) + ", " + std::to_string(aux_rows) +
             " and " + std::to_string(task.state.aux_fitness.empty() ? 0 : 1);
    why = state_problem(g, d, 1, "summary.migrant.", non_finite_position);
    if (why.empty()) {
      why = non_finite(m.best_x, "summary.best_x");
      non_finite_position = !why.empty();
    }
    if (!why.empty()) return why;
    why = bad_evaluation(m.best, "summary.best");
    return why.empty() ? best_problem(a, m.best) : why;
  }
  const PopulationState& s = outcome.state;
  if (s.x.rows() != d || s.x.cols() != n)
    return "x is " + std::to_string(s.x.rows()) + " x " + std::to_string(s.x.cols()) +
           ", expected " + std::to_string(d) + " x " + std::to_string(n);
  if (static_cast<Eigen::Index>(s.fitness.size()) != n)
    return "fitness has " + std::to_string(s.fitness.size()) + " values, expected " +
           std::to_string(n);
  std::string why = counters_problem(task, a, s.iteration, s.evaluations, outcome.log.size(),
                                     allow_partial, "");
  if (!why.empty()) return why;
  if (s.best_x.size() != d)
    return "best_x has " + std::to_string(s.best_x.size()) + " values, expected " +
           std::to_string(d);
  why = state_problem(s, d, n, "", non_finite_position);
  if (why.empty()) why = bad_evaluation(s.best, "best");
  return why.empty() ? best_problem(a, s.best) : why;
}

}  // namespace

OutcomeCheck check_outcome(const IslandTask& task, const IslandOutcome& outcome,
                           bool allow_partial) {
  bool nan = false;
  std::string why = outcome_problem(task, outcome, allow_partial, nan);
  if (why.empty()) return {};
  return {nan ? IslandFaultKind::nan : IslandFaultKind::malformed, std::move(why)};
}

const char* to_string(IslandFaultKind k) {
  switch (k) {
    case IslandFaultKind::none:
      return "none";
    case IslandFaultKind::liveliness_lost:
      return "liveliness_lost";
    case IslandFaultKind::deadline:
      return "deadline";
    case IslandFaultKind::malformed:
      return "malformed";
    case IslandFaultKind::nan:
      return "nan";
    case IslandFaultKind::error:
      return "error";
  }
  return "?";
}

bool parse_fault_kind(const std::string& text, IslandFaultKind& out) {
  for (IslandFaultKind k :
       {IslandFaultKind::none, IslandFaultKind::liveliness_lost, IslandFaultKind::deadline,
        IslandFaultKind::malformed, IslandFaultKind::nan, IslandFaultKind::error})
    if (text == to_string(k)) {
      out = k;
      return true;
    }
  return false;
}

std::string spot_check(const Problem& problem, const IslandOutcome& outcome, int member) {
  const PopulationState& s = outcome.has_state ? outcome.state : outcome.summary.migrant;
  auto compare = [&](const Eigen::VectorXd& x, const Evaluation& claimed, const std::string& what) {
    std::vector<Evaluation> ev;
    problem.evaluate_batch(Eigen::MatrixXd(x), ev);  // as the algorithms evaluate
    const Evaluation e = ev.at(0);
    if (same_bits(e.objective, claimed.objective) && same_bits(e.violation, claimed.violation))
      return std::string();
    return what + " claims (objective " + num(claimed.objective) + ", violation " +
           num(claimed.violation) + ") but evaluates to (" + num(e.objective) + ", " +
           num(e.violation) + ")";
  };
  const Eigen::VectorXd& best_x = outcome.has_state ? s.best_x : outcome.summary.best_x;
  const Evaluation& best = outcome.has_state ? s.best : outcome.summary.best;
  if (best_x.size() > 0) {
    std::string why = compare(best_x, best, "best");
    if (!why.empty()) return why;
  }
  if (s.x.cols() > 0 && !s.fitness.empty()) {
    const auto j = static_cast<Eigen::Index>(member % s.x.cols());
    return compare(s.x.col(j), s.fitness[static_cast<std::size_t>(j)],
                   outcome.has_state ? "member " + std::to_string(j) : std::string("migrant"));
  }
  return {};
}

namespace {

/// One island as the coordinator holds it: the latest whole state it has (`base`), the epochs run
/// since on a worker that kept the state (`replay`), the summary after the last epoch and the
/// migrant it receives before the next one.
struct Track {
  PopulationState base;
  std::vector<IslandStep> replay;
  IslandSummary now;
  std::optional<PopulationState> immigrant;
  bool current() const { return replay.empty(); }  // base is the state after the last epoch
};

/// The task of one island for one epoch. The base moves into the task when the runner always
/// answers with the whole state (it comes back in the outcome); else it is copied.
IslandTask island_task(Track& t, int island, int epoch, int gens, int total_iterations,
                       std::uint64_t seed, bool move_base, bool need_state) {
  IslandTask task;
  task.island = island;
  task.epoch = epoch;
  task.generations = gens;
  task.total_iterations = total_iterations;
  task.seed = seed;
  task.replay = t.replay;
  task.immigrant = t.immigrant;
  task.start = t.now;
  if (t.immigrant) {  // the start: the migrant replaced the worst member (only x/fitness matter here)
    const Evaluation& e = t.immigrant->fitness.front();
    if (task.start.best_x.size() == 0 || better(e, task.start.best)) {
      task.start.best = e;
      task.start.best_x = t.immigrant->x.col(0);
    }
  }
  task.need_state = need_state;
  task.state = move_base ? std::move(t.base) : t.base;
  return task;
}

/// Takes an epoch's outcome into the island's track (checked by the caller). A summary with no
/// generation (an island abandoned when the run stopped) leaves the track as it was.
void take_outcome(Track& t, IslandTask& task, IslandOutcome& o) {
  const int ran = static_cast<int>(o.log.size());
  if (o.has_state) {
    t.base = std::move(o.state);
    t.replay.clear();
    t.now = summarize(t.base);
  } else if (ran > 0) {
    t.replay.push_back({task.epoch, ran, std::move(task.immigrant)});
    t.now = std::move(o.summary);
  } else {
    return;  // abandoned: its immigrant is still to be received
  }
  t.immigrant.reset();
}

/// Checks an epoch's outcomes (a bad one is the runner's bug: std::logic_error), merges the rows
/// of the generations every island ran and takes the outcomes into the tracks. True if an island
/// stopped inside the epoch.
bool take_epoch(std::vector<IslandTask>& tasks, std::vector<IslandOutcome>& outcomes,
                const std::vector<int>& sizes, int gens, std::vector<Track>& tracks,
                std::vector<IslandSummary>& summaries, std::vector<IterationLog>& rows) {
  bool partial = false;
  std::size_t rows_common = static_cast<std::size_t>(gens);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const std::string where =
        "island runner: island " + std::to_string(k) + " epoch " + std::to_string(tasks[k].epoch);
    const OutcomeCheck why = check_outcome(tasks[k], outcomes[k], true);
    if (!why.ok())
      throw std::logic_error(where + ": " + to_string(why.kind) + ": " + why.detail);
    if (tasks[k].need_state && !outcomes[k].has_state && !outcomes[k].log.empty())
      throw std::logic_error(where + ": the task needs the whole state and the outcome has none");
    if (static_cast<int>(outcomes[k].log.size()) != gens) partial = true;
    rows_common = std::min(rows_common, outcomes[k].log.size());
  }
  for (std::size_t g = 0; g < rows_common; ++g) {
    std::vector<IterationLog> per(tasks.size());
    for (std::size_t k = 0; k < tasks.size(); ++k) per[k] = outcomes[k].log[g];
    rows.push_back(merge_rows(per, sizes));
  }
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    take_outcome(tracks[k], tasks[k], outcomes[k]);
    summaries[k] = tracks[k].now;
  }
  return partial;
}

/// The islands as the last epoch left them, with the migration that followed it, if any; what
/// only a worker holds is replayed here.
std::vector<PopulationState> final_states(const Optimizer& optimizer, const Problem& problem,
                                          std::vector<Track>& tracks, int total_iterations,
                                          std::uint64_t seed) {
  std::vector<PopulationState> out;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    Track& t = tracks[k];
    if (!t.current()) {
      IslandTask task =
          island_task(t, static_cast<int>(k), 0, 0, total_iterations, seed, true, true);
      task.immigrant.reset();
      t.base = evolve_island(optimizer, problem, task).state;
    }
    if (t.immigrant) receive_migrant(t.base, *t.immigrant);
    out.push_back(std::move(t.base));
  }
  return out;
}

}  // namespace

IslandRunResult minimize_islands(const Optimizer& optimizer, const Problem& problem,
                                 const Budget& budget, std::uint64_t seed,
                                 const IslandOptions& options, const EpochObserver& observer) {
  check_param("budget", "iterations", static_cast<long long>(budget.iterations), 1, 100000000);
  check_param("budget", "max_evaluations", static_cast<long long>(budget.max_evaluations), 0,
              std::numeric_limits<long long>::max());
  check_param("islands", "checkpoint_epochs", static_cast<long long>(options.checkpoint_epochs),
              1, kMaxCheckpointEpochs);
  const int population = optimizer.population();
  check_island_settings(options.settings, population);
  const int K = options.settings.islands;
  const int E = options.settings.migration_interval;
  const std::vector<int> sizes = island_sizes(population, K);

  ThreadIslandRunner fallback(options.runner ? 1
                                             : std::min(K, threads_or_hardware(options.threads)));
  IslandRunner& runner = options.runner ? *options.runner : fallback;
  const bool keeps = runner.keeps_states();

  IslandRunResult out;
  out.islands = K;
  OptimResult& res = out.result;

  // The start population exactly as minimize draws it, then split.
  Rng rng(seed);
  const PopulationState whole = optimizer.initialize(problem, rng);
  if (whole.x.cols() != population)
    throw std::logic_error(optimizer.name() + ": initialize gave " +
                           std::to_string(whole.x.cols()) + " members for a population of " +
                           std::to_string(population));
  std::vector<Track> tracks(static_cast<std::size_t>(K));
  std::vector<IslandSummary> summaries(static_cast<std::size_t>(K));
  {
    std::vector<PopulationState> split = split_population(whole, sizes);
    for (int k = 0; k < K; ++k) {
      Track& t = tracks[static_cast<std::size_t>(k)];
      t.base = std::move(split[static_cast<std::size_t>(k)]);
      t.now = summarize(t.base);
      summaries[static_cast<std::size_t>(k)] = t.now;
    }
  }
  res.log.push_back(make_log(whole));

  const int epochs = (budget.iterations + E - 1) / E;
  Eigen::VectorXd best_x = whole.best_x;
  Evaluation best = whole.best;
  auto refresh_best = [&] {
    for (const Track& t : tracks)  // lowest island index wins ties
      if (t.now.best_x.size() > 0 && (best_x.size() == 0 || better(t.now.best, best))) {
        best = t.now.best;
        best_x = t.now.best_x;
      }
  };
  auto total_evaluations = [&] {
    std::int64_t e = 0;
    for (const Track& t : tracks) e += t.now.evaluations;
    return e;
  };

  bool go_on = true;
  if (observer) {
    const std::vector<IterationLog> rows0 = {res.log.front()};
    EpochReport rep{0, epochs, &rows0, &summaries, &best_x, best, 0.0};
    go_on = observer(rep);
  }
  int done = 0;  // generations done by every island
  int epoch = 0;
  while (go_on && done < budget.iterations &&
         !(budget.max_evaluations > 0 && total_evaluations() >= budget.max_evaluations)) {
    if (options.stop && options.stop()) {
      go_on = false;
      break;
    }
    const int gens = std::min(E, budget.iterations - done);
    const bool last = done + gens >= budget.iterations;
    std::vector<IslandTask> tasks;
    tasks.reserve(tracks.size());
    for (int k = 0; k < K; ++k) {
      Track& t = tracks[static_cast<std::size_t>(k)];
      const bool need = !keeps || (last && options.final_states) ||
                        static_cast<int>(t.replay.size()) + 1 >= options.checkpoint_epochs;
      tasks.push_back(island_task(t, k, epoch, gens, budget.iterations, seed, !keeps, need));
    }
    const Clock::time_point t0 = Clock::now();
    std::vector<IslandOutcome> outcomes = runner.run(optimizer, problem, tasks, options.stop);
    const double epoch_time = std::chrono::duration<double>(Clock::now() - t0).count();
    if (outcomes.size() != tasks.size())
      throw std::logic_error("island runner returned " + std::to_string(outcomes.size()) +
                             " outcomes for " + std::to_string(tasks.size()) + " tasks");
    std::vector<IterationLog> rows;
    const bool partial = take_epoch(tasks, outcomes, sizes, gens, tracks, summaries, rows);
    res.log.insert(res.log.end(), rows.begin(), rows.end());
    ++epoch;
    if (partial) {  // stopped inside the epoch
      go_on = false;
      refresh_best();
      break;
    }
    done += gens;
    if (done < budget.iterations && K > 1)  // ring migration, applied as the next epoch starts
      for (int k = 0; k < K; ++k)
        tracks[static_cast<std::size_t>((k + 1) % K)].immigrant =
            tracks[static_cast<std::size_t>(k)].now.migrant;
    refresh_best();
    if (observer) {
      EpochReport rep{epoch, epochs, &rows, &summaries, &best_x, best, epoch_time};
      go_on = observer(rep);
    }
  }
  refresh_best();
  res.cancelled = !go_on;
  res.best_x = best_x;
  res.best = best;
  res.evaluations = total_evaluations();
  res.iterations = tracks.front().now.iteration;
  for (const Track& t : tracks) res.iterations = std::min(res.iterations, t.now.iteration);
  out.epochs = epoch;
  if (options.final_states) out.final = final_states(optimizer, problem, tracks, budget.iterations, seed);
  out.faults = runner.faults();
  out.workers_used = runner.workers_used();
  return out;
}

}  // namespace delta::optim
