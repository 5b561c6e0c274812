#include "math/nurbs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace delta {
namespace {

constexpr int kP = QuinticNurbs::kDegree;

[[noreturn]] void fail(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  throw std::invalid_argument(std::string("QuinticNurbs: ") + buf);
}

/// Non-zero basis functions N_{span-5..span, 5}(u) (the de Boor-Cox recurrence, Eq. 9) and
/// their derivatives up to order ND <= 5 (Eq. 11; the derivatives of the basis functions take
/// the place of Eq. 12's differences of control vertices)
/// (Piegl & Tiller, The NURBS Book, A2.3). ders[k][j] = d^k N_{span-5+j} / du^k. Requires
/// U[span] < U[span+1] and U[span] <= u <= U[span+1]. Unlike the book, the lower triangle of ndu
/// holds reciprocal knot differences, so that the derivative loop multiplies instead of divides.
template <int ND>
inline void basis_ders(const double* U, int span, double u, double (&ders)[ND + 1][kP + 1]) {
  double ndu[kP + 1][kP + 1];
  double left[kP + 1], right[kP + 1];
  ndu[0][0] = 1.0;
#pragma GCC unroll 6
  for (int j = 1; j <= kP; ++j) {
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    double saved = 0.0;
#pragma GCC unroll 6
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = 1.0 / (right[r + 1] + left[j - r]);  // 1 / knot difference (lower triangle)
      const double temp = ndu[r][j - 1] * ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;  // basis functions (upper triangle)
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= kP; ++j) ders[0][j] = ndu[j][kP];
  if constexpr (ND > 0) {
    double a[2][kP + 1];
#pragma GCC unroll 6
    for (int r = 0; r <= kP; ++r) {
      int s1 = 0, s2 = 1;
      a[0][0] = 1.0;
#pragma GCC unroll 6
      for (int k = 1; k <= ND; ++k) {
        double d = 0.0;
        const int rk = r - k, pk = kP - k;
        if (r >= k) {
          a[s2][0] = a[s1][0] * ndu[pk + 1][rk];
          d = a[s2][0] * ndu[rk][pk];
        }
        const int j1 = rk >= -1 ? 1 : -rk;
        const int j2 = (r - 1 <= pk) ? k - 1 : kP - r;
#pragma GCC unroll 6
        for (int j = j1; j <= j2; ++j) {
          a[s2][j] = (a[s1][j] - a[s1][j - 1]) * ndu[pk + 1][rk + j];
          d += a[s2][j] * ndu[rk + j][pk];
        }
        if (r <= pk) {
          a[s2][k] = -a[s1][k - 1] * ndu[pk + 1][r];
          d += a[s2][k] * ndu[r][pk];
        }
        ders[k][r] = d;
        std::swap(s1, s2);
      }
    }
    double f = kP;
    for (int k = 1; k <= ND; ++k) {
      for (int j = 0; j <= kP; ++j) ders[k][j] *= f;
      f *= kP - k;
    }
  }
}

void validate(const std::vector<Vec3>& pts, const std::vector<double>& ts,
              const std::vector<double>& ws) {
  if (pts.size() < 3) fail("key_points needs at least 3 points, got %zu", pts.size());
  if (ts.size() != pts.size()) {
    fail("times_s has %zu entries but key_points has %zu (must be equal)", ts.size(), pts.size());
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) {
      fail("key_points[%zu] = (%g, %g, %g) m is not finite", i, pts[i].x(), pts[i].y(),
           pts[i].z());
    }
  }
  if (!(ts[0] == 0.0)) fail("times_s[0] must be 0 s, got %.9g", ts[0]);
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (!std::isfinite(ts[i])) fail("times_s[%zu] = %g s is not finite", i, ts[i]);
    if (!(ts[i] > ts[i - 1])) {
      fail("times_s must be strictly increasing: times_s[%zu] = %.9g s <= times_s[%zu] = %.9g s", i,
           ts[i], i - 1, ts[i - 1]);
    }
  }
  const std::size_t nctrl = pts.size() + 4;
  if (!ws.empty()) {
    if (ws.size() != nctrl) {
      fail("weights has %zu entries; need 0 (all 1) or n+5 = %zu for %zu key points", ws.size(),
           nctrl, pts.size());
    }
    for (std::size_t j = 0; j < ws.size(); ++j) {
      if (!std::isfinite(ws[j]) || !(ws[j] > 0.0)) {
        fail("weights[%zu] must be finite and > 0, got %g", j, ws[j]);
      }
    }
  }
}

}  // namespace

QuinticNurbs::QuinticNurbs(const std::vector<Vec3>& key_points, const std::vector<double>& times_s,
                           const std::vector<double>& weights) {
  fit(key_points, times_s, weights);
}

// Construction (Eqs. 6-14). Knots: 0 (x6), t_1/T .. t_{n-1}/T (Eq. 8), 1 (x6). Control points
// d_0..d_{n+4}. End conditions: d_0 = d_1 = d_2 = p_0 and d_{n+2} = d_{n+3} = d_{n+4} = p_n. This
// is necessary and sufficient for p(0) = p_0, p'(0) = p''(0) = 0 (and likewise at u = 1) for any
// positive weights: p(u) - p_0 = sum_j N_j w_j (d_j - p_0) / sum_j N_j w_j, and with the six-fold
// knot at 0 the function N_j vanishes to order j at u = 0, so the numerator is O(u^3); conversely
// p'(0) is proportional to w_1 (d_1 - d_0) and then p''(0) to w_2 (d_2 - d_0). The n-1 interior
// points d_3..d_{n+1} solve the interpolation conditions p(t_i/T) = p_i, i = 1..n-1 (Eq. 10),
// sum_j N_j(u_i) w_j (d_j - p_i) = 0, which is linear in d. The collocation matrix is banded
// (2 below, 3 above the diagonal) and totally positive with nonzero diagonal (Schoenberg-Whitney:
// t_{i-3} < t_i < t_{i+3}), so Gaussian elimination without pivoting is stable.
void QuinticNurbs::fit(const std::vector<Vec3>& key_points, const std::vector<double>& times_s,
                       const std::vector<double>& weights) {
  validate(key_points, times_s, weights);
  const int n = static_cast<int>(key_points.size()) - 1;
  const int nctrl = n + 5;
  const double T = times_s.back();

  times_ = times_s;
  // The knot vector U of Eq. 7: 6 + (n - 1) + 6 knots, interior ones at t_i / T (Eq. 8).
  knots_.resize(static_cast<std::size_t>(n + 11));
  for (int j = 0; j <= kP; ++j) {
    knots_[static_cast<std::size_t>(j)] = 0.0;
    knots_[static_cast<std::size_t>(n + 5 + j)] = 1.0;
  }
  for (int i = 1; i < n; ++i) knots_[static_cast<std::size_t>(kP + i)] = times_s[i] / T;

  if (weights.empty()) {
    weights_.assign(static_cast<std::size_t>(nctrl), 1.0);
  } else {
    weights_ = weights;
  }
  rational_ = std::any_of(weights_.begin(), weights_.end(), [](double w) { return w != 1.0; });

  ctrl_.resize(static_cast<std::size_t>(nctrl));
  const Vec3& p0 = key_points.front();
  const Vec3& pn = key_points.back();
  for (int j = 0; j < 3; ++j) {
    ctrl_[static_cast<std::size_t>(j)] = p0;
    ctrl_[static_cast<std::size_t>(n + 2 + j)] = pn;
  }

  // Interpolation system A_N d = p (Eqs. 10 and 13): row r = i-1 (i = 1..n-1), column c = j-3
  // (j = 3..n+1).
  const int m = n - 1;
  sys_.assign(static_cast<std::size_t>(m * m), 0.0);
  rhs_.resize(static_cast<std::size_t>(m));
  auto A = [&](int r, int c) -> double& { return sys_[static_cast<std::size_t>(r * m + c)]; };
  for (int i = 1; i < n; ++i) {
    const int span = kP + i;
    double N[1][kP + 1];
    basis_ders<0>(knots_.data(), span, knots_[static_cast<std::size_t>(span)], N);
    Vec3 rhs = Vec3::Zero();
    const Vec3& pi = key_points[static_cast<std::size_t>(i)];
    for (int l = 0; l <= kP; ++l) {
      const int j = span - kP + l;
      const double nw = N[0][l] * weights_[static_cast<std::size_t>(j)];
      rhs += nw * pi;
      if (j < 3 || j > n + 1) {
        rhs -= nw * ctrl_[static_cast<std::size_t>(j)];
      } else {
        A(i - 1, j - 3) = nw;
      }
    }
    rhs_[static_cast<std::size_t>(i - 1)] = rhs;
  }
  // Banded elimination without pivoting (lower bandwidth 2, upper 3).
  for (int k = 0; k < m; ++k) {
    const double piv = A(k, k);
    if (!(std::abs(piv) > 0.0) || !std::isfinite(piv)) {
      times_.clear();  // leave an empty curve rather than a half-built one
      fail("interpolation system is singular at key point %d (times_s too uneven?)", k + 1);
    }
    const int cmax = std::min(k + 3, m - 1);
    for (int r = k + 1; r <= std::min(k + 2, m - 1); ++r) {
      const double f = A(r, k) / piv;
      if (f == 0.0) continue;
      for (int c = k; c <= cmax; ++c) A(r, c) -= f * A(k, c);
      rhs_[static_cast<std::size_t>(r)] -= f * rhs_[static_cast<std::size_t>(k)];
    }
  }
  for (int k = m - 1; k >= 0; --k) {
    Vec3 x = rhs_[static_cast<std::size_t>(k)];
    for (int c = k + 1; c <= std::min(k + 3, m - 1); ++c) {
      x -= A(k, c) * ctrl_[static_cast<std::size_t>(c + 3)];
    }
    ctrl_[static_cast<std::size_t>(k + 3)] = x / A(k, k);
  }

  // Power form of each span (Taylor coefficients in time at the span's origin), so that
  // evaluate() is a few Horner steps: c_k = (d^k/du^k at the origin) / (k! T^k), homogeneous
  // (w d, w) if rational. The origin is t_i, except for the last span whose origin is T: then
  // every key point and both rest conditions are evaluated at tau = 0, free of Horner rounding.
  poly_.resize(static_cast<std::size_t>(6 * n));
  wpoly_.resize(rational_ ? static_cast<std::size_t>(6 * n) : 0);
  const double inv_t = 1.0 / T;
  for (int i = 0; i < n; ++i) {
    const int span = kP + i;
    const double u0 = i + 1 < n ? knots_[static_cast<std::size_t>(span)] : 1.0;
    double N[kP + 1][kP + 1];
    basis_ders<kP>(knots_.data(), span, u0, N);
    double f = 1.0;  // 1 / (k! T^k)
    for (int k = 0; k <= kP; ++k) {
      Vec3 acc = Vec3::Zero();
      double wacc = 0.0;
      for (int l = 0; l <= kP; ++l) {
        const auto j = static_cast<std::size_t>(span - kP + l);
        const double nw = N[k][l] * weights_[j];
        acc += nw * ctrl_[j];
        wacc += nw;
      }
      poly_[static_cast<std::size_t>(6 * i + k)] = f * acc;
      if (rational_) wpoly_[static_cast<std::size_t>(6 * i + k)] = f * wacc;
      f *= inv_t / (k + 1);
    }
  }
}

namespace {

/// Index i of the time interval [t_i, t_{i+1}] holding t (t already clamped to [0, T]).
inline int interval_of(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin() + 1, times.end() - 1, t);
  return static_cast<int>(it - times.begin()) - 1;
}

/// Origin of span i's Taylor form (see fit()): t_i, or T for the last span.
inline double origin_of(const std::vector<double>& times, int i) {
  return i + 2 < static_cast<int>(times.size()) ? times[static_cast<std::size_t>(i)]
                                                : times.back();
}

}  // namespace

CartesianJet QuinticNurbs::evaluate(double t_s) const {
  CartesianJet out;
  if (times_.empty()) return out;
  const double t = std::clamp(t_s, 0.0, times_.back());
  const int i = interval_of(times_, t);
  const double x = t - origin_of(times_, i);
  const Vec3* c = poly_.data() + 6 * i;
  // Horner on the Taylor form: value and first three derivatives.
  Vec3 d[4];
  d[0] = ((((c[5] * x + c[4]) * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
  d[1] = (((5.0 * c[5] * x + 4.0 * c[4]) * x + 3.0 * c[3]) * x + 2.0 * c[2]) * x + c[1];
  d[2] = ((20.0 * c[5] * x + 12.0 * c[4]) * x + 6.0 * c[3]) * x + 2.0 * c[2];
  d[3] = (60.0 * c[5] * x + 24.0 * c[4]) * x + 6.0 * c[3];
  if (!rational_) {
    out.p = d[0];
    out.pd = d[1];
    out.pdd = d[2];
    out.pddd = d[3];
    return out;
  }
  // Quotient rule (Piegl & Tiller A4.2): C^(k) = (A^(k) - sum_i binom(k,i) w^(i) C^(k-i)) / w.
  const double* b = wpoly_.data() + 6 * i;
  const double w0 = ((((b[5] * x + b[4]) * x + b[3]) * x + b[2]) * x + b[1]) * x + b[0];
  const double w1 = (((5.0 * b[5] * x + 4.0 * b[4]) * x + 3.0 * b[3]) * x + 2.0 * b[2]) * x + b[1];
  const double w2 = ((20.0 * b[5] * x + 12.0 * b[4]) * x + 6.0 * b[3]) * x + 2.0 * b[2];
  const double w3 = (60.0 * b[5] * x + 24.0 * b[4]) * x + 6.0 * b[3];
  const double iw = 1.0 / w0;
  out.p = d[0] * iw;
  out.pd = (d[1] - w1 * out.p) * iw;
  out.pdd = (d[2] - 2.0 * w1 * out.pd - w2 * out.p) * iw;
  out.pddd = (d[3] - 3.0 * w1 * out.pdd - 3.0 * w2 * out.pd - w3 * out.p) * iw;
  return out;
}

void QuinticNurbs::add_polynomial(const std::array<Vec3, 6>& a) {
  if (times_.empty())
    throw std::invalid_argument("curve: got an empty curve; allowed: a fitted curve");
  if (rational_)
    throw std::invalid_argument("curve: got a rational curve; allowed: weights all 1 (a polynomial "
                                "is added to the power form of a non-rational curve only)");
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!a[k].allFinite())
      throw std::invalid_argument("polynomial[" + std::to_string(k) + "]: got a non-finite "
                                  "coefficient; allowed: finite numbers");
  // Re-expanded at each span's origin o: sum_k a_k (o + x)^k = sum_j x^j sum_{k>=j} C(k,j) a_k
  // o^(k-j).
  static constexpr double kBinom[6][6] = {{1, 0, 0, 0, 0, 0},  {1, 1, 0, 0, 0, 0},
                                          {1, 2, 1, 0, 0, 0},  {1, 3, 3, 1, 0, 0},
                                          {1, 4, 6, 4, 1, 0},  {1, 5, 10, 10, 5, 1}};
  for (int i = 0; i < span_count(); ++i) {
    const double o = origin_of(times_, i);
    double pw[6] = {1, o, o * o, o * o * o, o * o * o * o, o * o * o * o * o};
    for (int j = 0; j < 6; ++j) {
      Vec3 c = Vec3::Zero();
      for (int k = j; k < 6; ++k) c += kBinom[k][j] * pw[k - j] * a[static_cast<std::size_t>(k)];
      poly_[static_cast<std::size_t>(6 * i + j)] += c;
    }
  }
}

Vec3 QuinticNurbs::position(double t_s) const {
  if (times_.empty()) return Vec3::Zero();
  const double t = std::clamp(t_s, 0.0, times_.back());
  const int i = interval_of(times_, t);
  const double x = t - origin_of(times_, i);
  const Vec3* c = poly_.data() + 6 * i;
  const Vec3 a = ((((c[5] * x + c[4]) * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0];
  if (!rational_) return a;
  const double* b = wpoly_.data() + 6 * i;
  return a / (((((b[5] * x + b[4]) * x + b[3]) * x + b[2]) * x + b[1]) * x + b[0]);
}

}  // namespace delta
