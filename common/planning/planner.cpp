#include "planning/planner.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "planning/deadline.hpp"
#include "planning/fields.hpp"
#include "planning/json.hpp"
#include "planning/minimax_refine.hpp"
#include "planning/pick.hpp"

namespace delta::planning {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string percent_change(double now, double before) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << (100.0 * (now / before - 1.0)) << "%";
  std::string s = os.str();
  return (now >= before ? "+" : "") + s;
}

std::string fmt(double v, int precision = 6) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

/// Dense checks tried at most when falling back through earlier bests.
constexpr int kMaxFallbackChecks = 25;

/// A plan's answer: a decision vector with its dense metrics and evaluation, and how it was
/// chosen ("" = the optimizer's best as it is).
struct Answer {
  Eigen::VectorXd x;
  TrajectoryMetrics metrics;
  optim::Evaluation eval;
  std::string note;
  Candidate candidate;  ///< the verified candidate (shape-scale: the verified scale applied)
};

/// Dense verification of the optimizer's best, falling back through the earlier grid-feasible
/// bests (newest first, at most kMaxFallbackChecks), never to anything worse than the baseline.
Answer verify_with_fallback(const TrajectoryProblem& problem, const TaskConfig& cfg,
                            const Eigen::VectorXd& best_x,
                            const std::vector<Eigen::VectorXd>& bests, const Answer& baseline) {
  Answer out = baseline;
  // Dense verification of the optimizer's answer, falling back through earlier bests.
  std::vector<Eigen::VectorXd> tries;
  if (best_x.size() > 0) tries.push_back(best_x);
  for (auto it = bests.rbegin(); it != bests.rend(); ++it)
    if (tries.empty() || *it != tries.front()) tries.push_back(*it);
  bool found = false;
  std::string first_failure;
  int checks = 0;
  Eigen::VectorXd best_infeasible;
  TrajectoryMetrics best_infeasible_m;
  Candidate best_infeasible_c;
  optim::Evaluation best_infeasible_e;
  for (const Eigen::VectorXd& x : tries) {
    if (checks++ >= kMaxFallbackChecks) break;
    TrajectoryMetrics dm;
    Candidate vc = problem.verified(x, dm);
    const optim::Evaluation e = problem.score(dm);
    if (e.feasible()) {
      out.candidate = std::move(vc);
      if (checks > 1)
        out.note = "the optimizer's best failed the dense verification (" + first_failure +
                   "); answered with its most recent earlier best that passes";
      out.x = x;
      out.metrics = dm;
      out.eval = e;
      found = true;
      break;
    }
    if (checks == 1) {
      first_failure = worst_violation(dm, cfg.limits, cfg.pick);
      if (first_failure.empty()) first_failure = "duration above objective.max_duration_s";
      best_infeasible = x;
      best_infeasible_c = std::move(vc);
      best_infeasible_m = dm;
      best_infeasible_e = e;
    }
  }
  if (found && (optim::better(out.eval, baseline.eval) || !baseline.eval.feasible())) {
    // keep the optimizer's answer
  } else if (baseline.eval.feasible()) {
    out.x = baseline.x;
    out.candidate = baseline.candidate;
    out.metrics = baseline.metrics;
    out.eval = baseline.eval;
    out.note =
        found ? "the optimizer found nothing better than the baseline; answered with the baseline"
              : "no optimizer candidate passed the dense verification" +
                    (first_failure.empty() ? std::string() : " (" + first_failure + ")") +
                    "; answered with the baseline";
  } else if (!found && best_infeasible.size() > 0 &&
             optim::better(best_infeasible_e, baseline.eval)) {
    out.x = best_infeasible;
    out.candidate = best_infeasible_c;
    out.metrics = best_infeasible_m;
    out.eval = best_infeasible_e;
  }
  return out;
}

/// The first part of a plan's message: the answer against the baseline, how it stopped, islands.
std::string plan_summary(const TaskConfig& cfg, const PlanResult& r, const TrajectoryMetrics& m,
                         bool timed_out, int iterations, int migration_interval) {
  const double k1 = r.baseline.metrics.duration_s, k2 = r.baseline.metrics.jerk_rms_sum;
  std::string head = cfg.optimizer.algorithm + ": duration " + fmt(m.duration_s) + " s (" +
                     percent_change(m.duration_s, k1) + " vs baseline), kappa2 " +
                     fmt(rad2deg(m.jerk_rms_sum)) + " deg/s^3 (" +
                     percent_change(m.jerk_rms_sum, k2) + ")";
  if (r.cancelled)
    head += timed_out
                ? "; stopped at the time limit after " + std::to_string(iterations) + " iterations"
                : "; cancelled after " + std::to_string(iterations) + " iterations";
  if (r.islands > 1)
    head +=
        "; " + std::to_string(r.islands) + " islands, migration every " +
        std::to_string(migration_interval) + " generations, " +
        (r.workers_used > 0 ? std::to_string(r.workers_used) + " worker(s)"
                            : std::string("in-process")) +
        (r.faults.empty() ? std::string()
                          : ", " + std::to_string(r.faults.size()) + " worker fault(s) handled");
  return head;
}

/// What the optimizer's run gave the plan.
struct SearchOutcome {
  optim::OptimResult res;
  std::vector<Eigen::VectorXd> bests;  // distinct grid-feasible bests, oldest first
  bool timed_out = false, cancelled = false;
  int workers_used = 0;
  std::vector<optim::IslandFault> faults;
};

/// Runs the optimizer on the problem (one population, or islands for K > 1), recording every
/// distinct feasible best and reporting progress; stops at the time limit or a cancel.
SearchOutcome run_search(const TaskConfig& cfg, const PlanOptions& options,
                         const TrajectoryProblem& problem, const Baseline& baseline,
                         const ProgressFn& progress, Clock::time_point t0) {
  optim::AlgorithmOptions aopt = options.algorithm;
  aopt.population = cfg.optimizer.population;
  const std::unique_ptr<optim::Optimizer> opt = optim::make_optimizer(cfg.optimizer.algorithm, aopt);
  optim::Budget budget;
  budget.iterations = cfg.optimizer.iterations;
  SearchOutcome out;
  std::vector<Eigen::VectorXd>& bests = out.bests;
  bool& timed_out = out.timed_out;
  bool& cancelled = out.cancelled;
  // After every iteration (K = 1) or every epoch (islands): record the best, report progress.
  const auto note_iteration = [&](const optim::IterationLog& log, const optim::Evaluation& best,
                                  const Eigen::VectorXd& best_x) {
    if (best.feasible() && best_x.size() > 0 && (bests.empty() || bests.back() != best_x))
      bests.push_back(best_x);
    bool go = true;
    if (progress) {
      PlanProgress p;
      p.iteration = log.iteration;
      p.iterations = cfg.optimizer.iterations;
      p.evaluations = log.evaluations;
      p.best_objective = log.best;
      p.elapsed_s = seconds_since(t0);
      if (!progress(p)) {
        go = false;
        cancelled = true;
      }
    }
    if (options.time_limit_s > 0 && seconds_since(t0) >= options.time_limit_s) {
      go = false;
      timed_out = true;
    }
    return go;
  };
  if (options.islands.islands <= 1) {
    out.res = opt->minimize(problem, budget, cfg.optimizer.seed,
                            [&](const optim::IterationLog& log, const optim::PopulationState& st) {
                              return note_iteration(log, st.best, st.best_x);
                            });
    return out;
  }
  const std::unique_ptr<optim::IslandRunner> runner =
      options.island_runner ? options.island_runner(cfg, aopt, baseline) : nullptr;
  std::atomic<bool> out_of_time{false};
  optim::IslandOptions io;
  io.settings = options.islands;
  io.runner = runner.get();
  io.final_states = false;  // a plan needs the best only: the islands may stay on the workers
  io.stop = [&] {  // polled between generations: a time limit does not wait for the epoch
    if (options.time_limit_s > 0 && seconds_since(t0) >= options.time_limit_s) out_of_time = true;
    return out_of_time.load();
  };
  optim::IslandRunResult ir = optim::minimize_islands(
      *opt, problem, budget, cfg.optimizer.seed, io, [&](const optim::EpochReport& e) {
        return note_iteration(e.rows->back(), e.best, *e.best_x);
      });
  out.res = std::move(ir.result);
  timed_out = timed_out || out_of_time;
  out.workers_used = ir.workers_used;
  out.faults = std::move(ir.faults);
  return out;
}

/// Sets a plan's status when its answer fails a constraint, and puts why before the message.
void mark_infeasible(PlanResult& r, const TaskConfig& cfg, std::string& note) {
  r.status = PlanStatus::limits_violated;
  std::string why = worst_violation(r.metrics, cfg.limits, cfg.pick);
  if (cfg.objective.mode == ObjectiveMode::min_jerk &&
      r.metrics.duration_s > cfg.objective.max_duration_s) {
    // The shortest duration found that meets every limit: the answer itself when it does
    // (shape-scale: the search minimised the duration), else the baseline's.
    const double shortest = why.empty() ? r.metrics.duration_s : r.baseline.metrics.duration_s;
    if (why.empty()) r.status = PlanStatus::infeasible;
    why = (why.empty() ? std::string() : why + "; ") + "objective.max_duration_s: got " +
          fmt(cfg.objective.max_duration_s) +
          " s; allowed: >= the shortest feasible duration found, " + fmt(shortest) + " s";
  }
  note = "no candidate meets every constraint: " + why + "; " + note;
}

}  // namespace

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::ok:
      return "ok";
    case PlanStatus::limits_violated:
      return "limits_violated";
    case PlanStatus::infeasible:
      return "infeasible";
    case PlanStatus::unreachable:
      return "unreachable";
    case PlanStatus::cancelled:
      return "cancelled";
  }
  return "internal_error";  // not reached: every enumerator is named above
}

bool parse_plan_status(const std::string& text, PlanStatus& out) {
  for (PlanStatus s : {PlanStatus::ok, PlanStatus::limits_violated, PlanStatus::infeasible,
                       PlanStatus::unreachable, PlanStatus::cancelled})
    if (text == to_string(s)) {
      out = s;
      return true;
    }
  return false;
}

void check_island_options(const optim::IslandSettings& o, int population,
                          const std::string& prefix) {
  FieldNaming naming;
  naming.spelling = Spelling::idl;  // the island fields are not in the file: their own paths
  if (prefix.empty() || prefix == "islands.") {
    naming.prefix = "";
  } else {
    naming.prefix = prefix;
  }
  check_island_options(o, population, naming);
}

void check_island_options(const optim::IslandSettings& o, int population,
                          const FieldNaming& naming) {
  const FieldSpec& k = field_spec("islands.islands");
  check_field(k, static_cast<std::int64_t>(o.islands), naming);
  if (o.islands > population)
    throw ConfigError(
        naming.path(k), std::to_string(o.islands),
        "an integer in [1, " + std::to_string(population) + "] (at most the population)");
  check_field(field_spec("islands.migration_interval"),
              static_cast<std::int64_t>(o.migration_interval), naming);
  check_field(field_spec("islands.max_workers"), static_cast<std::int64_t>(o.max_workers), naming);
}

PlanResult plan(const TaskConfig& cfg_in, const PlanOptions& options, const ProgressFn& progress) {
  const Clock::time_point t0 = Clock::now();
  check_field(field_spec("time_limit_s"), options.time_limit_s);
  if (options.algorithm.population < 0)
    throw std::invalid_argument("population: got " + std::to_string(options.algorithm.population) +
                                "; allowed: 0 (use the config) or an integer >= 4");
  TaskConfig cfg = cfg_in;
  if (options.algorithm.population > 0) cfg.optimizer.population = options.algorithm.population;
  apply_pick(cfg);  // a pick request's key points always follow from it
  validate(cfg);
  check_algorithm_options(options.algorithm);
  check_island_options(options.islands, cfg.optimizer.population);

  PlanResult r;
  r.algorithm = cfg.optimizer.algorithm;
  r.seed = cfg.optimizer.seed;
  r.objective = to_string(cfg.objective.mode);
  {
    const PhaseDeadline phase(options.time_limit_s, "the baseline");
    r.baseline = compute_baseline(cfg);
  }
  const TrajectoryProblem problem(cfg, r.baseline);
  const Eigen::VectorXd base_x = problem.baseline_vector();
  const optim::Evaluation base_eval = problem.score(r.baseline.metrics);

  Eigen::VectorXd answer = base_x;
  const Candidate base_c{r.baseline.intervals_s, cfg.key_points};  // the baseline as it is
  Candidate answer_candidate = base_c;
  TrajectoryMetrics answer_metrics = r.baseline.metrics;
  optim::Evaluation answer_eval = base_eval;
  std::string note;

  if (cfg.optimizer.algorithm == "none") {
    note =
        "baseline (no optimization): chord-length intervals scaled uniformly to the shortest "
        "duration that meets every limit";
  } else {
    SearchOutcome search = run_search(cfg, options, problem, r.baseline, progress, t0);
    optim::OptimResult& res = search.res;
    const bool timed_out = search.timed_out;
    // min-time, min-jerk: the minimax refinement of the search's best (docs/design.md §3),
    // unless the plan was stopped early; its evaluations count in the plan's.
    MinimaxRefineResult refined;
    if (!(timed_out || search.cancelled || res.cancelled)) {
      refined = refine_search_result(problem, res, default_refine_evaluations(problem));
      if (refined.improved) search.bests.push_back(res.best_x);
    }
    r.workers_used = search.workers_used;
    r.faults = std::move(search.faults);
    r.islands = options.islands.islands;
    r.log = res.log;
    r.evaluations = res.evaluations;
    r.cancelled = res.cancelled || search.cancelled || timed_out;

    // Dense verification of the optimizer's answer (falling back through earlier bests) has
    // time_limit_s of its own after a search that used it up (docs/design.md, "Time limit").
    const PhaseDeadline phase(options.time_limit_s, "the dense verification");
    const Answer chosen = verify_with_fallback(problem, cfg, res.best_x, search.bests,
                                               {base_x, r.baseline.metrics, base_eval, "", base_c});
    answer = chosen.x;
    answer_metrics = chosen.metrics;
    answer_eval = chosen.eval;
    note = chosen.note;
    answer_candidate = chosen.candidate;
    const std::string head =
        plan_summary(cfg, r, answer_metrics, timed_out, res.iterations,
                     options.islands.migration_interval);
    const std::string refine_note =
        refined.runs > 0 ? "minimax refinement: " + std::to_string(refined.evaluations) +
                               " of the " + std::to_string(res.evaluations) + " evaluations"
                         : std::string();
    note = note.empty() ? head : head + "; " + note;
    if (!refine_note.empty()) note += "; " + refine_note;
  }

  r.decision = answer;
  r.intervals_s = answer_candidate.intervals_s;
  r.key_points_m = answer_candidate.key_points;
  r.metrics = answer_metrics;
  r.objective_value = answer_eval.objective;
  r.feasible = answer_eval.feasible();
  if (!r.feasible) mark_infeasible(r, cfg, note);
  r.message = note;
  r.wall_time_ms = 1e3 * seconds_since(t0);
  return r;
}

}  // namespace delta::planning
