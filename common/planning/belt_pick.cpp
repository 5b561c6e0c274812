#include "planning/belt_pick.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "math/kinematics.hpp"
#include "optim/optimizer.hpp"
#include "planning/fields.hpp"
#include "planning/json.hpp"
#include "planning/pick.hpp"
#include "planning/problem.hpp"

namespace delta::planning {
namespace {

std::string num(double v) {
  return format_double(v);
}

// What a segment is made of: its y key points as a function of its duration, the blend, where
// the object is at segment time t, and which span is the corridor above the object.
struct SegmentSpec {
  std::function<std::vector<Vec3>(double duration_s)> key_points;
  Vec3 velocity = Vec3::Zero();
  BeltRamp ramp = BeltRamp::up;
  const char* which = "approach";
  std::function<Vec3(double t_s)> object_at;  // at segment time t
  double lateral_m = 1e-3;                    // allowed distance from the object's vertical
};

// A segment of the given intervals.
BeltSegment build_segment(const SegmentSpec& spec, const std::vector<double>& intervals) {
  BeltSegment out;
  double T = 0;
  for (double h : intervals) T += h;
  out.key_points = spec.key_points(T);
  out.intervals_s = intervals;
  out.velocity_m_s = spec.velocity;
  out.ramp = spec.ramp;
  return out;
}

// A warm-started search stays within +-15 % of the nearest shape's intervals (docs/design.md "Warm
// start of a pick stream": measured against 8 and 30 %).
constexpr double kWarmBoxShare = 0.15;

// Share of the corridor's tolerance the search allows (docs/design.md "Picking from a moving
// belt").
constexpr double kCorridorSearchShare = 0.9;

// The corridor above the object: the approach's last span (down from lift_m above the touch) or
// the lift's first span (up to lift_m). Its violation: sum over `samples` samples of the span of
// max(0, distance from the moving object's vertical - lateral) / 1 mm; `worst` the largest
// distance.
double corridor_violation(const SegmentSpec& spec, const BeltSegment& s, const QuinticNurbs& c,
                          int samples, double lateral_m, double* worst = nullptr) {
  const double T = s.duration_s();
  const double t0 = spec.ramp == BeltRamp::up ? T - s.intervals_s.back() : 0.0;
  const double t1 = spec.ramp == BeltRamp::up ? T : s.intervals_s.front();
  double violation = 0, far = 0;
  for (int k = 0; k <= samples; ++k) {
    const double t = t0 + (t1 - t0) * k / samples;
    Vec3 d = c.position(t) - spec.object_at(t);
    d.z() = 0;
    const double dist = d.norm();
    far = std::max(far, dist);
    violation += std::max(0.0, dist - lateral_m) / 1e-3;
  }
  if (worst) *worst = far;
  return violation;
}

// Parts of a segment's dense check, shared with the helper thread (planning/chunks.hpp): a pick's
// latency is mostly its two dense checks (docs/design.md, "Latency of a pick").
constexpr int kDenseParts = 8;

// Dense metrics of a segment; the corridor at every dense step goes into `corridor`.
TrajectoryMetrics dense(const TaskConfig& cfg, const SegmentSpec& spec, const BeltSegment& s,
                        double& corridor) {
  const QuinticNurbs c = segment_curve(s);
  const double span = spec.ramp == BeltRamp::up ? s.intervals_s.back() : s.intervals_s.front();
  corridor = corridor_violation(
      spec, s, c, std::max(1, static_cast<int>(std::ceil(span / cfg.sampling.dense_step_s))),
      spec.lateral_m);
  return verify_dense_parts(cfg.geometry, c, cfg.limits, cfg.sampling.dense_step_s, kDenseParts);
}

bool meets_limits(const TrajectoryMetrics& m) {
  return m.reachable && m.violation <= 0;
}

// The shortest duration whose segment (centripetal ratios of its own key points) meets every
// limit and the corridor under the dense check: grow or shrink by factors to bracket it, then
// bisect to 1e-4.
BeltSegment segment_baseline(const TaskConfig& cfg, const SegmentSpec& spec,
                             TrajectoryMetrics& metrics) {
  const auto at = [&](double T, BeltSegment& s, TrajectoryMetrics& m) {
    std::vector<double> h = centripetal_intervals(spec.key_points(T));
    for (double& x : h) x *= T;
    s = build_segment(spec, h);
    double corridor = 0;
    m = dense(cfg, spec, s, corridor);
    return meets_limits(m) && corridor <= 0;
  };
  constexpr double kLongest = 20.0;  // [s]: a pick segment beyond this is not a pick
  double hi = 0.3, lo = 0;
  BeltSegment best;
  TrajectoryMetrics best_m;
  bool found = at(hi, best, best_m);
  while (!found && hi < kLongest) {
    lo = hi;
    hi *= 1.5;
    found = at(hi, best, best_m);
  }
  if (!found)
    throw BaselineError(BaselineFailure::limits_unmet,
                        std::string("belt pick ") + spec.which + ": no duration up to " +
                            num(kLongest) +
                            " s meets the joint limits, the workspace and the corridor above the "
                            "object (it may leave the workspace before the robot gets there)");
  if (lo == 0) {  // shrink until infeasible
    lo = hi;
    BeltSegment s;
    TrajectoryMetrics m;
    while (lo > 1e-3 && at(lo * 0.5, s, m)) {
      lo *= 0.5;
      best = s;
      best_m = m;
    }
    hi = lo;
    lo *= 0.5;
  }
  while (hi - lo > 1e-4 * hi) {
    const double mid = 0.5 * (lo + hi);
    BeltSegment s;
    TrajectoryMetrics m;
    if (at(mid, s, m)) {
      hi = mid;
      best = s;
      best_m = m;
    } else {
      lo = mid;
    }
  }
  metrics = best_m;
  return best;
}

// The search over a segment's intervals (the paper's box around the baseline's intervals).
class BeltSegmentProblem : public optim::Problem {
 public:
  // The box [min, max] factor x h0 and the normalizers sum(h0) and k0 (docs/design.md §3).
  BeltSegmentProblem(const TaskConfig& cfg, const SegmentSpec& spec,
                     const std::vector<double>& reference_s, double reference_jerk)
      : cfg_(cfg),
        spec_(spec),
        grid_limits_(scaled(cfg.limits, 1.0 - cfg.sampling.grid_margin)),
        t0_(0),
        k0_(std::max(1e-12, reference_jerk)) {
    const auto n = static_cast<Eigen::Index>(reference_s.size());
    bounds_.lower.resize(n);
    bounds_.upper.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double h = reference_s[static_cast<std::size_t>(i)];
      t0_ += h;
      bounds_.lower[i] = cfg.interval_min_factor * h;
      bounds_.upper[i] = cfg.interval_max_factor * h;
    }
  }
  /// Narrows the box to +-share around `centre` (within the reference's box): a warm start's
  /// local search.
  void narrow(const std::vector<double>& centre, double share) {
    for (Eigen::Index i = 0; i < bounds_.lower.size(); ++i) {
      const double c = centre[static_cast<std::size_t>(i)];
      bounds_.lower[i] = std::clamp((1 - share) * c, bounds_.lower[i], bounds_.upper[i]);
      bounds_.upper[i] = std::clamp((1 + share) * c, bounds_.lower[i], bounds_.upper[i]);
    }
  }
  std::string name() const override { return "delta-belt-segment"; }
  optim::Bounds bounds() const override { return bounds_; }
  optim::Evaluation evaluate(const Eigen::VectorXd& x) const override {
    BeltSegment s;
    if (!segment(x, s)) return {1e3, 1e3};
    const QuinticNurbs c = segment_curve(s);
    const TrajectoryMetrics m =
        evaluate_grid(cfg_.geometry, c, grid_limits_, cfg_.sampling.grid_per_span);
    optim::Evaluation e = score(m);
    // The corridor on the search's samples against 90 % of the tolerance: a margin for the
    // distance between them, as grid_margin is for the limits (the dense check takes 100 %).
    e.violation += corridor_violation(spec_, s, c, 4 * cfg_.sampling.grid_per_span,
                                      kCorridorSearchShare * spec_.lateral_m);
    return e;
  }
  bool segment(const Eigen::VectorXd& x, BeltSegment& s) const {
    std::vector<double> h(static_cast<std::size_t>(x.size()));
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      if (!(std::isfinite(x[i]) && x[i] > 0)) return false;
      h[static_cast<std::size_t>(i)] = x[i];
    }
    s = build_segment(spec_, h);
    return true;
  }
  optim::Evaluation score(const TrajectoryMetrics& m) const {
    optim::Evaluation e;
    e.violation = m.violation;
    e.objective = belt_segment_objective(cfg_.objective, m, t0_, k0_);
    return e;
  }

 private:
  const TaskConfig& cfg_;
  const SegmentSpec& spec_;
  JointLimits grid_limits_;
  double t0_, k0_;
  optim::Bounds bounds_;
};

// How much slower a curve must run to meet the limits its dense metrics exceed: a pure time
// scale s divides the velocity by s, the acceleration by s^2, the jerk by s^3.
double limit_scale(const TrajectoryMetrics& m, const JointLimits& l) {
  double s = 1;
  for (int j = 0; j < 3; ++j) {
    s = std::max(s, m.peak_velocity[j] / l.velocity_rad_s[j]);
    s = std::max(s, std::sqrt(m.peak_acceleration[j] / l.acceleration_rad_s2[j]));
    s = std::max(s, std::cbrt(m.peak_jerk[j] / l.jerk_rad_s3[j]));
  }
  return s;
}

// The dense check of a search's answer; one that fails a limit by a little (a peak between the
// grid's samples) is stretched in time by the scale its peaks ask for, plus 0.2 %, at most three
// times (the touch point moves with the duration, so a stretch is not an exact time scale).
bool dense_or_repaired(const TaskConfig& cfg, const SegmentSpec& spec,
                       const BeltSegmentProblem& problem, BeltSegment& answer,
                       TrajectoryMetrics& m) {
  for (int attempt = 0;; ++attempt) {
    double corridor = 0;
    m = dense(cfg, spec, answer, corridor);
    if (meets_limits(m) && corridor <= 0) return true;
    if (attempt == 3 || !m.reachable || corridor > 0) return false;
    const double s = std::max(1.002, 1.002 * limit_scale(m, cfg.limits));
    Eigen::VectorXd x(static_cast<Eigen::Index>(answer.intervals_s.size()));
    for (std::size_t i = 0; i < answer.intervals_s.size(); ++i)
      x[static_cast<Eigen::Index>(i)] = s * answer.intervals_s[i];
    if (!problem.segment(x, answer)) return false;
  }
}

// Called after every generation of a segment's search; false stops it.
using GenerationFn = std::function<bool(const optim::IterationLog&)>;

// What planning one segment gives.
struct SegmentOutcome {
  BeltSegment segment;
  TrajectoryMetrics metrics;
  BeltSegmentShape shape;
  double objective = 0;
  bool optimized = false, warm = false, stopped = false;
  std::int64_t evaluations = 0;
};

// The search over the box of `reference` from `members` (none: a cold search); the answer when
// it is feasible under the dense check.
bool search_segment(const TaskConfig& cfg, const SegmentSpec& spec,
                    const BeltSegmentProblem& problem, const Eigen::MatrixXd& members,
                    const GenerationFn& keep_going, SegmentOutcome& out) {
  optim::AlgorithmOptions a;
  a.population = cfg.optimizer.population;
  const std::unique_ptr<optim::Optimizer> opt = optim::make_optimizer(cfg.optimizer.algorithm, a);
  optim::Budget budget;
  budget.iterations = cfg.optimizer.iterations;
  const optim::Observer observer = [&](const optim::IterationLog& log,
                                       const optim::PopulationState&) {
    return !keep_going || keep_going(log);
  };
  const optim::OptimResult res =
      members.cols() > 0
          ? opt->minimize_from(problem, budget, cfg.optimizer.seed, members, observer)
          : opt->minimize(problem, budget, cfg.optimizer.seed, observer);
  out.evaluations += res.evaluations;
  out.stopped = out.stopped || res.cancelled;
  BeltSegment answer;
  if (!res.best.feasible() || !problem.segment(res.best_x, answer)) return false;
  TrajectoryMetrics m;
  if (!dense_or_repaired(cfg, spec, problem, answer, m)) return false;
  out.segment = answer;
  out.metrics = m;
  out.objective = problem.score(m).objective;
  return true;
}

// Baseline, search, dense verification of one segment; the baseline when the answer fails or
// does not beat it.
SegmentOutcome plan_segment_cold(const TaskConfig& cfg, const SegmentSpec& spec,
                                 const GenerationFn& keep_going) {
  SegmentOutcome out;
  TrajectoryMetrics base_m;
  const BeltSegment base = segment_baseline(cfg, spec, base_m);
  const BeltSegmentProblem problem(cfg, spec, base.intervals_s, base_m.jerk_rms_sum);
  out.shape.reference_intervals_s = base.intervals_s;
  out.shape.reference_jerk_rms_sum = base_m.jerk_rms_sum;
  const double base_objective = problem.score(base_m).objective;
  SegmentOutcome searched = out;
  if (cfg.optimizer.algorithm != "none" &&
      search_segment(cfg, spec, problem, Eigen::MatrixXd(), keep_going, searched) &&
      searched.objective < base_objective) {
    out = searched;
    out.optimized = true;
  } else {
    out.evaluations = searched.evaluations;
    out.stopped = searched.stopped;
    out.segment = base;
    out.metrics = base_m;
    out.objective = base_objective;
  }
  out.shape.intervals_s = out.segment.intervals_s;
  return out;
}

// Warm start: the search in the first shape's box from every shape's answer; cold when no
// shape fits (another door layout) or the answer fails the dense check.
SegmentOutcome plan_segment(const TaskConfig& cfg, const SegmentSpec& spec,
                            const std::vector<const BeltSegmentShape*>& warm,
                            const GenerationFn& keep_going) {
  const std::size_t n = spec.key_points(1.0).size() - 1;
  std::vector<const BeltSegmentShape*> fit;
  for (const BeltSegmentShape* w : warm)
    if (w->reference_intervals_s.size() == n && w->intervals_s.size() == n) fit.push_back(w);
  if (fit.empty() || cfg.optimizer.algorithm == "none")
    return plan_segment_cold(cfg, spec, keep_going);
  const auto count =
      std::min<std::size_t>(fit.size(), static_cast<std::size_t>(cfg.optimizer.population));
  Eigen::MatrixXd members(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(count));
  for (std::size_t j = 0; j < count; ++j)
    for (std::size_t i = 0; i < n; ++i)
      members(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = fit[j]->intervals_s[i];
  BeltSegmentProblem problem(cfg, spec, fit.front()->reference_intervals_s,
                             fit.front()->reference_jerk_rms_sum);
  problem.narrow(fit.front()->intervals_s, kWarmBoxShare);
  SegmentOutcome out;
  out.shape.reference_intervals_s = fit.front()->reference_intervals_s;
  out.shape.reference_jerk_rms_sum = fit.front()->reference_jerk_rms_sum;
  if (!search_segment(cfg, spec, problem, members, keep_going, out)) {
    SegmentOutcome cold = plan_segment_cold(cfg, spec, keep_going);
    cold.evaluations += out.evaluations;
    return cold;
  }
  out.optimized = out.warm = true;
  out.shape.intervals_s = out.segment.intervals_s;
  return out;
}

// The dwell: the tool on the object, at the belt's velocity, sampled at the dense step.
TrajectoryMetrics dwell_metrics(const TaskConfig& cfg, const BeltObject& obj, double t_touch_abs,
                                double dwell_s) {
  std::vector<TrajectorySample> samples;
  const double step = cfg.sampling.dense_step_s;
  const int count = dwell_s > 0 ? dense_sample_count(dwell_s, step) : 1;
  samples.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    TrajectorySample s;
    s.t_s = std::min(dwell_s, k * step);
    s.cart.p = obj.at(t_touch_abs + s.t_s);
    s.cart.pd = obj.velocity_m_s;
    s.reachable = joint_jet(cfg.geometry, s.cart, s.joints) < 0;
    samples.push_back(s);
  }
  TrajectoryMetrics m = check_samples(samples, cfg.limits);
  m.duration_s = dwell_s;
  return m;
}

void require_finite(const Vec3& v, const std::string& field) {
  if (!v.allFinite()) throw ConfigError(field, format_point(v), "finite coordinates [m or m/s]");
}

}  // namespace

double belt_blend_rate(BeltRamp ramp, double s) {
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
  return ramp == BeltRamp::up ? 6 * s2 - 8 * s3 + 3 * s4 : 1 - 4 * s3 + 3 * s4;
}

std::array<double, 6> belt_blend_polynomial(BeltRamp ramp, double T) {
  // up: B = T (2 s^3 - 2 s^4 + 0.6 s^5); down: B = T (s - s^4 + 0.6 s^5), s = t / T.
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T;
  if (ramp == BeltRamp::up) return {0, 0, 0, 2 / T2, -2 / T3, 0.6 / T4};
  return {0, 1, 0, 0, -1 / T3, 0.6 / T4};
}

double BeltSegment::duration_s() const {
  double T = 0;
  for (double h : intervals_s) T += h;
  return T;
}

QuinticNurbs segment_curve(const BeltSegment& s) {
  QuinticNurbs c = build_curve(s.key_points, s.intervals_s);
  const std::array<double, 6> b = belt_blend_polynomial(s.ramp, s.duration_s());
  std::array<Vec3, 6> a;
  for (std::size_t k = 0; k < 6; ++k) a[k] = b[k] * s.velocity_m_s;
  c.add_polynomial(a);
  return c;
}

CartesianJet BeltPickPlan::evaluate(double t) const {
  const double t1 = touch_time_s();
  if (t <= t1) return segment_curve(approach).evaluate(t);
  if (t <= t1 + dwell_s) {
    CartesianJet j;
    j.p = touch_m + (t - t1) * approach.velocity_m_s;
    j.pd = approach.velocity_m_s;
    return j;
  }
  return segment_curve(lift).evaluate(t - t1 - dwell_s);
}

std::vector<Vec3> approach_key_points(const BeltPickRequest& r, double t1) {
  const Vec3& v = r.object.velocity_m_s;
  PickRequest p = r.pick;
  p.enabled = true;
  p.pick_m = r.object.at(r.start_time_s + t1) - kBeltBlendTravel * t1 * v;  // y_T
  p.place_m = r.start_m;
  std::vector<Vec3> k = door_layout(p).key_points;
  std::reverse(k.begin(), k.end());
  return k;
}

std::vector<Vec3> lift_key_points(const BeltPickRequest& r, const Vec3& depart_m, double t2) {
  PickRequest p = r.pick;
  p.enabled = true;
  p.pick_m = depart_m;
  p.place_m = r.pick.place_m - kBeltBlendTravel * t2 * r.object.velocity_m_s;
  return door_layout(p).key_points;
}

void validate_belt_pick(const DeltaGeometry& g, const BeltPickRequest& r) {
  require_finite(r.object.position_m, "belt.object.position_m");
  require_finite(r.object.velocity_m_s, "belt.object.velocity_m_s");
  require_finite(r.start_m, "belt.start_m");
  require_finite(r.pick.place_m, "pick.place_m");
  const Vec3& v = r.object.velocity_m_s;
  const FieldSpec& vf = field_spec("belt.object.velocity_m_s");
  for (int j = 0; j < 3; ++j) check_field(vf, v[j], {}, j);
  if (std::abs(v.z()) > 1e-12 || v.norm() > 2.0)
    throw ConfigError("belt.object.velocity_m_s", format_point(v),
                      "a horizontal velocity (z = 0) of at most 2 m/s");
  check_field(field_spec("belt.object.stamp_s"), r.object.stamp_s);
  check_field(field_spec("belt.start_time_s"), r.start_time_s);
  check_field(field_spec("belt.dwell_s"), r.dwell_s);
  JointJet q;
  CartesianJet c;
  c.p = r.start_m;
  if (joint_jet(g, c, q) >= 0)
    throw ConfigError("belt.start_m", format_point(r.start_m), "a point in the workspace", true);
}

double belt_segment_objective(const ObjectiveConfig& o, const TrajectoryMetrics& m, double t0,
                              double k0) {
  const double k1 = m.duration_s / t0, k2 = m.jerk_rms_sum / std::max(1e-12, k0);
  switch (o.mode) {
    case ObjectiveMode::min_time:
      return k1;
    case ObjectiveMode::min_jerk:
      return k2;
    case ObjectiveMode::weighted:
      break;
  }
  return o.time_weight * k1 + o.jerk_weight * k2;
}

BeltPickPlan plan_belt_pick(const TaskConfig& cfg, const BeltPickRequest& r,
                            const BeltPickOptions& options) {
  validate_belt_pick(cfg.geometry, r);
  const Vec3& v = r.object.velocity_m_s;
  BeltPickPlan plan;
  plan.object_id = r.object.id;
  plan.start_time_s = r.start_time_s;
  plan.dwell_s = r.dwell_s;
  std::vector<const BeltSegmentShape*> warm_approach, warm_lift;
  for (const BeltPickShape& w : options.warm) {
    warm_approach.push_back(&w.approach);
    warm_lift.push_back(&w.lift);
  }
  SegmentSpec approach;
  approach.key_points = [&](double T) { return approach_key_points(r, T); };
  approach.velocity = v;
  approach.ramp = BeltRamp::up;
  approach.which = "approach";
  approach.object_at = [&](double t) { return r.object.at(r.start_time_s + t); };
  approach.lateral_m = r.pick.tolerances.lateral_m;
  const auto start = std::chrono::steady_clock::now();
  // Progress over both searches: the lift's generations follow the approach's.
  const auto progress = [&](int offset, std::int64_t evaluations) -> GenerationFn {
    if (!options.progress) return {};
    return [&options, &cfg, start, offset, evaluations](const optim::IterationLog& log) {
      PlanProgress p;
      p.iteration = offset + log.iteration;
      p.iterations = 2 * cfg.optimizer.iterations;
      p.evaluations = evaluations + log.evaluations;
      p.best_objective = log.best;
      p.elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return options.progress(p);
    };
  };
  SegmentOutcome a = plan_segment(cfg, approach, warm_approach, progress(0, 0));
  // The dwell and the lift after approach `a` (the touch point moves with its duration).
  double touch_abs = 0;
  Vec3 depart = Vec3::Zero();
  SegmentSpec lift = approach;
  lift.key_points = [&](double T) { return lift_key_points(r, depart, T); };
  lift.ramp = BeltRamp::down;
  lift.which = "lift";
  lift.object_at = [&](double t) { return r.object.at(touch_abs + r.dwell_s + t); };
  const auto after = [&](const SegmentOutcome& approach_outcome) {
    plan.approach = approach_outcome.segment;
    plan.approach_metrics = approach_outcome.metrics;
    touch_abs = r.start_time_s + plan.touch_time_s();
    plan.touch_m = r.object.at(touch_abs);
    plan.depart_m = r.object.at(touch_abs + r.dwell_s);
    plan.dwell_metrics = dwell_metrics(cfg, r.object, touch_abs, r.dwell_s);
    depart = plan.depart_m;
    return plan_segment(cfg, lift, warm_lift,
                        progress(cfg.optimizer.iterations, approach_outcome.evaluations));
  };
  SegmentOutcome l;
  try {
    l = after(a);
  } catch (const BaselineError&) {
    // An optimized approach that touches too far along the belt for any lift (the object leaves
    // the reach first): the fastest approach, the baseline, touches earliest; its lift or the
    // same error (docs/design.md, "Picking from a moving belt").
    if (!a.optimized) throw;
    TaskConfig fastest = cfg;
    fastest.optimizer.algorithm = "none";
    SegmentOutcome base = plan_segment_cold(fastest, approach, {});
    base.evaluations += a.evaluations;
    a = base;
    l = after(a);
  }
  plan.lift = l.segment;
  plan.lift_metrics = l.metrics;
  plan.evaluations = a.evaluations + l.evaluations;
  plan.optimized = a.optimized || l.optimized;
  plan.warm_started = a.warm && l.warm;
  plan.stopped = a.stopped || l.stopped;
  plan.objective_value = 0.5 * (a.objective + l.objective);
  plan.shape = {a.shape, l.shape};
  plan.feasible = meets_limits(plan.approach_metrics) && meets_limits(plan.dwell_metrics) &&
                  meets_limits(plan.lift_metrics);
  return plan;
}

}  // namespace delta::planning
