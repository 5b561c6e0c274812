#pragma once
// Joint-space motion profiles the executor adds around a plan: the jerk-limited stop (brings a
// moving joint to rest within its velocity, acceleration and jerk limits) and the rest-to-rest
// approach move to a plan's start. Exact piecewise-polynomial profiles, no sampling error.

#include <array>
#include <vector>

#include "math/geometry.hpp"
#include "math/nurbs.hpp"
#include "math/types.hpp"
#include "planning/config.hpp"
#include "sim/motion_path.hpp"

namespace delta::sim {

/// One joint's jerk-limited stop from (q0, v0, a0) to rest: a sequence of constant-jerk segments
/// (at most three: ramp the acceleration to the braking peak, hold it, ramp it back to zero).
class JointStop {
 public:
  /// Time-optimal stop under |a| <= a_max and |j| <= j_max. v_max only enters through the
  /// initial overshoot v0 + a0|a0|/(2 j_max), which stays within v_max whenever (v0, a0) comes
  /// from a trajectory that meets the same limits. Throws std::invalid_argument on limits <= 0.
  JointStop(double q0_rad, double v0_rad_s, double a0_rad_s2, double a_max_rad_s2,
            double j_max_rad_s3);

  double duration() const { return duration_; }  ///< time to rest in [s]
  /// Position, velocity, acceleration, jerk at t_s >= 0 (held at rest after duration()).
  std::array<double, 4> evaluate(double t_s) const;
  double final_position() const;  ///< where the joint comes to rest [rad]

 private:
  struct Segment {
    double duration_s, jerk;
  };
  double q0_, v0_, a0_;
  std::vector<Segment> segments_;
  double duration_ = 0;
};

/// A joint-space profile of all three joints (stop or approach), sampled exactly.
class JointProfile {
 public:
  virtual ~JointProfile() = default;
  virtual double duration() const = 0;           ///< [s]
  virtual JointJet evaluate(double t_s) const = 0;  ///< at t in [0, duration], held after
};

/// The three joints' independent jerk-limited stops (each joint brakes at its own limits; the
/// profile ends when the slowest joint is at rest).
class StopProfile final : public JointProfile {
 public:
  StopProfile(const JointJet& start, const planning::JointLimits& limits);
  double duration() const override { return duration_; }
  JointJet evaluate(double t_s) const override;

 private:
  std::vector<JointStop> joints_;
  double duration_ = 0;
};

/// A stop that stays on the planned path: the rest of the path is re-timed, s(tau) with
/// ds/dtau = sigma(tau) = 1 - (10u^3 - 15u^4 + 6u^5), u = tau / D, from the plan's speed
/// (sigma = 1, sigma' = sigma" = 0: q and its first three derivatives are continuous) to rest
/// (sigma = sigma' = sigma" = 0) over the path from motion time t0 to t0 + D/2. D is the shortest
/// (bisection to 0.1 %) that keeps every joint within its velocity, acceleration and jerk limits
/// (checked every 0.5 ms). If no re-timing that ends before the plan's end meets the limits, the
/// rest of the plan itself is the stop (it ends at rest, on the path, within the limits).
class PathStopProfile final : public JointProfile {
 public:
  PathStopProfile(const DeltaGeometry& g, const MotionPath& curve, double t0_s,
                  const planning::JointLimits& limits);
  double duration() const override { return duration_; }
  JointJet evaluate(double t_s) const override;
  /// Length of the path travelled while braking [m].
  double distance_m() const { return distance_m_; }
  /// True if the rest of the plan is the stop (no shorter re-timing met the limits).
  bool follows_plan() const { return follow_plan_; }

 private:
  CartesianJet cartesian(double tau, double D) const;
  bool within_limits(double D) const;

  DeltaGeometry g_;
  MotionPath curve_;
  planning::JointLimits limits_;
  double t0_ = 0, D_ = 0, duration_ = 0, distance_m_ = 0;
  bool follow_plan_ = false;
};

/// Rest-to-rest quintic move q0 -> q1 (s = 10u^3 - 15u^4 + 6u^5, all joints synchronized) with
/// the shortest duration that keeps every joint within `fraction` of its limits:
/// peak |q'| = 1.875 D/T, |q''| = 5.7735 D/T^2, |q'''| = 60 D/T^3 for a displacement D.
class ApproachProfile final : public JointProfile {
 public:
  ApproachProfile(const Vec3& q0_rad, const Vec3& q1_rad, const planning::JointLimits& limits,
                  double fraction = 0.5);
  double duration() const override { return duration_; }
  JointJet evaluate(double t_s) const override;

 private:
  Vec3 q0_, dq_;
  double duration_ = 0;
};

}  // namespace delta::sim
