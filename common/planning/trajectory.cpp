#include "planning/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "planning/admission.hpp"
#include "planning/chunks.hpp"
#include "planning/deadline.hpp"
#include "planning/json.hpp"

namespace delta::planning {

namespace {

// ---- Gauss-Lobatto rule -------------------------------------------------------------------------

/// Gauss-Lobatto nodes and weights on [0, 1] (weights sum to 1), m = intervals + 1 points.
struct LobattoRule {
  int intervals = 0;
  std::vector<double> x, w;
};

/// Nodes are the ends and the roots of P'_N (N = m - 1), found by Newton's method on the
/// Legendre recurrence from the Chebyshev-Gauss-Lobatto points; w_k = 2 / (N (N + 1) P_N(x_k)^2).
LobattoRule make_lobatto(int intervals) {
  const int n = intervals;
  std::vector<double> x(static_cast<std::size_t>(n + 1)), p(static_cast<std::size_t>(n + 1));
  LobattoRule rule;
  rule.intervals = n;
  rule.x.resize(x.size());
  rule.w.resize(x.size());
  for (int k = 0; k <= n; ++k) {
    double xi = std::cos(kPi * k / n);
    for (int iter = 0; iter < 100; ++iter) {
      double p0 = 1.0, p1 = xi;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2.0 * j - 1.0) * xi * p1 - (j - 1.0) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      // p1 = P_N(xi), p0 = P_{N-1}(xi)
      const double dx = (xi * p1 - p0) / ((n + 1.0) * p1);
      xi -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    double p0 = 1.0, p1 = xi;
    for (int j = 2; j <= n; ++j) {
      const double p2 = ((2.0 * j - 1.0) * xi * p1 - (j - 1.0) * p0) / j;
      p0 = p1;
      p1 = p2;
    }
    const auto idx = static_cast<std::size_t>(n - k);  // ascending order
    rule.x[idx] = 0.5 * (1.0 + xi);
    rule.w[idx] = 1.0 / (n * (n + 1.0) * p1 * p1);  // halved: [0, 1] instead of [-1, 1]
  }
  rule.x.front() = 0.0;
  rule.x.back() = 1.0;
  return rule;
}

const LobattoRule& lobatto(int intervals) {
  thread_local std::vector<LobattoRule> cache;
  for (const LobattoRule& r : cache)
    if (r.intervals == intervals) return r;
  cache.push_back(make_lobatto(intervals));
  return cache.back();
}

// ---- limits and violation ----------------------------------------------------------------------

/// The constraints of Eq. 3 (|q'|, |q''|, |q'''| of each joint under its limits), checked on the
/// joint samples themselves: Eq. 4's bounds on the control vertices do not apply, since the
/// curve is in Cartesian space and q(t) = IK(p(t)) is not a NURBS with those vertices.
/// violation = sum over joints and orders of max(0, peak/limit - 1) (+ 1 + unreached fraction).
void finish(TrajectoryMetrics& m, const JointLimits& l, int unreached, int total) {
  double v = 0;
  for (int j = 0; j < 3; ++j) {
    v += std::max(0.0, m.peak_velocity[j] / l.velocity_rad_s[j] - 1.0);
    v += std::max(0.0, m.peak_acceleration[j] / l.acceleration_rad_s2[j] - 1.0);
    v += std::max(0.0, m.peak_jerk[j] / l.jerk_rad_s3[j] - 1.0);
  }
  m.reachable = unreached == 0;
  if (!m.reachable) v += 1.0 + static_cast<double>(unreached) / std::max(1, total);
  if (!std::isfinite(v)) v = 1e300;
  m.violation = v;
}

void update_peaks(TrajectoryMetrics& m, const JointJet& q) {
  m.peak_velocity = m.peak_velocity.cwiseMax(q.qd.cwiseAbs());
  m.peak_acceleration = m.peak_acceleration.cwiseMax(q.qdd.cwiseAbs());
  m.peak_jerk = m.peak_jerk.cwiseMax(q.qddd.cwiseAbs());
}

/// Max of |H| on [0, 1] for the cubic Hermite H with values f0, f1 and slopes L d0, L d1.
double hermite_abs_max(double f0, double d0, double f1, double d1, double len) {
  const double b = len * d0;
  const double c = 3.0 * (f1 - f0) - 2.0 * len * d0 - len * d1;
  const double d = 2.0 * (f0 - f1) + len * d0 + len * d1;
  auto h = [&](double s) { return std::abs(f0 + s * (b + s * (c + s * d))); };
  double best = std::max(std::abs(f0), std::abs(f1));
  // H'(s) = b + 2c s + 3d s^2
  const double qa = 3.0 * d, qb = 2.0 * c, qc = b;
  if (std::abs(qa) < 1e-300) {
    if (std::abs(qb) > 1e-300) {
      const double s = -qc / qb;
      if (s > 0 && s < 1) best = std::max(best, h(s));
    }
    return best;
  }
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0) return best;
  const double sq = std::sqrt(disc);
  // Numerically stable roots.
  const double t = -0.5 * (qb + (qb >= 0 ? sq : -sq));
  const double r1 = t / qa;
  const double r2 = t != 0 ? qc / t : r1;
  if (r1 > 0 && r1 < 1) best = std::max(best, h(r1));
  if (r2 > 0 && r2 < 1) best = std::max(best, h(r2));
  return best;
}

/// Vertex of the parabola through (x0, y0), (x1, y1), (x2, y2) with x0 < x1 < x2 and y1 the
/// largest; returns x1 if degenerate. Clamped to [x0, x2].
double parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2) {
  const double d01 = x0 - x1, d21 = x2 - x1;
  const double num = d01 * d01 * (y1 - y2) - d21 * d21 * (y1 - y0);
  const double den = d01 * (y1 - y2) - d21 * (y1 - y0);
  if (!(std::abs(den) > 0)) return x1;
  const double x = x1 - 0.5 * num / den;
  if (!std::isfinite(x)) return x1;
  return std::clamp(x, x0, x2);
}

/// One inserted sample: the midpoint of an interval, its joint rates, and the midpoints inserted
/// in its left and right halves (indices into GridScratch::mids, -1 if none).
struct Midpoint {
  double t = 0;
  JointJet q;
  bool ok = false;
  int left = -1, right = -1;
};

/// An interval (ta, tb) with its midpoint `mid` (index into GridScratch::mids) inserted at
/// `depth` (0 between two nodes). Its ends are samples: a >= 0 is mids[a], a < 0 node -a - 1.
struct Split {
  int mid = 0;
  double ta = 0, tb = 0;
  int a = 0, b = 0;
  int depth = 0;
};

/// Scratch of evaluate_grid (thread_local: one per thread, reused).
struct GridScratch {
  std::vector<double> node_t, node_w;  // the Lobatto nodes of all spans and their weights [s]
  std::vector<CartesianJet> node_c;    // the curve at the nodes
  std::vector<JointJet> node_q;        // joint rates at the nodes
  std::vector<unsigned char> node_ok;  // reachable
  std::vector<Midpoint> mids;          // inserted samples, a tree per under-resolved interval
  std::vector<Split> splits;           // the intervals between nodes that are under-resolved
  std::vector<Split> level, next;      // the midpoints of one depth, to evaluate together
  std::vector<CartesianJet> mid_c;     // the curve at those midpoints
  std::vector<JointJet> mid_q;         // joint rates there
  std::vector<unsigned char> mid_ok;   // reachable
  std::vector<double> t;               // sample times (nodes plus inserted midpoints) [s]
  std::vector<double> weight;          // quadrature weight of each sample (0 if inserted) [s]
  std::vector<JointJet> q;             // joint jets of the samples
  std::vector<unsigned char> ok;       // reachable
};

/// The thread's scratch of evaluate_grid (it keeps the last call's nodes).
GridScratch& grid_scratch() {
  thread_local GridScratch sc;
  return sc;
}

/// An interval is under-resolved when the trapezoidal rule applied to the next order misses the
/// change of q' or q'' by more than this fraction of its limit, or q''' changes by more than
/// kMaxJerkJump of its limit: then its midpoint is sampled too (recursively, up to kMaxDepth).
/// This catches the narrow peaks near the workspace boundary that a fixed grid would miss.
constexpr double kResolveTol = 0.02;
constexpr double kMaxJerkJump = 0.5;
constexpr int kMaxDepth = 6;

bool under_resolved(const JointJet& a, const JointJet& b, double len, const JointLimits& l) {
  for (int j = 0; j < 3; ++j) {
    const double ev = std::abs(b.qd[j] - a.qd[j] - 0.5 * len * (a.qdd[j] + b.qdd[j]));
    const double ea = std::abs(b.qdd[j] - a.qdd[j] - 0.5 * len * (a.qddd[j] + b.qddd[j]));
    if (ev > kResolveTol * l.velocity_rad_s[j] || ea > kResolveTol * l.acceleration_rad_s2[j] ||
        std::abs(b.qddd[j] - a.qddd[j]) > kMaxJerkJump * l.jerk_rad_s3[j])
      return true;
  }
  return false;
}

/// The joint rates of sample `ref` (Split::a, Split::b).
const JointJet& rates_of(const GridScratch& sc, int ref) {
  return ref >= 0 ? sc.mids[static_cast<std::size_t>(ref)].q
                  : sc.node_q[static_cast<std::size_t>(-ref - 1)];
}

/// Inserts the midpoints that resolve the intervals sc.splits, depth by depth: every midpoint of
/// a depth is evaluated in one batch (joint_rates of many jets); a half of a reachable midpoint
/// gets its own midpoint if it is under-resolved, down to kMaxDepth. Which samples are inserted
/// does not depend on the order of evaluation, only on the samples themselves.
void resolve_splits(const DeltaGeometry& g, const QuinticNurbs& curve, const JointLimits& l,
                    GridScratch& sc) {
  sc.level = sc.splits;
  while (!sc.level.empty()) {
    const std::size_t n = sc.level.size();
    sc.mid_c.resize(n);
    sc.mid_q.resize(n);
    sc.mid_ok.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      sc.mid_c[i] = curve.evaluate(sc.mids[static_cast<std::size_t>(sc.level[i].mid)].t);
    joint_rates(g, sc.mid_c, sc.mid_q, sc.mid_ok);
    sc.next.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Split sp = sc.level[i];
      auto& m = sc.mids[static_cast<std::size_t>(sp.mid)];
      m.q = sc.mid_q[i];
      m.ok = sc.mid_ok[i] != 0;
      if (!m.ok || sp.depth + 1 >= kMaxDepth) continue;
      const double tm = m.t;
      const bool left = under_resolved(rates_of(sc, sp.a), m.q, tm - sp.ta, l);
      const bool right = under_resolved(m.q, rates_of(sc, sp.b), sp.tb - tm, l);
      if (left) {
        const int c = static_cast<int>(sc.mids.size());
        sc.mids[static_cast<std::size_t>(sp.mid)].left = c;
        sc.mids.push_back(Midpoint{0.5 * (sp.ta + tm), JointJet{}, false, -1, -1});
        sc.next.push_back(Split{c, sp.ta, tm, sp.a, sp.mid, sp.depth + 1});
      }
      if (right) {
        const int c = static_cast<int>(sc.mids.size());
        sc.mids[static_cast<std::size_t>(sp.mid)].right = c;
        sc.mids.push_back(Midpoint{0.5 * (tm + sp.tb), JointJet{}, false, -1, -1});
        sc.next.push_back(Split{c, tm, sp.tb, sp.mid, sp.b, sp.depth + 1});
      }
    }
    std::swap(sc.level, sc.next);
  }
}

/// Appends midpoint i and the midpoints of its halves in time order (weight 0).
void append_in_order(GridScratch& sc, int i) {
  const Midpoint& m = sc.mids[static_cast<std::size_t>(i)];
  if (m.left >= 0) append_in_order(sc, m.left);
  sc.t.push_back(m.t);
  sc.weight.push_back(0.0);
  sc.q.push_back(m.q);
  sc.ok.push_back(m.ok ? 1 : 0);
  if (m.right >= 0) append_in_order(sc, m.right);
}

/// The samples of the search grid in time order (sc.t, weight, q, ok) from the nodes
/// (sc.node_t, node_w): every node, and midpoints where an interval between reachable nodes is
/// under-resolved; the joint rates of the nodes, and of each depth of midpoints, in one batch.
void grid_samples(const DeltaGeometry& g, const QuinticNurbs& curve, const JointLimits& limits,
                  GridScratch& sc) {
  const std::size_t un = sc.node_t.size();
  sc.node_c.resize(un);
  sc.node_q.resize(un);
  sc.node_ok.resize(un);
  for (std::size_t k = 0; k < un; ++k) sc.node_c[k] = curve.evaluate(sc.node_t[k]);
  joint_rates(g, sc.node_c, sc.node_q, sc.node_ok);
  sc.mids.clear();
  sc.splits.clear();
  for (std::size_t k = 1; k < un; ++k)
    if (sc.node_ok[k - 1] && sc.node_ok[k] &&
        under_resolved(sc.node_q[k - 1], sc.node_q[k], sc.node_t[k] - sc.node_t[k - 1], limits)) {
      const double ta = sc.node_t[k - 1], tb = sc.node_t[k];
      sc.splits.push_back(Split{static_cast<int>(sc.mids.size()), ta, tb,
                                -static_cast<int>(k - 1) - 1, -static_cast<int>(k) - 1, 0});
      sc.mids.push_back(Midpoint{0.5 * (ta + tb), JointJet{}, false, -1, -1});
    }
  resolve_splits(g, curve, limits, sc);
  sc.t.clear();
  sc.weight.clear();
  sc.q.clear();
  sc.ok.clear();
  std::size_t next_split = 0;
  for (std::size_t k = 0; k < un; ++k) {
    if (next_split < sc.splits.size() && sc.splits[next_split].b == -static_cast<int>(k) - 1) {
      append_in_order(sc, sc.splits[next_split].mid);
      ++next_split;
    }
    sc.t.push_back(sc.node_t[k]);
    sc.weight.push_back(sc.node_w[k]);
    sc.q.push_back(sc.node_q[k]);
    sc.ok.push_back(sc.node_ok[k]);
  }
}

/// Local maxima of |q'''| within this fraction of the largest sample are refined.
constexpr double kJerkRefineBand = 0.9;

/// Samples of the dense check per batch of joint rates (divides 4096, the deadline's period).
constexpr int kDenseBlock = 64;

/// Dense time grid: k * step for k = 0..N, plus T if it is not on the grid.
int dense_count(double T, double step) {
  admission::check_dense(T, step, "step_s");  // bounded work, no overflow below
  const auto n = static_cast<long long>(std::floor(T / step + 1e-9));
  const bool tail = T - static_cast<double>(n) * step > 1e-12;
  return static_cast<int>(n + 1 + (tail ? 1 : 0));
}
double dense_time(int k, int count, double T, double step) {
  return k == count - 1 ? T : std::min(T, k * step);
}

void check_step(double step_s) {
  if (!(std::isfinite(step_s) && step_s >= admission::kMinDenseStepS))
    throw std::invalid_argument("step_s: got " + format_double(step_s) + "; allowed: a number >= " +
                                format_double(admission::kMinDenseStepS) + " [s] (admission limit)");
}

/// Running peaks and the trapezoidal kappa_2 of a sequence of samples.
class SampleAccumulator {
 public:
  void add(double t, const JointJet* q) {
    if (!q) {
      add_ordered(t, nullptr);
      return;
    }
    update_peaks(m_, *q);
    const Vec3 sq = q->qddd.cwiseAbs2();
    add_ordered(t, &sq);
  }
  /// The samples' part of add() that depends on their order: the trapezoidal sum of q'''^2
  /// (sq = the sample's q''' squared, nullptr when it is out of reach); the peaks, which do not,
  /// come from add_peaks (verify_dense_parts: the peaks by part, this in order).
  void add_ordered(double t, const Vec3* sq) {
    ++total_;
    if (!sq) {
      ++unreached_;
      have_prev_ = false;
      return;
    }
    if (have_prev_) integral_ += 0.5 * (t - prev_t_) * (*sq + prev_sq_);
    prev_t_ = t;
    prev_sq_ = *sq;
    have_prev_ = true;
  }
  void add_peaks(const TrajectoryMetrics& peaks) {
    m_.peak_velocity = m_.peak_velocity.cwiseMax(peaks.peak_velocity);
    m_.peak_acceleration = m_.peak_acceleration.cwiseMax(peaks.peak_acceleration);
    m_.peak_jerk = m_.peak_jerk.cwiseMax(peaks.peak_jerk);
  }
  TrajectoryMetrics finish_with(double duration, const JointLimits& l) {
    m_.duration_s = duration;
    m_.jerk_rms_sum = 0;
    if (duration > 0)
      for (int j = 0; j < 3; ++j) m_.jerk_rms_sum += std::sqrt(integral_[j] / duration);  // Eq. 2
    finish(m_, l, unreached_, total_);
    return m_;
  }

 private:
  TrajectoryMetrics m_;
  Vec3 integral_ = Vec3::Zero();
  Vec3 prev_sq_ = Vec3::Zero();
  double prev_t_ = 0;
  bool have_prev_ = false;
  int unreached_ = 0, total_ = 0;
};

}  // namespace

int dense_sample_count(double duration_s, double step_s) {
  check_step(step_s);
  return dense_count(duration_s, step_s);
}

void fit_curve(QuinticNurbs& curve, const std::vector<Vec3>& key_points,
               const std::vector<double>& intervals_s, std::vector<double>& times) {
  if (intervals_s.size() + 1 != key_points.size())
    throw std::invalid_argument("intervals_s: got " + std::to_string(intervals_s.size()) +
                                " intervals; allowed: one per span (" +
                                std::to_string(key_points.size() > 0 ? key_points.size() - 1 : 0) +
                                ")");
  times.resize(key_points.size());
  times[0] = 0.0;
  for (std::size_t i = 0; i < intervals_s.size(); ++i) {
    const double h = intervals_s[i];
    if (!(std::isfinite(h) && h > 0))
      throw std::invalid_argument("intervals_s[" + std::to_string(i) + "]: got " +
                                  format_double(h) + "; allowed: a finite number > 0 [s]");
    times[i + 1] = times[i] + h;  // T = times.back() = kappa_1 = sum h_i (Eq. 2)
  }
  curve.fit(key_points, times);
}

QuinticNurbs build_curve(const std::vector<Vec3>& key_points,
                         const std::vector<double>& intervals_s) {
  QuinticNurbs curve;
  std::vector<double> times;
  fit_curve(curve, key_points, intervals_s, times);
  return curve;
}

TrajectoryMetrics evaluate_grid(const DeltaGeometry& g, const QuinticNurbs& curve,
                                const JointLimits& limits, int grid_per_span,
                                std::vector<JointJet>& nodes) {
  TrajectoryMetrics m = evaluate_grid(g, curve, limits, grid_per_span);
  const GridScratch& sc = grid_scratch();
  nodes.assign(sc.node_q.begin(), sc.node_q.end());
  for (std::size_t k = 0; k < nodes.size(); ++k)
    if (!sc.node_ok[k]) nodes[k] = JointJet{};
  return m;
}

TrajectoryMetrics evaluate_grid(const DeltaGeometry& g, const QuinticNurbs& curve,
                                const JointLimits& limits, int grid_per_span) {
  if (grid_per_span < 2)
    throw std::invalid_argument("grid_per_span: got " + std::to_string(grid_per_span) +
                                "; allowed: an integer >= 2");
  const int n = curve.span_count();
  if (n < 1) throw std::invalid_argument("curve: got an empty curve; allowed: a fitted curve");
  GridScratch& sc = grid_scratch();
  const std::vector<double>& times = curve.times();
  const double T = curve.duration();
  const LobattoRule& rule = lobatto(grid_per_span);
  const int m = grid_per_span;

  // Nodes: the Lobatto nodes of every span, shared ends once, with their quadrature weights.
  const int nodes = n * m + 1;
  sc.node_t.resize(static_cast<std::size_t>(nodes));
  sc.node_w.assign(static_cast<std::size_t>(nodes), 0.0);
  for (int i = 0; i < n; ++i) {
    const double t0 = times[static_cast<std::size_t>(i)];
    const double t1 = times[static_cast<std::size_t>(i) + 1];
    for (int k = 0; k <= m; ++k) {
      const auto idx = static_cast<std::size_t>(i * m + k);
      sc.node_w[idx] += (t1 - t0) * rule.w[static_cast<std::size_t>(k)];
      sc.node_t[idx] = k == m ? t1 : t0 + (t1 - t0) * rule.x[static_cast<std::size_t>(k)];
    }
  }
  grid_samples(g, curve, limits, sc);
  const std::size_t ucount = sc.t.size();
  const int count = static_cast<int>(ucount);

  TrajectoryMetrics mtr;
  mtr.duration_s = T;
  Vec3 integral = Vec3::Zero();
  int unreached = 0;
  for (std::size_t s = 0; s < ucount; ++s) {
    if (!sc.ok[s]) {
      ++unreached;
      continue;
    }
    integral += sc.weight[s] * sc.q[s].qddd.cwiseAbs2();
    update_peaks(mtr, sc.q[s]);
  }
  // kappa_2 (Eq. 2, with the jerk q''' in the integrand): the Lobatto quadrature of q'''^2.
  for (int j = 0; j < 3; ++j) mtr.jerk_rms_sum += std::sqrt(std::max(0.0, integral[j]) / T);

  if (unreached == 0) {
    for (int j = 0; j < 3; ++j) {
      // Velocity and acceleration: the cubic Hermite interpolant (slopes from the next order) on
      // every interval where the slope changes sign, i.e. where an interior extremum lies.
      for (std::size_t s = 0; s + 1 < ucount; ++s) {
        const JointJet& a = sc.q[s];
        const JointJet& b = sc.q[s + 1];
        const double len = sc.t[s + 1] - sc.t[s];
        if (a.qdd[j] * b.qdd[j] <= 0)
          mtr.peak_velocity[j] = std::max(
              mtr.peak_velocity[j], hermite_abs_max(a.qd[j], a.qdd[j], b.qd[j], b.qdd[j], len));
        if (a.qddd[j] * b.qddd[j] <= 0)
          mtr.peak_acceleration[j] =
              std::max(mtr.peak_acceleration[j],
                       hermite_abs_max(a.qdd[j], a.qddd[j], b.qdd[j], b.qddd[j], len));
      }
      // Jerk: parabolic steps (with new evaluations) from each local maximum of the samples that
      // could be the largest.
      const double band = kJerkRefineBand * mtr.peak_jerk[j];
      for (std::size_t c = 1; c + 1 < ucount; ++c) {
        const double yc = std::abs(sc.q[c].qddd[j]);
        if (yc < band || yc < std::abs(sc.q[c - 1].qddd[j]) || yc < std::abs(sc.q[c + 1].qddd[j]))
          continue;
        double x[3] = {sc.t[c - 1], sc.t[c], sc.t[c + 1]};
        double y[3] = {std::abs(sc.q[c - 1].qddd[j]), yc, std::abs(sc.q[c + 1].qddd[j])};
        for (int step = 0; step < 2; ++step) {
          const double tv = parabola_vertex(x[0], y[0], x[1], y[1], x[2], y[2]);
          if (tv <= x[0] || tv >= x[2] || tv == x[1]) break;
          JointJet q;
          if (joint_rates(g, curve.evaluate(tv), q) >= 0) break;  // not between reachable samples
          update_peaks(mtr, q);
          const double yv = std::abs(q.qddd[j]);
          // Keep the three points that bracket the larger of (x1, tv).
          if (tv < x[1]) {
            if (yv > y[1]) {
              x[2] = x[1], y[2] = y[1], x[1] = tv, y[1] = yv;
            } else {
              x[0] = tv, y[0] = yv;
            }
          } else {
            if (yv > y[1]) {
              x[0] = x[1], y[0] = y[1], x[1] = tv, y[1] = yv;
            } else {
              x[2] = tv, y[2] = yv;
            }
          }
        }
      }
    }
  }
  finish(mtr, limits, unreached, count);
  return mtr;
}

TrajectoryMetrics verify_dense(const DeltaGeometry& g, const QuinticNurbs& curve,
                               const JointLimits& limits, double step_s) {
  check_step(step_s);
  if (curve.span_count() < 1)
    throw std::invalid_argument("curve: got an empty curve; allowed: a fitted curve");
  const double T = curve.duration();
  const int count = dense_count(T, step_s);
  SampleAccumulator acc;
  // In blocks of kDenseBlock samples, whose joint rates are computed in one batch.
  std::array<double, kDenseBlock> t;
  std::array<CartesianJet, kDenseBlock> c;
  std::array<JointJet, kDenseBlock> q;
  std::array<unsigned char, kDenseBlock> ok;
  for (int k0 = 0; k0 < count; k0 += kDenseBlock) {
    if ((k0 & 4095) == 0) PhaseDeadline::check();  // a plan's time limit (planning/deadline.hpp)
    const auto n = static_cast<std::size_t>(std::min(kDenseBlock, count - k0));
    for (std::size_t i = 0; i < n; ++i) {
      t[i] = dense_time(k0 + static_cast<int>(i), count, T, step_s);
      c[i] = curve.evaluate(t[i]);
    }
    joint_rates(g, std::span(c.data(), n), std::span(q.data(), n), std::span(ok.data(), n));
    for (std::size_t i = 0; i < n; ++i) acc.add(t[i], ok[i] ? &q[i] : nullptr);
  }
  return acc.finish_with(T, limits);
}

namespace {

/// One part of verify_dense_parts: the peaks of its samples, and per sample the time and q'''^2
/// (ok = 0: out of reach) for the sum in order.
struct DensePart {
  TrajectoryMetrics peaks;
  std::vector<double> t;
  std::vector<Vec3> sq;
  std::vector<unsigned char> ok;
};

void dense_part(const DeltaGeometry& g, const QuinticNurbs& curve, double T, double step_s,
                int count, int k_begin, int k_end, DensePart& out) {
  const auto n_all = static_cast<std::size_t>(k_end - k_begin);
  out.peaks = TrajectoryMetrics{};
  out.t.resize(n_all);
  out.sq.resize(n_all);
  out.ok.resize(n_all);
  std::array<CartesianJet, kDenseBlock> c;
  std::array<JointJet, kDenseBlock> q;
  for (int k0 = k_begin; k0 < k_end; k0 += kDenseBlock) {
    const auto n = static_cast<std::size_t>(std::min(kDenseBlock, k_end - k0));
    const auto base = static_cast<std::size_t>(k0 - k_begin);
    for (std::size_t i = 0; i < n; ++i) {
      out.t[base + i] = dense_time(k0 + static_cast<int>(i), count, T, step_s);
      c[i] = curve.evaluate(out.t[base + i]);
    }
    joint_rates(g, std::span(c.data(), n), std::span(q.data(), n),
                std::span(out.ok.data() + base, n));
    for (std::size_t i = 0; i < n; ++i)
      if (out.ok[base + i]) {
        update_peaks(out.peaks, q[i]);
        out.sq[base + i] = q[i].qddd.cwiseAbs2();
      }
  }
}

}  // namespace

TrajectoryMetrics verify_dense_parts(const DeltaGeometry& g, const QuinticNurbs& curve,
                                     const JointLimits& limits, double step_s, int parts) {
  check_step(step_s);
  if (curve.span_count() < 1)
    throw std::invalid_argument("curve: got an empty curve; allowed: a fitted curve");
  if (parts < 1 || parts > kMaxDenseParts)
    throw std::invalid_argument("parts: got " + std::to_string(parts) + "; allowed: 1 to " +
                                std::to_string(kMaxDenseParts));
  const double T = curve.duration();
  const int count = dense_count(T, step_s);
  PhaseDeadline::check();  // a plan's time limit (planning/deadline.hpp), on the calling thread
  // Part boundaries on whole blocks, so that every part batches as verify_dense does.
  const int blocks = (count + kDenseBlock - 1) / kDenseBlock;
  const int n = std::min(parts, blocks);
  // The caller's buffers, reused (no allocation once warm); the helper writes into them through
  // this reference (a thread_local named inside the lambda would be the helper's own).
  thread_local std::array<DensePart, kMaxDenseParts> buffers;
  std::array<DensePart, kMaxDenseParts>& part = buffers;
  const auto first = [&](int p) { return std::min(count, (blocks * p / n) * kDenseBlock); };
  run_chunks(n, [&part, &g, &curve, T, step_s, count, &first](int p) {
    dense_part(g, curve, T, step_s, count, first(p), first(p + 1), part[static_cast<std::size_t>(p)]);
  });
  SampleAccumulator acc;
  for (int p = 0; p < n; ++p) {
    const DensePart& d = part[static_cast<std::size_t>(p)];
    acc.add_peaks(d.peaks);
    for (std::size_t i = 0; i < d.t.size(); ++i) acc.add_ordered(d.t[i], d.ok[i] ? &d.sq[i] : nullptr);
  }
  PhaseDeadline::check();
  return acc.finish_with(T, limits);
}

int dense_passive_stride(double step_s) {
  return std::max(1, static_cast<int>(std::floor(kDensePassiveSpacing_s / step_s + 1e-9)));
}

TrajectoryMetrics verify_dense(const DeltaGeometry& g, const QuinticNurbs& curve,
                               const JointLimits& limits, double step_s, const PickRequest& pick) {
  if (!pick.enabled) return verify_dense(g, curve, limits, step_s);
  check_step(step_s);
  if (curve.span_count() < 1)
    throw std::invalid_argument("curve: got an empty curve; allowed: a fitted curve");
  const double T = curve.duration();
  const int count = dense_count(T, step_s);
  SampleAccumulator acc;
  std::vector<double> ts(static_cast<std::size_t>(count));
  std::vector<Vec3> ps(static_cast<std::size_t>(count));
  std::array<CartesianJet, kDenseBlock> c;
  std::array<JointJet, kDenseBlock> q;
  std::array<unsigned char, kDenseBlock> ok;
  for (int k0 = 0; k0 < count; k0 += kDenseBlock) {
    if ((k0 & 4095) == 0) PhaseDeadline::check();
    const auto n = static_cast<std::size_t>(std::min(kDenseBlock, count - k0));
    const auto base = static_cast<std::size_t>(k0);
    for (std::size_t i = 0; i < n; ++i) {
      ts[base + i] = dense_time(k0 + static_cast<int>(i), count, T, step_s);
      c[i] = curve.evaluate(ts[base + i]);
      ps[base + i] = c[i].p;
    }
    joint_rates(g, std::span(c.data(), n), std::span(q.data(), n), std::span(ok.data(), n));
    for (std::size_t i = 0; i < n; ++i) acc.add(ts[base + i], ok[i] ? &q[i] : nullptr);
  }
  TrajectoryMetrics m = acc.finish_with(T, limits);
  m.path = check_path(g, pick, ts, ps, 0, nullptr, dense_passive_stride(step_s));
  return m;
}

std::vector<TrajectorySample> sample(const DeltaGeometry& g, const QuinticNurbs& curve,
                                     double step_s) {
  check_step(step_s);
  if (curve.span_count() < 1)
    throw std::invalid_argument("curve: got an empty curve; allowed: a fitted curve");
  const double T = curve.duration();
  const int count = dense_count(T, step_s);
  std::vector<TrajectorySample> out(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    TrajectorySample& s = out[static_cast<std::size_t>(k)];
    s.t_s = dense_time(k, count, T, step_s);
    s.cart = curve.evaluate(s.t_s);
    s.reachable = joint_jet(g, s.cart, s.joints) < 0;
    if (!s.reachable) s.joints = JointJet{};
  }
  return out;
}

TrajectoryMetrics check_samples(const std::vector<TrajectorySample>& samples,
                                const JointLimits& limits) {
  SampleAccumulator acc;
  for (const TrajectorySample& s : samples) acc.add(s.t_s, s.reachable ? &s.joints : nullptr);
  const double T = samples.empty() ? 0.0 : samples.back().t_s - samples.front().t_s;
  return acc.finish_with(T, limits);
}

TrajectoryMetrics check_samples(const std::vector<TrajectorySample>& samples,
                                const JointLimits& limits, const DeltaGeometry& g,
                                const PickRequest& pick) {
  TrajectoryMetrics m = check_samples(samples, limits);
  if (!pick.enabled) return m;
  std::vector<double> ts;
  std::vector<Vec3> ps;
  ts.reserve(samples.size());
  ps.reserve(samples.size());
  for (const TrajectorySample& s : samples) {
    ts.push_back(s.t_s);
    ps.push_back(s.cart.p);
  }
  m.path = check_path(g, pick, ts, ps);
  return m;
}

std::string worst_violation(const TrajectoryMetrics& m, const JointLimits& l,
                            const PickRequest& pick) {
  const std::string limits = worst_violation(m, l);
  const std::string path = worst_path_violation(m.path, pick);
  if (path.empty()) return limits;
  return limits.empty() ? path : limits + "; " + path;
}

std::string worst_violation(const TrajectoryMetrics& m, const JointLimits& l) {
  double worst = 0;
  std::string text;
  auto consider = [&](double peak, double limit, const char* what, int joint, const char* unit) {
    const double ratio = peak / limit;
    if (ratio > 1.0 && ratio - 1.0 > worst) {
      worst = ratio - 1.0;
      std::ostringstream os;
      os.precision(6);
      os << what << " of joint " << joint + 1 << ": " << rad2deg(peak) << " " << unit << " > "
         << rad2deg(limit) << " " << unit;
      text = os.str();
    }
  };
  for (int j = 0; j < 3; ++j) {
    consider(m.peak_velocity[j], l.velocity_rad_s[j], "velocity", j, "deg/s");
    consider(m.peak_acceleration[j], l.acceleration_rad_s2[j], "acceleration", j, "deg/s^2");
    consider(m.peak_jerk[j], l.jerk_rad_s3[j], "jerk", j, "deg/s^3");
  }
  if (!m.reachable)
    text =
        text.empty() ? "the path leaves the workspace" : "the path leaves the workspace; " + text;
  return text;
}

}  // namespace delta::planning
