#pragma once
// deltactl's remote modes: `plan` over DDS (the default; `--local` plans in-process) with
// progress, and `ik` / `fk` / `verify --remote`, on the client library (client/client.hpp). The
// command parsing stays in deltactl's commands; these functions take the parsed task, run one
// call on a Session (SIGINT/SIGTERM cancel it: exit 130) and return the library's outcomes.

#include <iosfwd>
#include <string>
#include <vector>

#include "client/client.hpp"

namespace delta::deltactl {

/// Options of every remote call.
struct RemoteOptions {
  int domain = -1;                   ///< DDS domain; -1 = $DELTA_DOMAIN (default 0)
  double timeout_s = 3600;           ///< longest wait for the reply [s]
  double discovery_timeout_s = 10;   ///< longest wait for the service to appear [s]
};

/// How to show progress: a bar on a terminal, plain lines otherwise (automatic), or not at all.
enum class ProgressStyle { automatic, bar, lines, none };

/// Outcomes of the remote calls: the client library's (client/client.hpp).
using RemoteFault = client::PlanFault;
using RemotePlan = client::PlanOutcome;
using RemotePointResult = client::PointResult;
using RemoteKinematics = client::KinematicsOutcome;

/// Sends the task to the planning service, shows progress on `progress_out` and waits for the
/// reply. Ctrl-C sends a cancel and waits for the (cancelled) reply. Never throws for remote
/// failures (they are in RemotePlan); throws std::invalid_argument for a task it cannot encode.
/// Runs on a Session of its own (remote_session.hpp).
RemotePlan remote_plan(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                       int pareto_points, const RemoteOptions& remote,
                       ProgressStyle style, std::ostream& progress_out);

/// plan_json(result, cfg) with the remote members added: "transport": "dds", "verification",
/// "time_limited" (plan_json already has "islands", "workers_used" and "faults").
std::string with_remote_members(const std::string& plan_json, const RemotePlan& p);

RemoteKinematics remote_ik(const DeltaGeometry& g, const std::vector<Vec3>& points_m,
                           const RemoteOptions& remote);
RemoteKinematics remote_fk(const DeltaGeometry& g, const std::vector<Vec3>& joints_rad,
                           const RemoteOptions& remote);
/// Dense verification by the kinematics service (dense_step_s 0 = 1e-4 s).
RemoteKinematics remote_verify(const DeltaGeometry& g, const planning::JointLimits& limits,
                               const std::vector<Vec3>& key_points_m,
                               const std::vector<double>& intervals_s, double dense_step_s,
                               const RemoteOptions& remote);

}  // namespace delta::deltactl
