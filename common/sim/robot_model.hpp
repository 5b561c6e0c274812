#pragma once
// The simulated Delta robot (docs/executor.md): a second-order servo per joint tracking the
// streamed setpoints, and a lightly damped platform vibration mode per Cartesian axis driven by
// the platform's acceleration (computed exactly from the measured joints). Pure math, no DDS.

#include <string>

#include "math/geometry.hpp"
#include "math/types.hpp"

namespace delta::sim {

/// Joint servo: q'' = [qdd_ref] + wn^2 (q_ref - q) + 2 zeta wn ([qd_ref] - q'), bracketed terms
/// are the optional feed-forwards.
struct ServoParams {
  double natural_frequency_hz = 30.0;     ///< wn / 2pi in [Hz], > 0
  double damping_ratio = 0.7;             ///< zeta, > 0
  bool velocity_feedforward = true;       ///< add 2 zeta wn qd_ref (drive velocity offset)
  bool acceleration_feedforward = false;  ///< add qdd_ref (drive torque offset)
};

/// Platform vibration mode per Cartesian axis: x'' + 2 zeta_p wp x' + wp^2 x = -a_platform.
struct PlatformModeParams {
  double frequency_hz = 12.0;   ///< wp / 2pi in [Hz], > 0
  double damping_ratio = 0.02;  ///< zeta_p, > 0 and < 1 (lightly damped)
};

/// Everything the simulated robot needs besides the geometry.
struct SimParams {
  ServoParams servo;
  PlatformModeParams mode;
  double substep_s = 1e-4;  ///< fixed RK4 integration step in [s], in (0, 1e-3]
};

/// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const SimParams& p);

/// A joint setpoint as the drives receive it. Between setpoints the drive extrapolates the
/// reference with the setpoint's derivatives: q_ref(t_k + s) = q + qd s + qdd s^2 / 2.
struct JointReference {
  Vec3 q = Vec3::Zero();    ///< position in [rad]
  Vec3 qd = Vec3::Zero();   ///< velocity in [rad/s]
  Vec3 qdd = Vec3::Zero();  ///< acceleration in [rad/s^2]
};

/// Platform velocity and acceleration from joint position, velocity and acceleration, by
/// differentiating the loop-closure equations |C_i(p) - E_i(q_i)| = L2 twice (docs/executor.md).
struct PlatformJet {
  bool ok = false;          ///< false when FK fails or the constraint Jacobian is singular
  Vec3 p = Vec3::Zero();    ///< platform centre in [m]
  Vec3 pd = Vec3::Zero();   ///< velocity in [m/s]
  Vec3 pdd = Vec3::Zero();  ///< acceleration in [m/s^2]
};
PlatformJet platform_jet(const DeltaGeometry& g, const Vec3& q, const Vec3& qd, const Vec3& qdd);
/// Same, with the platform position already known (skips the FK).
PlatformJet platform_jet(const DeltaGeometry& g, const Vec3& p, const Vec3& q, const Vec3& qd,
                         const Vec3& qdd);

/// State of the simulated robot.
struct RobotState {
  double t_s = 0;                      ///< simulated time in [s]
  Vec3 q = Vec3::Zero();               ///< measured joint angles in [rad]
  Vec3 qd = Vec3::Zero();              ///< joint velocities in [rad/s]
  Vec3 qdd = Vec3::Zero();             ///< joint accelerations in [rad/s^2]
  Vec3 platform_m = Vec3::Zero();      ///< rigid-body platform position (FK of q) in [m]
  Vec3 platform_acc = Vec3::Zero();    ///< rigid-body platform acceleration in [m/s^2]
  Vec3 vib_m = Vec3::Zero();           ///< vibration-mode deflection x in [m]
  Vec3 vib_vel = Vec3::Zero();         ///< x' in [m/s]
  Vec3 vib_acc = Vec3::Zero();         ///< x'' in [m/s^2] (what an accelerometer on the mode sees)
  bool kinematics_ok = true;           ///< false if FK failed somewhere (mode then unforced)
};

/// |FK(q) - target| of a state [m]: how far the tool is from where it must be (a pick's object).
/// Infinity when the state's FK failed.
double tracking_error_m(const RobotState& s, const Vec3& target_m);

/// Three servoed joints and the platform mode, integrated with fixed RK4 substeps.
class SimRobot {
 public:
  /// Starts at rest at q0 [rad] with the mode at rest. Throws like validate().
  SimRobot(DeltaGeometry g, SimParams params, const Vec3& q0_rad);

  /// Puts the robot at rest at q0 [rad], time t0 [s], with the mode at rest.
  void reset(const Vec3& q0_rad, double t0_s = 0.0);
  /// Integrates duration_s [s] (> 0) tracking `ref` (extrapolated from the current time).
  void advance(const JointReference& ref, double duration_s);

  const RobotState& state() const { return state_; }
  const SimParams& params() const { return params_; }
  const DeltaGeometry& geometry() const { return g_; }

 private:
  struct Deriv;

  DeltaGeometry g_;
  SimParams params_;
  double wn_, zeta_, wp_, zeta_p_;
  RobotState state_;
};

}  // namespace delta::sim
