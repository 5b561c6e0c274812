#pragma once
// Exact time scaling of a motion (docs/design.md §3 "Shape and scale"). Scaling every interval by
// s keeps the path and maps t -> s t, so q' scales as 1/s, q'' as 1/s^2, q''' as 1/s^3, the
// duration kappa_1 as s and kappa_2 = sum_j sqrt(1/T int q'''_j^2 dt) as s^-3. For one shape the
// shortest feasible scale and the objective's optimal scale are therefore closed-form.

#include "planning/config.hpp"
#include "planning/trajectory.hpp"

namespace delta::planning {

/// The metrics of the same motion with every interval multiplied by s > 0: peaks / s, s^2, s^3,
/// duration * s, kappa_2 / s^3, violation recomputed against `limits`.
TrajectoryMetrics rescaled(const TrajectoryMetrics& m, double s, const JointLimits& limits);

/// The smallest s that makes rescaled(m, s) meet the limits:
/// s_min = max_j max(v_j / vmax_j, sqrt(a_j / amax_j), cbrt(j_j / jmax_j)).
double min_feasible_scale(const TrajectoryMetrics& m, const JointLimits& limits);

/// The objective's best scale of one shape.
struct ScaleChoice {
  double scale = 1;      ///< s to apply to the shape's intervals
  double violation = 0;  ///< > 0 only if no admissible s meets the objective's constraint
};

/// The best s in [s_min, s_max] for the objective, with the shape's metrics m (reachable, at
/// scale 1) and the baseline's kappa_1, kappa_2 (the normalisers of Eq. 5):
///   min-time: s = s_min;
///   weighted: f(s) = A s + B s^-3 with A = w_t k1/k1_0, B = w_j k2/k2_0, so
///             s = clamp((3B/A)^(1/4), s_min, s_max) (s_max if w_t = 0, s_min if w_j = 0);
///   min-jerk: kappa_2 falls with s, so s = min(T_max / k1, s_max); if that is below s_min, the
///             constraint cannot be met by this shape: s = s_min and violation = s_min k1/T_max
///             - 1.
/// If s_min > s_max, s_max yields: s_max = s_min (the limits come first).
ScaleChoice optimal_scale(const ObjectiveConfig& objective, const TrajectoryMetrics& m,
                          double s_min, double s_max, double baseline_duration_s,
                          double baseline_jerk_rms_sum);

}  // namespace delta::planning
