#pragma once
// Chains of executions (docs/executor.md, "Chains"): plans run back to back, each starting at the
// tick after the previous one's last setpoint, without approach, settle or residual window in
// between. Where a plan may start, and the offline run of a chain on the simulated robot.

#include <string>
#include <vector>

#include "sim/execution.hpp"

namespace delta::sim {

/// How far a chained plan may start from where the previous one ends, per joint.
struct ChainTolerance {
  double q_rad = 1e-4;       ///< position [rad]
  double qd_rad_s = 1e-3;    ///< velocity [rad/s]
  double qdd_rad_s2 = 1e-2;  ///< acceleration [rad/s^2]
};

/// The first sample of a checked plan (q, q', q'', q''' of its path at t = 0).
JointJet plan_start(const CheckedPlan& plan);
/// The last sample as the executor streams it: at the path's end, at rest.
JointJet plan_end(const CheckedPlan& plan);

/// "" if `next_start` continues `previous_end` (q, q' and q'' within `tol` at every joint); else
/// what differs, e.g. "plan starts 3.2 mm / 0.0041 rad (joint 2) from where the previous ends;
/// velocity differs by 0.2 rad/s (joint 1)" (the distance in mm between the tools, by FK).
std::string chain_mismatch(const DeltaGeometry& g, const JointJet& previous_end,
                           const JointJet& next_start, const ChainTolerance& tol = {});

/// Runs the plans back to back through Executions against one SimRobot that starts at the first
/// plan's start, as the executor chains them: the first one settles, every later one starts with
/// chained_start, and the residual window runs after the last only. Throws std::invalid_argument
/// if a plan does not continue the previous one (chain_mismatch).
std::vector<OfflineResult> simulate_chain(const std::vector<CheckedPlan>& plans,
                                          const ExecutionOptions& options, const SimParams& sim);

}  // namespace delta::sim
