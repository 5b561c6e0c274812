#include "optim/local_search.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

namespace delta::optim {
namespace {

constexpr double kFdStep = 1e-7;       // forward-difference step in normalized coordinates
constexpr double kMaxStep = 0.1;       // largest step, max-norm, in normalized coordinates
constexpr double kArmijo = 1e-4;       // sufficient-decrease constant
constexpr int kLineSearchTrials = 20;  // step lengths 1, 1/2, ..., 2^-19

/// The search's coordinates: u in [0, 1]^m over the m dimensions of the box with a
/// non-degenerate range; the others stay at x0's values.
struct NormalizedBox {
  const Bounds& bounds;
  const Eigen::VectorXd& x0;
  Eigen::Index d = 0, m = 0;
  Eigen::VectorXd lo, span;
  std::vector<Eigen::Index> free_dims;  // dimensions with a non-degenerate range

  NormalizedBox(const Bounds& b, const Eigen::VectorXd& x) : bounds(b), x0(x) {
    d = x0.size();
    lo = bounds.lower;
    span = bounds.upper - bounds.lower;
    for (Eigen::Index i = 0; i < d; ++i)
      if (span[i] > 0.0) free_dims.push_back(i);
    m = static_cast<Eigen::Index>(free_dims.size());
  }
  Eigen::VectorXd to_x(const Eigen::VectorXd& u) const {
    Eigen::VectorXd x = x0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index i = free_dims[static_cast<std::size_t>(k)];
      x[i] = std::clamp(lo[i] + span[i] * u[k], bounds.lower[i], bounds.upper[i]);
    }
    return x;
  }
  Eigen::VectorXd u_of_x0() const {
    Eigen::VectorXd u(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index i = free_dims[static_cast<std::size_t>(k)];
      u[k] = std::clamp((x0[i] - lo[i]) / span[i], 0.0, 1.0);
    }
    return u;
  }
};

/// Forward-difference gradient g of merit at uc (value fu), m evaluations in one batch; a probe
/// better than res.best becomes it.
void fd_gradient(const Problem& problem, const NormalizedBox& box, const Eigen::VectorXd& uc,
                 double fu, Eigen::VectorXd& g, std::vector<Evaluation>& batch,
                 LocalSearchResult& res) {
  const Eigen::Index d = box.d, m = box.m;
  Eigen::MatrixXd X(d, m);
  Eigen::VectorXd h(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    Eigen::VectorXd up = uc;
    h[k] = uc[k] + kFdStep <= 1.0 ? kFdStep : -kFdStep;
    up[k] += h[k];
    X.col(k) = box.to_x(up);
  }
  problem.evaluate_batch(X, batch);
  res.evaluations += m;
  g.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const Evaluation& e = batch[static_cast<std::size_t>(k)];
    if (better(e, res.best)) {  // a gradient probe may itself be the best point seen
      res.best = e;
      res.x = X.col(k);
    }
    const double gk = (merit(e) - fu) / h[k];
    g[k] = std::isfinite(gk) ? gk : 0.0;
  }
}

/// Reduced quasi-Newton step on the free variables F when some are held (A): with B = H^-1,
/// p_F = -(B_FF)^-1 g_F and (B_FF)^-1 = H_FF - H_FA H_AA^-1 H_AF (Schur complement), instead
/// of the projected full step -H_FF g_F, which ignores the coupling to the held variables.
/// Overwrites p when the reduced step exists and is finite.
void reduced_step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::VectorXd& gf,
                  Eigen::Index m, Eigen::VectorXd& p) {
  std::vector<Eigen::Index> fr, ac;
  for (Eigen::Index k = 0; k < m; ++k) (gf[k] == 0.0 && g[k] != 0.0 ? ac : fr).push_back(k);
  if (ac.empty() || fr.empty()) return;
  const auto nf = static_cast<Eigen::Index>(fr.size()), na = static_cast<Eigen::Index>(ac.size());
  Eigen::MatrixXd hff(nf, nf), hfa(nf, na), haa(na, na);
  Eigen::VectorXd gF(nf);
  for (Eigen::Index i = 0; i < nf; ++i) {
    gF[i] = gf[fr[static_cast<std::size_t>(i)]];
    for (Eigen::Index j = 0; j < nf; ++j)
      hff(i, j) = H(fr[static_cast<std::size_t>(i)], fr[static_cast<std::size_t>(j)]);
    for (Eigen::Index j = 0; j < na; ++j)
      hfa(i, j) = H(fr[static_cast<std::size_t>(i)], ac[static_cast<std::size_t>(j)]);
  }
  for (Eigen::Index i = 0; i < na; ++i)
    for (Eigen::Index j = 0; j < na; ++j)
      haa(i, j) = H(ac[static_cast<std::size_t>(i)], ac[static_cast<std::size_t>(j)]);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(haa);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    const Eigen::MatrixXd red = hff - hfa * ldlt.solve(hfa.transpose());
    const Eigen::VectorXd pF = -(red * gF);
    if (pF.allFinite()) {
      p.setZero();
      for (Eigen::Index i = 0; i < nf; ++i) p[fr[static_cast<std::size_t>(i)]] = pF[i];
    }
  }
}

/// The step p from u along -H g, with the active set (variables at a bound whose gradient pushes
/// outwards stay put), the reduced step when with_memory, a restart from steepest descent when
/// it is not a descent direction, and the cap kMaxStep. False when no variable can move.
bool search_direction(Eigen::MatrixXd& H, bool& h_is_identity, const Eigen::VectorXd& g,
                      const Eigen::VectorXd& u, bool with_memory, Eigen::VectorXd& p) {
  const Eigen::Index m = u.size();
  Eigen::VectorXd gf = g;
  for (Eigen::Index k = 0; k < m; ++k)
    if ((u[k] <= 0.0 && g[k] > 0.0) || (u[k] >= 1.0 && g[k] < 0.0)) gf[k] = 0.0;
  if (gf.squaredNorm() == 0.0) return false;
  p = -(H * gf);
  if (with_memory) reduced_step(H, g, gf, m, p);
  for (Eigen::Index k = 0; k < m; ++k)
    if (gf[k] == 0.0) p[k] = 0.0;
  if (gf.dot(p) >= 0.0) {  // not a descent direction: restart from steepest descent
    H.setIdentity();
    h_is_identity = true;
    p = -gf;
  }
  const double pinf = p.lpNorm<Eigen::Infinity>();
  if (pinf > kMaxStep) p *= kMaxStep / pinf;
  return true;
}

/// Armijo backtracking from u along p (halving up to kLineSearchTrials times) within the
/// budget; on success unew, fnew are the accepted point and its evaluation.
bool line_search(const Problem& problem, const NormalizedBox& box, const Eigen::VectorXd& u,
                 const Eigen::VectorXd& p, const Eigen::VectorXd& g, const Evaluation& fcur,
                 double mcur, std::int64_t max_evaluations, LocalSearchResult& res,
                 Eigen::VectorXd& unew, Evaluation& fnew) {
  double alpha = 1.0;
  for (int trial = 0; trial < kLineSearchTrials && res.evaluations < max_evaluations; ++trial) {
    unew = (u + alpha * p).cwiseMax(0.0).cwiseMin(1.0);
    const Eigen::VectorXd xt = box.to_x(unew);
    fnew = problem.evaluate(xt);
    ++res.evaluations;
    if (better(fnew, res.best)) {
      res.best = fnew;
      res.x = xt;
    }
    const double mnew = merit(fnew);
    const bool status_change = fnew.feasible() != fcur.feasible();
    if ((status_change && better(fnew, fcur)) ||
        (!status_change && mnew <= mcur + kArmijo * g.dot(unew - u) && mnew < mcur))
      return true;
    alpha *= 0.5;
  }
  return false;
}

/// The BFGS update of the inverse Hessian H by the step s and the gradient change y; a reset
/// to the identity when merit's scale changed or the curvature condition fails.
void bfgs_update(Eigen::MatrixXd& H, bool& h_is_identity, const Eigen::VectorXd& s,
                 const Eigen::VectorXd& y, bool status_change) {
  const Eigen::Index m = s.size();
  const double sy = s.dot(y);
  if (status_change || !(sy > 1e-12 * s.norm() * y.norm())) {
    H.setIdentity();  // merit's scale changed or curvature condition failed
    h_is_identity = true;
  } else {
    if (h_is_identity) H *= sy / y.squaredNorm();
    h_is_identity = false;
    const double rho = 1.0 / sy;
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
    H = (I - rho * s * y.transpose()) * H * (I - rho * y * s.transpose()) + rho * s * s.transpose();
  }
}

/// The quasi-Newton state of one search: H and the gradient g (valid at u when g_at_u).
struct QuasiNewtonState {
  Eigen::MatrixXd H;
  bool h_is_identity = true;  // scaled by s'y / y'y at the first update (Nocedal & Wright 6.20)
  Eigen::VectorXd g;
  bool g_at_u = false;  // g is the gradient at the current u
};

/// The state a search starts from: memory's H when it has the right size, its gradient when
/// it was taken at x0 with value mcur (bit for bit).
QuasiNewtonState load_memory(const QuasiNewtonMemory* memory, const Eigen::VectorXd& x0,
                             double mcur, Eigen::Index m) {
  QuasiNewtonState q;
  q.H = Eigen::MatrixXd::Identity(m, m);
  if (memory) {
    if (memory->H.rows() == m && memory->H.cols() == m && memory->H.allFinite()) {
      q.H = memory->H;
      q.h_is_identity = memory->h_is_identity;
    }
    if (memory->x.size() == x0.size() && memory->g.size() == m && memory->x == x0 &&
        memory->fx == mcur && memory->g.allFinite()) {
      q.g = memory->g;
      q.g_at_u = true;
    }
  }
  return q;
}

void save_memory(QuasiNewtonMemory* memory, const QuasiNewtonState& q, const NormalizedBox& box,
                 const Eigen::VectorXd& u, double mcur) {
  if (!memory) return;
  memory->H = q.H;
  memory->h_is_identity = q.h_is_identity;
  if (q.g_at_u) {
    memory->x = box.to_x(u);
    memory->fx = mcur;
    memory->g = q.g;
  } else {
    memory->x.resize(0);
    memory->g.resize(0);
  }
}

}  // namespace

LocalSearchResult bfgs_box(const Problem& problem, const Bounds& bounds, const Eigen::VectorXd& x0,
                           const Evaluation& f0, std::int64_t max_evaluations,
                           QuasiNewtonMemory* memory) {
  LocalSearchResult res{x0, f0, 0};
  const NormalizedBox box(bounds, x0);
  const Eigen::Index m = box.m;
  if (m == 0) return res;
  Eigen::VectorXd u = box.u_of_x0();

  std::vector<Evaluation> batch;
  Evaluation fcur = f0;
  double mcur = merit(fcur);
  if (!std::isfinite(mcur)) return res;
  QuasiNewtonState q = load_memory(memory, x0, mcur, m);
  if (!q.g_at_u) {
    if (max_evaluations < m + 1) {
      save_memory(memory, q, box, u, mcur);
      return res;
    }
    fd_gradient(problem, box, u, mcur, q.g, batch, res);
    q.g_at_u = true;
  }

  // With memory a step is only started when the gradient after it fits too, so the search ends
  // with the gradient at its point (handed to the next search).
  while (max_evaluations - res.evaluations >= (memory ? m + 1 : 1)) {
    Eigen::VectorXd p;
    if (!search_direction(q.H, q.h_is_identity, q.g, u, memory != nullptr, p)) break;
    Eigen::VectorXd unew;
    Evaluation fnew;
    if (!line_search(problem, box, u, p, q.g, fcur, mcur, max_evaluations, res, unew, fnew)) {
      if (res.evaluations < max_evaluations) {  // a genuine failure, not the end of the budget:
        q.H.setIdentity();  // the next search (with memory) starts again from steepest descent
        q.h_is_identity = true;
      }
      break;
    }
    const bool status_change = fnew.feasible() != fcur.feasible();
    const Eigen::VectorXd s = unew - u;
    u = unew;
    fcur = fnew;
    mcur = merit(fnew);
    q.g_at_u = false;
    // No room for a gradient and a step (with memory: for the gradient; the step is the next
    // search's, which then starts from this gradient).
    if (max_evaluations - res.evaluations < (memory ? m : m + 1)) break;
    Eigen::VectorXd gnew;
    fd_gradient(problem, box, u, mcur, gnew, batch, res);
    q.g_at_u = true;
    const Eigen::VectorXd y = gnew - q.g;
    q.g = gnew;
    bfgs_update(q.H, q.h_is_identity, s, y, status_change);
  }
  save_memory(memory, q, box, u, mcur);
  return res;
}

}  // namespace delta::optim
