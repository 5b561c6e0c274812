#pragma once
// Delta kinematics: inverse (paper Eq. 1), closed-form forward, Jacobian, and exact joint-space
// time derivatives up to jerk. Free functions over an immutable DeltaGeometry.

#include <span>
#include <string>

#include "math/geometry.hpp"

namespace delta {

/// Outcome of a kinematic computation. Expected outcomes are statuses, not exceptions.
enum class KinStatus {
  ok,           ///< solved
  unreachable,  ///< point outside the workspace (negative discriminant of Eq. 1 or no sphere intersection)
  singular,     ///< configuration where the Jacobian is not invertible
};

/// Human-readable name of a status ("ok", "unreachable", "singular").
const char* to_string(KinStatus s);

/// Result of inverse kinematics.
struct IkResult {
  KinStatus status = KinStatus::ok;
  Vec3 joints_rad = Vec3::Zero();  ///< q1, q2, q3 in [rad], positive downwards
  int arm = -1;                    ///< the arm (0..2) that failed, -1 if none
  std::string message;             ///< empty when ok; names the point and the arm otherwise
  bool ok() const { return status == KinStatus::ok; }
};

/// Result of forward kinematics.
struct FkResult {
  KinStatus status = KinStatus::ok;
  Vec3 point_m = Vec3::Zero();  ///< platform centre in [m]
  std::string message;
  bool ok() const { return status == KinStatus::ok; }
};

/// Inverse kinematics, Eq. 1 with the minus root (working branch, elbows out), q in (-pi, pi].
/// Unreachable (message names the point in m and the arm, 1-based) if the discriminant
/// N^2 + M^2 - P^2 is negative or the point is not finite.
IkResult inverse_kinematics(const DeltaGeometry& g, const Vec3& point_m);

/// Inverse kinematics without building messages (hot path). Returns the failing arm or -1.
int inverse_kinematics_fast(const DeltaGeometry& g, const Vec3& point_m, Vec3& joints_rad);

/// Forward kinematics: intersection of three spheres, the lower solution (z below the base).
/// Unreachable if the spheres do not meet, singular if their centres are collinear.
FkResult forward_kinematics(const DeltaGeometry& g, const Vec3& joints_rad);

/// Jacobian J = dp/dq (3x3) at a consistent pair (q, p), from A dp = B dq (implicit
/// differentiation of the loop closures). Returns singular if J is not invertible: either A is
/// (parallel singularity; J is then NaN) or B is (serial singularity; J is still filled).
KinStatus jacobian(const DeltaGeometry& g, const Vec3& joints_rad, const Vec3& point_m, Mat3& J);

/// Exact joint-space jet from a Cartesian jet: q = IK(p) and its first three time derivatives,
/// by truncated Taylor arithmetic on the loop-closure equations. On failure returns the failing
/// arm (0..2) and leaves `out` unspecified; returns -1 on success. Allocates nothing. Fails also
/// on the workspace boundary (zero discriminant), where the derivatives are unbounded.
int joint_jet(const DeltaGeometry& g, const CartesianJet& cart, JointJet& out);
/// joint_jet without the angles: fills qd, qdd, qddd (bit-identical to joint_jet's) and leaves
/// out.q untouched, saving the three atan2 calls that the search grid does not need.
int joint_rates(const DeltaGeometry& g, const CartesianJet& cart, JointJet& out);
/// joint_rates of many jets (the search grid's nodes, the dense check's samples), two per vector
/// instruction and bit-identical to the single-jet joint_rates: for k below the smallest size,
/// ok[k] is 1 and out[k] filled (qd, qdd, qddd; out[k].q untouched) if jet k is reachable, else
/// ok[k] is 0 and out[k] unspecified. Returns the number of unreachable jets. Allocates nothing.
int joint_rates(const DeltaGeometry& g, std::span<const CartesianJet> cart, std::span<JointJet> out,
                std::span<unsigned char> ok);

}  // namespace delta
