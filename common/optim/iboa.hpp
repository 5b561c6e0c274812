#pragma once
// IBOA, the paper's improved butterfly optimization algorithm (§5.2, Steps 1-6): circle-map
// start, fragrance-scaled JADE-style global move (Eq. 17) with Grünwald-Letnikov memory
// (Eq. 25), BOA's local move (Eq. 18), an opposite-point + BFGS secondary search, greedy
// replacement and elitism. See docs/algorithms.md for every reading of the paper made here.

#include "optim/optimizer.hpp"

namespace delta::optim {

/// How Eq. 25's fractional memory composes with the move.
enum class MemoryMode {
  convex,   ///< x^{t+1} = sum_k w_k x^{t-k} / sum_k w_k + move (translation invariant; default)
  literal,  ///< x^{t+1} = sum_k w_k x^{t-k} + move, as printed (contracts toward the origin)
};

/// IBOA parameters (defaults are the paper's where it gives one).
struct IboaParams {
  int population = 50;               ///< N, in [3, 100000]
  double sensory_modality = 0.01;    ///< initial c, in (0, 1000]
  double power_exponent = 0.1;       ///< a, in [0, 1]
  double switch_probability = 0.8;   ///< p: probability of the global move, in [0, 1]
  double fractional_order = 0.9;     ///< v of the G-L memory, in (0, 1); 0.9 from the sensitivity study
  MemoryMode memory = MemoryMode::convex;  ///< reading of Eq. 25
  bool chaotic_init = true;          ///< circle-map start (false: uniform random)
  bool fractional_memory = true;     ///< Eq. 25 memory (false: plain Eq. 17)
  bool secondary_search = true;      ///< Step 4 (false: skipped)
  int secondary_evaluations = 0;     ///< evaluations per secondary search; 0 = 2 d + 9 (IBOA+: 4 (d + 2)); else [2, 100000]
  /// Variant (not the paper's): the secondary search starts from the best member instead of a
  /// random one, so the quasi-Newton steps refine g* across iterations.
  bool secondary_from_best = false;
  /// Variant (IBOA+, not the paper's): the secondary search keeps its quasi-Newton state (inverse
  /// Hessian, gradient at the last point) from one generation to the next in
  /// PopulationState::quasi_newton, so the BFGS iteration continues instead of restarting from the
  /// identity every generation. Meant with secondary_from_best.
  bool persistent_quasi_newton = false;
  double circle_a = 0.5;             ///< circle-map a, in [0, 10]
  double circle_b = 0.2;             ///< circle-map b, in [0, 1]
};

/// The four G-L coefficients of Eq. 25 for order v: v, v(1-v)/2, v(1-v)(2-v)/6,
/// v(1-v)(2-v)(3-v)/24 (the magnitudes of (-1)^{m+1} binom(v, m), m = 1..4).
Eigen::Vector4d gl_coefficients(double v);

class Iboa final : public Optimizer {
 public:
  explicit Iboa(IboaParams params = {});
  /// "iboa+" with persistent_quasi_newton (the variant), else "iboa".
  std::string name() const override { return p_.persistent_quasi_newton ? "iboa+" : "iboa"; }
  int population() const override { return p_.population; }
  const IboaParams& params() const { return p_; }
  /// State: scalars = [c] (IBOA+ also: quasi_newton); history = [x^{t-1}, x^{t-2}, x^{t-3}] (newest first).
  PopulationState initialize(const Problem& problem, Rng& rng) const override;
  void iterate(PopulationState& state, const Problem& problem, Rng& rng,
               int total_iterations) const override;

 private:
  IboaParams p_;
};

}  // namespace delta::optim
