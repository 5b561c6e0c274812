#pragma once
// deltactl's remote modes: `plan` over DDS (the default; `--local` plans in-process) with
// progress, and `ik` / `fk` / `verify --remote`. The command parsing stays in deltactl's commands;
// these functions take the parsed task and return results shaped like the local ones.

#include <iosfwd>
#include <string>
#include <vector>

#include "planning/config.hpp"
#include "planning/pareto.hpp"
#include "planning/planner.hpp"

namespace delta::deltactl {

/// Options of every remote call.
struct RemoteOptions {
  int domain = -1;                   ///< DDS domain; -1 = $DELTA_DOMAIN (default 0)
  double timeout_s = 3600;           ///< longest wait for the reply [s]
  double discovery_timeout_s = 10;   ///< longest wait for the service to appear [s]
};

/// How to show progress: a bar on a terminal, plain lines otherwise (automatic), or not at all.
enum class ProgressStyle { automatic, bar, lines, none };

/// Something the island coordinator handled (from the reply).
struct RemoteFault {
  std::string worker_id, kind, action;
  int island = -1, epoch = -1;
};

/// Outcome of a remote plan.
struct RemotePlan {
  bool replied = false;         ///< a reply arrived (else `error` says why, naming the service)
  std::string error;            ///< no reply: no planner, timeout, planner went away
  std::string status = "ok";    ///< the reply's status ("ok", "invalid_argument", ...)
  std::string message;          ///< the reply's message
  planning::PlanResult result;  ///< the plan, as planning::plan() returns it
  bool time_limited = false;    ///< stopped at the allowed planning time
  bool verified = false;        ///< the kinematics service checked it
  bool verification_feasible = false;
  std::string verification_status, verification_message;
  unsigned verification_samples = 0;
  int islands = 1, workers_used = 0;
  std::vector<RemoteFault> faults;
  std::vector<planning::ParetoPoint> pareto;  ///< with pareto_points > 0
  int pareto_chosen = -1;
  std::string client_id;        ///< this client's id on DDS
  /// Process exit code: 0 ok, 1 no feasible plan / rejected by verification, 2 invalid request,
  /// 3 no reply (service missing, timeout, lost), 130 interrupted (the plan was cancelled).
  int exit_code = 0;
};

/// Sends the task to the planning service, shows progress on `progress_out` and waits for the
/// reply. Ctrl-C sends a cancel and waits for the (cancelled) reply. Never throws for remote
/// failures (they are in RemotePlan); throws std::invalid_argument for a task it cannot encode.
RemotePlan remote_plan(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                       int pareto_points, const RemoteOptions& remote,
                       ProgressStyle style, std::ostream& progress_out);

/// plan_json(result, cfg) with the remote members added: "transport": "dds", "verification",
/// "time_limited" (plan_json already has "islands", "workers_used" and "faults").
std::string with_remote_members(const std::string& plan_json, const RemotePlan& p);

/// One IK or FK answer.
struct RemotePointResult {
  bool ok = false;
  Vec3 value = Vec3::Zero();  ///< IK: joints [rad]; FK: point [m]
  std::string message;        ///< why not, naming the point and the arm
};

/// Outcome of a remote IK / FK / verify.
struct RemoteKinematics {
  bool replied = false;
  std::string error;            ///< no reply (names the kinematics service)
  std::string status = "ok";
  std::string message;
  std::vector<RemotePointResult> points;   ///< IK / FK
  planning::TrajectoryMetrics metrics;     ///< verify
  bool feasible = false;                   ///< verify
  unsigned samples = 0;                    ///< verify
  int exit_code = 0;            ///< 0 ok, 1 unreachable / limits violated, 2 invalid, 3 no reply
};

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
