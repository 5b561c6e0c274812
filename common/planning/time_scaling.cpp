#include "planning/time_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace delta::planning {

TrajectoryMetrics rescaled(const TrajectoryMetrics& m, double s, const JointLimits& l) {
  TrajectoryMetrics r = m;
  const double s2 = s * s, s3 = s2 * s;
  r.duration_s = m.duration_s * s;
  r.jerk_rms_sum = m.jerk_rms_sum / s3;
  r.peak_velocity = m.peak_velocity / s;
  r.peak_acceleration = m.peak_acceleration / s2;
  r.peak_jerk = m.peak_jerk / s3;
  double v = 0;
  for (int j = 0; j < 3; ++j) {
    v += std::max(0.0, r.peak_velocity[j] / l.velocity_rad_s[j] - 1.0);
    v += std::max(0.0, r.peak_acceleration[j] / l.acceleration_rad_s2[j] - 1.0);
    v += std::max(0.0, r.peak_jerk[j] / l.jerk_rad_s3[j] - 1.0);
  }
  // Unreachability does not depend on the time axis: keep its part of the violation.
  if (!m.reachable) {
    double lim = 0;
    for (int j = 0; j < 3; ++j) {
      lim += std::max(0.0, m.peak_velocity[j] / l.velocity_rad_s[j] - 1.0);
      lim += std::max(0.0, m.peak_acceleration[j] / l.acceleration_rad_s2[j] - 1.0);
      lim += std::max(0.0, m.peak_jerk[j] / l.jerk_rad_s3[j] - 1.0);
    }
    v += std::max(0.0, m.violation - lim);
  }
  r.violation = std::isfinite(v) ? v : 1e300;
  return r;
}

double min_feasible_scale(const TrajectoryMetrics& m, const JointLimits& l) {
  double s = 0;
  for (int j = 0; j < 3; ++j) {
    s = std::max(s, m.peak_velocity[j] / l.velocity_rad_s[j]);
    s = std::max(s, std::sqrt(m.peak_acceleration[j] / l.acceleration_rad_s2[j]));
    s = std::max(s, std::cbrt(m.peak_jerk[j] / l.jerk_rad_s3[j]));
  }
  return s;
}

ScaleChoice optimal_scale(const ObjectiveConfig& o, const TrajectoryMetrics& m, double s_min,
                          double s_max, double k1_0, double k2_0) {
  ScaleChoice c;
  s_max = std::max(s_max, s_min);  // a slow shape: the cap yields to the limits
  switch (o.mode) {
    case ObjectiveMode::min_time:
      c.scale = s_min;
      break;
    case ObjectiveMode::weighted: {
      const double a = o.time_weight * m.duration_s / k1_0;
      const double b = o.jerk_weight * m.jerk_rms_sum / k2_0;
      if (!(a > 0)) {
        c.scale = s_max;
      } else if (!(b > 0)) {
        c.scale = s_min;
      } else {
        c.scale = std::clamp(std::sqrt(std::sqrt(3.0 * b / a)), s_min, s_max);
      }
      break;
    }
    case ObjectiveMode::min_jerk: {
      double s = std::min(o.max_duration_s / m.duration_s, s_max);
      // T_max / T * T can round above T_max by an ulp: the duration must not exceed it
      while (s > 0 && s * m.duration_s > o.max_duration_s) s = std::nextafter(s, 0.0);
      if (s >= s_min) {
        c.scale = s;
      } else {
        c.scale = s_min;
        c.violation = s_min * m.duration_s / o.max_duration_s - 1.0;
      }
      break;
    }
  }
  if (!std::isfinite(c.scale) || !(c.scale > 0)) {
    c.scale = 1;
    c.violation = 1e300;
  }
  return c;
}

}  // namespace delta::planning
