#include "optim/cmaes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace delta::optim {

namespace {

struct Strategy {
  int n, lambda, mu;
  Eigen::VectorXd w;
  double mueff, cc, cs, c1, cmu, ds, chi_n;
  Strategy(int dim, int lam) : n(dim), lambda(lam), mu(lam / 2) {
    w.resize(mu);
    for (int i = 0; i < mu; ++i) w[i] = std::log((lam + 1.0) / 2.0) - std::log(i + 1.0);
    w /= w.sum();
    mueff = 1.0 / w.squaredNorm();
    const double nn = n;
    cc = (4.0 + mueff / nn) / (nn + 4.0 + 2.0 * mueff / nn);
    cs = (mueff + 2.0) / (nn + mueff + 5.0);
    c1 = 2.0 / ((nn + 1.3) * (nn + 1.3) + mueff);
    cmu = std::min(1.0 - c1, 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nn + 2.0) * (nn + 2.0) + mueff));
    ds = 1.0 + 2.0 * std::max(0.0, std::sqrt((mueff - 1.0) / (nn + 1.0)) - 1.0) + cs;
    chi_n = std::sqrt(nn) * (1.0 - 1.0 / (4.0 * nn) + 1.0 / (21.0 * nn * nn));
  }
};

Eigen::VectorXd to_problem(const Bounds& b, const Eigen::VectorXd& u) {
  return b.lower + (b.upper - b.lower).cwiseProduct(u);
}

}  // namespace

Cmaes::Cmaes(CmaesParams p) : p_(p) {
  if (p_.population < 4 || p_.population > 100000)
    throw std::invalid_argument("cmaes population: got " + std::to_string(p_.population) +
                                "; allowed: an integer in [4, 100000]");
  if (!(p_.initial_sigma > 0 && p_.initial_sigma <= 1))
    throw std::invalid_argument("cmaes initial_sigma: got " + std::to_string(p_.initial_sigma) +
                                "; allowed: a number in (0, 1]");
}

PopulationState Cmaes::initialize(const Problem& problem, Rng& rng) const {
  const Bounds b = problem.bounds();
  const int n = static_cast<int>(b.dimension());
  PopulationState s;
  s.aux = Eigen::MatrixXd::Zero(n, n + 3);
  s.aux.leftCols(n) = Eigen::MatrixXd::Identity(n, n);
  s.aux.col(n) = Eigen::VectorXd::Constant(n, 0.5);  // the centre of the box
  s.scalars = Eigen::VectorXd::Constant(1, p_.initial_sigma);
  // Generation 0: lambda samples around the centre (evaluated, ranked by iterate's next step).
  s.x.resize(n, p_.population);
  s.fitness.resize(static_cast<std::size_t>(p_.population));
  for (int k = 0; k < p_.population; ++k) {
    Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u[i] = std::clamp(0.5 + p_.initial_sigma * rng.normal(), 0.0, 1.0);
    s.x.col(k) = to_problem(b, u);
    s.fitness[static_cast<std::size_t>(k)] = problem.evaluate(s.x.col(k));
    ++s.evaluations;
    if (s.best_x.size() == 0 || better(s.fitness[static_cast<std::size_t>(k)], s.best)) {
      s.best = s.fitness[static_cast<std::size_t>(k)];
      s.best_x = s.x.col(k);
    }
  }
  return s;
}

void Cmaes::iterate(PopulationState& s, const Problem& problem, Rng& rng, int) const {
  const Bounds b = problem.bounds();
  const int n = static_cast<int>(b.dimension());
  const Strategy st(n, p_.population);
  Eigen::MatrixXd C = s.aux.leftCols(n);
  Eigen::VectorXd m = s.aux.col(n), pc = s.aux.col(n + 1), ps = s.aux.col(n + 2);
  double sigma = s.scalars[0];
  const Eigen::VectorXd range = b.upper - b.lower;
  // Rank the last generation (unit-cube coordinates) and update the distribution from it.
  Eigen::MatrixXd u(n, st.lambda);
  for (int k = 0; k < st.lambda; ++k) u.col(k) = (s.x.col(k) - b.lower).cwiseQuotient(range);
  std::vector<int> order(static_cast<std::size_t>(st.lambda));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int c) {
    return better(s.fitness[static_cast<std::size_t>(a)], s.fitness[static_cast<std::size_t>(c)]);
  });
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
  Eigen::VectorXd d = eig.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
  const Eigen::MatrixXd B = eig.eigenvectors();
  const Eigen::MatrixXd c_inv_sqrt = B * d.cwiseInverse().asDiagonal() * B.transpose();
  Eigen::VectorXd m_new = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < st.mu; ++i) m_new += st.w[i] * u.col(order[static_cast<std::size_t>(i)]);
  const Eigen::VectorXd yw = (m_new - m) / sigma;
  ps = (1 - st.cs) * ps + std::sqrt(st.cs * (2 - st.cs) * st.mueff) * (c_inv_sqrt * yw);
  const double g = s.iteration + 1.0;
  const double ps_norm = ps.norm();
  const bool hs =
      ps_norm / std::sqrt(1 - std::pow(1 - st.cs, 2 * g)) < (1.4 + 2.0 / (n + 1.0)) * st.chi_n;
  pc = (1 - st.cc) * pc + (hs ? std::sqrt(st.cc * (2 - st.cc) * st.mueff) : 0.0) * yw;
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < st.mu; ++i) {
    const Eigen::VectorXd y = (u.col(order[static_cast<std::size_t>(i)]) - m) / sigma;
    rank_mu += st.w[i] * y * y.transpose();
  }
  C = (1 - st.c1 - st.cmu) * C +
      st.c1 * (pc * pc.transpose() + (hs ? 0.0 : st.cc * (2 - st.cc)) * C) + st.cmu * rank_mu;
  C = 0.5 * (C + C.transpose());
  sigma *= std::exp((st.cs / st.ds) * (ps_norm / st.chi_n - 1.0));
  sigma = std::clamp(sigma, 1e-12, 1.0);
  m = m_new;
  // Sample and evaluate the next generation.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig2(C);
  const Eigen::VectorXd d2 = eig2.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd BD = eig2.eigenvectors() * d2.asDiagonal();
  for (int k = 0; k < st.lambda; ++k) {
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z[i] = rng.normal();
    const Eigen::VectorXd v = (m + sigma * (BD * z)).cwiseMax(0.0).cwiseMin(1.0);
    s.x.col(k) = to_problem(b, v);
    s.fitness[static_cast<std::size_t>(k)] = problem.evaluate(s.x.col(k));
    ++s.evaluations;
    if (better(s.fitness[static_cast<std::size_t>(k)], s.best)) {
      s.best = s.fitness[static_cast<std::size_t>(k)];
      s.best_x = s.x.col(k);
    }
  }
  s.aux.leftCols(n) = C;
  s.aux.col(n) = m;
  s.aux.col(n + 1) = pc;
  s.aux.col(n + 2) = ps;
  s.scalars[0] = sigma;
  ++s.iteration;
}

}  // namespace delta::optim
