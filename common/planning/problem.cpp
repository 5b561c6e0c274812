#include "planning/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planning/admission.hpp"
#include "planning/json.hpp"

namespace delta::planning {

namespace {

/// The uniform time scale that makes metrics m (taken at some scale) just meet the limits.
double required_scale(const TrajectoryMetrics& m, const JointLimits& l) {
  double s = 0;
  for (int j = 0; j < 3; ++j) {
    s = std::max(s, m.peak_velocity[j] / l.velocity_rad_s[j]);
    s = std::max(s, std::sqrt(m.peak_acceleration[j] / l.acceleration_rad_s2[j]));
    s = std::max(s, std::cbrt(m.peak_jerk[j] / l.jerk_rad_s3[j]));
  }
  return s;
}

constexpr double kScaleMargin = 1e-9;  // against rounding at the binding limit
/// The search grid checks the path constraints with the lateral tolerance and the limits shrunk
/// by this fraction, so that an answer at the edge of the grid check passes the dense one.
constexpr double kPathGridTighten = 0.05;

/// Per-thread scratch of TrajectoryProblem::evaluate.
struct EvalScratch {
  std::vector<Vec3> key_points;
  std::vector<double> intervals, times;
  QuinticNurbs curve;
};

}  // namespace

std::vector<double> chord_intervals(const std::vector<Vec3>& kp) {
  if (kp.size() < 2)
    throw std::invalid_argument("key_points: got fewer than 2 points; allowed: >= 2");
  std::vector<double> h(kp.size() - 1);
  double total = 0;
  for (std::size_t i = 0; i + 1 < kp.size(); ++i) {
    h[i] = (kp[i + 1] - kp[i]).norm();
    total += h[i];
  }
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(h[i] > 0))
      throw std::invalid_argument("key_points[" + std::to_string(i + 1) + "]: got " +
                                  format_point(kp[i + 1]) + "; allowed: distinct from key_points[" +
                                  std::to_string(i) + "]");
    h[i] /= total;
  }
  return h;
}

std::vector<double> centripetal_intervals(const std::vector<Vec3>& kp) {
  std::vector<double> h = chord_intervals(kp);
  double total = 0;
  for (double& x : h) total += (x = std::sqrt(x));
  for (double& x : h) x /= total;
  return h;
}

Baseline compute_baseline(const TaskConfig& cfg) {
  for (std::size_t i = 0; i < cfg.key_points.size(); ++i) {
    const IkResult ik = inverse_kinematics(cfg.geometry, cfg.key_points[i]);
    if (!ik.ok())
      throw BaselineError(BaselineFailure::key_point_unreachable,
                          "baseline: key_points[" + std::to_string(i) + "] " +
                              format_point(cfg.key_points[i]) + " is unreachable (" + ik.message +
                              ")");
  }
  Baseline b;
  // T = 1 s trial. A pick request's door uses centripetal intervals (docs/design.md §3).
  b.intervals_s = cfg.pick.enabled ? centripetal_intervals(cfg.key_points)
                                   : chord_intervals(cfg.key_points);
  const double step = cfg.sampling.dense_step_s;
  QuinticNurbs curve = build_curve(cfg.key_points, b.intervals_s);
  TrajectoryMetrics m = verify_dense(cfg.geometry, curve, cfg.limits, step);
  if (!m.reachable)
    throw BaselineError(BaselineFailure::path_unreachable,
                        "baseline: the path through the key points leaves the workspace");
  // Exact scaling from the trial's peaks; then re-check at the final times, where the dense grid
  // samples other instants (a peak can rise by the sampling error, ~1e-8 relative).
  for (int pass = 0; pass < 8; ++pass) {
    const double s = required_scale(m, cfg.limits);
    if (!(std::isfinite(s) && s > 0))
      throw BaselineError(BaselineFailure::degenerate_motion,
                          "baseline: degenerate motion (scale " + format_double(s) + ")");
    if (pass > 0 && m.violation <= 0) break;
    for (double& h : b.intervals_s) h *= s * (1.0 + kScaleMargin);
    admission::check_baseline(cfg, b.intervals_s);  // before the work the limits would make
    curve = build_curve(cfg.key_points, b.intervals_s);
    m = verify_dense(cfg.geometry, curve, cfg.limits, step);
  }
  if (m.violation > 0)
    throw BaselineError(BaselineFailure::limits_unmet,
                        "baseline: no uniform time scale meets the limits (" +
                            worst_violation(m, cfg.limits) + ")");
  if (cfg.pick.enabled) {
    m.path = verify_dense(cfg.geometry, curve, cfg.limits, step, cfg.pick).path;
    if (m.path.violation > 0)
      throw BaselineError(BaselineFailure::path_constraint_broken,
                          "baseline: the door generated from the pick request breaks a path "
                          "constraint (" +
                              worst_path_violation(m.path, cfg.pick) + ")");
  }
  b.metrics = m;
  return b;
}

TrajectoryProblem::TrajectoryProblem(TaskConfig cfg, Baseline baseline)
    : cfg_(std::move(cfg)), baseline_(std::move(baseline)) {
  const std::size_t n = baseline_.intervals_s.size();
  if (n + 1 != cfg_.key_points.size())
    throw std::invalid_argument("baseline: got " + std::to_string(n) + " intervals; allowed: " +
                                std::to_string(cfg_.key_points.size() - 1) + " (one per span)");
  if (!(baseline_.metrics.duration_s > 0 && baseline_.metrics.jerk_rms_sum > 0))
    throw std::invalid_argument("baseline: got duration " +
                                format_double(baseline_.metrics.duration_s) + " s, kappa_2 " +
                                format_double(baseline_.metrics.jerk_rms_sum) +
                                "; allowed: both > 0 (from compute_baseline)");
  for (std::size_t i = 1; i + 1 < cfg_.key_points.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (box(i)[a] > 0) offset_axis_.push_back(static_cast<int>(i) * 3 + a);
  interval_vars_ = static_cast<int>(shape_scale() ? n - 1 : n);
  const auto nv = static_cast<std::size_t>(interval_vars_);
  const int dim = static_cast<int>(nv + offset_axis_.size());
  bounds_.lower.resize(dim);
  bounds_.upper.resize(dim);
  const double ratio = std::log(cfg_.interval_max_factor / cfg_.interval_min_factor);
  for (std::size_t i = 0; i < nv; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (shape_scale()) {
      bounds_.lower[k] = -ratio;
      bounds_.upper[k] = ratio;
    } else {
      bounds_.lower[k] = cfg_.interval_min_factor * baseline_.intervals_s[i];
      bounds_.upper[k] = cfg_.interval_max_factor * baseline_.intervals_s[i];
    }
  }
  for (std::size_t d = 0; d < offset_axis_.size(); ++d) {
    const double w = box(static_cast<std::size_t>(offset_axis_[d] / 3))[offset_axis_[d] % 3];
    bounds_.lower[static_cast<Eigen::Index>(nv + d)] = -w;
    bounds_.upper[static_cast<Eigen::Index>(nv + d)] = w;
  }
  grid_limits_ = scaled(cfg_.limits, 1.0 - cfg_.sampling.grid_margin);
}

bool TrajectoryProblem::unpack(const Eigen::VectorXd& x, std::vector<double>& h,
                               std::vector<Vec3>& kp) const {
  if (x.size() != bounds_.dimension() || !x.allFinite()) return false;
  const std::size_t n = baseline_.intervals_s.size();
  const auto nv = static_cast<std::size_t>(interval_vars_);
  if (shape_scale()) {
    // Shape: h_i = b_i exp(lambda_i) (h_n = b_n), normalised to the baseline's duration.
    h.resize(n);
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      h[i] = baseline_.intervals_s[i] * (i < nv ? std::exp(x[static_cast<Eigen::Index>(i)]) : 1.0);
      total += h[i];
    }
    const double norm = baseline_.metrics.duration_s / total;
    for (double& v : h) v *= norm;
  } else {
    h.assign(x.data(), x.data() + n);
  }
  for (double v : h)
    if (!(v > 0 && std::isfinite(v))) return false;
  kp.assign(cfg_.key_points.begin(), cfg_.key_points.end());
  for (std::size_t d = 0; d < offset_axis_.size(); ++d)
    kp[static_cast<std::size_t>(offset_axis_[d] / 3)][offset_axis_[d] % 3] +=
        x[static_cast<Eigen::Index>(nv + d)];
  return true;
}

ScaleChoice TrajectoryProblem::choose_scale(const TrajectoryMetrics& m0) const {
  // The duration stays within max_factor x the baseline's (the shape is at the baseline's).
  const double s_min = min_feasible_scale(m0, grid_limits_) * (1.0 + kScaleMargin);
  return optimal_scale(cfg_.objective, m0, s_min, cfg_.interval_max_factor,
                       baseline_.metrics.duration_s, baseline_.metrics.jerk_rms_sum);
}

Candidate TrajectoryProblem::decode(const Eigen::VectorXd& x) const {
  if (x.size() != bounds_.dimension())
    throw std::invalid_argument("x: got dimension " + std::to_string(x.size()) +
                                "; allowed: " + std::to_string(bounds_.dimension()));
  Candidate c;
  if (!unpack(x, c.intervals_s, c.key_points))
    throw std::invalid_argument(
        "x: got a non-finite value or a non-positive interval; allowed: "
        "finite values within the bounds");
  if (shape_scale()) {
    double s = 1;
    shape_metrics(x, &s);
    for (double& h : c.intervals_s) h *= s;
    if (cfg_.objective.mode == ObjectiveMode::min_jerk) {
      // The sum of the scaled intervals can round a few ulp above T_max: take them off.
      const auto total = [&] {
        double t = 0;
        for (double h : c.intervals_s) t += h;
        return t;
      };
      const double t_max = cfg_.objective.max_duration_s;
      if (total() <= t_max * (1.0 + 1e-12))  // at T_max, not a shape too slow for it
        for (int k = 0; k < 16 && total() > t_max; ++k)
          for (double& h : c.intervals_s) h = std::nextafter(h, 0.0);
    }
  }
  return c;
}

Eigen::VectorXd TrajectoryProblem::encode(const Candidate& c) const {
  const std::size_t n = baseline_.intervals_s.size();
  if (c.intervals_s.size() != n || c.key_points.size() != cfg_.key_points.size())
    throw std::invalid_argument("candidate: got " + std::to_string(c.intervals_s.size()) +
                                " intervals and " + std::to_string(c.key_points.size()) +
                                " key points; allowed: " + std::to_string(n) + " and " +
                                std::to_string(n + 1));
  const auto nv = static_cast<std::size_t>(interval_vars_);
  Eigen::VectorXd x(bounds_.dimension());
  for (std::size_t i = 0; i < nv; ++i) {
    if (!(c.intervals_s[i] > 0 && c.intervals_s[n - 1] > 0))
      throw std::invalid_argument("candidate.intervals_s[" + std::to_string(i) + "]: got " +
                                  format_double(c.intervals_s[i]) + "; allowed: > 0 [s]");
    x[static_cast<Eigen::Index>(i)] =
        shape_scale() ? std::log((c.intervals_s[i] / c.intervals_s[n - 1]) /
                                 (baseline_.intervals_s[i] / baseline_.intervals_s[n - 1]))
                      : c.intervals_s[i];
  }
  // Every coordinate without a decision variable must equal the configured key point.
  for (std::size_t i = 0; i < c.key_points.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const int code = static_cast<int>(i) * 3 + a;
      const auto it = std::find(offset_axis_.begin(), offset_axis_.end(), code);
      const double off = c.key_points[i][a] - cfg_.key_points[i][a];
      if (it == offset_axis_.end()) {
        if (off != 0.0)
          throw std::invalid_argument("candidate.key_points[" + std::to_string(i) + "]: got " +
                                      format_point(c.key_points[i]) + "; allowed: coordinate " +
                                      std::to_string(a) + " fixed at " +
                                      format_double(cfg_.key_points[i][a]));
      } else {
        x[static_cast<Eigen::Index>(nv) + (it - offset_axis_.begin())] = off;
      }
    }
  return x;
}

Eigen::VectorXd TrajectoryProblem::baseline_vector() const {
  Candidate c;
  c.intervals_s = baseline_.intervals_s;
  c.key_points = cfg_.key_points;
  return encode(c);
}

TrajectoryMetrics TrajectoryProblem::shape_metrics(const Eigen::VectorXd& x, double* scale,
                                                 std::vector<JointJet>* nodes) const {
  thread_local EvalScratch sc;
  if (scale) *scale = 1.0;
  if (!unpack(x, sc.intervals, sc.key_points)) {
    TrajectoryMetrics bad;
    bad.reachable = false;
    bad.violation = 1e300;
    bad.duration_s = bad.jerk_rms_sum = std::numeric_limits<double>::quiet_NaN();
    if (nodes) nodes->clear();
    return bad;
  }
  fit_curve(sc.curve, sc.key_points, sc.intervals, sc.times);
  TrajectoryMetrics m =
      nodes ? evaluate_grid(cfg_.geometry, sc.curve, grid_limits_, cfg_.sampling.grid_per_span,
                            *nodes)
            : evaluate_grid(cfg_.geometry, sc.curve, grid_limits_, cfg_.sampling.grid_per_span);
  if (cfg_.pick.enabled)
    m.path = check_path_grid(cfg_.geometry, cfg_.pick, sc.curve, cfg_.sampling.grid_per_span,
                             kPathGridTighten);
  if (scale && shape_scale() && m.reachable) *scale = choose_scale(m).scale;
  return m;
}

TrajectoryMetrics TrajectoryProblem::grid_metrics(const Eigen::VectorXd& x) const {
  TrajectoryMetrics m = shape_metrics(x, nullptr);
  if (!shape_scale() || !m.reachable) return m;
  return rescaled(m, choose_scale(m).scale, grid_limits_);
}

optim::Evaluation TrajectoryProblem::evaluate_shape(const Eigen::VectorXd& x,
                                                   TrajectoryMetrics& shape,
                                                   std::vector<JointJet>* nodes) const {
  shape = shape_metrics(x, nullptr, nodes);
  if (!shape_scale() || !shape.reachable) return score(shape);
  return score(rescaled(shape, choose_scale(shape).scale, grid_limits_));
}

TrajectoryMetrics TrajectoryProblem::dense_metrics(const Eigen::VectorXd& x) const {
  TrajectoryMetrics m;
  verified(x, m);
  return m;
}

Candidate TrajectoryProblem::verified(const Eigen::VectorXd& x, TrajectoryMetrics& m) const {
  Candidate c = decode(x);
  QuinticNurbs curve = build_curve(c.key_points, c.intervals_s);
  m = verify_dense(cfg_.geometry, curve, cfg_.limits, cfg_.sampling.dense_step_s, cfg_.pick);
  if (!shape_scale() || !m.reachable) return c;
  const bool tighten = cfg_.objective.mode == ObjectiveMode::min_time;
  for (int pass = 0; pass < 5; ++pass) {
    const double sigma = min_feasible_scale(m, cfg_.limits) * (1.0 + kScaleMargin);
    if (!(std::isfinite(sigma) && sigma > 0)) break;
    if (m.violation <= 0 && (!tighten || pass > 0 || sigma >= 1.0)) break;
    Candidate next = c;
    for (double& h : next.intervals_s) h *= sigma;
    curve = build_curve(next.key_points, next.intervals_s);
    const TrajectoryMetrics mn =
        verify_dense(cfg_.geometry, curve, cfg_.limits, cfg_.sampling.dense_step_s, cfg_.pick);
    if (m.violation <= 0 && mn.violation > 0) break;  // tightening failed: keep the feasible one
    c = std::move(next);
    m = mn;
  }
  return c;
}

optim::Evaluation TrajectoryProblem::score(const TrajectoryMetrics& m) const {
  const double k1 = m.duration_s / baseline_.metrics.duration_s;
  const double k2 = m.jerk_rms_sum / baseline_.metrics.jerk_rms_sum;
  optim::Evaluation e;
  e.violation = m.violation + m.path.violation;
  switch (cfg_.objective.mode) {
    case ObjectiveMode::weighted:
      e.objective = cfg_.objective.time_weight * k1 + cfg_.objective.jerk_weight * k2;
      break;
    case ObjectiveMode::min_time:
      e.objective = k1;
      break;
    case ObjectiveMode::min_jerk:
      e.objective = k2;
      e.violation += std::max(0.0, m.duration_s / cfg_.objective.max_duration_s - 1.0);
      break;
  }
  if (!std::isfinite(e.violation)) e.violation = 1e300;
  return e;
}

optim::Evaluation TrajectoryProblem::evaluate(const Eigen::VectorXd& x) const {
  return score(grid_metrics(x));
}

}  // namespace delta::planning
