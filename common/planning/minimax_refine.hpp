#pragma once
// The minimax refinement of a search's answer in the min-time and min-jerk modes
// (docs/design.md §3 "Shape and scale", docs/algorithms.md "Minimax refinement").
//
// In shape-scale form the min-time objective is f(x) = max_k r_k(x), the largest of the nine peak
// ratios of the shape (per joint: v/v_max, sqrt(a/a_max), cbrt(j/j_max)); at its optimum several
// ratios are equal, so f has a kink there and population methods and BFGS on f stall. The
// refinement solves the epigraph form instead, where every function is smooth:
//   min-time: min over (x, t) of t subject to r_k(x) <= t (k = 1..9);
//   min-jerk: min over x of kappa2(x) s^-3 / kappa2_0 subject to r_k(x) <= s, with the scale
//             s = min(T_max / T_0, max_factor) that the mode takes;
// and, for pick requests, the grid's path-constraint violation <= 0. Each ratio is itself a
// maximum over time (its argmax jumps between local peaks), so the runs alternate: SLSQP (NLopt)
// on the joint rates at the search grid's nodes, each against its limit (|q^(o)_j(t_i)| /
// limit <= t^o: smooth in x, the kinks resolved), then SLSQP on the nine refined ratios (exact
// between nodes); a new pair from the best point while the last one improved. Forward-difference
// Jacobians: one evaluation of the problem gives every piece, d + 1 evaluations a Jacobian.
// Deterministic; every evaluation is counted; the answer is the best point by the problem's own
// evaluate() (the feasibility rule), never worse than the start.

#include <Eigen/Core>
#include <cstdint>

#include "optim/optimizer.hpp"
#include "planning/problem.hpp"

namespace delta::planning {

/// Outcome of one refinement.
struct MinimaxRefineResult {
  Eigen::VectorXd x;             ///< best point found (the start if nothing improved)
  optim::Evaluation best;        ///< its evaluation (TrajectoryProblem::evaluate)
  std::int64_t evaluations = 0;  ///< evaluations of the problem spent (<= the budget)
  int runs = 0;                  ///< SLSQP runs (the first and the restarts)
  bool improved = false;         ///< best is strictly better than the start
};

/// Whether the refinement applies: formulation shape-scale and mode min-time or min-jerk.
bool minimax_refine_applies(const TrajectoryProblem& problem);

/// Evaluations the planner and the study give the refinement of a problem: 120 forward-difference
/// Jacobians, 120 (d + 1) (1560 on the paper's 12-dimensional task; docs/algorithms.md).
std::int64_t default_refine_evaluations(const TrajectoryProblem& problem);

/// Refines x0 (evaluated as f0; it must be feasible, else x0 is returned unchanged) within the
/// box, spending at most max_evaluations evaluations (>= 0). Throws std::invalid_argument if
/// the refinement does not apply to the problem or x0 has the wrong size.
MinimaxRefineResult minimax_refine(const TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                                   const optim::Evaluation& f0, std::int64_t max_evaluations);

/// Applies minimax_refine to a search's result when it applies and the result is feasible, from
/// up to 3 starts: the best, then the feasible members of the last population (final_x) in the
/// feasibility rule's order that lie at least 0.1 of the box's width (max-norm) from every start
/// chosen (other basins; a task can have several), each with an equal share of
/// max_evaluations (what one leaves goes to the next). best and best_x become the best refined
/// point, the evaluations are added to `evaluations`, and a log row (iteration = the search's
/// last + 1) records it. Otherwise leaves `result` as it is. Returns the outcome over the starts
/// (runs = 0 if it did not run).
MinimaxRefineResult refine_search_result(const TrajectoryProblem& problem,
                                         optim::OptimResult& result, std::int64_t max_evaluations);

}  // namespace delta::planning
