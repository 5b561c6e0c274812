#include "sim/motion_path.hpp"

#include <algorithm>

namespace delta::sim {

MotionPath::MotionPath(QuinticNurbs curve) : first_(std::move(curve)) {
  duration_ = first_.duration();
}

MotionPath::MotionPath(const planning::BeltPickPlan& pick)
    : first_(planning::segment_curve(pick.approach)), second_(planning::segment_curve(pick.lift)) {
  PickWindow w;
  w.begin_s = first_.duration();
  w.end_s = w.begin_s + pick.dwell_s;
  w.touch_m = pick.touch_m;
  w.velocity_m_s = pick.approach.velocity_m_s;
  window_ = w;
  duration_ = w.end_s + second_.duration();
}

CartesianJet MotionPath::evaluate(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_);
  if (!window_ || t <= window_->begin_s) return first_.evaluate(t);
  if (t <= window_->end_s) {  // the dwell: on the object, at the belt's velocity
    CartesianJet j;
    j.p = window_->target(t);
    j.pd = window_->velocity_m_s;
    return j;
  }
  return second_.evaluate(t - window_->end_s);
}

}  // namespace delta::sim
