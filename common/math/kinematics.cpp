#include "math/kinematics.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <type_traits>

namespace delta {
namespace {

/// Coefficients of the loop-closure equation of one arm, g(q) = P - M cos q + N sin q = 0 (Eq. 1).
struct ArmEquation {
  double m, n, p;  ///< M, N, P of Eq. 1 in [m^2]
};

/// M, N, P of Eq. 1 for arm i at platform position x. With a = x + (r_t - r) e_i:
/// M = 2 L1 (a . e_i), N = 2 L1 a_z, P = |a|^2 + L1^2 - L2^2.
inline ArmEquation arm_equation(const DeltaGeometry& g, int arm, const Vec3& x) {
  const Vec3& e = g.arm_axis(arm);
  const Vec3 a = x + (g.platform_radius() - g.base_radius()) * e;
  const double l1 = g.upper_arm(), l2 = g.lower_arm();
  return {2.0 * l1 * a.dot(e), 2.0 * l1 * a.z(), a.squaredNorm() + l1 * l1 - l2 * l2};
}

/// Solution of one arm on the working branch.
struct ArmSolution {
  double disc;  ///< N^2 + M^2 - P^2 of Eq. 1 in [m^4]; negative means out of reach
  double root;  ///< sqrt(disc) in [m^2]; -root = dg/dq at the solution
  double c, s;  ///< cos q, sin q
  double q;     ///< q in [rad], in (-pi, pi]
};

/// Eq. 1 with the minus root, in a form without the division by P + M: with R^2 = M^2 + N^2 and
/// D = sqrt(R^2 - P^2), the minus root of tan(q/2) = (-N - D)/(P + M) is the angle with
/// cos q = (M P - N D)/R^2 and sin q = -(N P + M D)/R^2 (substitute and compare). It is defined
/// wherever D is, including P + M = 0, and gives sin and cos without trigonometry. At that root
/// dg/dq = M sin q + N cos q = -D. Returns false (and leaves q unset) if disc < 0 or R = 0.
inline bool solve_arm(const ArmEquation& k, ArmSolution& out) {
  const double r2 = k.m * k.m + k.n * k.n;
  out.disc = r2 - k.p * k.p;
  if (!(out.disc >= 0.0) || !(r2 > 0.0)) return false;  // also rejects NaN
  out.root = std::sqrt(out.disc);
  const double inv_r2 = 1.0 / r2;
  out.c = (k.m * k.p - k.n * out.root) * inv_r2;
  out.s = -(k.n * k.p + k.m * out.root) * inv_r2;
  out.q = std::atan2(out.s, out.c);
  return true;
}

/// Elbow B_i = (r + L1 cos q) e_i - L1 sin q z (q positive downwards).
inline Vec3 elbow(const DeltaGeometry& g, int arm, double q) {
  const Vec3& e = g.arm_axis(arm);
  const double l1 = g.upper_arm();
  return (g.base_radius() + l1 * std::cos(q)) * e + Vec3(0.0, 0.0, -l1 * std::sin(q));
}

}  // namespace

const char* to_string(KinStatus s) {
  switch (s) {
    case KinStatus::ok:
      return "ok";
    case KinStatus::unreachable:
      return "unreachable";
    case KinStatus::singular:
      return "singular";
  }
  return "unknown";
}

IkResult inverse_kinematics(const DeltaGeometry& g, const Vec3& point_m) {
  IkResult res;
  for (int i = 0; i < 3; ++i) {
    const ArmEquation k = arm_equation(g, i, point_m);
    ArmSolution sol;
    if (!solve_arm(k, sol)) {
      res.status = KinStatus::unreachable;
      res.arm = i;
      char buf[256];
      if (sol.disc >= 0.0) {  // M = N = 0: the arm's equation does not depend on q
        std::snprintf(buf, sizeof buf,
                      "point (%.6g, %.6g, %.6g) m is out of reach of arm %d: degenerate Eq. 1 "
                      "(M = N = 0)",
                      point_m.x(), point_m.y(), point_m.z(), i + 1);
      } else {
        std::snprintf(buf, sizeof buf,
                      "point (%.6g, %.6g, %.6g) m is out of reach of arm %d: discriminant "
                      "N^2 + M^2 - P^2 of Eq. 1 is %.6g m^4 (must be >= 0)",
                      point_m.x(), point_m.y(), point_m.z(), i + 1, sol.disc);
      }
      res.message = buf;
      return res;
    }
    res.joints_rad[i] = sol.q;
  }
  return res;
}

int inverse_kinematics_fast(const DeltaGeometry& g, const Vec3& point_m, Vec3& joints_rad) {
  for (int i = 0; i < 3; ++i) {
    ArmSolution sol;
    if (!solve_arm(arm_equation(g, i, point_m), sol)) return i;
    joints_rad[i] = sol.q;
  }
  return -1;
}

FkResult forward_kinematics(const DeltaGeometry& g, const Vec3& joints_rad) {
  FkResult res;
  auto fail = [&](KinStatus st, const char* why) {
    res.status = st;
    char buf[256];
    std::snprintf(buf, sizeof buf, "joints (%.6g, %.6g, %.6g) rad = (%.6g, %.6g, %.6g) deg: %s",
                  joints_rad.x(), joints_rad.y(), joints_rad.z(), rad2deg(joints_rad.x()),
                  rad2deg(joints_rad.y()), rad2deg(joints_rad.z()), why);
    res.message = buf;
    return res;
  };
  if (!joints_rad.allFinite()) return fail(KinStatus::unreachable, "joint angles are not finite");
  // Sphere centres C_i = B_i - r_t e_i, radius L2: the platform centre p lies on all three.
  std::array<Vec3, 3> c;
  for (int i = 0; i < 3; ++i) {
    c[static_cast<std::size_t>(i)] =
        elbow(g, i, joints_rad[i]) - g.platform_radius() * g.arm_axis(i);
  }
  // p = C0 + (circumcentre of the triangle, relative to C0) +- h * unit normal.
  const Vec3 a = c[1] - c[0], b = c[2] - c[0];
  const Vec3 n = a.cross(b);
  const double nn = n.squaredNorm();
  const double scale = a.squaredNorm() * b.squaredNorm();
  if (!(nn > 1e-24 * scale) || !(scale > 0.0)) {
    return fail(KinStatus::singular, "the three sphere centres are collinear (no unique point)");
  }
  const Vec3 cc = (a.squaredNorm() * b.cross(n) + b.squaredNorm() * n.cross(a)) / (2.0 * nn);
  const double h2 = g.lower_arm() * g.lower_arm() - cc.squaredNorm();
  if (!(h2 >= 0.0)) {
    return fail(KinStatus::unreachable,
                "the three lower-arm spheres do not intersect (no platform position)");
  }
  Vec3 unit = n / std::sqrt(nn);
  if (unit.z() < 0.0) unit = -unit;
  res.point_m = c[0] + cc - std::sqrt(h2) * unit;  // the lower of the two intersections
  return res;
}

// Differentiating |P_i - B_i|^2 = L2^2 with s_i = P_i - B_i and t_i = dB_i/dq_i gives
// s_i . dp = (s_i . t_i) dq_i, i.e. A dp = B dq with rows A_i = s_i^T and B = diag(s_i . t_i).
// Singular when A is (parallel singularity, dp/dq undefined) or B is (serial singularity, an arm
// stretched or folded along its lower arm: J exists but is not invertible).
KinStatus jacobian(const DeltaGeometry& g, const Vec3& joints_rad, const Vec3& point_m, Mat3& J) {
  constexpr double kTol = 1e-9;  // reciprocal condition number below which we call it singular
  Mat3 A;
  Vec3 bdiag;
  const double l1 = g.upper_arm(), l2 = g.lower_arm();
  for (int i = 0; i < 3; ++i) {
    const Vec3& e = g.arm_axis(i);
    const double q = joints_rad[i];
    const Vec3 s = point_m + g.platform_radius() * e - elbow(g, i, q);
    const Vec3 t = -l1 * (std::sin(q) * e + Vec3(0.0, 0.0, std::cos(q)));
    A.row(i) = s.transpose() / l2;  // unit rows at a consistent pair
    bdiag[i] = s.dot(t) / l2;
  }
  const Eigen::JacobiSVD<Mat3> svd(A);
  const Vec3 sv = svd.singularValues();
  if (!(sv[2] > kTol * sv[0])) {
    J.setConstant(std::numeric_limits<double>::quiet_NaN());
    return KinStatus::singular;
  }
  J = A.inverse() * bdiag.asDiagonal();
  if (!(bdiag.cwiseAbs().minCoeff() > kTol * l1)) return KinStatus::singular;
  return KinStatus::ok;
}

// Truncated Taylor arithmetic of order 3 in t: x(t0 + h) = x0 + x1 h + x2 h^2 + x3 h^3 with
// x_k = x^(k)/k!. P is quadratic in p, M and N linear, so their jets are exact. Order by order,
// g_k = P_k - sum_j M_j c_{k-j} + sum_j N_j s_{k-j} (c, s the jets of cos q, sin q), where q_k
// enters only through c_k = ... - q_k s_0 and s_k = ... + q_k c_0, i.e. through
// (M_0 s_0 + N_0 c_0) q_k = -D q_k. So q_k = (g_k with q_k = 0) / D.
namespace {

/// Jets side by side in GCC/Clang vectors of doubles, whose operations are the scalar IEEE
/// operations lane by lane (no FMA: neither the x86-64 baseline nor the AVX path below has it to
/// contract them into), so each lane gives the scalar code's result bit for bit.
using Lanes = double __attribute__((vector_size(16)));  // two jets (SSE2)
using LaneMask = decltype(Lanes{} > 0.0);               // all bits set in a lane where true
// Four jets (AVX, chosen at run time). Every function taking or returning them is inlined into
// the AVX one, so the ABI note about 32-byte vectors without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
using Lanes4 = double __attribute__((vector_size(32)));
using LaneMask4 = decltype(Lanes4{} > 0.0);

template <class V>
constexpr int lane_count() {
  return static_cast<int>(sizeof(V) / sizeof(double));
}

[[gnu::always_inline]] inline double lane_sqrt(double x) {
  return std::sqrt(x);
}
template <class V>
[[gnu::always_inline]] inline V lane_sqrt(V x) {
  V r;
  for (int k = 0; k < lane_count<V>(); ++k) r[k] = std::sqrt(x[k]);
  return r;
}

template <class T>
[[gnu::always_inline]] inline T dot3(const T (&a)[3], const T (&b)[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// Taylor coefficients of the platform position, p[k][axis] = p^(k)/k! (k = 0..3), one jet per
/// lane of T (double or Lanes).
template <class T>
struct TaylorPoint {
  T p[4][3];
};

/// Per arm i: the rates qd, qdd, qddd in rate[i][0..2], and cos q, sin q.
template <class T>
struct ArmRates {
  T rate[3][3];
  T c0[3], s0[3];
};

/// The three arms' rates from one Taylor point; the same operations in the same order for T =
/// double (one jet: returns false at the first arm out of reach, naming it in *failed_arm) and
/// T = Lanes (returns the mask of the lanes with every arm strictly inside its reach, D > 0; the
/// other lanes hold unspecified rates).
template <class T, class Ok>
[[gnu::always_inline]] inline Ok arm_rates(const DeltaGeometry& g, const TaylorPoint<T>& tp,
                                           ArmRates<T>& out, int* failed_arm) {
  constexpr bool kOne = std::is_same_v<T, double>;
  const double l1 = g.upper_arm(), l2 = g.lower_arm();
  const double two_l1 = 2.0 * l1;
  const double dr = g.platform_radius() - g.base_radius();
  const auto& p0 = tp.p[0];
  const auto& p1 = tp.p[1];
  const auto& p2 = tp.p[2];
  const auto& p3 = tp.p[3];
  // With a = p + dr e (e . z = 0): a.e = p.e + dr, a_z = p_z, |a|^2 = |p|^2 + 2 dr p.e + dr^2.
  // Arm-independent parts of the P jet (P_k = sum_j a_j . a_{k-j}):
  const T pk0 = dot3(p0, p0) + dr * dr + l1 * l1 - l2 * l2;
  const T pk1 = 2.0 * dot3(p0, p1);
  const T pk2 = 2.0 * dot3(p0, p2) + dot3(p1, p1);
  const T pk3 = 2.0 * (dot3(p0, p3) + dot3(p1, p2));
  const T n0 = two_l1 * p0[2], n1 = two_l1 * p1[2], n2 = two_l1 * p2[2], n3 = two_l1 * p3[2];
  Ok ok{};
  for (int i = 0; i < 3; ++i) {
    const Vec3& e = g.arm_axis(i);
    const double ex = e.x(), ey = e.y();
    const T e0 = ex * p0[0] + ey * p0[1], e1 = ex * p1[0] + ey * p1[1],
            e2 = ex * p2[0] + ey * p2[1], e3 = ex * p3[0] + ey * p3[1];
    const T m0 = two_l1 * (e0 + dr), m1 = two_l1 * e1, m2 = two_l1 * e2, m3 = two_l1 * e3;
    const T pp0 = pk0 + 2.0 * dr * e0, pp1 = pk1 + 2.0 * dr * e1, pp2 = pk2 + 2.0 * dr * e2,
            pp3 = pk3 + 2.0 * dr * e3;
    // solve_arm() inlined with one division for both 1/R^2 and 1/D.
    const T r2 = m0 * m0 + n0 * n0;
    const T disc = r2 - pp0 * pp0;
    if constexpr (kOne) {
      if (!(disc > 0.0)) {  // out of reach, on the boundary (D = 0), or NaN
        *failed_arm = i;
        return false;
      }
    } else {
      // A lane out of reach goes on with NaN (sqrt of a negative number); the mask drops it.
      ok = i == 0 ? (disc > 0.0) : (ok & (disc > 0.0));
    }
    const T root = lane_sqrt(disc);
    const T inv = 1.0 / (r2 * root);
    const T inv_r2 = root * inv, inv_d = r2 * inv;
    const T c0 = (m0 * pp0 - n0 * root) * inv_r2;
    const T s0 = -(n0 * pp0 + m0 * root) * inv_r2;
    // Order 1.
    const T q1 = (pp1 - m1 * c0 + n1 * s0) * inv_d;
    const T s1 = c0 * q1, c1 = -s0 * q1;
    // Order 2: 2 s_2 = q1 c1 + 2 q2 c0, 2 c_2 = -(q1 s1 + 2 q2 s0).
    const T s2p = 0.5 * q1 * c1, c2p = -0.5 * q1 * s1;
    const T q2 = (pp2 - (m0 * c2p + m1 * c1 + m2 * c0) + (n0 * s2p + n1 * s1 + n2 * s0)) * inv_d;
    const T s2 = s2p + q2 * c0, c2 = c2p - q2 * s0;
    // Order 3: 3 s_3 = q1 c2 + 2 q2 c1 + 3 q3 c0, 3 c_3 = -(q1 s2 + 2 q2 s1 + 3 q3 s0).
    const T s3p = (q1 * c2 + 2.0 * q2 * c1) * (1.0 / 3.0);
    const T c3p = -(q1 * s2 + 2.0 * q2 * s1) * (1.0 / 3.0);
    const T q3 = (pp3 - (m0 * c3p + m1 * c2 + m2 * c1 + m3 * c0) +
                  (n0 * s3p + n1 * s2 + n2 * s1 + n3 * s0)) *
                 inv_d;
    out.c0[i] = c0;
    out.s0[i] = s0;
    out.rate[i][0] = q1;
    out.rate[i][1] = 2.0 * q2;
    out.rate[i][2] = 6.0 * q3;
  }
  if constexpr (kOne) {
    *failed_arm = -1;
    return true;
  } else {
    return ok;
  }
}

/// Lane l of a Taylor point from a Cartesian jet: p, p', p''/2, p'''/6.
template <class T>
[[gnu::always_inline]] inline void load_lane(TaylorPoint<T>& tp, int l, const CartesianJet& c) {
  for (int a = 0; a < 3; ++a) {
    const double v[4] = {c.p[a], c.pd[a], 0.5 * c.pdd[a], (1.0 / 6.0) * c.pddd[a]};
    for (int k = 0; k < 4; ++k) {
      if constexpr (std::is_same_v<T, double>)
        tp.p[k][a] = v[k];
      else
        tp.p[k][a][l] = v[k];
    }
  }
}

template <bool kAngles>
int joint_jet_impl(const DeltaGeometry& g, const CartesianJet& cart, JointJet& out) {
  TaylorPoint<double> tp;
  load_lane(tp, 0, cart);
  ArmRates<double> r;
  int failed = -1;
  if (!arm_rates<double, bool>(g, tp, r, &failed)) return failed;
  for (int i = 0; i < 3; ++i) {
    if constexpr (kAngles) out.q[i] = std::atan2(r.s0[i], r.c0[i]);
    out.qd[i] = r.rate[i][0];
    out.qdd[i] = r.rate[i][1];
    out.qddd[i] = r.rate[i][2];
  }
  return -1;
}

}  // namespace

int joint_jet(const DeltaGeometry& g, const CartesianJet& cart, JointJet& out) {
  return joint_jet_impl<true>(g, cart, out);
}

int joint_rates(const DeltaGeometry& g, const CartesianJet& cart, JointJet& out) {
  return joint_jet_impl<false>(g, cart, out);
}

namespace {

/// joint_rates of jets k, k + 1, ... in groups of V's lanes, as long as a whole group is left;
/// returns the first jet not done and adds the unreachable ones to *unreached.
template <class V, class M>
[[gnu::always_inline]] inline std::size_t rates_in_lanes(const DeltaGeometry& g,
                                                         std::span<const CartesianJet> cart,
                                                         std::span<JointJet> out,
                                                         std::span<unsigned char> ok, std::size_t k,
                                                         std::size_t n, int* unreached) {
  constexpr int kLanes = lane_count<V>();
  for (; k + kLanes <= n; k += kLanes) {
    TaylorPoint<V> tp{};
    for (int l = 0; l < kLanes; ++l) load_lane(tp, l, cart[k + static_cast<std::size_t>(l)]);
    ArmRates<V> r;
    const M m = arm_rates<V, M>(g, tp, r, nullptr);
    for (int l = 0; l < kLanes; ++l) {
      const std::size_t s = k + static_cast<std::size_t>(l);
      for (int i = 0; i < 3; ++i) {
        out[s].qd[i] = r.rate[i][0][l];
        out[s].qdd[i] = r.rate[i][1][l];
        out[s].qddd[i] = r.rate[i][2][l];
      }
      ok[s] = m[l] != 0 ? 1 : 0;
      *unreached += ok[s] ? 0 : 1;
    }
  }
  return k;
}

#if defined(__x86_64__) && defined(__GNUC__)
/// Four jets per AVX instruction (the same IEEE operations: AVX has no FMA).
[[gnu::target("avx")]] std::size_t rates_avx(const DeltaGeometry& g,
                                             std::span<const CartesianJet> cart,
                                             std::span<JointJet> out, std::span<unsigned char> ok,
                                             std::size_t n, int* unreached) {
  return rates_in_lanes<Lanes4, LaneMask4>(g, cart, out, ok, 0, n, unreached);
}
/// The CPU and the OS support AVX (libgcc's check; __builtin_cpu_init first, since this runs
/// during static initialisation).
const bool kHaveAvx = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx") != 0;
}();
#endif

}  // namespace

int joint_rates(const DeltaGeometry& g, std::span<const CartesianJet> cart, std::span<JointJet> out,
                std::span<unsigned char> ok) {
  const std::size_t n = std::min({cart.size(), out.size(), ok.size()});
  int unreached = 0;
  std::size_t k = 0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (kHaveAvx) k = rates_avx(g, cart, out, ok, n, &unreached);
#endif
  k = rates_in_lanes<Lanes, LaneMask>(g, cart, out, ok, k, n, &unreached);
  for (; k < n; ++k) {
    ok[k] = joint_rates(g, cart[k], out[k]) < 0 ? 1 : 0;
    unreached += ok[k] ? 0 : 1;
  }
  return unreached;
}

}  // namespace delta
