#pragma once
// A suite of pick-and-place tasks generated from a seed (docs/algorithms.md "Task suite"): pick and
// place points across the reachable workspace, door heights 25-100 mm, spans 100-600 mm.

#include <cstdint>
#include <string>
#include <vector>

#include "planning/config.hpp"

namespace delta::planning {

/// One generated task.
struct SuiteTask {
  std::string name;   ///< "T01".."Tnn"
  TaskConfig config;  ///< the base config with this task's key points, box and T_max
  double door_height_m = 0;
  double span_m = 0;
  double baseline_duration_s = 0;
};

/// `count` tasks from `seed` (same seed, same tasks). Each task: pick P and place Q at the same
/// height, |PQ| = span, a door of height H between them; key points P, P + H/2 up, P + 0.3 PQ + H
/// up, P + 0.7 PQ + H up, Q + H/2 up, Q (the shape of the paper's Table 5). The offset box is
/// min(0.05, H/2) on every axis; objective.max_duration_s (min-jerk) is 0.7 x the task's baseline
/// duration. Everything else (geometry, limits, intervals, formulation, optimizer, sampling)
/// comes from `base`. A drawn task whose key points or baseline path are unreachable is drawn
/// again. Throws std::invalid_argument if count is not in [1, 1000].
std::vector<SuiteTask> make_task_suite(const TaskConfig& base, int count, std::uint64_t seed);

}  // namespace delta::planning
