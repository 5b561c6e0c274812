#include "planning/pareto.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <locale>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "planning/deadline.hpp"
#include "planning/json.hpp"

namespace delta::planning {

namespace {

struct Shape {
  double duration_s, jerk_rms_sum;  // of its feasible plan
  std::vector<double> intervals_s;
  std::vector<Vec3> key_points_m;
  double invariant() const { return jerk_rms_sum * duration_s * duration_s * duration_s; }
};

double objective_of(const TaskConfig& cfg, const Baseline& b, double t, double k2) {
  const double k1n = t / b.metrics.duration_s, k2n = k2 / b.metrics.jerk_rms_sum;
  switch (cfg.objective.mode) {
    case ObjectiveMode::weighted:
      return cfg.objective.time_weight * k1n + cfg.objective.jerk_weight * k2n;
    case ObjectiveMode::min_time:
      return k1n;
    case ObjectiveMode::min_jerk:
      return k2n;
  }
  return k1n;
}

/// Thrown out of a search that its progress callback stopped: the front ends there.
struct FrontStopped {
  PlanResult plan;
};

/// The front's searches and points; a stopped search throws FrontStopped.
ParetoResult pareto_front_searches(const TaskConfig& cfg_in, int n, const PlanOptions& options,
                                   const ProgressFn& progress);

}  // namespace

ParetoResult pareto_front(const TaskConfig& cfg, int n, const PlanOptions& options,
                          const ProgressFn& progress) {
  try {
    return pareto_front_searches(cfg, n, options, progress);
  } catch (FrontStopped& s) {
    ParetoResult out;
    out.plan = std::move(s.plan);  // cancelled: no point, the stopped search's best
    return out;
  }
}

namespace {

/// The points no other point dominates (a guard: by construction they all are).
std::vector<ParetoPoint> non_dominated(const std::vector<ParetoPoint>& points) {
  std::vector<ParetoPoint> kept;
  for (const ParetoPoint& p : points) {
    bool dominated = false;
    for (const ParetoPoint& q : points)
      if (&p != &q && q.duration_s <= p.duration_s && q.jerk_rms_sum <= p.jerk_rms_sum &&
          (q.duration_s < p.duration_s || q.jerk_rms_sum < p.jerk_rms_sum))
        dominated = true;
    if (!dominated) kept.push_back(p);
  }
  return kept;
}

/// The chosen point: best under the configured objective (min-jerk: within T_max); -1 if none.
int chosen_point(const TaskConfig& cfg, const std::vector<ParetoPoint>& points) {
  int chosen = -1;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const ParetoPoint& p = points[k];
    if (cfg.objective.mode == ObjectiveMode::min_jerk &&
        p.duration_s > cfg.objective.max_duration_s * (1 + 1e-12))
      continue;
    if (chosen < 0 || p.objective_value < points[static_cast<std::size_t>(chosen)].objective_value)
      chosen = static_cast<int>(k);
  }
  return chosen;
}

/// The front's searches under one time limit: each gets what is left of it, and one that would
/// start with nothing left, or runs out of it before its plan, is left out (the front is made of
/// the shapes found); the first one always runs (docs/design.md, "Time limit"). A search its
/// progress callback stopped throws FrontStopped.
class FrontSearches {
 public:
  FrontSearches(const PlanOptions& options, const ProgressFn& progress,
                std::chrono::steady_clock::time_point t0)
      : options_(options), progress_(progress), t0_(t0) {}

  std::vector<Shape> shapes;  ///< of the feasible plans found
  int skipped = 0;            ///< searches left out at the time limit

  /// One search; nullopt when left out. Counts it in out.plans / out.evaluations.
  std::optional<PlanResult> run(const TaskConfig& c, ParetoResult& out) {
    std::optional<PlanResult> done = run_in_time(c, out.plans == 0);
    if (!done) return done;
    PlanResult& r = *done;
    if (stopped_) throw FrontStopped{std::move(r)};
    ++out.plans;
    out.evaluations += r.evaluations;
    if (r.feasible && r.metrics.violation <= 0)
      shapes.push_back(
          {r.metrics.duration_s, r.metrics.jerk_rms_sum, r.intervals_s, r.key_points_m});
    return done;
  }

 private:
  std::optional<PlanResult> run_in_time(const TaskConfig& c, bool first) {
    const ProgressFn watch = [this](const PlanProgress& p) {
      stopped_ = stopped_ || (progress_ && !progress_(p));
      return !stopped_;
    };
    if (options_.time_limit_s <= 0 || first) return plan(c, options_, watch);
    PlanOptions o = options_;
    o.time_limit_s = options_.time_limit_s -
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    try {
      if (o.time_limit_s > 0) return plan(c, o, watch);
    } catch (const TimeLimitExceeded&) {
    }
    ++skipped;
    return std::nullopt;
  }

  const PlanOptions& options_;
  const ProgressFn& progress_;
  std::chrono::steady_clock::time_point t0_;
  bool stopped_ = false;
};

ParetoResult pareto_front_searches(const TaskConfig& cfg_in, int n, const PlanOptions& options,
                                   const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (n < 2 || n > 100)
    throw ConfigError("pareto", std::to_string(n), "an integer in [2, 100] (points of the front)");
  TaskConfig cfg = cfg_in;
  cfg.formulation = Formulation::shape_scale;
  if (cfg.optimizer.algorithm == "none")
    throw ConfigError("optimizer.algorithm", "'none'",
                      "an optimizer (the front over shapes is the search's job)");
  validate(cfg);
  ParetoResult out;
  FrontSearches searches(options, progress, t0);
  std::vector<Shape>& shapes = searches.shapes;
  const auto run = [&](const TaskConfig& c) { return searches.run(c, out); };
  TaskConfig fastest = cfg;
  fastest.objective.mode = ObjectiveMode::min_time;
  const PlanResult fast = *run(fastest);  // the first search: always run
  if (!fast.feasible)
    throw ParetoError("pareto: the min-time search found no feasible plan (" + fast.message + ")");
  const Baseline& base = fast.baseline;
  PlanResult configured = fast;
  if (cfg.objective.mode != ObjectiveMode::min_time) {
    std::optional<PlanResult> c = run(cfg);
    if (c) configured = std::move(*c);
    configured.objective = to_string(cfg.objective.mode);
  }
  const double t_lo = fast.metrics.duration_s;
  double t_hi = std::max(base.metrics.duration_s, 1.2 * t_lo);
  if (cfg.objective.mode == ObjectiveMode::min_jerk)
    t_hi = std::max(t_hi, cfg.objective.max_duration_s);
  // Durations: geometric from t_lo to t_hi, with the configured plan's own duration in place of
  // the nearest interior one (so that its optimum is on the grid).
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    t[static_cast<std::size_t>(k)] = t_lo * std::pow(t_hi / t_lo, static_cast<double>(k) / (n - 1));
  const double tc = configured.feasible ? configured.metrics.duration_s : t_lo;
  if (n > 2 && tc > t_lo && tc < t_hi) {
    std::size_t best = 1;
    for (std::size_t k = 1; k + 1 < t.size(); ++k)
      if (std::abs(std::log(t[k] / tc)) < std::abs(std::log(t[best] / tc))) best = k;
    t[best] = tc;
    std::sort(t.begin(), t.end());
  }
  for (std::size_t k = 1; k + 1 < t.size(); ++k) {
    if (t[k] == tc) continue;  // the configured plan covers it
    TaskConfig c = cfg;
    c.objective.mode = ObjectiveMode::min_jerk;
    c.objective.max_duration_s = t[k];
    run(c);
  }
  // Each point: the best invariant among the shapes that reach it, slowed to t_k; the dense
  // checks have the time limit of their own, as a plan's dense verification.
  const PhaseDeadline phase(options.time_limit_s, "the Pareto front's dense checks");
  for (double tk : t) {
    const Shape* best = nullptr;
    for (const Shape& s : shapes)
      if (s.duration_s <= tk * (1 + 1e-12) && (!best || s.invariant() < best->invariant()))
        best = &s;
    if (!best) continue;
    ParetoPoint p;
    const double s = std::max(1.0, tk / best->duration_s);
    p.intervals_s = best->intervals_s;
    for (double& h : p.intervals_s) h *= s;
    p.key_points_m = best->key_points_m;
    p.metrics = verify_dense(cfg.geometry, build_curve(p.key_points_m, p.intervals_s), cfg.limits,
                             cfg.sampling.dense_step_s, cfg.pick);
    if (p.metrics.violation > 0) continue;  // cannot happen when slowing a feasible plan
    p.duration_s = p.metrics.duration_s;
    p.jerk_rms_sum = p.metrics.jerk_rms_sum;
    p.objective_value = objective_of(cfg, base, p.duration_s, p.jerk_rms_sum);
    out.points.push_back(std::move(p));
  }
  out.points = non_dominated(out.points);
  if (out.points.empty()) throw ParetoError("pareto: no feasible point");
  out.chosen = chosen_point(cfg, out.points);
  out.plan = configured;
  if (out.chosen >= 0) {
    const ParetoPoint& c = out.points[static_cast<std::size_t>(out.chosen)];
    out.plan.intervals_s = c.intervals_s;
    out.plan.key_points_m = c.key_points_m;
    out.plan.metrics = c.metrics;
    out.plan.objective_value = c.objective_value;
    out.plan.feasible = true;
    out.plan.status = PlanStatus::ok;
    out.plan.decision = Eigen::VectorXd();
  }
  out.plan.evaluations = out.evaluations;
  out.plan.message = "pareto front: " + std::to_string(out.points.size()) + " points from " +
                     std::to_string(out.plans) + " searches (" + cfg.optimizer.algorithm +
                     "); chosen: point " + std::to_string(out.chosen) + " (best " +
                     to_string(cfg.objective.mode) + "), duration " +
                     format_double(out.plan.metrics.duration_s) + " s" +
                     (searches.skipped > 0
                          ? "; time limit: " + std::to_string(searches.skipped) + " of " +
                                std::to_string(searches.skipped + out.plans) + " searches left out"
                          : std::string());
  out.wall_time_ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.plan.wall_time_ms = out.wall_time_ms;
  return out;
}

}  // namespace

std::string pareto_csv(const std::vector<ParetoPoint>& points, int chosen) {
  std::ostringstream f;
  f.imbue(std::locale::classic());
  f.precision(17);
  f << "point,duration_s,kappa2_deg_s3,objective,chosen,violation,intervals_s\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    const ParetoPoint& p = points[k];
    f << k << "," << p.duration_s << "," << rad2deg(p.jerk_rms_sum) << "," << p.objective_value
      << "," << (static_cast<int>(k) == chosen ? 1 : 0) << "," << p.metrics.violation << ",";
    for (std::size_t i = 0; i < p.intervals_s.size(); ++i) f << (i ? " " : "") << p.intervals_s[i];
    f << "\n";
  }
  return f.str();
}

std::string pareto_json(const std::vector<ParetoPoint>& points, int chosen) {
  std::ostringstream os;
  os << "[";
  for (std::size_t k = 0; k < points.size(); ++k) {
    const ParetoPoint& p = points[k];
    os << (k ? "," : "") << "{\"duration_s\":" << format_double(p.duration_s)
       << ",\"kappa2_deg_s3\":" << format_double(rad2deg(p.jerk_rms_sum))
       << ",\"objective\":" << format_double(p.objective_value)
       << ",\"chosen\":" << (static_cast<int>(k) == chosen ? "true" : "false")
       << ",\"violation\":" << format_double(p.metrics.violation) << "}";
  }
  os << "]";
  return os.str();
}

}  // namespace delta::planning
