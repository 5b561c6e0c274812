#pragma once
// The Cartesian path an execution follows (docs/executor.md): a plan's quintic NURBS, or a belt
// pick (planning::BeltPickPlan: approach x = y + v B, the dwell on the object, the lift), with the
// pick window in which the tool must be on the moving object.

#include <optional>

#include "math/nurbs.hpp"
#include "planning/belt_pick.hpp"

namespace delta::sim {

/// Where a pick's tool must be: from the touch to the end of the dwell it follows the object.
struct PickWindow {
  double begin_s = 0;                ///< plan time of the touch [s]
  double end_s = 0;                  ///< plan time of the end of the dwell [s]
  Vec3 touch_m = Vec3::Zero();       ///< the object at the touch [m]
  Vec3 velocity_m_s = Vec3::Zero();  ///< the belt's velocity [m/s]
  bool contains(double t_s) const { return t_s >= begin_s - 1e-12 && t_s <= end_s + 1e-12; }
  /// The object's position at plan time t [m].
  Vec3 target(double t_s) const { return touch_m + (t_s - begin_s) * velocity_m_s; }
};

/// A path in plan time t in [0, duration()]. Evaluates exactly what planning::BeltPickPlan::
/// evaluate does, with the segments' curves built once.
class MotionPath {
 public:
  MotionPath() = default;
  MotionPath(QuinticNurbs curve);  // NOLINT: a plain plan is a path
  /// Throws std::invalid_argument on malformed segments (planning::segment_curve).
  explicit MotionPath(const planning::BeltPickPlan& pick);

  double duration() const { return duration_; }  ///< [s]
  /// The tool's Cartesian jet at t, clamped to [0, duration()].
  CartesianJet evaluate(double t_s) const;
  /// The pick window of a belt pick; none for a plain plan.
  const std::optional<PickWindow>& window() const { return window_; }

 private:
  QuinticNurbs first_;   // the whole plan, or a pick's approach
  QuinticNurbs second_;  // a pick's lift
  std::optional<PickWindow> window_;
  double duration_ = 0;
};

}  // namespace delta::sim
