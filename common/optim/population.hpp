#pragma once
// Building blocks shared by every algorithm: parameter checks, bounds, evaluation accounting,
// the best-so-far record, greedy replacement, elitism and the BOA-family stimulus.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/optimizer.hpp"

namespace delta::optim {

/// Throws std::invalid_argument "<algo>: <param> must be in <range>, got <value>" unless value
/// lies in the interval (open ends when lo_open / hi_open). NaN always fails.
void check_param(const std::string& algo, const std::string& param, double value, double lo,
                 double hi, bool lo_open = false, bool hi_open = false);

/// Integer variant: throws unless lo <= value <= hi.
void check_param(const std::string& algo, const std::string& param, long long value, long long lo,
                 long long hi);

/// The problem's bounds, checked: dimension >= 1, equal sizes, finite, lower <= upper.
/// Throws std::invalid_argument naming the problem, the index and the values.
Bounds checked_bounds(const Problem& problem);

/// N members drawn uniformly in the box (dimension x N).
Eigen::MatrixXd uniform_population(const Bounds& bounds, int n, Rng& rng);

/// Clamps every column of X into the box ("clamp to bounds everywhere"); NaN -> box centre.
void clamp_to_bounds(Eigen::Ref<Eigen::MatrixXd> X, const Bounds& bounds);

/// Evaluates every column of X through Problem::evaluate_batch, counts the evaluations into
/// state.evaluations and updates the best-so-far record.
void evaluate_into(const Problem& problem, const Eigen::MatrixXd& X, std::vector<Evaluation>& out,
                   PopulationState& state);

/// Updates state.best / state.best_x with any column of X that is better (first wins ties).
void track_best(PopulationState& state, const Eigen::MatrixXd& X,
                const std::vector<Evaluation>& fitness);

/// A fresh state for the initial population X: evaluated, best recorded, iteration 0.
PopulationState start_state(const Problem& problem, Eigen::MatrixXd X);

/// Warm start: the columns of `members` (clamped into the box) replace the worst members of a
/// freshly initialized state (rank_order, from the worst), evaluated and counted; the memory
/// copies of those members (IBOA's history, PSO's personal bests: aux's lower d rows) follow, and
/// the best-so-far record is updated. Throws std::invalid_argument for a wrong row count or more
/// members than the population.
void inject_members(PopulationState& state, const Problem& problem, Eigen::MatrixXd members);

/// Index of the best / worst evaluation under `better` (lowest index on ties).
int best_index(const std::vector<Evaluation>& fitness);
int worst_index(const std::vector<Evaluation>& fitness);

/// Member indices from best to worst under `better`, stable (ties keep index order).
std::vector<int> rank_order(const std::vector<Evaluation>& fitness);

/// Greedy replacement: member j takes trial j when the trial is at least as good
/// (!better(old, trial), as the BOA reference code's `<=`). Returns how many were replaced.
int greedy_replace(PopulationState& state, const Eigen::MatrixXd& trial,
                   const std::vector<Evaluation>& trial_fitness);

/// Elitism: if the population lost the best-so-far member, it replaces the worst member.
void keep_elite(PopulationState& state);

/// Stimulus intensity I of the BOA family for minimization: rank based, I = (N - rank) / N, so
/// the best member has I = 1, the worst 1/N; non-negative, grows as solutions improve, and
/// independent of the objective's sign and scale (infeasible members rank by violation).
Eigen::VectorXd rank_stimulus(const std::vector<Evaluation>& fitness);

/// BOA's sensory-modality schedule c <- c + 0.025 / (c * iterations) (reference code).
double next_sensory_modality(double c, int total_iterations);

/// Two distinct indices in [0, n) both different from `self` when n >= 3 (distinct from each
/// other when n >= 2).
void pick_two(Rng& rng, int n, int self, int& r1, int& r2);

}  // namespace delta::optim
