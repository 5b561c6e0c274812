#include "sim/profiles.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "math/kinematics.hpp"

namespace delta::sim {
namespace {

// Exact constant-jerk propagation over dt.
void propagate(double& q, double& v, double& a, double jerk, double dt) {
  q += v * dt + a * dt * dt / 2 + jerk * dt * dt * dt / 6;
  v += a * dt + jerk * dt * dt / 2;
  a += jerk * dt;
}

void require_limit(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream os;
    os << field << " = " << value << " is invalid: allowed > 0";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

JointStop::JointStop(double q0_rad, double v0_rad_s, double a0_rad_s2, double a_max_rad_s2,
                     double j_max_rad_s3)
    : q0_(q0_rad), v0_(v0_rad_s), a0_(a0_rad_s2) {
  require_limit(a_max_rad_s2, "a_max_rad_s2");
  require_limit(j_max_rad_s3, "j_max_rad_s3");
  if (!std::isfinite(q0_rad) || !std::isfinite(v0_rad_s) || !std::isfinite(a0_rad_s2))
    throw std::invalid_argument("JointStop: start state is not finite");
  const double amax = a_max_rad_s2, jmax = j_max_rad_s3;
  a0_ = std::clamp(a0_, -amax, amax);
  // Velocity reached if the acceleration were ramped to zero right away.
  const double v_if = v0_ + a0_ * std::abs(a0_) / (2 * jmax);
  const double tiny = 1e-12 * std::max(1.0, std::abs(v0_));
  if (std::abs(v_if) <= tiny) {
    if (a0_ != 0) segments_.push_back({std::abs(a0_) / jmax, a0_ > 0 ? -jmax : jmax});
  } else {
    // Mirror so that the joint brakes with a negative acceleration.
    const double d = v_if > 0 ? 1.0 : -1.0;
    const double v0 = d * v0_, a0 = d * a0_;
    double ap = std::sqrt(jmax * v0 + a0 * a0 / 2);  // braking peak without a hold phase
    double t2 = 0;
    if (ap > amax) {
      ap = amax;
      t2 = std::max(0.0, (v0 + a0 * a0 / (2 * jmax) - amax * amax / jmax) / amax);
    }
    const double t1 = std::max(0.0, (a0 + ap) / jmax);
    const double t3 = ap / jmax;
    if (t1 > 0) segments_.push_back({t1, -d * jmax});
    if (t2 > 0) segments_.push_back({t2, 0.0});
    if (t3 > 0) segments_.push_back({t3, d * jmax});
  }
  for (const Segment& s : segments_) duration_ += s.duration_s;
}

std::array<double, 4> JointStop::evaluate(double t_s) const {
  double q = q0_, v = v0_, a = a0_;
  double t = std::max(0.0, t_s);
  for (const Segment& s : segments_) {
    if (t < s.duration_s) {
      propagate(q, v, a, s.jerk, t);
      return {q, v, a, s.jerk};
    }
    propagate(q, v, a, s.jerk, s.duration_s);
    t -= s.duration_s;
  }
  return {q, 0.0, 0.0, 0.0};  // at rest (v, a are zero up to rounding)
}

double JointStop::final_position() const { return evaluate(duration_)[0]; }

StopProfile::StopProfile(const JointJet& start, const planning::JointLimits& limits) {
  for (int j = 0; j < 3; ++j) {
    joints_.emplace_back(start.q[j], start.qd[j], start.qdd[j], limits.acceleration_rad_s2[j],
                         limits.jerk_rad_s3[j]);
    duration_ = std::max(duration_, joints_.back().duration());
  }
}

JointJet StopProfile::evaluate(double t_s) const {
  JointJet out;
  for (int j = 0; j < 3; ++j) {
    const auto s = joints_[static_cast<std::size_t>(j)].evaluate(t_s);
    out.q[j] = s[0];
    out.qd[j] = s[1];
    out.qdd[j] = s[2];
    out.qddd[j] = s[3];
  }
  return out;
}

ApproachProfile::ApproachProfile(const Vec3& q0_rad, const Vec3& q1_rad,
                                 const planning::JointLimits& limits, double fraction)
    : q0_(q0_rad), dq_(q1_rad - q0_rad) {
  if (!(fraction > 0 && fraction <= 1)) {
    std::ostringstream os;
    os << "fraction = " << fraction << " is invalid: allowed (0, 1]";
    throw std::invalid_argument(os.str());
  }
  if (!dq_.allFinite()) throw std::invalid_argument("ApproachProfile: joints are not finite");
  for (int j = 0; j < 3; ++j) {
    const double d = std::abs(dq_[j]);
    if (d == 0) continue;
    const double v = fraction * limits.velocity_rad_s[j];
    const double a = fraction * limits.acceleration_rad_s2[j];
    const double jk = fraction * limits.jerk_rad_s3[j];
    require_limit(v, "limits.velocity_rad_s");
    require_limit(a, "limits.acceleration_rad_s2");
    require_limit(jk, "limits.jerk_rad_s3");
    duration_ = std::max({duration_, 1.875 * d / v, std::sqrt(10 / std::sqrt(3.0) * d / a),
                          std::cbrt(60 * d / jk)});
  }
}

JointJet ApproachProfile::evaluate(double t_s) const {
  JointJet out;
  if (duration_ <= 0) {
    out.q = q0_ + dq_;
    return out;
  }
  const double T = duration_;
  const double u = std::clamp(t_s / T, 0.0, 1.0);
  const double s = u * u * u * (10 - 15 * u + 6 * u * u);
  const bool moving = t_s >= 0 && t_s <= T;
  const double s1 = moving ? 30 * u * u * (1 - u) * (1 - u) / T : 0.0;
  const double s2 = moving ? 60 * u * (1 - u) * (1 - 2 * u) / (T * T) : 0.0;
  const double s3 = moving ? (60 - 360 * u + 360 * u * u) / (T * T * T) : 0.0;
  out.q = q0_ + s * dq_;
  out.qd = s1 * dq_;
  out.qdd = s2 * dq_;
  out.qddd = s3 * dq_;
  return out;
}

PathStopProfile::PathStopProfile(const DeltaGeometry& g, const MotionPath& curve, double t0_s,
                                 const planning::JointLimits& limits)
    : g_(g), curve_(curve), limits_(limits), t0_(t0_s) {
  const double T = curve_.duration();
  const double d_max = 2.0 * (T - t0_);  // s(D) = t0 + D/2 must stay within the plan
  double hi = 0;
  for (double D = 0.01; D <= d_max; D *= 1.5)
    if (within_limits(D)) {
      hi = D;
      break;
    }
  if (hi == 0 && d_max > 0 && within_limits(d_max)) hi = d_max;
  if (hi == 0) {
    follow_plan_ = true;  // the rest of the plan: on the path, within the limits, ends at rest
    duration_ = std::max(0.0, T - t0_);
  } else {
    double lo = hi / 1.5;
    for (int i = 0; i < 40 && hi - lo > 1e-3 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (within_limits(mid) ? hi : lo) = mid;
    }
    D_ = hi;
    duration_ = D_;
  }
  Vec3 prev = cartesian(0.0, D_).p;
  const int n = 400;
  for (int k = 1; k <= n; ++k) {
    const Vec3 p = cartesian(duration_ * k / n, D_).p;
    distance_m_ += (p - prev).norm();
    prev = p;
  }
}

CartesianJet PathStopProfile::cartesian(double tau, double D) const {
  const double T = curve_.duration();
  if (follow_plan_) {
    CartesianJet c = curve_.evaluate(std::min(t0_ + tau, T));
    if (t0_ + tau >= T) c.pd.setZero(), c.pdd.setZero(), c.pddd.setZero();
    return c;
  }
  const double u = std::clamp(tau / D, 0.0, 1.0);
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u, u6 = u5 * u;
  const double s = t0_ + D * (u - (2.5 * u4 - 3.0 * u5 + u6));
  const double sigma = 1.0 - (10 * u3 - 15 * u4 + 6 * u5);
  const double sigma_d = -(30 * u2 - 60 * u3 + 30 * u4) / D;
  const double sigma_dd = -(60 * u - 180 * u2 + 120 * u3) / (D * D);
  const CartesianJet c = curve_.evaluate(std::min(s, T));
  CartesianJet out;
  out.p = c.p;
  out.pd = c.pd * sigma;
  out.pdd = c.pdd * sigma * sigma + c.pd * sigma_d;
  out.pddd = c.pddd * sigma * sigma * sigma + 3.0 * c.pdd * sigma * sigma_d + c.pd * sigma_dd;
  return out;
}

bool PathStopProfile::within_limits(double D) const {
  JointJet jj;
  const int n = std::max(8, static_cast<int>(std::ceil(D / 5e-4)));
  for (int k = 0; k <= n; ++k) {
    if (joint_jet(g_, cartesian(D * k / n, D), jj) >= 0) return false;
    for (int j = 0; j < 3; ++j)
      if (!(std::abs(jj.qd[j]) <= limits_.velocity_rad_s[j] &&
            std::abs(jj.qdd[j]) <= limits_.acceleration_rad_s2[j] &&
            std::abs(jj.qddd[j]) <= limits_.jerk_rad_s3[j]))
        return false;
  }
  return true;
}

JointJet PathStopProfile::evaluate(double t_s) const {
  JointJet jj;
  const double tau = std::clamp(t_s, 0.0, duration_);
  if (joint_jet(g_, cartesian(tau, D_), jj) >= 0)
    throw std::logic_error("PathStopProfile: the checked path became unreachable");
  if (t_s >= duration_) jj.qd.setZero(), jj.qdd.setZero(), jj.qddd.setZero();  // at rest
  return jj;
}

}  // namespace delta::sim
