#pragma once
// Pick requests (docs/design.md §3 "Pick requests and path constraints"): the door key points and
// the optimizer's boxes generated from a pick, a place, lift, lower and clearance heights; the
// `pick:` and `path_constraints:` blocks of the config; the named tasks; the full cycle.

#include <string>
#include <vector>

#include "planning/config.hpp"

namespace YAML {
class Node;
}

namespace delta::planning {

/// The generated key points and the offset box of each intermediate one.
struct PickLayout {
  std::vector<Vec3> key_points;  ///< pick, corridor, transfer, corridor, place [m]
  std::vector<Vec3> boxes_m;     ///< half-widths per key point (first and last 0) [m]
};

/// Door key points of a pick request (8 points): the pick; on its vertical the lift height and
/// the corridor's extension e above it; two transfer points at the top z_top = max(clearance
/// height, lift height, lower height) + e, inset from each vertical by max(e, z_top - corridor
/// top) (a 45 deg climb, at most 0.3 of the span); then the mirror image down to the place.
/// e = min(lift, lower) / 4. Boxes: the corridor points stay on their verticals (the lift and
/// lower points fixed, the extension points +-e/2 vertically); the transfer points +-inset/2
/// along the transfer's horizontal axes and +-e vertically. Throws ConfigError naming the field.
PickLayout pick_layout(const DeltaGeometry& g, const PickRequest& pick);
/// The same key points and boxes without any check (a belt pick's door is a virtual curve whose
/// points need not be reachable, planning/belt_pick.hpp). The heights must be positive.
PickLayout door_layout(const PickRequest& pick);

/// Validates a pick request against the geometry (reachability of pick, place, corridor tops
/// and the transfer height; positive heights; tolerances in range). Throws ConfigError with the
/// field (prefixed "pick." / "path_constraints.").
void validate_pick(const DeltaGeometry& g, const PickRequest& pick);

/// If cfg.pick.enabled: validates it, sets cfg.key_points and cfg.point_box_m from pick_layout.
void apply_pick(TaskConfig& cfg);

/// Reads the `pick:` block and the optional `path_constraints:` block (null node = defaults).
PickRequest parse_pick(const YAML::Node& pick, const YAML::Node& constraints);
/// The `pick:` and `path_constraints:` blocks as YAML text (degrees for angles).
std::string pick_to_yaml(const PickRequest& pick);

/// Names of the built-in tasks: "standard-cycle" (25/305/25 mm), "cycle-90-400-90", "paper-pick"
/// (Table 5's door as a pick request).
const std::vector<std::string>& named_tasks();
/// A built-in task: the paper's geometry, Table 6's limits and optimizer settings, with a pick
/// block. Throws ConfigError (field "task") for an unknown name.
TaskConfig named_task(const std::string& name);

/// The full cycle: pick -> place, dwell, the return (the same motion reversed in time: the same
/// joint peaks, so the same limits hold), dwell. cycle = 2 T + dwell_pick + dwell_place.
struct CycleTime {
  double cycle_time_s = 0;   ///< [s]
  double picks_per_min = 0;  ///< 60 / cycle_time_s
};
CycleTime cycle_time(double motion_duration_s, const PickRequest& pick);

}  // namespace delta::planning
