#pragma once
// (mu/mu_w, lambda)-CMA-ES (Hansen 2016, "The CMA Evolution Strategy: A Tutorial", default
// parameters) in the unit cube of the bounds, started at the centre of the box with sigma 0.3.
// Samples outside the box are clipped to it (the clipped point is evaluated and used in the
// update). Candidates are ranked by the feasibility rule (optim::better).

#include "optim/optimizer.hpp"

namespace delta::optim {

struct CmaesParams {
  int population = 50;         ///< lambda, in [4, 100000]
  double initial_sigma = 0.3;  ///< step size in the unit cube, in (0, 1]
};

class Cmaes final : public Optimizer {
 public:
  explicit Cmaes(CmaesParams params = {});
  std::string name() const override { return "cmaes"; }
  int population() const override { return p_.population; }
  /// State: x = the last generation (dimension x lambda, in problem units); aux = [C | mean | p_c
  /// | p_sigma] (dimension x (dimension + 3), unit-cube coordinates); scalars = [sigma].
  PopulationState initialize(const Problem& problem, Rng& rng) const override;
  void iterate(PopulationState& state, const Problem& problem, Rng& rng,
               int total_iterations) const override;

 private:
  CmaesParams p_;
};

}  // namespace delta::optim
