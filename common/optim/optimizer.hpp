#pragma once
// One interface for every algorithm: bounded, seeded, budgeted, logged, observable, steppable.
//
// Every algorithm is a state machine over a PopulationState so that the island model can hand an
// island (its members, memory and algorithm scalars) to another process and continue it there.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "optim/problem.hpp"
#include "optim/rng.hpp"

namespace delta::optim {

/// Budget: the run stops at whichever limit comes first.
struct Budget {
  int iterations = 50;            ///< generations, >= 1
  std::int64_t max_evaluations = 0;  ///< 0 = no limit on evaluations
};

/// One row of the typed convergence log.
struct IterationLog {
  int iteration = 0;               ///< 0 = the initial population
  std::int64_t evaluations = 0;    ///< cumulative objective evaluations
  double best = 0.0;               ///< best objective so far (merit if none feasible)
  double mean = 0.0;               ///< mean merit of the population
  double feasible_fraction = 0.0;  ///< share of feasible members, in [0, 1]
};

/// Quasi-Newton state carried from one local search to the next (IBOA+'s persistent secondary
/// search): the inverse-Hessian approximation H in normalized coordinates and, when `x` is not
/// empty, the forward-difference gradient `g` of merit at `x` (value `fx`). Part of the population state (PopulationState::quasi_newton).
struct QuasiNewtonMemory {
  /// Layout version of this part in PopulationStateValue (idl/Island.idl).
  static constexpr int kVersion = 1;
  Eigen::MatrixXd H;        ///< m x m inverse Hessian (normalized coordinates); empty = identity
  bool h_is_identity = true;///< H not yet scaled by s'y / y'y
  Eigen::VectorXd x;        ///< point where g was computed (original coordinates); empty = none
  double fx = 0.0;          ///< merit at x
  Eigen::VectorXd g;        ///< gradient of merit at x (normalized coordinates)
};

/// Everything an algorithm needs to continue a population (serializable as plain numbers).
struct PopulationState {
  Eigen::MatrixXd x;                       ///< dimension x N, current members
  std::vector<Evaluation> fitness;         ///< N evaluations of x
  std::vector<Eigen::MatrixXd> history;    ///< previous positions (IBOA's G-L memory, newest first)
  Eigen::MatrixXd aux;                     ///< per-member extra state (PSO velocity, personal bests...)
  std::vector<Evaluation> aux_fitness;     ///< evaluations tied to aux (PSO personal bests)
  Eigen::VectorXd scalars;                 ///< algorithm scalars (BOA's c, CMA-ES's sigma)
  /// Named, versioned parts of one algorithm's own state (each has its own IDL type):
  std::optional<QuasiNewtonMemory> quasi_newton;  ///< IBOA+ (persistent_quasi_newton)
  Eigen::VectorXd best_x;                  ///< best member seen
  Evaluation best;                         ///< its evaluation
  int iteration = 0;                       ///< generations done
  std::int64_t evaluations = 0;            ///< evaluations done
};

/// Observer called after every iteration (progress hook). Return false to stop early (cancel).
using Observer = std::function<bool(const IterationLog&, const PopulationState&)>;

/// Result of a whole run.
struct OptimResult {
  Eigen::VectorXd best_x;
  Evaluation best;
  std::vector<IterationLog> log;
  std::int64_t evaluations = 0;
  int iterations = 0;
  bool cancelled = false;
  /// The last population (dimension x N) and its evaluations: the starts of a local stage
  /// after the search (planning's minimax refinement). Empty where a run does not have one
  /// (the island model, the pagmo peers).
  Eigen::MatrixXd final_x;
  std::vector<Evaluation> final_fitness;
};

/// Base of every algorithm. Constructors validate every parameter and throw
/// std::invalid_argument with the parameter, its allowed range and the value received.
class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;
  /// Population size N.
  virtual int population() const = 0;
  /// Creates and evaluates the initial population.
  virtual PopulationState initialize(const Problem& problem, Rng& rng) const = 0;
  /// Advances one generation. `total_iterations` lets schedules (WOA's a, PSO's w) follow the
  /// budget. Counts its evaluations into state.evaluations.
  virtual void iterate(PopulationState& state, const Problem& problem, Rng& rng,
                       int total_iterations) const = 0;

  /// Runs initialize + iterate until the budget is spent, the observer says stop, or done.
  OptimResult minimize(const Problem& problem, const Budget& budget, std::uint64_t seed,
                       const Observer& observer = {}) const;
  /// The same, starting from `members` (dimension x k, k <= population, clamped into the
  /// bounds): they replace the k worst members of the initial population (inject_members), so a
  /// warm start keeps the algorithm's own spread around them. Same seed and members -> same run.
  OptimResult minimize_from(const Problem& problem, const Budget& budget, std::uint64_t seed,
                            const Eigen::MatrixXd& members, const Observer& observer = {}) const;

 private:
  OptimResult run(PopulationState state, const Problem& problem, const Budget& budget, Rng& rng,
                  const Observer& observer) const;
};

/// Computes the log row of a state (best, mean merit, feasible fraction).
IterationLog make_log(const PopulationState& state);

/// Names accepted by make_optimizer: "iboa" (the paper's), "iboa+" (the documented variant:
/// elite secondary search with persistent quasi-Newton state), "boa", "hpsoboa", "woa", "ga",
/// "pso".
const std::vector<std::string>& algorithm_names();

/// Generic options understood by make_optimizer (each algorithm validates its own).
struct AlgorithmOptions {
  int population = 50;
  double fractional_order = -1.0;  ///< IBOA's v; < 0 = the documented default
  bool chaotic_init = true;        ///< IBOA ablation switches
  bool fractional_memory = true;
  bool secondary_search = true;
  bool paper_memory = false;       ///< IBOA: Eq. 25 read literally (MemoryMode::literal)
  bool elite_local_search = false; ///< IBOA variant: secondary search from the best member
  int secondary_evaluations = 0;   ///< IBOA: evaluations per secondary search (0 = 2 d + 9)
  bool persistent_quasi_newton = false;  ///< IBOA variant: BFGS state kept across generations
};

/// Builds an algorithm by name; throws std::invalid_argument naming the unknown algorithm and
/// listing the known ones.
std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const AlgorithmOptions& opts);

}  // namespace delta::optim
