#pragma once
// Picking from a moving belt (docs/design.md §3 "Picking from a moving belt"): the belt blend
// that brings the tool to the belt's velocity, the intercept of an object whose position depends
// on the plan's own duration, and the plan of one pick: approach, dwell on the object, lift and
// place.

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "math/nurbs.hpp"
#include "planning/config.hpp"
#include "planning/planner.hpp"
#include "planning/trajectory.hpp"

namespace delta::planning {

/// An object on the belt as the vision system reports it.
struct BeltObject {
  std::uint64_t id = 0;
  Vec3 position_m = Vec3::Zero();    ///< where it was at stamp_s [m]
  double stamp_s = 0;                ///< time of that position, on the cell's clock [s]
  Vec3 velocity_m_s = Vec3::Zero();  ///< the belt's velocity, horizontal [m/s]
  /// Where it is at t_s [m].
  Vec3 at(double t_s) const { return position_m + (t_s - stamp_s) * velocity_m_s; }
};

/// The direction of a segment's belt blend: up brings the tool from rest to the belt's velocity
/// (the approach), down from the belt's velocity to rest (the lift).
enum class BeltRamp { up, down };

/// The fraction of the belt's velocity a blend has reached at s = t / T in [0, 1]:
/// up: phi(s) = 6 s^2 - 8 s^3 + 3 s^4; down: 1 - 4 s^3 + 3 s^4 = phi(1 - s). Both leave the
/// acceleration and the jerk of the belt's side continuous: phi'(1) = phi''(1) = 0 at the touch,
/// phi'(0) = 0 at the rest end.
double belt_blend_rate(BeltRamp ramp, double s);
/// The blend's displacement factor B(t) = int_0^t phi(u / T) du as a polynomial in t [s]:
/// coefficients b[k] of t^k. B(T) = 0.6 T for both ramps.
std::array<double, 6> belt_blend_polynomial(BeltRamp ramp, double duration_s);
/// The displacement the blend adds over a whole segment, per unit of belt velocity: 0.6 T.
inline constexpr double kBeltBlendTravel = 0.6;

/// One segment of a belt pick: x(t) = y(t) + v B(t), where y is a rest-to-rest door through the
/// key points (the planner's curve) and B the blend of `ramp` over the segment's duration.
struct BeltSegment {
  std::vector<Vec3> key_points;      ///< of y [m]
  std::vector<double> intervals_s;   ///< h_1..h_n [s]
  Vec3 velocity_m_s = Vec3::Zero();  ///< the belt's velocity
  BeltRamp ramp = BeltRamp::up;
  double duration_s() const;
};
/// The segment's curve x = y + v B, exact (a non-rational quintic per span; QuinticNurbs::
/// add_polynomial). Throws std::invalid_argument on malformed key points or intervals.
QuinticNurbs segment_curve(const BeltSegment& segment);

/// What to pick and how.
struct BeltPickRequest {
  /// Heights and tolerances of the door (lift_m: the vertical corridor above the object, used
  /// to descend and to lift; lower_m: the corridor above the start and above the place;
  /// clearance_m: the transfer height). pick_m is not used (the object gives it); place_m is where
  /// the object is put down, at rest.
  PickRequest pick;
  BeltObject object;
  Vec3 start_m = Vec3::Zero();  ///< the tool, at rest, at start_time_s [m]
  double start_time_s = 0;      ///< when the plan starts, on the cell's clock [s]
  double dwell_s = 0.05;        ///< the tool follows the object this long after the touch [s]
};

/// What one segment of a pick leaves for a later pick's search (the warm start, docs/design.md
/// "Warm start of a pick stream"): the reference of its box and normalizers (the baseline's
/// intervals and jerk, or the reference it inherited when it was itself warm-started) and its
/// answer.
struct BeltSegmentShape {
  std::vector<double> reference_intervals_s;  ///< h0: the box is [min, max] factor x h0 [s]
  double reference_jerk_rms_sum = 0;          ///< kappa2 of h0, the jerk normalizer [rad/s^3]
  std::vector<double> intervals_s;            ///< the answer's intervals [s]
};
/// Both segments' shapes of one pick.
struct BeltPickShape {
  BeltSegmentShape approach, lift;
};

/// How to plan a pick beyond the request.
struct BeltPickOptions {
  /// Warm start: previous picks' shapes, nearest first (BeltPickHistory::nearest). Non-empty:
  /// each segment's search takes the first shape's reference as its box and normalizers instead
  /// of a baseline, and starts with every shape's answer in its population; a segment whose
  /// answer fails the dense check is planned cold (baseline and search).
  std::vector<BeltPickShape> warm;
  /// Called after every generation of each segment's search (the lift's generations counted
  /// after the approach's: iterations = 2 x the budget's); false stops the search (cancel, time
  /// limit), and the best answer so far is dense-checked as usual.
  ProgressFn progress;
};

/// The plan of one pick. Times are from the plan's start unless named absolute.
struct BeltPickPlan {
  BeltSegment approach;  ///< start (rest) -> touch (the belt's velocity)
  BeltSegment lift;      ///< end of the dwell (the belt's velocity) -> place (rest)
  std::uint64_t object_id = 0;  ///< the object picked (BeltObject::id)
  double start_time_s = 0;
  double dwell_s = 0;
  Vec3 touch_m = Vec3::Zero();   ///< the object's position at the touch [m]
  Vec3 depart_m = Vec3::Zero();  ///< the object's position at the end of the dwell [m]
  TrajectoryMetrics approach_metrics, dwell_metrics,
      lift_metrics;        ///< dense, at the request's step
  bool feasible = false;   ///< every segment meets the limits under the dense check
  bool optimized = false;  ///< false: the baseline (the search found nothing better)
  std::int64_t evaluations = 0;
  /// The configured objective (Eq. 5 on each segment, normalized by the segment's reference),
  /// the mean of both segments; 1 = the baselines of a cold plan.
  double objective_value = 0;
  bool warm_started = false;  ///< both segments searched from BeltPickOptions::warm
  bool stopped = false;       ///< `progress` stopped a search early
  BeltPickShape shape;        ///< what a later pick of the stream starts from

  double touch_time_s() const { return approach.duration_s(); }
  double duration_s() const { return approach.duration_s() + dwell_s + lift.duration_s(); }
  /// The tool's Cartesian jet at plan time t in [0, duration] (approach, dwell, lift).
  CartesianJet evaluate(double t_s) const;
};

/// The approach's y key points when the approach lasts t1_s: the door (planning::door_layout,
/// reversed) from the start to the touch point of y, y_T = object.at(start + t1) - 0.6 t1 v, so
/// that x(t1) = y_T + 0.6 t1 v is the object's position then. y is a virtual curve: its points
/// need not be reachable (the dense check of x is).
std::vector<Vec3> approach_key_points(const BeltPickRequest& r, double t1_s);
/// The lift's y key points when it lasts t2_s: the door from the end of the dwell to
/// place - 0.6 t2 v.
std::vector<Vec3> lift_key_points(const BeltPickRequest& r, const Vec3& depart_m, double t2_s);

/// Validates the request (finite numbers, a horizontal belt velocity, dwell >= 0, the door's
/// heights) and throws ConfigError naming the field ("belt.object.velocity_m_s", ...).
void validate_belt_pick(const DeltaGeometry& g, const BeltPickRequest& r);

/// Plans one pick: for each segment in turn (approach, then lift from where the dwell ends), the
/// baseline (centripetal interval ratios, the shortest duration that meets the limits under the
/// dense check, found by bisection since the touch point moves with the duration) and a search
/// over the intervals with cfg.optimizer (algorithm, population, iterations, seed) on cfg's
/// objective weights, normalized by the baseline. The answer of each segment is dense-verified;
/// a segment whose answer fails falls back to its baseline. Throws ConfigError for an invalid
/// request, BaselineError when no duration meets the limits.
BeltPickPlan plan_belt_pick(const TaskConfig& cfg, const BeltPickRequest& r,
                            const BeltPickOptions& options = {});

/// The objective of Eq. 5 (cfg's mode and weights) of a segment's dense metrics, normalized by a
/// reference duration and jerk (a baseline's): what the search minimizes.
double belt_segment_objective(const ObjectiveConfig& objective, const TrajectoryMetrics& m,
                              double reference_duration_s, double reference_jerk_rms_sum);

}  // namespace delta::planning
