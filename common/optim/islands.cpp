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

void migrate_ring(std::vector<PopulationState>& islands) {
  const std::size_t k = islands.size();
  if (k < 2) return;
  // Snapshot every migrant (as a one-member state) and every target before replacing anything.
  std::vector<PopulationState> migrants(k);
  std::vector<int> targets(k);
  for (std::size_t i = 0; i < k; ++i) {
    const PopulationState& src = islands[i];
    const int b = best_index(src.fitness);
    PopulationState& m = migrants[i];
    m.x = src.x.col(b);
    m.fitness = {src.fitness[static_cast<std::size_t>(b)]};
    for (const Eigen::MatrixXd& h : src.history)
      m.history.push_back(h.cols() == src.x.cols() ? Eigen::MatrixXd(h.col(b)) : Eigen::MatrixXd());
    if (src.aux.cols() == src.x.cols()) m.aux = src.aux.col(b);
    if (src.aux_fitness.size() == src.fitness.size())
      m.aux_fitness = {src.aux_fitness[static_cast<std::size_t>(b)]};
    targets[(i + 1) % k] = worst_index(islands[(i + 1) % k].fitness);
  }
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t dst = (i + 1) % k;
    copy_member(migrants[i], 0, islands[dst], targets[dst]);
  }
}

IslandOutcome evolve_island(const Optimizer& optimizer, const Problem& problem,
                            const IslandTask& task, const StopFn& stop) {
  IslandOutcome out;
  out.state = task.state;
  Rng rng = Rng::derived(task.seed, static_cast<std::uint64_t>(task.island),
                         static_cast<std::uint64_t>(task.epoch));
  out.log.reserve(static_cast<std::size_t>(std::max(0, task.generations)));
  for (int g = 0; g < task.generations; ++g) {
    if (stop && stop()) break;
    optimizer.iterate(out.state, problem, rng, task.total_iterations);
    out.log.push_back(make_log(out.state));
  }
  return out;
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

/// What is wrong with an outcome ("" = nothing); `non_finite_position` says it is a NaN/inf.
std::string outcome_problem(const IslandTask& task, const IslandOutcome& outcome,
                            bool allow_partial, bool& non_finite_position) {
  const PopulationState& a = task.state;
  const PopulationState& s = outcome.state;
  const Eigen::Index d = a.x.rows(), n = a.x.cols();
  if (s.x.rows() != d || s.x.cols() != n)
    return "x is " + std::to_string(s.x.rows()) + " x " + std::to_string(s.x.cols()) +
           ", expected " + std::to_string(d) + " x " + std::to_string(n);
  if (static_cast<Eigen::Index>(s.fitness.size()) != n)
    return "fitness has " + std::to_string(s.fitness.size()) + " values, expected " +
           std::to_string(n);
  const int ran = s.iteration - a.iteration;
  if (ran > task.generations || ran < 0 || (!allow_partial && ran != task.generations))
    return "iteration = " + std::to_string(s.iteration) + ", expected " +
           std::to_string(a.iteration + task.generations);
  if (static_cast<int>(outcome.log.size()) != ran)
    return "log has " + std::to_string(outcome.log.size()) + " rows for " + std::to_string(ran) +
           " generations";
  if (s.evaluations < a.evaluations)
    return "evaluations = " + std::to_string(s.evaluations) + " < " +
           std::to_string(a.evaluations) + " before the epoch";
  for (std::size_t k = 0; k < s.history.size(); ++k)
    if (s.history[k].rows() != d || s.history[k].cols() != n)
      return "history[" + std::to_string(k) + "] is " + std::to_string(s.history[k].rows()) +
             " x " + std::to_string(s.history[k].cols()) + ", expected " + std::to_string(d) +
             " x " + std::to_string(n);
  if (s.aux.size() > 0 && s.aux.cols() != n)
    return "aux has " + std::to_string(s.aux.cols()) + " columns, expected " + std::to_string(n);
  if (!s.aux_fitness.empty() && static_cast<Eigen::Index>(s.aux_fitness.size()) != n)
    return "aux_fitness has " + std::to_string(s.aux_fitness.size()) + " values, expected " +
           std::to_string(n);
  if (s.best_x.size() != d)
    return "best_x has " + std::to_string(s.best_x.size()) + " values, expected " +
           std::to_string(d);
  std::string bad = non_finite(s.x, "x");
  for (std::size_t k = 0; bad.empty() && k < s.history.size(); ++k)
    bad = non_finite(s.history[k], "history[" + std::to_string(k) + "]");
  if (bad.empty()) bad = non_finite(s.aux, "aux");
  if (bad.empty()) bad = non_finite(s.scalars, "scalars");
  if (bad.empty() && s.quasi_newton) {
    bad = non_finite(s.quasi_newton->H, "quasi_newton.inverse_hessian");
    if (bad.empty()) bad = non_finite(s.quasi_newton->x, "quasi_newton.x");
    if (bad.empty()) bad = non_finite(s.quasi_newton->g, "quasi_newton.gradient");
  }
  if (bad.empty()) bad = non_finite(s.best_x, "best_x");
  if (!bad.empty()) {
    non_finite_position = true;
    return bad;
  }
  for (std::size_t j = 0; bad.empty() && j < s.fitness.size(); ++j)
    bad = bad_evaluation(s.fitness[j], "fitness[" + std::to_string(j) + "]");
  for (std::size_t j = 0; bad.empty() && j < s.aux_fitness.size(); ++j)
    bad = bad_evaluation(s.aux_fitness[j], "aux_fitness[" + std::to_string(j) + "]");
  if (bad.empty()) bad = bad_evaluation(s.best, "best");
  if (!bad.empty()) return bad;
  // The best so far can only improve.
  if (a.best_x.size() > 0 && better(a.best, s.best))
    return "best got worse during the epoch (objective " + num(s.best.objective) + ", violation " +
           num(s.best.violation) + " after " + num(a.best.objective) + ", " +
           num(a.best.violation) + ")";
  return "";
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
  const PopulationState& s = outcome.state;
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
  if (s.best_x.size() > 0) {
    std::string why = compare(s.best_x, s.best, "best");
    if (!why.empty()) return why;
  }
  if (s.x.cols() > 0 && !s.fitness.empty()) {
    const auto j = static_cast<Eigen::Index>(member % s.x.cols());
    return compare(s.x.col(j), s.fitness[static_cast<std::size_t>(j)],
                   "member " + std::to_string(j));
  }
  return {};
}

namespace {

/// One epoch's tasks: every island moves into its task.
std::vector<IslandTask> epoch_tasks(std::vector<PopulationState>& islands, int epoch, int gens,
                                    int total_iterations, std::uint64_t seed) {
  std::vector<IslandTask> tasks(islands.size());
  for (std::size_t k = 0; k < islands.size(); ++k) {
    IslandTask& t = tasks[k];
    t.island = static_cast<int>(k);
    t.epoch = epoch;
    t.generations = gens;
    t.total_iterations = total_iterations;
    t.seed = seed;
    t.state = std::move(islands[k]);
  }
  return tasks;
}

/// Checks an epoch's outcomes (a bad one is the runner's bug: std::logic_error), moves the
/// islands back and merges their rows of the generations every island ran. True if an island
/// stopped inside the epoch.
bool collect_epoch(const std::vector<IslandTask>& tasks, std::vector<IslandOutcome>& outcomes,
                   const std::vector<int>& sizes, int gens, std::vector<PopulationState>& islands,
                   std::vector<IterationLog>& rows) {
  const std::size_t K = tasks.size();
  bool partial = false;
  std::size_t rows_common = static_cast<std::size_t>(gens);
  for (std::size_t k = 0; k < K; ++k) {
    const OutcomeCheck why = check_outcome(tasks[k], outcomes[k], true);
    if (!why.ok())
      throw std::logic_error("island runner: island " + std::to_string(k) + " epoch " +
                             std::to_string(tasks[k].epoch) + ": " + to_string(why.kind) + ": " +
                             why.detail);
    if (static_cast<int>(outcomes[k].log.size()) != gens) partial = true;
    rows_common = std::min(rows_common, outcomes[k].log.size());
    islands[k] = std::move(outcomes[k].state);
  }
  for (std::size_t g = 0; g < rows_common; ++g) {
    std::vector<IterationLog> per(K);
    for (std::size_t k = 0; k < K; ++k) per[k] = outcomes[k].log[g];
    rows.push_back(merge_rows(per, sizes));
  }
  return partial;
}

}  // namespace

IslandRunResult minimize_islands(const Optimizer& optimizer, const Problem& problem,
                                 const Budget& budget, std::uint64_t seed,
                                 const IslandOptions& options, const EpochObserver& observer) {
  check_param("budget", "iterations", static_cast<long long>(budget.iterations), 1, 100000000);
  check_param("budget", "max_evaluations", static_cast<long long>(budget.max_evaluations), 0,
              std::numeric_limits<long long>::max());
  const int population = optimizer.population();
  check_island_settings(options.settings, population);
  const int K = options.settings.islands;
  const int E = options.settings.migration_interval;
  const std::vector<int> sizes = island_sizes(population, K);

  ThreadIslandRunner fallback(options.runner ? 1
                                             : std::min(K, threads_or_hardware(options.threads)));
  IslandRunner& runner = options.runner ? *options.runner : fallback;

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
  std::vector<PopulationState> islands = split_population(whole, sizes);
  res.log.push_back(make_log(whole));

  const int epochs = (budget.iterations + E - 1) / E;
  Eigen::VectorXd best_x = whole.best_x;
  Evaluation best = whole.best;
  auto refresh_best = [&] {
    for (const PopulationState& s : islands)  // lowest island index wins ties
      if (s.best_x.size() > 0 && (best_x.size() == 0 || better(s.best, best))) {
        best = s.best;
        best_x = s.best_x;
      }
  };
  auto total_evaluations = [&] {
    std::int64_t e = 0;
    for (const PopulationState& s : islands) e += s.evaluations;
    return e;
  };

  bool go_on = true;
  if (observer) {
    const std::vector<IterationLog> rows0 = {res.log.front()};
    EpochReport rep{0, epochs, &rows0, &islands, &best_x, best, 0.0};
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
    std::vector<IslandTask> tasks = epoch_tasks(islands, epoch, gens, budget.iterations, seed);
    const Clock::time_point t0 = Clock::now();
    std::vector<IslandOutcome> outcomes = runner.run(optimizer, problem, tasks, options.stop);
    const double epoch_time = std::chrono::duration<double>(Clock::now() - t0).count();
    if (outcomes.size() != tasks.size())
      throw std::logic_error("island runner returned " + std::to_string(outcomes.size()) +
                             " outcomes for " + std::to_string(tasks.size()) + " tasks");
    std::vector<IterationLog> rows;
    const bool partial = collect_epoch(tasks, outcomes, sizes, gens, islands, rows);
    res.log.insert(res.log.end(), rows.begin(), rows.end());
    ++epoch;
    if (partial) {  // stopped inside the epoch
      go_on = false;
      refresh_best();
      break;
    }
    done += gens;
    if (done < budget.iterations) migrate_ring(islands);
    refresh_best();
    if (observer) {
      EpochReport rep{epoch, epochs, &rows, &islands, &best_x, best, epoch_time};
      go_on = observer(rep);
    }
  }
  refresh_best();
  res.cancelled = !go_on;
  res.best_x = best_x;
  res.best = best;
  res.evaluations = total_evaluations();
  res.iterations = islands.front().iteration;
  for (const PopulationState& s : islands) res.iterations = std::min(res.iterations, s.iteration);
  out.epochs = epoch;
  out.final = std::move(islands);
  out.faults = runner.faults();
  out.workers_used = runner.workers_used();
  return out;
}

}  // namespace delta::optim
