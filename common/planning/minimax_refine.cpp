#include "planning/minimax_refine.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "planning/time_scaling.hpp"

namespace delta::planning {

namespace {

constexpr double kFdStep = 1e-6;       // forward-difference step in normalized coordinates
constexpr double kScaleMargin = 1e-9;  // the problem's margin on s_min (problem.cpp)
/// min-jerk: the ratios are kept this much (relative) below the mode's scale, so that the
/// points SLSQP returns at the edge of its constraints are feasible for the problem.
constexpr double kJerkSlack = 1e-7;
constexpr double kUnreachable = 1e3;  // the ratios given to a shape the grid cannot reach
constexpr int kMaxRuns = 12;          // SLSQP runs (restarts from the best point)
/// The refinement's budget: this many forward-difference Jacobians (d + 1 evaluations each)
/// shared by its starts (docs/algorithms.md "Minimax refinement": the measured curve).
constexpr int kJacobiansPerDimension = 120;
constexpr int kMaxStarts = 3;  // the search's best and up to two members in other basins
/// A start's distance from the others (max-norm over the box's widths) to count as another basin.
constexpr double kStartDistance = 0.1;

/// One inequality of a run: piece `index` of the sample vector times `factor`, against the
/// scale to the power `order` (c = factor g - t^order, min-time; factor g / s^order - 1,
/// min-jerk) or, with order 0, against 0 (the path violation: c = g).
struct Inequality {
  Eigen::Index index = 0;
  double factor = 1;
  int order = 1;
};

/// The epigraph problem over z = [u (the free dimensions of x, normalized to [0, 1]), t
/// (min-time only)], with cached values and forward-difference Jacobians of the pieces.
/// Pieces of one evaluation: the 9 ratios, the path violation, the shape's kappa2, then the
/// joint rates at the grid's nodes (node, joint, order 1..3).
class Epigraph {
 public:
  static constexpr Eigen::Index kPath = 9, kJerk = 10, kNodes = 11;

  Epigraph(const TrajectoryProblem& p, const Eigen::VectorXd& x0, const optim::Evaluation& f0,
           std::int64_t budget)
      : p_(p), budget_(budget), best_x_(x0), best_(f0) {
    const optim::Bounds b = p.bounds();
    lo_ = b.lower;
    span_ = b.upper - b.lower;
    for (Eigen::Index i = 0; i < x0.size(); ++i)
      if (span_[i] > 0) free_.push_back(i);
    min_time_ = p.config().objective.mode == ObjectiveMode::min_time;
    pick_ = p.config().pick.enabled;
    const double t0 = p.baseline().metrics.duration_s;
    scale_ = std::min(p.config().objective.max_duration_s / t0, p.config().interval_max_factor);
    nodes_ = p.interval_count() * p.config().sampling.grid_per_span + 1;
  }

  unsigned variables() const { return static_cast<unsigned>(free_.size()) + (min_time_ ? 1 : 0); }
  unsigned constraints() const { return static_cast<unsigned>(rows_.size()); }
  std::int64_t used() const { return used_; }
  bool min_time() const { return min_time_; }
  bool can_start() const { return budget_ - used_ >= static_cast<std::int64_t>(free_.size()) + 2; }
  const Eigen::VectorXd& best_x() const { return best_x_; }
  const optim::Evaluation& best() const { return best_; }
  void set_opt(nlopt_opt opt) { opt_ = opt; }

  /// The start of a run at the best point (u and, for min-time, t = the largest ratio) and its
  /// inequalities: the 9 ratios (nodes = false), or the rate of every node, joint and order
  /// against its limit with each sign, leaving out a sign that is below -kNodeBand x the bound
  /// at the start (nodes = true); the path violation for pick requests.
  std::vector<double> start(bool nodes) {
    std::vector<double> z(variables());
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const Eigen::Index i = free_[k];
      z[k] = std::clamp((best_x_[i] - lo_[i]) / span_[i], 0.0, 1.0);
    }
    Eigen::VectorXd g;
    sample(best_x_, g);
    const double t = g.head(9).maxCoeff();
    if (min_time_) z.back() = t;
    const double bound = min_time_ ? t : scale_;
    rows_.clear();
    if (!nodes)
      for (Eigen::Index k = 0; k < 9; ++k) rows_.push_back({k, 1.0, 1});
    const JointLimits& l = p_.grid_limits();
    for (int n = 0; nodes && n < nodes_; ++n)
      for (int j = 0; j < 3; ++j)
        for (int o = 1; o <= 3; ++o) {
          const Eigen::Index k = kNodes + (n * 3 + j) * 3 + (o - 1);
          const double lim =
              o == 1 ? l.velocity_rad_s[j] : (o == 2 ? l.acceleration_rad_s2[j] : l.jerk_rad_s3[j]);
          const double v = g[k] / lim;
          const double band = kNodeBand * std::pow(bound, o);
          if (v >= -band) rows_.push_back({k, 1.0 / lim, o});
          if (v <= band) rows_.push_back({k, -1.0 / lim, o});
        }
    if (pick_) rows_.push_back({kPath, 1.0, 0});
    return z;
  }

  double objective(const double* z, double* grad) {
    const unsigned n = variables();
    if (min_time_) {  // t itself
      if (grad) {
        std::fill(grad, grad + n, 0.0);
        grad[n - 1] = 1.0;
      }
      return z[n - 1];
    }
    const bool ok = at(z, grad != nullptr);
    const double k2 = p_.baseline().metrics.jerk_rms_sum * scale_ * scale_ * scale_;
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[j] = ok ? jacobian_(kJerk, j) / k2 : 0.0;
    return value_[kJerk] / k2;
  }

  void constraint(unsigned m, double* result, const double* z, double* grad) {
    const unsigned n = variables();
    const unsigned nu = static_cast<unsigned>(free_.size());
    const bool ok = at(z, grad != nullptr);
    const double t = min_time_ ? z[n - 1] : 0.0;
    for (unsigned k = 0; k < m; ++k) {
      const Inequality& q = rows_[k];
      double a = q.factor, c = 0, dt = 0;
      if (q.order == 0) {
        c = 0;
      } else if (min_time_) {
        c = std::pow(t, q.order);
        dt = -q.order * std::pow(t, q.order - 1);
      } else {
        a *= (1.0 + kScaleMargin) * (1.0 + kJerkSlack) / std::pow(scale_, q.order);
        c = 1.0;
      }
      result[k] = a * value_[q.index] - c;
      if (!grad) continue;
      for (unsigned j = 0; j < nu; ++j) grad[k * n + j] = ok ? a * jacobian_(q.index, j) : 0.0;
      if (min_time_) grad[k * n + n - 1] = dt;
    }
  }

 private:
  static constexpr double kNodeBand = 0.7;

  const TrajectoryProblem& p_;
  std::int64_t budget_, used_ = 0;
  Eigen::VectorXd best_x_;
  optim::Evaluation best_;
  Eigen::VectorXd lo_, span_;
  std::vector<Eigen::Index> free_;
  bool min_time_ = true, pick_ = false;
  double scale_ = 1;
  int nodes_ = 0;
  std::vector<Inequality> rows_;
  nlopt_opt opt_ = nullptr;
  // the cache: pieces at the last u, and their Jacobian there (if has_jacobian_)
  std::vector<double> u_;
  Eigen::VectorXd value_;
  Eigen::MatrixXd jacobian_;
  bool has_value_ = false, has_jacobian_ = false;
  std::vector<JointJet> node_rates_;

  Eigen::VectorXd to_x(const double* z) const {
    Eigen::VectorXd x = best_x_;
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const Eigen::Index i = free_[k];
      x[i] = std::clamp(lo_[i] + span_[i] * z[k], lo_[i], lo_[i] + span_[i]);
    }
    return x;
  }

  /// One evaluation of the problem at x: its pieces into g; the best point is kept.
  void sample(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    ++used_;
    TrajectoryMetrics m;
    const optim::Evaluation e = p_.evaluate_shape(x, m, &node_rates_);
    if (optim::better(e, best_)) {
      best_ = e;
      best_x_ = x;
    }
    g.setZero(kNodes + nodes_ * 9);
    const JointLimits& l = p_.grid_limits();
    for (int j = 0; j < 3; ++j) {
      g[j] = m.peak_velocity[j] / l.velocity_rad_s[j];
      g[3 + j] = std::sqrt(m.peak_acceleration[j] / l.acceleration_rad_s2[j]);
      g[6 + j] = std::cbrt(m.peak_jerk[j] / l.jerk_rad_s3[j]);
    }
    const bool reached =
        m.reachable && g.head(9).allFinite() && static_cast<int>(node_rates_.size()) == nodes_;
    if (!reached) g.head(9).setConstant(kUnreachable);
    g[kPath] = std::isfinite(m.path.violation) ? m.path.violation : kUnreachable;
    g[kJerk] = std::isfinite(m.jerk_rms_sum) ? m.jerk_rms_sum
                                             : kUnreachable * p_.baseline().metrics.jerk_rms_sum;
    for (int n = 0; n < nodes_; ++n)
      for (int j = 0; j < 3; ++j) {
        const Eigen::Index k = kNodes + (n * 3 + j) * 3;
        if (!reached) {  // beyond every bound
          g.segment(k, 3).setConstant(kUnreachable * l.jerk_rad_s3[j]);
          continue;
        }
        const JointJet& q = node_rates_[static_cast<std::size_t>(n)];
        g[k] = q.qd[j];
        g[k + 1] = q.qdd[j];
        g[k + 2] = q.qddd[j];
      }
  }

  /// Fills the cache at z (and its Jacobian if `grad`); false when the budget cannot pay for
  /// it (NLopt is then told to stop, and the cache keeps what it had).
  bool at(const double* z, bool grad) {
    const unsigned nu = static_cast<unsigned>(free_.size());
    const bool same = has_value_ && std::equal(u_.begin(), u_.end(), z);
    const std::int64_t need = (same ? 0 : 1) + (grad && !(same && has_jacobian_) ? nu : 0);
    if (used_ + need > budget_) {
      nlopt_force_stop(opt_);
      if (!has_value_) value_ = Eigen::VectorXd::Constant(kNodes + nodes_ * 9, kUnreachable);
      if (jacobian_.size() == 0) jacobian_ = Eigen::MatrixXd::Zero(value_.size(), nu);
      return false;
    }
    if (!same) {
      u_.assign(z, z + nu);
      sample(to_x(z), value_);
      has_value_ = true;
      has_jacobian_ = false;
    }
    if (grad && !has_jacobian_) {
      jacobian_.setZero(value_.size(), nu);
      Eigen::VectorXd g;
      std::vector<double> probe(u_);
      for (unsigned j = 0; j < nu; ++j) {
        const double h = u_[j] + kFdStep <= 1.0 ? kFdStep : -kFdStep;  // backwards at the top
        probe[j] = u_[j] + h;
        sample(to_x(probe.data()), g);
        probe[j] = u_[j];
        jacobian_.col(j) = (g - value_) / h;
      }
      has_jacobian_ = true;
    }
    return true;
  }
};

double objective_cb(unsigned, const double* z, double* grad, void* data) {
  return static_cast<Epigraph*>(data)->objective(z, grad);
}

void constraint_cb(unsigned m, double* result, unsigned, const double* z, double* grad,
                   void* data) {
  static_cast<Epigraph*>(data)->constraint(m, result, z, grad);
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

/// One SLSQP run from the best point; the best point found is kept by `e`.
void run_slsqp(Epigraph& e, bool nodes) {
  const unsigned n = e.variables();
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(
      nlopt_create(NLOPT_LD_SLSQP, n));
  if (!opt) throw std::runtime_error("minimax refinement: NLopt could not create SLSQP");
  e.set_opt(opt.get());
  std::vector<double> z = e.start(nodes);
  std::vector<double> lb(n, 0.0), ub(n, 1.0);
  if (e.min_time()) ub.back() = HUGE_VAL;  // t: the epigraph's variable, only bounded below
  nlopt_set_lower_bounds(opt.get(), lb.data());
  nlopt_set_upper_bounds(opt.get(), ub.data());
  nlopt_set_min_objective(opt.get(), objective_cb, &e);
  const std::vector<double> tol(e.constraints(), 0.0);
  nlopt_add_inequality_mconstraint(opt.get(), e.constraints(), constraint_cb, &e, tol.data());
  nlopt_set_xtol_rel(opt.get(), 1e-10);
  nlopt_set_ftol_rel(opt.get(), 1e-12);
  double f = 0;
  (void)nlopt_optimize(opt.get(), z.data(), &f);  // the outcome is read from e's best point
  e.set_opt(nullptr);
}

}  // namespace

bool minimax_refine_applies(const TrajectoryProblem& problem) {
  const ObjectiveMode m = problem.config().objective.mode;
  return problem.shape_scale() && (m == ObjectiveMode::min_time || m == ObjectiveMode::min_jerk);
}

std::int64_t default_refine_evaluations(const TrajectoryProblem& problem) {
  return static_cast<std::int64_t>(kJacobiansPerDimension) * (problem.bounds().dimension() + 1);
}

MinimaxRefineResult minimax_refine(const TrajectoryProblem& problem, const Eigen::VectorXd& x0,
                                   const optim::Evaluation& f0, std::int64_t max_evaluations) {
  if (!minimax_refine_applies(problem))
    throw std::invalid_argument("minimax refinement: got formulation/mode " +
                                std::string(problem.shape_scale() ? "shape-scale" : "paper") + "/" +
                                to_string(problem.config().objective.mode) +
                                "; allowed: shape-scale with min-time or min-jerk");
  if (x0.size() != problem.bounds().dimension())
    throw std::invalid_argument("minimax refinement: x0: got dimension " +
                                std::to_string(x0.size()) +
                                "; allowed: " + std::to_string(problem.bounds().dimension()));
  if (max_evaluations < 0)
    throw std::invalid_argument("minimax refinement: max_evaluations: got " +
                                std::to_string(max_evaluations) + "; allowed: >= 0");
  MinimaxRefineResult r;
  r.x = x0;
  r.best = f0;
  if (!f0.feasible() || !std::isfinite(f0.objective)) return r;
  Epigraph e(problem, x0, f0, max_evaluations);
  // Pairs of runs: on the node rates (smooth: the kinks of the peaks are resolved into their
  // nodes), then on the nine refined ratios (exact: peaks between nodes); another pair only
  // while the last one improved.
  optim::Evaluation before = f0;
  while (r.runs < kMaxRuns && e.can_start()) {
    run_slsqp(e, r.runs % 2 == 0);
    ++r.runs;
    if (r.runs % 2 != 0) continue;
    if (!(e.best().objective < before.objective * (1.0 - 1e-12))) break;
    before = e.best();
  }
  r.x = e.best_x();
  r.best = e.best();
  r.evaluations = e.used();
  r.improved = optim::better(r.best, f0);
  return r;
}

/// The other starts of a search result's refinement: the last population's feasible members in
/// the feasibility rule's order, each at least kStartDistance from the best and from every start
/// chosen, up to kMaxStarts - 1 (none without a final population).
std::vector<Eigen::Index> refine_starts(const TrajectoryProblem& problem,
                                        const optim::OptimResult& result) {
  std::vector<Eigen::Index> order;
  const auto n = static_cast<Eigen::Index>(result.final_fitness.size());
  if (result.final_x.cols() != n || result.final_x.rows() != problem.bounds().dimension())
    return order;
  for (Eigen::Index i = 0; i < n; ++i)
    if (result.final_fitness[static_cast<std::size_t>(i)].feasible()) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return optim::better(result.final_fitness[static_cast<std::size_t>(a)],
                         result.final_fitness[static_cast<std::size_t>(b)]);
  });
  const optim::Bounds b = problem.bounds();
  const Eigen::ArrayXd span = (b.upper - b.lower).array().max(1e-300);
  const auto far = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    return ((x - y).array().abs() / span).maxCoeff() >= kStartDistance;
  };
  std::vector<Eigen::Index> chosen;
  std::vector<Eigen::VectorXd> picked{result.best_x};
  for (Eigen::Index i : order) {
    if (static_cast<int>(chosen.size()) + 1 >= kMaxStarts) break;
    const Eigen::VectorXd x = result.final_x.col(i);
    if (std::all_of(picked.begin(), picked.end(),
                    [&](const Eigen::VectorXd& y) { return far(x, y); })) {
      chosen.push_back(i);
      picked.push_back(x);
    }
  }
  return chosen;
}

MinimaxRefineResult refine_search_result(const TrajectoryProblem& problem,
                                         optim::OptimResult& result, std::int64_t max_evaluations) {
  MinimaxRefineResult r;
  if (!minimax_refine_applies(problem) || result.best_x.size() == 0 || !result.best.feasible())
    return r;
  // The best, then other members of the last population far from it (another basin), each
  // with an equal share of the budget (what one leaves goes to the next).
  const std::vector<Eigen::Index> others = refine_starts(problem, result);
  const auto starts = static_cast<std::int64_t>(others.size()) + 1;
  r.x = result.best_x;
  r.best = result.best;
  for (std::int64_t k = 0; k < starts; ++k) {
    const std::int64_t share = (max_evaluations - r.evaluations) / (starts - k);
    const MinimaxRefineResult one =
        k == 0
            ? minimax_refine(problem, result.best_x, result.best, share)
            : minimax_refine(problem, result.final_x.col(others[static_cast<std::size_t>(k - 1)]),
                             result.final_fitness[static_cast<std::size_t>(
                                 others[static_cast<std::size_t>(k - 1)])],
                             share);
    r.evaluations += one.evaluations;
    r.runs += one.runs;
    if (optim::better(one.best, r.best)) {
      r.best = one.best;
      r.x = one.x;
    }
  }
  r.improved = optim::better(r.best, result.best);
  result.best_x = r.x;
  result.best = r.best;
  result.evaluations += r.evaluations;
  optim::IterationLog row = result.log.empty() ? optim::IterationLog{} : result.log.back();
  row.iteration = result.log.empty() ? 0 : row.iteration + 1;
  row.evaluations = result.evaluations;
  row.best = r.best.objective;
  result.log.push_back(row);
  return r;
}

}  // namespace delta::planning
