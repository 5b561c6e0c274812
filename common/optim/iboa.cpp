#include "optim/iboa.hpp"

#include <cmath>

#include "optim/chaos.hpp"
#include "optim/local_search.hpp"
#include "optim/population.hpp"

namespace delta::optim {
namespace {

constexpr int kMemoryDepth = 3;  // x^{t-1}, x^{t-2}, x^{t-3} besides x^t (four G-L terms)

/// Step 4: a random member and its opposite lb + ub - x; BFGS from the better; the member is
/// replaced when the search improved on it.
void secondary_search(PopulationState& state, const Problem& problem, const Bounds& b, Rng& rng,
                      int budget, bool from_best, bool persistent) {
  const auto n = static_cast<std::uint64_t>(state.x.cols());
  const auto pick = static_cast<Eigen::Index>(rng.below(n));  // drawn in both modes (same stream)
  const Eigen::Index k = from_best ? best_index(state.fitness) : pick;
  const auto ks = static_cast<std::size_t>(k);
  Eigen::MatrixXd opposite = (b.lower + b.upper) - state.x.col(k);
  std::vector<Evaluation> fo;
  evaluate_into(problem, opposite, fo, state);
  const bool from_opposite = better(fo[0], state.fitness[ks]);
  const Eigen::VectorXd start = from_opposite ? Eigen::VectorXd(opposite.col(0))
                                              : Eigen::VectorXd(state.x.col(k));
  const Evaluation fstart = from_opposite ? fo[0] : state.fitness[ks];
  // IBOA+: the quasi-Newton memory continues from the last generation (a state without it,
  // e.g. a fresh island, starts afresh).
  QuasiNewtonMemory memory;
  if (persistent && state.quasi_newton) memory = *state.quasi_newton;
  LocalSearchResult r =
      bfgs_box(problem, b, start, fstart, budget - 1, persistent ? &memory : nullptr);
  if (persistent) state.quasi_newton = std::move(memory);
  state.evaluations += r.evaluations;
  if (better(r.best, state.best)) {
    state.best = r.best;
    state.best_x = r.x;
  }
  if (better(r.best, state.fitness[ks])) {
    state.x.col(k) = r.x;
    state.fitness[ks] = r.best;
  }
}

}  // namespace

// The Grunwald-Letnikov derivative (Eqs. 20-21) in discrete time (Eq. 22, sampling period
// T = 1) truncated after four terms: the weights of Eq. 25 on x^t .. x^{t-3}.
Eigen::Vector4d gl_coefficients(double v) {
  return {v, v * (1.0 - v) / 2.0, v * (1.0 - v) * (2.0 - v) / 6.0,
          v * (1.0 - v) * (2.0 - v) * (3.0 - v) / 24.0};
}

Iboa::Iboa(IboaParams params) : p_(params) {
  const std::string a = "iboa";
  check_param(a, "population", static_cast<long long>(p_.population), 3, 100000);
  check_param(a, "sensory_modality", p_.sensory_modality, 0.0, 1000.0, true, false);
  check_param(a, "power_exponent", p_.power_exponent, 0.0, 1.0);
  check_param(a, "switch_probability", p_.switch_probability, 0.0, 1.0);
  check_param(a, "fractional_order", p_.fractional_order, 0.0, 1.0, true, true);
  if (p_.secondary_evaluations != 0)
    check_param(a, "secondary_evaluations", static_cast<long long>(p_.secondary_evaluations), 2,
                100000);
  check_param(a, "circle_a", p_.circle_a, 0.0, 10.0);
  check_param(a, "circle_b", p_.circle_b, 0.0, 1.0);
}

PopulationState Iboa::initialize(const Problem& problem, Rng& rng) const {
  const Bounds b = checked_bounds(problem);
  Eigen::MatrixXd X = p_.chaotic_init
                          ? circle_map_population(b, p_.population, rng, p_.circle_a, p_.circle_b)
                          : uniform_population(b, p_.population, rng);
  clamp_to_bounds(X, b);
  PopulationState s = start_state(problem, std::move(X));
  s.scalars = Eigen::VectorXd::Constant(1, p_.sensory_modality);
  s.history.assign(kMemoryDepth, s.x);  // before t = 0 the memory holds the start positions
  return s;
}

void Iboa::iterate(PopulationState& state, const Problem& problem, Rng& rng,
                   int total_iterations) const {
  const Bounds b = checked_bounds(problem);
  const Eigen::Index d = state.x.rows();
  const int n = static_cast<int>(state.x.cols());
  if (state.scalars.size() < 1) state.scalars = Eigen::VectorXd::Constant(1, p_.sensory_modality);
  while (static_cast<int>(state.history.size()) < kMemoryDepth) state.history.push_back(state.x);
  const double c = state.scalars[0];

  // Eq. 25 weights on x^t, x^{t-1}, x^{t-2}, x^{t-3}.
  Eigen::Vector4d w = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  if (p_.fractional_memory) {
    w = gl_coefficients(p_.fractional_order);
    if (p_.memory == MemoryMode::convex) w /= w.sum();
  }

  // Step 3: every move is computed from the start-of-generation state, then evaluated in one
  // batch (the sequential reference code would see members moved earlier in the same loop).
  const Eigen::VectorXd I = rank_stimulus(state.fitness);
  const Eigen::VectorXd g = state.best_x;
  Eigen::MatrixXd T(d, n);
  for (int i = 0; i < n; ++i) {
    const double f = c * std::pow(I[i], p_.power_exponent);  // Eq. 15
    if (rng.uniform() < p_.switch_probability) {
      const double r = rng.uniform();
      int r1 = 0, r2 = 0;
      pick_two(rng, n, i, r1, r2);
      // The right-hand side of Eqs. 23-24 (Eq. 17's move), added to the memory of Eq. 25.
      const Eigen::VectorXd move =
          (r * (g - state.x.col(i)) + (1.0 - r) * (state.x.col(r1) - state.x.col(r2))) * f;
      Eigen::VectorXd base = w[0] * state.x.col(i);
      for (int k = 0; k < kMemoryDepth; ++k)
        base += w[k + 1] * state.history[static_cast<std::size_t>(k)].col(i);
      T.col(i) = base + move;  // Eq. 17 (memory off) / Eq. 25
    } else {
      const double eps = rng.uniform();
      int j = 0, k = 0;
      pick_two(rng, n, -1, j, k);
      T.col(i) = state.x.col(i) + (eps * eps * state.x.col(j) - state.x.col(k)) * f;  // Eq. 18
    }
  }
  clamp_to_bounds(T, b);
  std::vector<Evaluation> ft;
  evaluate_into(problem, T, ft, state);

  // Memory of accepted positions, newest first.
  state.history.insert(state.history.begin(), state.x);
  state.history.resize(kMemoryDepth);
  greedy_replace(state, T, ft);  // Step 5

  if (p_.secondary_search) {  // Step 4
    // Default: 2 d + 9 (the paper's reading); IBOA+ 4 (d + 2), the opposite point and about
    // four gradient + step iterations of the continued quasi-Newton search.
    const int budget = p_.secondary_evaluations > 0 ? p_.secondary_evaluations
                       : p_.persistent_quasi_newton ? 4 * (static_cast<int>(d) + 2)
                                                    : 2 * static_cast<int>(d) + 9;
    secondary_search(state, problem, b, rng, budget, p_.secondary_from_best,
                     p_.persistent_quasi_newton);
  }
  keep_elite(state);  // Step 5
  state.scalars[0] = next_sensory_modality(c, total_iterations);
  ++state.iteration;
}

}  // namespace delta::optim
