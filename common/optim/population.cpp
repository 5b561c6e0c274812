#include "optim/population.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "math/errors.hpp"

namespace delta::optim {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

void check_param(const std::string& algo, const std::string& param, double value, double lo,
                 double hi, bool lo_open, bool hi_open) {
  const bool ok_lo = lo_open ? value > lo : value >= lo;
  const bool ok_hi = hi_open ? value < hi : value <= hi;
  if (ok_lo && ok_hi) return;
  throw std::invalid_argument(error_message(algo + "." + param, num(value),
                                            std::string("a number in ") + (lo_open ? "(" : "[") +
                                                num(lo) + ", " + num(hi) + (hi_open ? ")" : "]")));
}

void check_param(const std::string& algo, const std::string& param, long long value, long long lo,
                 long long hi) {
  if (value >= lo && value <= hi) return;
  throw std::invalid_argument(error_message(
      algo + "." + param, std::to_string(value),
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"));
}

Bounds checked_bounds(const Problem& problem) {
  Bounds b = problem.bounds();
  const std::string who = "problem '" + problem.name() + "'.";
  if (b.lower.size() < 1)
    throw std::invalid_argument(error_message(who + "bounds", "dimension 0", "dimension >= 1"));
  if (b.lower.size() != b.upper.size())
    throw std::invalid_argument(error_message(
        who + "bounds", std::to_string(b.lower.size()) + " lower and " +
                            std::to_string(b.upper.size()) + " upper entries",
        "as many upper as lower entries"));
  for (Eigen::Index i = 0; i < b.lower.size(); ++i) {
    const double lo = b.lower[i], hi = b.upper[i];
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
      throw std::invalid_argument(error_message(who + "bounds[" + std::to_string(i) + "]",
                                                "[" + num(lo) + ", " + num(hi) + "]",
                                                "finite numbers with lower <= upper"));
  }
  return b;
}

Eigen::MatrixXd uniform_population(const Bounds& bounds, int n, Rng& rng) {
  const Eigen::Index d = bounds.lower.size();
  Eigen::MatrixXd X(d, n);
  for (int j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < d; ++i) X(i, j) = rng.uniform(bounds.lower[i], bounds.upper[i]);
  return X;
}

void clamp_to_bounds(Eigen::Ref<Eigen::MatrixXd> X, const Bounds& bounds) {
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      double& v = X(i, j);
      if (std::isnan(v))
        v = 0.5 * (bounds.lower[i] + bounds.upper[i]);
      else
        v = std::clamp(v, bounds.lower[i], bounds.upper[i]);
    }
}

void track_best(PopulationState& state, const Eigen::MatrixXd& X,
                const std::vector<Evaluation>& fitness) {
  for (std::size_t j = 0; j < fitness.size(); ++j) {
    if (state.best_x.size() == 0 || better(fitness[j], state.best)) {
      state.best = fitness[j];
      state.best_x = X.col(static_cast<Eigen::Index>(j));
    }
  }
}

void evaluate_into(const Problem& problem, const Eigen::MatrixXd& X, std::vector<Evaluation>& out,
                   PopulationState& state) {
  problem.evaluate_batch(X, out);
  if (out.size() != static_cast<std::size_t>(X.cols()))
    throw std::logic_error("problem '" + problem.name() + "': evaluate_batch returned " +
                           std::to_string(out.size()) + " results for " +
                           std::to_string(X.cols()) + " candidates");
  state.evaluations += X.cols();
  track_best(state, X, out);
}

PopulationState start_state(const Problem& problem, Eigen::MatrixXd X) {
  PopulationState s;
  s.x = std::move(X);
  evaluate_into(problem, s.x, s.fitness, s);
  return s;
}

void inject_members(PopulationState& state, const Problem& problem, Eigen::MatrixXd members) {
  const Bounds b = checked_bounds(problem);
  const Eigen::Index d = state.x.rows(), n = state.x.cols(), k = members.cols();
  if (k == 0) return;
  if (members.rows() != d || k > n)
    throw std::invalid_argument("inject_members: members must be " + std::to_string(d) +
                                " x k with k <= " + std::to_string(n) + ", got " +
                                std::to_string(members.rows()) + " x " + std::to_string(k));
  clamp_to_bounds(members, b);
  std::vector<Evaluation> fitness;
  evaluate_into(problem, members, fitness, state);
  const std::vector<int> order = rank_order(state.fitness);
  const bool personal_bests =
      state.aux.rows() == 2 * d && state.aux.cols() == n && state.aux_fitness.size() == state.fitness.size();
  for (Eigen::Index j = 0; j < k; ++j) {
    const int slot = order[order.size() - 1 - static_cast<std::size_t>(j)];
    state.x.col(slot) = members.col(j);
    state.fitness[static_cast<std::size_t>(slot)] = fitness[static_cast<std::size_t>(j)];
    for (Eigen::MatrixXd& h : state.history)
      if (h.cols() == n && h.rows() == d) h.col(slot) = members.col(j);
    if (personal_bests) {
      state.aux.col(slot).bottomRows(d) = members.col(j);
      state.aux_fitness[static_cast<std::size_t>(slot)] = fitness[static_cast<std::size_t>(j)];
    }
  }
}

int best_index(const std::vector<Evaluation>& fitness) {
  int b = 0;
  for (std::size_t j = 1; j < fitness.size(); ++j)
    if (better(fitness[j], fitness[static_cast<std::size_t>(b)])) b = static_cast<int>(j);
  return b;
}

int worst_index(const std::vector<Evaluation>& fitness) {
  int w = 0;
  for (std::size_t j = 1; j < fitness.size(); ++j)
    if (better(fitness[static_cast<std::size_t>(w)], fitness[j])) w = static_cast<int>(j);
  return w;
}

std::vector<int> rank_order(const std::vector<Evaluation>& fitness) {
  std::vector<int> idx(fitness.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return better(fitness[static_cast<std::size_t>(a)], fitness[static_cast<std::size_t>(b)]);
  });
  return idx;
}

int greedy_replace(PopulationState& state, const Eigen::MatrixXd& trial,
                   const std::vector<Evaluation>& trial_fitness) {
  int replaced = 0;
  for (std::size_t j = 0; j < trial_fitness.size(); ++j) {
    if (!better(state.fitness[j], trial_fitness[j])) {
      state.x.col(static_cast<Eigen::Index>(j)) = trial.col(static_cast<Eigen::Index>(j));
      state.fitness[j] = trial_fitness[j];
      ++replaced;
    }
  }
  return replaced;
}

void keep_elite(PopulationState& state) {
  if (state.best_x.size() == 0 || state.fitness.empty()) return;
  const int b = best_index(state.fitness);
  if (!better(state.best, state.fitness[static_cast<std::size_t>(b)])) return;
  const int w = worst_index(state.fitness);
  state.x.col(w) = state.best_x;
  state.fitness[static_cast<std::size_t>(w)] = state.best;
}

Eigen::VectorXd rank_stimulus(const std::vector<Evaluation>& fitness) {
  const auto order = rank_order(fitness);
  const auto n = static_cast<double>(fitness.size());
  Eigen::VectorXd I(static_cast<Eigen::Index>(fitness.size()));
  for (std::size_t r = 0; r < order.size(); ++r) I[order[r]] = (n - static_cast<double>(r)) / n;
  return I;
}

double next_sensory_modality(double c, int total_iterations) {
  return c + 0.025 / (c * static_cast<double>(total_iterations));
}

void pick_two(Rng& rng, int n, int self, int& r1, int& r2) {
  if (n >= 3) {
    do r1 = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    while (r1 == self);
    do r2 = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    while (r2 == self || r2 == r1);
  } else {
    r1 = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    r2 = n >= 2 ? 1 - r1 : r1;
  }
}

}  // namespace delta::optim
