#include "sim/robot_model.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "math/kinematics.hpp"

namespace delta::sim {
namespace {

void require(bool ok, const char* field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << " is invalid: allowed " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

void validate(const SimParams& p) {
  require(std::isfinite(p.servo.natural_frequency_hz) && p.servo.natural_frequency_hz > 0,
          "servo.natural_frequency_hz", p.servo.natural_frequency_hz, "> 0 Hz");
  require(std::isfinite(p.servo.damping_ratio) && p.servo.damping_ratio > 0,
          "servo.damping_ratio", p.servo.damping_ratio, "> 0");
  require(std::isfinite(p.mode.frequency_hz) && p.mode.frequency_hz > 0, "mode.frequency_hz",
          p.mode.frequency_hz, "> 0 Hz");
  require(std::isfinite(p.mode.damping_ratio) && p.mode.damping_ratio > 0 &&
              p.mode.damping_ratio < 1,
          "mode.damping_ratio", p.mode.damping_ratio, "in (0, 1)");
  require(std::isfinite(p.substep_s) && p.substep_s > 0 && p.substep_s <= 1e-3, "substep_s",
          p.substep_s, "in (0, 1e-3] s");
  // RK4 is stable for w*h < 2.78; keep a wide margin so the discretization stays accurate.
  const double w_max =
      2 * kPi * std::max(p.servo.natural_frequency_hz, p.mode.frequency_hz);
  require(w_max * p.substep_s <= 0.5, "substep_s", p.substep_s,
          "<= 0.5 / (2 pi max(servo, mode frequency))");
}

PlatformJet platform_jet(const DeltaGeometry& g, const Vec3& q, const Vec3& qd, const Vec3& qdd) {
  const FkResult fk = forward_kinematics(g, q);
  if (!fk.ok()) return {};
  return platform_jet(g, fk.point_m, q, qd, qdd);
}

PlatformJet platform_jet(const DeltaGeometry& g, const Vec3& p, const Vec3& q, const Vec3& qd,
                         const Vec3& qdd) {
  // Loop closure of arm i: w_i = C_i - E_i with C_i = p + r_t u_i (platform joint) and
  // E_i = (r + L1 cos q_i) u_i - L1 sin q_i z (elbow; q positive downwards, as in Eq. 1).
  // |w_i|^2 = L2^2 differentiated once and twice gives W p' = b1 and W p'' = b2 (rows w_i^T).
  const double l1 = g.upper_arm();
  const Vec3 z_axis(0, 0, 1);
  Mat3 w_rows;
  Vec3 b1, e_dot_w, f_dot_w;
  for (int i = 0; i < 3; ++i) {
    const Vec3& u = g.arm_axis(i);
    const double s = std::sin(q[i]), c = std::cos(q[i]);
    const Vec3 w = p + (g.platform_radius() - g.base_radius() - l1 * c) * u + l1 * s * z_axis;
    const Vec3 e = s * u + c * z_axis;  // d(-E_i)/dq_i / L1
    const Vec3 f = c * u - s * z_axis;  // de/dq_i
    w_rows.row(i) = w.transpose();
    e_dot_w[i] = w.dot(e);
    f_dot_w[i] = w.dot(f);
    b1[i] = -l1 * qd[i] * e_dot_w[i];
  }
  const Eigen::PartialPivLU<Mat3> lu(w_rows);
  const double scale = w_rows.row(0).norm() * w_rows.row(1).norm() * w_rows.row(2).norm();
  if (!(std::abs(w_rows.determinant()) > 1e-9 * scale)) return {};
  PlatformJet out;
  out.p = p;
  out.pd = lu.solve(b1);
  Vec3 b2;
  for (int i = 0; i < 3; ++i) {
    const Vec3& u = g.arm_axis(i);
    const double s = std::sin(q[i]), c = std::cos(q[i]);
    const Vec3 wdot = out.pd + l1 * qd[i] * (s * u + c * z_axis);
    b2[i] = -wdot.squaredNorm() - l1 * qdd[i] * e_dot_w[i] - l1 * qd[i] * qd[i] * f_dot_w[i];
  }
  out.pdd = lu.solve(b2);
  out.ok = out.pd.allFinite() && out.pdd.allFinite();
  return out;
}

SimRobot::SimRobot(DeltaGeometry g, SimParams params, const Vec3& q0_rad)
    : g_(g), params_(params) {
  validate(params_);
  wn_ = 2 * kPi * params_.servo.natural_frequency_hz;
  zeta_ = params_.servo.damping_ratio;
  wp_ = 2 * kPi * params_.mode.frequency_hz;
  zeta_p_ = params_.mode.damping_ratio;
  reset(q0_rad);
}

void SimRobot::reset(const Vec3& q0_rad, double t0_s) {
  if (!q0_rad.allFinite()) throw std::invalid_argument("q0_rad is not finite");
  state_ = RobotState{};
  state_.t_s = t0_s;
  state_.q = q0_rad;
  const FkResult fk = forward_kinematics(g_, q0_rad);
  state_.kinematics_ok = fk.ok();
  if (fk.ok()) state_.platform_m = fk.point_m;
}

struct SimRobot::Deriv {
  Vec3 qd, qdd, xd, xdd, platform_acc;
  Vec3 p = Vec3::Zero();
  bool ok = true;
};

void SimRobot::advance(const JointReference& ref, double duration_s) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw std::invalid_argument("duration_s must be finite and > 0");
  const double ff_v = params_.servo.velocity_feedforward ? 1.0 : 0.0;
  const double ff_a = params_.servo.acceleration_feedforward ? 1.0 : 0.0;
  bool all_ok = true;
  // Right-hand side at reference time offset s (since the setpoint) and state (q, qd, x, xd).
  auto rhs = [&](double s, const Vec3& q, const Vec3& qd, const Vec3& x, const Vec3& xd) {
    Deriv d;
    const Vec3 q_ref = ref.q + ref.qd * s + 0.5 * ref.qdd * s * s;
    const Vec3 qd_ref = ref.qd + ref.qdd * s;
    d.qd = qd;
    d.qdd = ff_a * ref.qdd + wn_ * wn_ * (q_ref - q) + 2 * zeta_ * wn_ * (ff_v * qd_ref - qd);
    const PlatformJet pj = platform_jet(g_, q, qd, d.qdd);
    d.ok = pj.ok;
    d.platform_acc = pj.ok ? pj.pdd : Vec3::Zero();
    d.p = pj.p;
    d.xd = xd;
    d.xdd = -d.platform_acc - 2 * zeta_p_ * wp_ * xd - wp_ * wp_ * x;
    return d;
  };
  const int steps = std::max(1, static_cast<int>(std::ceil(duration_s / params_.substep_s - 1e-9)));
  const double h = duration_s / steps;
  RobotState& st = state_;
  for (int k = 0; k < steps; ++k) {
    const double s0 = k * h;
    const Deriv k1 = rhs(s0, st.q, st.qd, st.vib_m, st.vib_vel);
    const Deriv k2 = rhs(s0 + h / 2, st.q + h / 2 * k1.qd, st.qd + h / 2 * k1.qdd,
                         st.vib_m + h / 2 * k1.xd, st.vib_vel + h / 2 * k1.xdd);
    const Deriv k3 = rhs(s0 + h / 2, st.q + h / 2 * k2.qd, st.qd + h / 2 * k2.qdd,
                         st.vib_m + h / 2 * k2.xd, st.vib_vel + h / 2 * k2.xdd);
    const Deriv k4 = rhs(s0 + h, st.q + h * k3.qd, st.qd + h * k3.qdd, st.vib_m + h * k3.xd,
                         st.vib_vel + h * k3.xdd);
    all_ok = all_ok && k1.ok && k2.ok && k3.ok && k4.ok;
    st.q += h / 6 * (k1.qd + 2 * k2.qd + 2 * k3.qd + k4.qd);
    st.qd += h / 6 * (k1.qdd + 2 * k2.qdd + 2 * k3.qdd + k4.qdd);
    st.vib_m += h / 6 * (k1.xd + 2 * k2.xd + 2 * k3.xd + k4.xd);
    st.vib_vel += h / 6 * (k1.xdd + 2 * k2.xdd + 2 * k3.xdd + k4.xdd);
  }
  st.t_s += duration_s;
  // Outputs at the end of the interval, consistent with the new state.
  const Deriv end = rhs(duration_s, st.q, st.qd, st.vib_m, st.vib_vel);
  st.qdd = end.qdd;
  st.platform_acc = end.platform_acc;
  if (end.ok) st.platform_m = end.p;
  st.vib_acc = end.xdd;
  st.kinematics_ok = all_ok && end.ok;
}

}  // namespace delta::sim

namespace delta::sim {

double tracking_error_m(const RobotState& s, const Vec3& target_m) {
  if (!s.kinematics_ok) return std::numeric_limits<double>::infinity();
  return (s.platform_m - target_m).norm();
}

}  // namespace delta::sim
