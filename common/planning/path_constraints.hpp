#pragma once
// Path constraints of a pick-and-place motion (docs/design.md §3 "Pick requests and path
// constraints"): vertical depart and approach corridors, floor, clearance over the transfer,
// workspace margin and the passive joint angles of the parallelograms. They depend on the path's
// shape only (a uniform time scale does not move the path), and are checked on the search grid
// and on the dense verification like the joint limits.

#include <array>
#include <string>
#include <vector>

#include "math/geometry.hpp"
#include "math/nurbs.hpp"

namespace delta::planning {

/// Tolerances and limits of the path constraints (the `path_constraints:` block).
struct PathTolerances {
  double lateral_m = 1e-3;           ///< depart/approach: distance from the vertical [m]
  double floor_m = 0.0;              ///< floor: how far below the lower station plane [m]
  double workspace_margin_m = 5e-3;  ///< reach margin of every arm (see reach_margin) [m]
  /// Passive joints: |swing| <= swing_max; bend in [bend_min, bend_max]. Negative = the default
  /// from the geometry (default_passive_limits).
  double swing_max_rad = -1;
  double bend_min_rad = -1;
  double bend_max_rad = -1;
};

/// A pick request (the `pick:` block): the project generates the key points from it (pick.hpp).
struct PickRequest {
  bool enabled = false;         ///< false: the task gives explicit key points, no path constraints
  Vec3 pick_m = Vec3::Zero();   ///< pick point (start of the motion) [m]
  Vec3 place_m = Vec3::Zero();  ///< place point (end of the motion) [m]
  double lift_m = 0;            ///< vertical depart height above the pick [m], > 0
  double lower_m = 0;           ///< vertical approach height above the place [m], > 0
  double clearance_m = 0;       ///< height of the transfer above the higher station plane [m]
  double dwell_pick_s = 0;      ///< dwell at the pick in the full cycle [s], >= 0
  double dwell_place_s = 0;     ///< dwell at the place in the full cycle [s], >= 0
  PathTolerances tolerances;
};

/// The constraints, in the order of PathMetrics::constraints.
enum class PathConstraint { depart, approach, floor, clearance, workspace, swing, bend };
inline constexpr int kPathConstraintCount = 7;
/// "depart", "approach", "floor", "clearance", "workspace", "swing", "bend".
const char* to_string(PathConstraint c);

/// The worst sample of one constraint.
struct PathConstraintOutcome {
  /// Smallest margin over the samples it applies to [m; rad for swing and bend]; < 0 = violated.
  /// +inf if no sample applies.
  double margin = 0;
  double t_s = 0;               ///< where [s]
  Vec3 point_m = Vec3::Zero();  ///< where [m]
  bool violated = false;
};

/// Outcome of the path constraints on a set of samples.
struct PathMetrics {
  bool checked = false;  ///< false: the task has no path constraints
  std::array<PathConstraintOutcome, kPathConstraintCount> constraints{};
  /// Sum over the violated constraints of -margin / scale (1 mm, 1 deg); 0 = all met.
  double violation = 0;
  const PathConstraintOutcome& operator[](PathConstraint c) const {
    return constraints[static_cast<std::size_t>(c)];
  }
};

/// The passive joint limits of a geometry (used when the tolerances leave them negative):
/// swing_max = asin(min(1, L1 / L2)): the swing of a lower arm whose wrist sits L1 off its arm's
/// plane, so every point within a horizontal radius L1 of the axis is allowed as far as the swing
/// goes; bend in [10 deg, 170 deg]: 10 deg from the stretched and folded arm, where the
/// Jacobian loses rank.
PathTolerances resolved_tolerances(const DeltaGeometry& g, const PathTolerances& t);

/// Passive joint state of one platform position (all three arms).
struct PassiveState {
  bool reachable = false;
  double reach_margin_m = 0;  ///< min over arms of the in-plane distance to the reach limits [m]
  double swing_rad = 0;       ///< largest |swing| over arms [rad]
  double bend_min_rad = 0;    ///< smallest bend over arms [rad]
  double bend_max_rad = 0;    ///< largest bend over arms [rad]
};
/// Reach margin of arm i: the sphere of radius L2 around the wrist cuts the arm's plane in a
/// circle of radius rho centred at W'; reachable iff |L1 - rho| <= |S W'| <= L1 + rho, and the
/// margin is the distance of |S W'| to the nearer end. Swing = asin(out-of-plane offset / L2);
/// bend = the angle between the upper arm and the lower arm's projection on the arm's plane
/// (0 = stretched, pi = folded back).
PassiveState passive_state(const DeltaGeometry& g, const Vec3& point_m);

/// Checks samples (time order) of a path. `tighten` in [0, 1) shrinks the lateral tolerance and
/// the limits by that fraction (the search grid's margin). If `series` is given, it receives one
/// margin per constraint and sample (NaN where the constraint does not apply) for the report.
/// `passive_stride` > 1 checks the workspace and passive joints on every passive_stride-th sample
/// and the last only (the search grid's saving).
PathMetrics check_path(const DeltaGeometry& g, const PickRequest& pick,
                       const std::vector<double>& t_s, const std::vector<Vec3>& points_m,
                       double tighten = 0,
                       std::vector<std::array<double, kPathConstraintCount>>* series = nullptr,
                       int passive_stride = 1);

/// Search-grid check: samples_per_span uniform samples per knot span (ends included); the
/// workspace and passive joints on every 8th of them (the knots, at the default grid).
/// Allocation-free after a warm-up (thread_local scratch).
PathMetrics check_path_grid(const DeltaGeometry& g, const PickRequest& pick,
                            const QuinticNurbs& curve, int samples_per_span, double tighten);

/// One constraint's violation, e.g. "floor: 42.6 mm below the floor z = -1.25 m at t = 0.412 s,
/// point [..]": which constraint, by how much, where.
std::string path_violation_text(const PathMetrics& m, const PickRequest& pick, PathConstraint c);
/// Every violated path constraint, worst first, joined by "; " (empty if none is violated).
std::string worst_path_violation(const PathMetrics& m, const PickRequest& pick);

}  // namespace delta::planning
