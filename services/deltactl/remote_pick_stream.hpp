#pragma once
// deltactl pick-stream over DDS: starts a delta-belt of its own, plans a pick of each object it
// reports on the planning service (warm-started on one stream), runs the picks back to back as
// one chain on the executor (the simulated robot measures the tracking error) and records what
// became of every object (docs/executor.md, "Pick streams").

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "pick_stream.hpp"
#include "planning/config.hpp"
#include "remote_session.hpp"

namespace delta::deltactl {

/// What to run.
struct PickStreamOptions {
  int domain = -1;               ///< DDS domain; -1 = $DELTA_DOMAIN (default 0)
  double belt_speed_m_s = 0.2;   ///< the belt's speed [m/s]
  double rate_hz = 1.0;          ///< objects per second
  double duration_s = 30;        ///< how long the belt reports objects [s]
  std::uint64_t seed = 1;        ///< the belt's seed (lateral offsets) and the plans' seed
  double spread_m = 0.2;         ///< width of the band of objects across the belt [m]
  Vec3 entry_m = Vec3(-0.7, 0.15, -1.25);  ///< where the belt's objects are first seen [m]
  double dwell_s = 0.05;         ///< the tool follows each object this long [s]
  planning::TaskConfig cfg;      ///< robot, limits, objective, place and door heights; its
                                 ///< optimizer is the warm picks' (docs/design.md, "Warm start")
  planning::OptimizerConfig first_optimizer{"iboa+", 50, 50, 1};  ///< a stream's first, cold pick
  double first_lead_s = 0.5;     ///< a pick for an idle robot (the first, or one after a wait
                                 ///< for objects) starts this long after its plan is asked: its
                                 ///< plan, the hand-over, the residual window of the last [s]
  double residual_s = 0.2;       ///< the residual window after the chain's last pick [s]
  double plan_ahead_s = 0.6;     ///< a pick is planned this long before the robot is free [s]
  double handoff_s = 0.02;       ///< a plan must reach the executor this long before its start
  double discovery_timeout_s = 10;  ///< longest wait for the planner and the executor [s]
  std::string belt_exe;          ///< delta-belt's path ("" = beside deltactl, else PATH)
};

/// What the stream did.
struct PickStreamResult {
  std::vector<stream::PickRecord> records;  ///< one per object the belt reported, by id
  double duration_s = 0;  ///< stream start to the last place at rest (or the stream's end) [s]
  bool interrupted = false;
};

/// Runs the stream; progress lines go to `progress_out` (may be null). Throws CliError when the
/// belt cannot be started or a service is missing.
PickStreamResult run_pick_stream(Session& session, const PickStreamOptions& options,
                                 std::ostream* progress_out);

}  // namespace delta::deltactl
