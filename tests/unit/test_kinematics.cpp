// Delta kinematics: hand-made exact cases, seeded random sweeps of IK/FK identities, the Jacobian
// and the joint jet against finite differences, and every error path.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "math/kinematics.hpp"
#include "math/nurbs.hpp"

namespace delta {
namespace {

const DeltaGeometry kGeo = DeltaGeometry::paper_default();

/// Table 5 key points [m].
std::vector<Vec3> table5_points() {
  return {{-0.02, 0.30, -1.25},  {-0.02, 0.30, -1.20},  {-0.02, 0.12, -1.15},
          {-0.02, -0.12, -1.15}, {-0.02, -0.30, -1.20}, {-0.02, -0.30, -1.25}};
}

/// s_i . dB_i/dq_i > 0 for every arm: the configuration is on the working branch (minus root).
bool on_working_branch(const DeltaGeometry& g, const Vec3& q, const Vec3& p) {
  for (int i = 0; i < 3; ++i) {
    const Vec3& e = g.arm_axis(i);
    const double l1 = g.upper_arm();
    const Vec3 b = (g.base_radius() + l1 * std::cos(q[i])) * e + Vec3(0, 0, -l1 * std::sin(q[i]));
    const Vec3 s = p + g.platform_radius() * e - b;
    const Vec3 t = -l1 * (std::sin(q[i]) * e + Vec3(0, 0, std::cos(q[i])));
    if (!(s.dot(t) > 0.0)) return false;
  }
  return true;
}

std::string geometry_error(double r, double rt, double l1, double l2) {
  try {
    DeltaGeometry g(r, rt, l1, l2);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Geometry, DefaultValuesAndAxes) {
  EXPECT_DOUBLE_EQ(kGeo.base_radius(), 0.2);
  EXPECT_DOUBLE_EQ(kGeo.platform_radius(), 0.05);
  EXPECT_DOUBLE_EQ(kGeo.upper_arm(), 0.5);
  EXPECT_DOUBLE_EQ(kGeo.lower_arm(), 1.0);
  for (int i = 0; i < 3; ++i) {
    const double b = deg2rad(120.0 * i);
    EXPECT_DOUBLE_EQ(kGeo.arm_angle(i), b);
    EXPECT_NEAR(kGeo.arm_axis(i).x(), std::cos(b), 1e-15);
    EXPECT_NEAR(kGeo.arm_axis(i).y(), std::sin(b), 1e-15);
    EXPECT_EQ(kGeo.arm_axis(i).z(), 0.0);
    EXPECT_NEAR(kGeo.arm_axis(i).norm(), 1.0, 1e-15);
  }
}

TEST(Geometry, RejectsEveryBadLengthByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -0.1, nan, inf}) {
    EXPECT_NE(geometry_error(bad, 0.05, 0.5, 1.0).find("base_radius"), std::string::npos) << bad;
    EXPECT_NE(geometry_error(0.2, bad, 0.5, 1.0).find("platform_radius"), std::string::npos);
    EXPECT_NE(geometry_error(0.2, 0.05, bad, 1.0).find("upper_arm"), std::string::npos);
    EXPECT_NE(geometry_error(0.2, 0.05, 0.5, bad).find("lower_arm"), std::string::npos);
  }
  EXPECT_NE(geometry_error(0.2, 0.05, -0.25, 1.0).find("-0.25"), std::string::npos);
  const std::string msg = geometry_error(0.2, 0.2, 0.5, 1.0);
  EXPECT_NE(msg.find("platform_radius"), std::string::npos) << msg;
  EXPECT_NE(msg.find("a radius below base_radius"), std::string::npos) << msg;
  EXPECT_EQ(geometry_error(0.2, 0.05, 0.5, 1.0), "");
}

TEST(Kinematics, StatusNames) {
  EXPECT_STREQ(to_string(KinStatus::ok), "ok");
  EXPECT_STREQ(to_string(KinStatus::unreachable), "unreachable");
  EXPECT_STREQ(to_string(KinStatus::singular), "singular");
}

// Arm horizontal (q = 0): elbow at (r + L1) e_i, so the platform joint r_t e_i + (0, 0, z) is at
// distance L2 when (r + L1 - r_t)^2 + z^2 = L2^2.
TEST(InverseKinematics, ExactHorizontalArms) {
  const double z = -std::sqrt(1.0 - 0.65 * 0.65);
  const IkResult res = inverse_kinematics(kGeo, Vec3(0, 0, z));
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_TRUE(res.message.empty());
  EXPECT_EQ(res.arm, -1);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(res.joints_rad[i], 0.0, 1e-14);
}

// Arm vertical (q = 90 deg): elbow at r e_i - L1 z, so (r - r_t)^2 + (z + L1)^2 = L2^2.
TEST(InverseKinematics, ExactVerticalArms) {
  const double z = -0.5 - std::sqrt(1.0 - 0.15 * 0.15);
  const IkResult res = inverse_kinematics(kGeo, Vec3(0, 0, z));
  ASSERT_TRUE(res.ok()) << res.message;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(res.joints_rad[i], kPi / 2, 1e-14);
}

// Where P + M = 0 and N < 0, the working root of Eq. 1 is 0/0 as written. For arm 1 this happens
// on the sphere |p + (r_t - r + L1) e_1| = L2, e.g. at p = (-0.35, 0, -1): a = (-0.5, 0, -1),
// M = -0.5, N = -1, P = 0.5, and the root is tan(q/2) = M/N = 1/2 (cos q = 0.6, sin q = 0.8; the
// elbow (0.5, 0, -0.4) is exactly L2 from the platform joint (-0.3, 0, -1)).
TEST(InverseKinematics, ZeroOverZeroCaseOfEq1) {
  const IkResult res = inverse_kinematics(kGeo, Vec3(-0.35, 0, -1));
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_NEAR(res.joints_rad[0], 2 * std::atan(0.5), 1e-14);
  // Continuous through it.
  for (double d : {-1e-9, 1e-9}) {
    const IkResult near = inverse_kinematics(kGeo, Vec3(-0.35 + d, 0, -1 + d));
    ASSERT_TRUE(near.ok());
    EXPECT_LT((near.joints_rad - res.joints_rad).cwiseAbs().maxCoeff(), 1e-8);
  }
  CartesianJet cj;
  cj.p = Vec3(-0.35, 0, -1);
  cj.pd = Vec3(0.3, -0.2, 0.1);
  JointJet jj;
  ASSERT_EQ(joint_jet(kGeo, cj, jj), -1);
  EXPECT_NEAR(jj.q[0], 2 * std::atan(0.5), 1e-14);
  EXPECT_TRUE(jj.qd.allFinite() && jj.qdd.allFinite() && jj.qddd.allFinite());
}

TEST(InverseKinematics, PointOnAxisGivesEqualJointsAndMirrorSwapsArms) {
  for (double z : {-0.8, -1.0, -1.2, -1.4}) {
    const IkResult res = inverse_kinematics(kGeo, Vec3(0, 0, z));
    ASSERT_TRUE(res.ok()) << res.message;
    EXPECT_NEAR(res.joints_rad[1], res.joints_rad[0], 1e-14);
    EXPECT_NEAR(res.joints_rad[2], res.joints_rad[0], 1e-14);
  }
  // Mirroring y -> -y swaps arms 2 and 3 (beta = 120 and 240 deg) and keeps arm 1.
  const Vec3 p(-0.02, 0.3, -1.25);
  const IkResult a = inverse_kinematics(kGeo, p);
  const IkResult b = inverse_kinematics(kGeo, Vec3(p.x(), -p.y(), p.z()));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(a.joints_rad[0], b.joints_rad[0], 1e-13);
  EXPECT_NEAR(a.joints_rad[1], b.joints_rad[2], 1e-13);
  EXPECT_NEAR(a.joints_rad[2], b.joints_rad[1], 1e-13);
}

// Table 5's points are well inside the workspace: joints between 0 and 90 deg, elbows outside the
// base circle and below the base plane, on the working branch.
TEST(InverseKinematics, Table5PointsOnWorkingBranch) {
  for (const Vec3& p : table5_points()) {
    const IkResult res = inverse_kinematics(kGeo, p);
    ASSERT_TRUE(res.ok()) << res.message;
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(res.joints_rad[i], 0.0);
      EXPECT_LT(res.joints_rad[i], kPi / 2);
      const double radial = kGeo.base_radius() + kGeo.upper_arm() * std::cos(res.joints_rad[i]);
      EXPECT_GT(radial, kGeo.base_radius());
    }
    EXPECT_TRUE(on_working_branch(kGeo, res.joints_rad, p));
  }
}

TEST(InverseKinematics, UnreachablePointNamesPointAndArm) {
  const IkResult far = inverse_kinematics(kGeo, Vec3(0, 0, -2));
  EXPECT_EQ(far.status, KinStatus::unreachable);
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(far.arm, 0);
  EXPECT_NE(far.message.find("(0, 0, -2) m"), std::string::npos) << far.message;
  EXPECT_NE(far.message.find("arm 1"), std::string::npos) << far.message;

  // Far out along +x: arm 1 still reaches, arm 2 (the first to fail) does not.
  const IkResult side = inverse_kinematics(kGeo, Vec3(1.2, 0, -0.5));
  EXPECT_EQ(side.status, KinStatus::unreachable);
  EXPECT_EQ(side.arm, 1);
  EXPECT_NE(side.message.find("(1.2, 0, -0.5) m"), std::string::npos) << side.message;
  EXPECT_NE(side.message.find("arm 2"), std::string::npos) << side.message;

  Vec3 q;
  EXPECT_EQ(inverse_kinematics_fast(kGeo, Vec3(0, 0, -2), q), 0);
  EXPECT_EQ(inverse_kinematics_fast(kGeo, Vec3(1.2, 0, -0.5), q), 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(inverse_kinematics(kGeo, Vec3(nan, 0, -1)).status, KinStatus::unreachable);
  CartesianJet cj;
  cj.p = Vec3(1.2, 0, -0.5);
  JointJet jj;
  EXPECT_EQ(joint_jet(kGeo, cj, jj), 1);
}

// FK o IK = identity over seeded random reachable points; IK_fast agrees with IK.
TEST(ForwardKinematics, InvertsInverseKinematicsRandom) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(-1.5, -0.6);
  int reachable = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    const IkResult ik = inverse_kinematics(kGeo, p);
    Vec3 qf;
    const int failed = inverse_kinematics_fast(kGeo, p, qf);
    ASSERT_EQ(failed, ik.arm);
    if (!ik.ok()) continue;
    ++reachable;
    ASSERT_EQ(qf, ik.joints_rad);
    const FkResult fk = forward_kinematics(kGeo, ik.joints_rad);
    ASSERT_TRUE(fk.ok()) << fk.message;
    ASSERT_LT((fk.point_m - p).norm(), 1e-11) << p.transpose();
  }
  EXPECT_GT(reachable, 10000);
}

// IK o FK = identity over seeded random joints whose FK solution is on the working branch.
TEST(ForwardKinematics, InverseKinematicsInvertsItRandom) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> qd(deg2rad(-20.0), deg2rad(85.0));
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 q(qd(rng), qd(rng), qd(rng));
    const FkResult fk = forward_kinematics(kGeo, q);
    if (!fk.ok() || !on_working_branch(kGeo, q, fk.point_m)) continue;
    ++checked;
    ASSERT_LT(fk.point_m.z(), 0.0);
    const IkResult ik = inverse_kinematics(kGeo, fk.point_m);
    ASSERT_TRUE(ik.ok()) << ik.message;
    ASSERT_LT((ik.joints_rad - q).cwiseAbs().maxCoeff(), 1e-9) << q.transpose();
  }
  EXPECT_GT(checked, 15000);
}

TEST(ForwardKinematics, ExactHorizontalArmsAndLowerSolution) {
  const FkResult fk = forward_kinematics(kGeo, Vec3::Zero());
  ASSERT_TRUE(fk.ok()) << fk.message;
  EXPECT_NEAR(fk.point_m.x(), 0.0, 1e-15);
  EXPECT_NEAR(fk.point_m.y(), 0.0, 1e-15);
  EXPECT_NEAR(fk.point_m.z(), -std::sqrt(1.0 - 0.65 * 0.65), 1e-14);  // the lower one of +-
}

TEST(ForwardKinematics, NoIntersectionIsUnreachableWithMessage) {
  const DeltaGeometry short_links(0.2, 0.05, 0.5, 0.3);  // centres on a circle of radius 0.65 > L2
  const FkResult fk = forward_kinematics(short_links, Vec3::Zero());
  EXPECT_EQ(fk.status, KinStatus::unreachable);
  EXPECT_NE(fk.message.find("joints (0, 0, 0) rad"), std::string::npos) << fk.message;
  EXPECT_NE(fk.message.find("do not intersect"), std::string::npos) << fk.message;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(forward_kinematics(kGeo, Vec3(nan, 0, 0)).ok());
}

/// Central finite-difference Jacobian of FK.
Mat3 fd_jacobian(const Vec3& q, double h) {
  Mat3 J;
  for (int j = 0; j < 3; ++j) {
    Vec3 qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const FkResult a = forward_kinematics(kGeo, qp), b = forward_kinematics(kGeo, qm);
    EXPECT_TRUE(a.ok() && b.ok());
    J.col(j) = (a.point_m - b.point_m) / (2 * h);
  }
  return J;
}

TEST(Jacobian, MatchesFiniteDifferencesOfFk) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> xy(-0.4, 0.4), z(-1.4, -0.8);
  const double h = 1e-6;  // central FD: truncation ~h^2, rounding ~eps/h; both << tolerance
  int checked = 0;
  while (checked < 2000) {
    const Vec3 p(xy(rng), xy(rng), z(rng));
    const IkResult ik = inverse_kinematics(kGeo, p);
    if (!ik.ok()) continue;
    ++checked;
    Mat3 J;
    ASSERT_EQ(jacobian(kGeo, ik.joints_rad, p, J), KinStatus::ok);
    const Mat3 fd = fd_jacobian(ik.joints_rad, h);
    const double scale = std::max(1.0, J.cwiseAbs().maxCoeff());
    ASSERT_LT((J - fd).cwiseAbs().maxCoeff(), 1e-7 * scale) << "p = " << p.transpose();
  }
}

// Stretched arms (shoulder, elbow and platform joint aligned): serial singularity, on the
// boundary of the workspace. r + (L1 + L2) cos q = r_t gives cos q = -0.1.
TEST(Jacobian, StretchedArmsAreSingular) {
  const double q = std::acos(-0.1);
  const Vec3 p(0, 0, -1.5 * std::sin(q));
  Mat3 J;
  EXPECT_EQ(jacobian(kGeo, Vec3::Constant(q), p, J), KinStatus::singular);
}

// Lower arms horizontal (L1 cos q = L2 - (r - r_t)): all s_i in a plane, parallel singularity.
TEST(Jacobian, HorizontalLowerArmsAreSingular) {
  const DeltaGeometry g(0.2, 0.05, 0.5, 0.3);
  const double q = std::acos(0.3);
  const Vec3 p(0, 0, -0.5 * std::sin(q));
  ASSERT_TRUE(forward_kinematics(g, Vec3::Constant(q)).ok());
  Mat3 J;
  EXPECT_EQ(jacobian(g, Vec3::Constant(q), p, J), KinStatus::singular);
}

/// Samples a joint jet along a curve; t_k = k * dt.
struct JetChecker {
  double h;  ///< FD step [s]
  /// Max over the samples of |exact - central FD of the next lower order|, per order, and the
  /// largest magnitude of each order.
  double err[3] = {0, 0, 0}, scale[3] = {0, 0, 0};

  template <class Curve>
  void check(const Curve& curve, double t) {
    JointJet m, c, pl;
    ASSERT_EQ(joint_jet(kGeo, curve(t - h), m), -1);
    ASSERT_EQ(joint_jet(kGeo, curve(t), c), -1);
    ASSERT_EQ(joint_jet(kGeo, curve(t + h), pl), -1);
    // q itself must be the IK of the position.
    const IkResult ik = inverse_kinematics(kGeo, curve(t).p);
    ASSERT_TRUE(ik.ok());
    ASSERT_LT((ik.joints_rad - c.q).cwiseAbs().maxCoeff(), 1e-14);
    const Vec3 fd[3] = {(pl.q - m.q) / (2 * h), (pl.qd - m.qd) / (2 * h),
                        (pl.qdd - m.qdd) / (2 * h)};
    const Vec3 ex[3] = {c.qd, c.qdd, c.qddd};
    for (int k = 0; k < 3; ++k) {
      err[k] = std::max(err[k], (fd[k] - ex[k]).cwiseAbs().maxCoeff());
      scale[k] = std::max(scale[k], ex[k].cwiseAbs().maxCoeff());
    }
    // Velocity by the Jacobian: qd = J^-1 pd.
    Mat3 J;
    ASSERT_EQ(jacobian(kGeo, c.q, curve(t).p, J), KinStatus::ok);
    const Vec3 qd_j = J.inverse() * curve(t).pd;
    ASSERT_LT((qd_j - c.qd).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, c.qd.norm()));
  }
  void expect_close(double rel) const {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(scale[k], 0.0) << "order " << k + 1;
      EXPECT_LT(err[k], rel * std::max(1.0, scale[k])) << "order " << k + 1;
    }
  }
};

TEST(JointJet, MatchesFiniteDifferencesAlongCubicPath) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 p0(0.2 * u(rng), 0.2 * u(rng), -1.1 + 0.1 * u(rng));
    const Vec3 v(u(rng), u(rng), u(rng)), a(3 * u(rng), 3 * u(rng), 3 * u(rng)),
        j(20 * u(rng), 20 * u(rng), 20 * u(rng));
    // p(t) = p0 + v t + a t^2/2 + j t^3/6, exact derivatives.
    auto curve = [&](double t) {
      CartesianJet c;
      c.p = p0 + v * t + a * (t * t / 2) + j * (t * t * t / 6);
      c.pd = v + a * t + j * (t * t / 2);
      c.pdd = a + j * t;
      c.pddd = j;
      return c;
    };
    JetChecker chk{1e-5};
    for (int k = 0; k <= 20; ++k) chk.check(curve, 0.01 * k);
    chk.expect_close(1e-6);
  }
}

TEST(JointJet, MatchesFiniteDifferencesAlongNurbs) {
  const std::vector<double> times = {0.0, 0.1, 0.2, 0.35, 0.45, 0.55};
  for (const auto& weights :
       {std::vector<double>{}, std::vector<double>{1, 1, 1, 1.5, 0.7, 1.2, 0.8, 1, 1, 1}}) {
    const QuinticNurbs path(table5_points(), times, weights);
    auto curve = [&](double t) { return path.evaluate(t); };
    JetChecker chk{1e-6};
    for (int k = 1; k < 200; ++k) chk.check(curve, 0.55 * k / 200.0);
    chk.expect_close(1e-6);
  }
}

TEST(JointJet, RestAtTheEndsOfTheNurbs) {
  const QuinticNurbs path(table5_points(), {0.0, 0.1, 0.2, 0.35, 0.45, 0.55});
  for (double t : {0.0, 0.55}) {
    JointJet jj;
    ASSERT_EQ(joint_jet(kGeo, path.evaluate(t), jj), -1);
    EXPECT_LT(jj.qd.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(jj.qdd.cwiseAbs().maxCoeff(), 1e-9);
  }
}

/// Bitwise equality of two doubles (NaN-safe, -0 != +0).
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_rates(const JointJet& a, const JointJet& b) {
  for (int i = 0; i < 3; ++i)
    if (!same_bits(a.qd[i], b.qd[i]) || !same_bits(a.qdd[i], b.qdd[i]) ||
        !same_bits(a.qddd[i], b.qddd[i]))
      return false;
  return true;
}

// The batch (two jets per vector instruction) and the single-jet joint_rates, and joint_jet's
// rates, agree bit for bit on a seeded sweep that covers the workspace, its outside and rates
// over six decades; every count from 0 to 7 (an odd tail takes the single-jet path).
TEST(JointJet, BatchRatesAreBitIdenticalToSingleJet) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random_jet = [&] {
    CartesianJet c;
    c.p = Vec3(0.6 * u(rng), 0.6 * u(rng), -1.2 + 0.4 * u(rng));
    const double s = std::pow(10.0, 3.0 * u(rng));
    c.pd = s * Vec3(u(rng), u(rng), u(rng));
    c.pdd = 10.0 * s * Vec3(u(rng), u(rng), u(rng));
    c.pddd = 100.0 * s * Vec3(u(rng), u(rng), u(rng));
    return c;
  };
  int reachable = 0, unreachable = 0;
  for (int round = 0; round < 4000; ++round) {
    const std::size_t n = static_cast<std::size_t>(round % 8);
    std::vector<CartesianJet> c(n);
    for (CartesianJet& j : c) j = random_jet();
    std::vector<JointJet> batch(n);
    std::vector<unsigned char> ok(n, 7);
    const int missed = joint_rates(kGeo, c, batch, ok);
    int count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      JointJet one, full;
      const int arm = joint_rates(kGeo, c[k], one);
      ASSERT_EQ(joint_jet(kGeo, c[k], full), arm);
      ASSERT_EQ(ok[k], arm < 0 ? 1 : 0) << "jet " << k << " of " << n;
      if (arm >= 0) {
        ++count;
        ++unreachable;
        continue;
      }
      ++reachable;
      EXPECT_TRUE(same_rates(batch[k], one)) << "jet " << k << " of " << n;
      EXPECT_TRUE(same_rates(full, one)) << "jet " << k << " of " << n;
    }
    EXPECT_EQ(missed, count);
  }
  EXPECT_GT(reachable, 5000);
  EXPECT_GT(unreachable, 2000);
}

}  // namespace
}  // namespace delta
