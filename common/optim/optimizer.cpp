#include "optim/optimizer.hpp"

#include <limits>
#include <stdexcept>

#include "optim/boa.hpp"
#include "optim/cmaes.hpp"
#include "optim/ga.hpp"
#include "optim/hpsoboa.hpp"
#include "optim/iboa.hpp"
#include "optim/population.hpp"
#include "optim/pso.hpp"
#include "optim/woa.hpp"

namespace delta::optim {

OptimResult Optimizer::minimize(const Problem& problem, const Budget& budget, std::uint64_t seed,
                                const Observer& observer) const {
  check_param("budget", "iterations", static_cast<long long>(budget.iterations), 1, 100000000);
  check_param("budget", "max_evaluations", static_cast<long long>(budget.max_evaluations), 0,
              std::numeric_limits<long long>::max());
  Rng rng(seed);
  return run(initialize(problem, rng), problem, budget, rng, observer);
}

OptimResult Optimizer::minimize_from(const Problem& problem, const Budget& budget,
                                     std::uint64_t seed, const Eigen::MatrixXd& members,
                                     const Observer& observer) const {
  check_param("budget", "iterations", static_cast<long long>(budget.iterations), 1, 100000000);
  check_param("budget", "max_evaluations", static_cast<long long>(budget.max_evaluations), 0,
              std::numeric_limits<long long>::max());
  Rng rng(seed);
  PopulationState state = initialize(problem, rng);
  inject_members(state, problem, members);
  return run(std::move(state), problem, budget, rng, observer);
}

OptimResult Optimizer::run(PopulationState state, const Problem& problem, const Budget& budget,
                           Rng& rng, const Observer& observer) const {
  OptimResult result;
  result.log.push_back(make_log(state));
  bool go_on = !observer || observer(result.log.back(), state);
  auto spent = [&] {
    return budget.max_evaluations > 0 && state.evaluations >= budget.max_evaluations;
  };
  // A generation is atomic (the island model moves whole generations), so an evaluation limit
  // stops the run after the generation that reaches it.
  while (go_on && state.iteration < budget.iterations && !spent()) {
    iterate(state, problem, rng, budget.iterations);
    result.log.push_back(make_log(state));
    go_on = !observer || observer(result.log.back(), state);
  }
  result.cancelled = !go_on;
  result.best_x = state.best_x;
  result.best = state.best;
  result.evaluations = state.evaluations;
  result.iterations = state.iteration;
  result.final_x = std::move(state.x);
  result.final_fitness = std::move(state.fitness);
  return result;
}

IterationLog make_log(const PopulationState& state) {
  IterationLog row;
  row.iteration = state.iteration;
  row.evaluations = state.evaluations;
  row.best = state.best.feasible() ? state.best.objective : merit(state.best);
  double sum = 0.0;
  int feasible = 0;
  for (const Evaluation& e : state.fitness) {
    sum += merit(e);
    if (e.feasible()) ++feasible;
  }
  const auto n = static_cast<double>(state.fitness.size());
  row.mean = state.fitness.empty() ? 0.0 : sum / n;
  row.feasible_fraction = state.fitness.empty() ? 0.0 : feasible / n;
  return row;
}

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = {"iboa", "iboa+", "boa", "hpsoboa", "woa", "ga", "pso", "cmaes"};
  return names;
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const AlgorithmOptions& opts) {
  if (name == "iboa" || name == "iboa+") {
    IboaParams p;
    p.population = opts.population;
    if (opts.fractional_order >= 0.0) p.fractional_order = opts.fractional_order;
    p.chaotic_init = opts.chaotic_init;
    p.fractional_memory = opts.fractional_memory;
    p.secondary_search = opts.secondary_search;
    p.memory = opts.paper_memory ? MemoryMode::literal : MemoryMode::convex;
    p.secondary_from_best = opts.elite_local_search;
    p.secondary_evaluations = opts.secondary_evaluations;
    p.persistent_quasi_newton = opts.persistent_quasi_newton;
    if (name == "iboa+") {  // the variant: elite + persistent quasi-Newton secondary search
      p.secondary_from_best = true;
      p.persistent_quasi_newton = true;
    }
    return std::make_unique<Iboa>(p);
  }
  if (name == "boa") {
    BoaParams p;
    p.population = opts.population;
    return std::make_unique<Boa>(p);
  }
  if (name == "hpsoboa") {
    HpsoboaParams p;
    p.population = opts.population;
    return std::make_unique<Hpsoboa>(p);
  }
  if (name == "woa") {
    WoaParams p;
    p.population = opts.population;
    return std::make_unique<Woa>(p);
  }
  if (name == "ga") {
    GaParams p;
    p.population = opts.population;
    return std::make_unique<Ga>(p);
  }
  if (name == "cmaes") {
    CmaesParams p;
    p.population = opts.population;
    return std::make_unique<Cmaes>(p);
  }
  if (name == "pso") {
    PsoParams p;
    p.population = opts.population;
    return std::make_unique<Pso>(p);
  }
  std::string known;
  for (const auto& n : algorithm_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("algorithm: unknown name '" + name + "', expected one of " + known);
}

}  // namespace delta::optim
