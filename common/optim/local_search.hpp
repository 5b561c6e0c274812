#pragma once
// Box-projected quasi-Newton (BFGS) local search with forward-difference gradients, used by
// IBOA's secondary search (§5.2, Step 4).

#include <cstdint>

#include <Eigen/Core>

#include "optim/optimizer.hpp"
#include "optim/problem.hpp"

namespace delta::optim {

/// Outcome of one local search.
struct LocalSearchResult {
  Eigen::VectorXd x;              ///< best point found (the start if nothing improved)
  Evaluation best;                ///< its evaluation
  std::int64_t evaluations = 0;   ///< objective evaluations spent (<= the budget)
};


/// Minimizes merit() from x0 (already evaluated as f0) within the box, spending at most
/// max_evaluations evaluations. Works in coordinates normalized to [0, 1] per dimension, with
/// forward differences (step 1e-7 of the box, backwards at the upper bound, evaluated as one
/// batch), an active set for variables held at a bound, steps capped at 10% of the box and an
/// Armijo backtracking line search (halving up to 20 times); the first quasi-Newton update
/// rescales the identity by s'y / y'y. The returned point is never worse than x0.
LocalSearchResult bfgs_box(const Problem& problem, const Bounds& bounds, const Eigen::VectorXd& x0,
                           const Evaluation& f0, std::int64_t max_evaluations,
                           QuasiNewtonMemory* memory = nullptr);
/// With `memory`: starts from its H (if it has the right size) and, when x0 and merit(f0) equal
/// the stored point and value bit for bit, from its gradient (saving m evaluations); on return it
/// holds the final H and, if one was computed there, the gradient at the final point.

}  // namespace delta::optim
