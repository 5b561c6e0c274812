#pragma once
// Hand-made trajectories that break each path constraint (docs/design.md §3 "Pick requests and
// path constraints"): the standard cycle's generated door with points moved, or a tolerance
// tightened that the stations still meet. Shared by the planning, kinematics-service and
// executor tests, so that all three are shown the same motions.

#include <functional>
#include <string>
#include <vector>

#include "planning/pick.hpp"
#include "planning/problem.hpp"

namespace delta::test {

struct BrokenPath {
  std::string constraint;         ///< the constraint's name, as messages spell it ("floor")
  planning::TaskConfig task;      ///< the standard cycle (maybe with a tighter tolerance)
  std::vector<Vec3> key_points;   ///< moved key points [m]
  std::vector<double> intervals;  ///< the baseline's intervals [s]
};

inline std::vector<BrokenPath> broken_paths() {
  const planning::TaskConfig base = planning::named_task("standard-cycle");
  const std::vector<double> h = planning::compute_baseline(base).intervals_s;
  using Edit = std::function<void(planning::TaskConfig&, std::vector<Vec3>&)>;
  const std::vector<std::pair<std::string, Edit>> edits = {
      {"depart",
       [](planning::TaskConfig&, std::vector<Vec3>& k) { k[1].x() += 0.004, k[2].x() += 0.004; }},
      {"approach",
       [](planning::TaskConfig&, std::vector<Vec3>& k) { k[5].x() += 0.004, k[6].x() += 0.004; }},
      {"floor", [](planning::TaskConfig&, std::vector<Vec3>& k) { k[3].z() = k[4].z() = -1.27; }},
      {"clearance",
       [](planning::TaskConfig&, std::vector<Vec3>& k) { k[3].z() = k[4].z() = -1.235; }},
      {"workspace",
       [](planning::TaskConfig& t, std::vector<Vec3>& k) {
         t.pick.tolerances.workspace_margin_m = 0.2;  // the stations have 0.216 m
         k[3].x() = k[4].x() = 0.4;                   // 0.178 m out there
       }},
      {"swing",
       [](planning::TaskConfig& t, std::vector<Vec3>& k) {
         t.pick.tolerances.swing_max_rad = deg2rad(12);  // the stations swing 8.8 deg
         k[3].x() = k[4].x() = 0.2;                      // 12.9 deg out there
       }},
      {"bend",
       [](planning::TaskConfig& t, std::vector<Vec3>& k) {
         t.pick.tolerances.bend_max_rad = deg2rad(85);  // the stations bend up to 71.4 deg
         k[3].z() = k[4].z() = -1.1;                    // 91.9 deg up there
       }},
  };
  std::vector<BrokenPath> out;
  for (const auto& [name, edit] : edits) {
    BrokenPath b{name, base, base.key_points, h};
    edit(b.task, b.key_points);
    out.push_back(b);
  }
  return out;
}

}  // namespace delta::test
