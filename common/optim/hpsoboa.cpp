#include "optim/hpsoboa.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "optim/chaos.hpp"
#include "optim/population.hpp"

namespace delta::optim {

Hpsoboa::Hpsoboa(HpsoboaParams params) : p_(params) {
  const std::string a = "hpsoboa";
  check_param(a, "population", static_cast<long long>(p_.population), 2, 100000);
  check_param(a, "sensory_modality", p_.sensory_modality, 0.0, 1000.0, true, false);
  check_param(a, "a_first", p_.a_first, 0.0, 1.0);
  check_param(a, "a_final", p_.a_final, 0.0, 1.0);
  check_param(a, "mu", p_.mu, 1.0, 100.0);
  check_param(a, "switch_probability", p_.switch_probability, 0.0, 1.0);
  check_param(a, "inertia_min", p_.inertia_min, 0.0, 1.0);
  check_param(a, "inertia_max", p_.inertia_max, p_.inertia_min, 1.0);
  check_param(a, "c1", p_.c1, 0.0, 4.0);
  check_param(a, "vmax_fraction", p_.vmax_fraction, 0.0, 1.0, true, false);
}

PopulationState Hpsoboa::initialize(const Problem& problem, Rng& rng) const {
  const Bounds b = checked_bounds(problem);
  Eigen::MatrixXd X = cubic_map_population(b, p_.population, rng);
  clamp_to_bounds(X, b);
  PopulationState s = start_state(problem, std::move(X));
  s.scalars = Eigen::VectorXd::Constant(1, p_.sensory_modality);
  s.aux = Eigen::MatrixXd::Zero(s.x.rows(), s.x.cols());  // velocities start at rest
  return s;
}

void Hpsoboa::iterate(PopulationState& state, const Problem& problem, Rng& rng,
                      int total_iterations) const {
  const Bounds b = checked_bounds(problem);
  const Eigen::Index d = state.x.rows();
  const int n = static_cast<int>(state.x.cols());
  if (state.scalars.size() < 1) state.scalars = Eigen::VectorXd::Constant(1, p_.sensory_modality);
  if (state.aux.rows() != d || state.aux.cols() != n) state.aux = Eigen::MatrixXd::Zero(d, n);
  const double c = state.scalars[0];
  const double tau = std::min(1.0, static_cast<double>(state.iteration) /
                                       static_cast<double>(std::max(1, total_iterations)));
  // Nonlinear control of the power exponent.
  const double a =
      p_.a_first - (p_.a_first - p_.a_final) * std::sin(std::numbers::pi / p_.mu * tau * tau);
  const double w = rng.uniform(p_.inertia_min, p_.inertia_max);  // random inertia
  const Eigen::VectorXd vmax = p_.vmax_fraction * (b.upper - b.lower);

  const Eigen::VectorXd I = rank_stimulus(state.fitness);
  const Eigen::VectorXd g = state.best_x;
  Eigen::MatrixXd T(d, n);
  for (int i = 0; i < n; ++i) {
    const double f = c * std::pow(I[i], a);  // Eq. 15
    const double r = rng.uniform();
    Eigen::VectorXd y;
    if (rng.uniform() < p_.switch_probability) {
      y = w * state.x.col(i) + (r * r * g - w * state.x.col(i)) * f;  // global, inertia-weighted
    } else {
      int j = 0, k = 0;
      pick_two(rng, n, -1, j, k);
      y = w * state.x.col(i) + (r * r * state.x.col(j) - w * state.x.col(k)) * f;  // local
    }
    // PSO part: the velocity is pulled toward g* from the butterfly's new position.
    const double r1 = rng.uniform();
    Eigen::VectorXd v = w * state.aux.col(i) + p_.c1 * r1 * (g - y);
    v = v.cwiseMax(-vmax).cwiseMin(vmax);
    state.aux.col(i) = v;
    T.col(i) = y + v;
  }
  clamp_to_bounds(T, b);
  std::vector<Evaluation> ft;
  evaluate_into(problem, T, ft, state);
  greedy_replace(state, T, ft);
  state.scalars[0] = next_sensory_modality(c, total_iterations);
  ++state.iteration;
}

}  // namespace delta::optim
