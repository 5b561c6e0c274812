#pragma once
// A candidate trajectory (key points + interval times) and its checks: the fast search-grid
// evaluation and the dense verification (docs/design.md §3 "The planning problem").

#include <string>
#include <vector>

#include "math/kinematics.hpp"
#include "math/nurbs.hpp"
#include "planning/config.hpp"

namespace delta::planning {

/// Peaks and costs of a joint trajectory.
struct TrajectoryMetrics {
  bool reachable = true;                  ///< every checked point has an IK solution
  double duration_s = 0;                  ///< kappa_1 = sum h_i [s]
  double jerk_rms_sum = 0;                ///< kappa_2 = sum_j sqrt(1/T int q'''_j^2 dt) [rad/s^3]
  Vec3 peak_velocity = Vec3::Zero();      ///< max |q'_j| [rad/s]
  Vec3 peak_acceleration = Vec3::Zero();  ///< max |q''_j| [rad/s^2]
  Vec3 peak_jerk = Vec3::Zero();          ///< max |q'''_j| [rad/s^3]
  /// Total normalized limit violation: sum over joints and orders of max(0, peak/limit - 1),
  /// plus 1 + (unreached fraction) when a point is unreachable. 0 = meets every limit.
  double violation = 0;
  /// Path constraints (checked only for pick requests; path.violation is not in `violation`).
  PathMetrics path;
};

/// Builds the NURBS of a candidate. Throws std::invalid_argument on malformed input.
QuinticNurbs build_curve(const std::vector<Vec3>& key_points,
                         const std::vector<double>& intervals_s);
/// Same, re-fitting `curve` in place (hot path): `times_scratch` receives the key-point times.
void fit_curve(QuinticNurbs& curve, const std::vector<Vec3>& key_points,
               const std::vector<double>& intervals_s, std::vector<double>& times_scratch);

/// Fast check on the search grid. Each span is sampled at the grid_per_span + 1 Gauss-Lobatto
/// nodes of the span (ends shared with the neighbours); the same nodes give the quadrature of
/// kappa_2 (exact for polynomials of degree 2 grid_per_span - 1). Peaks are refined locally:
/// velocity and acceleration by the cubic Hermite interpolant (slopes from the next order) on each
/// interval where the slope changes sign; jerk by two parabolic steps (new evaluations) from every
/// local maximum of the samples within 10% of the largest. Samples are exact values of the curve.
/// Allocation-free after a warm-up (thread_local scratch); thread-safe.
TrajectoryMetrics evaluate_grid(const DeltaGeometry& g, const QuinticNurbs& curve,
                                const JointLimits& limits, int grid_per_span);
/// Same, and the joint rates at the grid's Gauss-Lobatto nodes (span_count * grid_per_span + 1,
/// in time order; zero at an unreachable node) into `nodes`: smooth functions of the key points
/// and times, unlike the refined peaks (the minimax refinement's constraints).
TrajectoryMetrics evaluate_grid(const DeltaGeometry& g, const QuinticNurbs& curve,
                                const JointLimits& limits, int grid_per_span,
                                std::vector<JointJet>& nodes);

/// Dense verification at step_s spacing (<= 1e-4 s) over [0, T], endpoints included.
TrajectoryMetrics verify_dense(const DeltaGeometry& g, const QuinticNurbs& curve,
                               const JointLimits& limits, double step_s);
/// Largest `parts` of verify_dense_parts.
inline constexpr int kMaxDenseParts = 16;
/// The same check in `parts` consecutive parts of the grid (whole batches of samples), run on
/// this thread and the helper thread of run_chunks (planning/chunks.hpp): each part's peaks and
/// its samples' q'''^2, then kappa_2's trapezoidal sum in order on this thread, so the metrics are
/// verify_dense's bit for bit. The time limit is checked before and after the parts.
TrajectoryMetrics verify_dense_parts(const DeltaGeometry& g, const QuinticNurbs& curve,
                                     const JointLimits& limits, double step_s, int parts);
/// The dense check evaluates the position constraints (depart, approach, floor, clearance) at
/// every sample and the workspace and passive-joint ones every kDensePassiveSpacing_s: smooth
/// angles whose extremum a 1 ms grid misses by at most a (dt/2)^2 / 2 (2.5e-4 deg at 2000 deg/s^2).
inline constexpr double kDensePassiveSpacing_s = 1e-3;
/// Samples between two workspace/passive checks of the dense grid at step_s (>= 1).
int dense_passive_stride(double step_s);
/// Same, and the path constraints of `pick` on the same samples (if pick.enabled).
TrajectoryMetrics verify_dense(const DeltaGeometry& g, const QuinticNurbs& curve,
                               const JointLimits& limits, double step_s, const PickRequest& pick);

/// One sample of the joint trajectory, for CSV output and the executor.
struct TrajectorySample {
  double t_s = 0;
  CartesianJet cart;
  JointJet joints;
  bool reachable = true;
};
/// Number of samples of the dense grid over [0, T]: k * step_s for k = 0..floor(T/step_s), plus
/// T itself when it is not on the grid.
int dense_sample_count(double duration_s, double step_s);

/// Samples [0, T] at step_s, endpoints included.
std::vector<TrajectorySample> sample(const DeltaGeometry& g, const QuinticNurbs& curve,
                                     double step_s);

/// Checks given samples (e.g. read from a CSV) against the limits: peaks of the sampled values,
/// kappa_2 by the trapezoidal rule, reachability from the samples' flags.
TrajectoryMetrics check_samples(const std::vector<TrajectorySample>& samples,
                                const JointLimits& limits);
/// Same, and the path constraints of `pick` on the samples' positions (if pick.enabled).
TrajectoryMetrics check_samples(const std::vector<TrajectorySample>& samples,
                                const JointLimits& limits, const DeltaGeometry& g,
                                const PickRequest& pick);

/// Limits and path constraints both met.
inline bool meets_all(const TrajectoryMetrics& m) {
  return m.reachable && m.violation <= 0 && m.path.violation <= 0;
}

/// The worst violated limit, e.g. "velocity of joint 2: 650.1 deg/s > 600 deg/s" (empty if none).
std::string worst_violation(const TrajectoryMetrics& m, const JointLimits& limits);
/// Same, then the worst violated path constraint of `pick` (planning/path_constraints.hpp).
std::string worst_violation(const TrajectoryMetrics& m, const JointLimits& limits,
                            const PickRequest& pick);

}  // namespace delta::planning
