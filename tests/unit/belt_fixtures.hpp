#pragma once
// Belt pick plans for the executor's tests (docs/executor.md, "Chains", "Tracking error"): picks
// of objects on a belt along +x, each starting at rest on the standard cycle's place point and
// putting its object down there, so that consecutive picks chain. A small search budget keeps
// them fast (the plans are feasible baselines or better either way).

#include <vector>

#include "planning/belt_pick.hpp"
#include "planning/pick.hpp"
#include "planning/problem.hpp"
#include "sim/execution.hpp"

namespace delta::test {

inline planning::TaskConfig belt_task() {
  planning::TaskConfig cfg = planning::named_task("standard-cycle");
  cfg.optimizer.population = 8;
  cfg.optimizer.iterations = 3;
  cfg.optimizer.seed = 7;
  return cfg;
}

/// Pick number `index` of a stream at `speed` [m/s]: the object reaches the standard pick point
/// about 1.3 s after the pick's start (the approach's duration at Table 6's limits).
inline planning::BeltPickRequest belt_request(const planning::TaskConfig& cfg, double speed,
                                              double start_time_s, std::uint64_t id) {
  planning::BeltPickRequest r;
  r.pick = cfg.pick;
  r.object.id = id;
  r.object.position_m = cfg.pick.pick_m + Vec3(-1.3 * speed, 0.01 * static_cast<double>(id % 3), 0);
  r.object.stamp_s = start_time_s;
  r.object.velocity_m_s = Vec3(speed, 0, 0);
  r.start_m = cfg.pick.place_m;
  r.start_time_s = start_time_s;
  r.dwell_s = 0.05;
  return r;
}

/// `count` picks back to back: each starts when the previous one ends.
inline std::vector<planning::BeltPickPlan> belt_chain(double speed, int count) {
  const planning::TaskConfig cfg = belt_task();
  std::vector<planning::BeltPickPlan> out;
  double t = 0;
  for (int i = 0; i < count; ++i) {
    out.push_back(planning::plan_belt_pick(cfg, belt_request(cfg, speed, t, 1 + i)));
    t += out.back().duration_s();
  }
  return out;
}

/// The executor's plan of a pick (the standard cycle's geometry and limits).
inline sim::ExecutionPlan belt_execution_plan(const planning::BeltPickPlan& pick) {
  const planning::TaskConfig cfg = belt_task();
  sim::ExecutionPlan p;
  p.geometry = cfg.geometry;
  p.limits = cfg.limits;
  p.belt_pick = pick;
  return p;
}

}  // namespace delta::test
