#pragma once
// The trajectory planning problem as an optim::Problem: decision vector, baseline, objective.

#include <stdexcept>
#include <string>
#include <vector>

#include "optim/problem.hpp"
#include "planning/config.hpp"
#include "planning/time_scaling.hpp"
#include "planning/trajectory.hpp"

namespace delta::planning {

/// The baseline ("no optimization"): key points as given, chord-length intervals scaled uniformly
/// to the shortest duration that meets every limit under the dense verification.
struct Baseline {
  std::vector<double> intervals_s;  ///< h_1..h_n [s]
  TrajectoryMetrics metrics;        ///< dense metrics of the baseline
};
/// Why there is no baseline.
enum class BaselineFailure {
  key_point_unreachable,  ///< a key point is outside the workspace
  path_unreachable,       ///< the curve between the key points leaves the workspace
  degenerate_motion,      ///< no finite scale (the motion has no extent)
  limits_unmet,           ///< no uniform time scale meets the limits
  path_constraint_broken, ///< the door generated from a pick request breaks a path constraint
};
/// compute_baseline's error: a reason and a message.
class BaselineError : public std::runtime_error {
 public:
  BaselineError(BaselineFailure reason, const std::string& message)
      : std::runtime_error(message), reason_(reason) {}
  BaselineFailure reason() const { return reason_; }
  /// A point or the path is outside the workspace (else the limits cannot be met).
  bool unreachable() const {
    return reason_ == BaselineFailure::key_point_unreachable ||
           reason_ == BaselineFailure::path_unreachable;
  }

 private:
  BaselineFailure reason_;
};

/// Computes the baseline; throws BaselineError if a key point or the path between them is
/// unreachable, or no time scale meets the limits. Scaling every interval by s keeps the path and
/// scales q', q'', q''' by 1/s, 1/s^2, 1/s^3, so the shortest feasible scale is exact from one
/// dense pass: s = max_j max(v_j/vmax_j, sqrt(a_j/amax_j), cbrt(j_j/jmax_j)), times (1 + 1e-9)
/// against rounding; a second pass re-checks at the final times (and corrects if sampling moved a
/// peak).
Baseline compute_baseline(const TaskConfig& cfg);

/// Chord-length intervals summing to 1 s: h_i = |p_i - p_{i-1}| / sum of chords.
std::vector<double> chord_intervals(const std::vector<Vec3>& key_points);

/// Centripetal intervals summing to 1 s: h_i proportional to sqrt(|p_i - p_{i-1}|) (the
/// baseline of a pick request: no overshoot at the door's corners, docs/design.md §3).
std::vector<double> centripetal_intervals(const std::vector<Vec3>& key_points);

/// A decoded decision vector.
struct Candidate {
  std::vector<double> intervals_s;  ///< h_1..h_n [s]
  std::vector<Vec3> key_points;     ///< offset key points [m] (first and last fixed)
};

/// The decision vector depends on cfg.formulation (docs/design.md §3 "Shape and scale"):
///  - paper: [h_1..h_n, then for each intermediate key point 1..n-1 its offsets along the axes
///    whose box half-width is > 0 (x, y, z order)]. Offsets in [m], intervals in [s]. Bounds: h_i
///    in [min_factor, max_factor] x the baseline's h_i; offsets in +-offset_box_m. Limits are
///    penalties (violation).
///  - shape-scale: [lambda_1..lambda_{n-1}, then the offsets as above]. lambda_i is the log ratio
///    ln((h_i/h_n) / (b_i/b_n)) against the baseline's intervals b, in
///    [ln(min_factor/max_factor), ln(max_factor/min_factor)] (the ratios the paper's box allows).
///    Each evaluation checks the shape once on the search grid at the baseline's duration, then
///    applies the objective's optimal scale s in closed form (optimal_scale(), with
///    s <= max_factor: the duration stays <= max_factor x the baseline's): the candidate meets
///    every limit by construction; only an unreachable path or an unmeetable
///    objective.max_duration_s is a violation.
/// evaluate() checks on the search grid against the limits shrunk by sampling.grid_margin.
/// Objective (docs/design.md §3, Eq. 5 with the baseline as the normaliser):
///   weighted: f = w_t k1/k1_0 + w_j k2/k2_0, violation = limit violation;
///   min-time: f = k1/k1_0, violation = limit violation;
///   min-jerk: f = k2/k2_0, violation = limit violation + max(0, k1/T_max - 1).
class TrajectoryProblem : public optim::Problem {
 public:
  TrajectoryProblem(TaskConfig cfg, Baseline baseline);

  std::string name() const override { return "delta-trajectory"; }
  optim::Bounds bounds() const override { return bounds_; }
  optim::Evaluation evaluate(const Eigen::VectorXd& x) const override;

  /// Decodes x into intervals and key points.
  Candidate decode(const Eigen::VectorXd& x) const;
  /// Encodes a candidate (inverse of decode); throws std::invalid_argument if it moves a fixed
  /// coordinate or has the wrong size.
  Eigen::VectorXd encode(const Candidate& c) const;
  /// The decision vector of the baseline (offsets 0).
  Eigen::VectorXd baseline_vector() const;
  int interval_count() const { return static_cast<int>(baseline_.intervals_s.size()); }  ///< n
  int offset_count() const { return static_cast<int>(offset_axis_.size()); }
  /// The limits the search grid checks against: limits * (1 - grid_margin).
  const JointLimits& grid_limits() const { return grid_limits_; }
  /// Search-grid metrics of x (what evaluate() uses).
  TrajectoryMetrics grid_metrics(const Eigen::VectorXd& x) const;
  /// Dense metrics of verified(x) (the verification).
  TrajectoryMetrics dense_metrics(const Eigen::VectorXd& x) const;
  /// The candidate of x as the planner answers it, with its dense metrics. paper: decode(x).
  /// shape-scale: decode(x), then the time scale corrected from the dense peaks (the scaling law
  /// is exact, so one pass suffices; up to 4 re-checks against sampling): min-time takes the
  /// dense s_min exactly; the other modes stretch only if a dense peak is above its limit.
  Candidate verified(const Eigen::VectorXd& x, TrajectoryMetrics& dense) const;
  /// Objective and violation from metrics (weighted, min-time or min-jerk, docs/design.md §3).
  optim::Evaluation score(const TrajectoryMetrics& m) const;
  /// shape-scale: the search-grid metrics of x's shape at the baseline's duration (scale 1) and the
  /// scale the objective picks for it. paper: x's grid metrics and scale 1.
  TrajectoryMetrics shape_metrics(const Eigen::VectorXd& x, double* scale,
                                  std::vector<JointJet>* nodes = nullptr) const;
  /// evaluate(x) and, from the same pass, the shape's search-grid metrics at scale 1 (what
  /// shape_metrics gives): one evaluation's cost (the minimax refinement reads the peaks).
  /// With `nodes`: also the joint rates at the grid's nodes (evaluate_grid) at scale 1.
  optim::Evaluation evaluate_shape(const Eigen::VectorXd& x, TrajectoryMetrics& shape,
                                   std::vector<JointJet>* nodes = nullptr) const;
  bool shape_scale() const { return cfg_.formulation == Formulation::shape_scale; }

  const TaskConfig& config() const { return cfg_; }
  const Baseline& baseline() const { return baseline_; }

 private:
  TaskConfig cfg_;
  Baseline baseline_;
  optim::Bounds bounds_;
  JointLimits grid_limits_;
  std::vector<int> offset_axis_;  ///< for each offset dimension: key point index * 3 + axis
  /// The box half-widths of key point i (point_box_m if given, else offset_box_m).
  const Vec3& box(std::size_t i) const {
    return cfg_.point_box_m.empty() ? cfg_.offset_box_m : cfg_.point_box_m[i];
  }
  int interval_vars_ = 0;         ///< n (paper) or n - 1 (shape-scale)

  /// Fills intervals and key points of x (intervals before any scaling); false if x is malformed.
  bool unpack(const Eigen::VectorXd& x, std::vector<double>& intervals,
              std::vector<Vec3>& key_points) const;
  /// The scale the objective picks for grid metrics m0 of a shape (shape-scale).
  ScaleChoice choose_scale(const TrajectoryMetrics& m0) const;
};

}  // namespace delta::planning
