#pragma once
// Degree-5 NURBS through n+1 key points at given times (paper Eqs. 6-14), with zero velocity and
// acceleration at both ends, and exact time derivatives up to third order.

#include <array>
#include <vector>

#include "math/types.hpp"

namespace delta {

/// A quintic NURBS trajectory p(t), t in [0, T]. Knots: six-fold at 0 and 1, interior knots at
/// t_i / T (Eq. 8). Control points: n+5, from the interpolation conditions plus four end
/// conditions (zero first and second derivative at both ends). Weights default to 1.
class QuinticNurbs {
 public:
  static constexpr int kDegree = 5;

  QuinticNurbs() = default;
  /// key_points: n+1 >= 3 points [m]; times_s: n+1 strictly increasing times with times_s[0] = 0
  /// [s]; weights: empty (all 1) or n+5 positive finite weights. Throws std::invalid_argument
  /// naming the argument, the index and the value.
  QuinticNurbs(const std::vector<Vec3>& key_points, const std::vector<double>& times_s,
               const std::vector<double>& weights = {});

  /// Re-fits in place (reuses storage; for the optimizer's hot path). Same contract as the ctor.
  void fit(const std::vector<Vec3>& key_points, const std::vector<double>& times_s,
           const std::vector<double>& weights = {});

  /// Position and exact time derivatives up to jerk at t_s (clamped to [0, T]). No allocation.
  /// A default-constructed (empty) curve returns an all-zero jet.
  CartesianJet evaluate(double t_s) const;
  /// Position only.
  Vec3 position(double t_s) const;

  /// Adds the polynomial sum_k a[k] t^k (a[k] in [m/s^k], t in [s] from the curve's start) to a
  /// fitted, non-rational curve: evaluate() and position() then give the sum, exactly (each
  /// span's Taylor form is shifted). key points, control points and knots still describe the
  /// curve as fitted; a refit drops the polynomial. Throws std::invalid_argument on an empty or
  /// rational curve, or a non-finite coefficient.
  void add_polynomial(const std::array<Vec3, 6>& a);

  double duration() const { return times_.empty() ? 0.0 : times_.back(); }  ///< T in [s]
  int span_count() const { return static_cast<int>(times_.size()) - 1; }    ///< n
  const std::vector<double>& times() const { return times_; }    ///< key-point times [s]
  const std::vector<double>& knots() const { return knots_; }    ///< knot vector on [0, 1]
  const std::vector<Vec3>& control_points() const { return ctrl_; }  ///< n+5 control points
  const std::vector<double>& weights() const { return weights_; }    ///< n+5 weights
  bool rational() const { return rational_; }  ///< true if any weight differs from 1

 private:
  std::vector<double> times_, knots_, weights_;
  std::vector<Vec3> ctrl_;
  // Each span i as a polynomial in tau = t - t_i [s] (6 Taylor coefficients per span): the
  // numerator sum_j N_j w_j d_j in poly_ [m/s^k] and, if rational_, sum_j N_j w_j in wpoly_.
  std::vector<Vec3> poly_;
  std::vector<double> wpoly_;
  std::vector<double> sys_;  // scratch: interpolation matrix, (n-1) x (n-1) row-major
  std::vector<Vec3> rhs_;    // scratch: right-hand sides, n-1
  bool rational_ = false;
};

}  // namespace delta
