#pragma once
// Every DDS topic name of the system and the QoS profile (deploy/qos/delta_qos.xml) its writers
// and readers use. The table in docs/dds.md mirrors this file.

namespace delta::dds::topics {

// Planning service (PlanRequest / PlanReply / PlanProgress / CancelRequest).
inline constexpr const char* kPlanRequest = "delta/plan/request";    ///< client -> planner
inline constexpr const char* kPlanReply = "delta/plan/reply";        ///< planner -> client
inline constexpr const char* kPlanProgress = "delta/plan/progress";  ///< planner -> client
inline constexpr const char* kPlanCancel = "delta/plan/cancel";      ///< client -> planner

// Kinematics service (KinematicsRequest / KinematicsReply: IK, FK, dense verification).
inline constexpr const char* kKinematicsRequest = "delta/kinematics/request";
inline constexpr const char* kKinematicsReply = "delta/kinematics/reply";
/// The hot path of the same service: best effort both ways, application-level retries
/// (profiles::kRequestHot / kReplyHot; docs/dds.md, "Latency").
inline constexpr const char* kKinematicsHotRequest = "delta/kinematics/hot/request";
inline constexpr const char* kKinematicsHotReply = "delta/kinematics/hot/reply";

// Island model (IslandTask / IslandResult / WorkerStatus).
inline constexpr const char* kIslandTask = "delta/optim/task";      ///< planner -> worker
inline constexpr const char* kIslandResult = "delta/optim/result";  ///< worker -> planner
inline constexpr const char* kWorkerStatus = "delta/optim/worker";  ///< worker -> planner

// Executor and drives (ExecuteRequest / ExecutionStatus / StopRequest / JointSetpoint / JointState).
inline constexpr const char* kExecRequest = "delta/exec/request";    ///< client -> executor
inline constexpr const char* kExecStatus = "delta/exec/status";      ///< executor -> client
inline constexpr const char* kExecStop = "delta/exec/stop";          ///< client -> executor
inline constexpr const char* kExecSetpoint = "delta/exec/setpoint";  ///< executor -> drives
inline constexpr const char* kExecState = "delta/exec/state";        ///< drives -> executor

// Simulated belt and vision (BeltObject).
inline constexpr const char* kBeltObjects = "delta/belt/objects";  ///< belt -> planner, clients

}  // namespace delta::dds::topics

namespace delta::dds::profiles {

/// Requests: reliable, keep-all, volatile, asynchronous writes (large samples fragment).
inline constexpr const char* kRequest = "delta.request";
/// Replies and status, belt objects: reliable, transient-local, keep-last 32, asynchronous writes.
inline constexpr const char* kReply = "delta.reply";
/// Small requests on the latency path (kinematics): as kRequest, synchronous writes.
inline constexpr const char* kRequestFast = "delta.request.fast";
/// Small replies on the latency path (kinematics): as kReply, synchronous writes.
inline constexpr const char* kReplyFast = "delta.reply.fast";
/// Replies of request/reply servers: kReply + MANUAL_BY_TOPIC liveliness, 1.5 s lease (presence);
/// the data_reader profile of the same name (clients) requests that liveliness, to watch it.
inline constexpr const char* kServiceReply = "delta.service.reply";
/// Replies of the kinematics server: kReplyFast + the same liveliness.
inline constexpr const char* kServiceReplyFast = "delta.service.reply.fast";
/// The hot path's requests and replies (writer and reader profiles of the same name): best effort,
/// volatile, synchronous writes, keep-last 64 readers; the client retries (same request id) and
/// the server's reply cache makes that safe.
inline constexpr const char* kRequestHot = "delta.request.hot";
inline constexpr const char* kReplyHot = "delta.reply.hot";
/// Progress, setpoints, joint state: best-effort, keep-last 1.
inline constexpr const char* kStream = "delta.stream";
/// Worker status: MANUAL_BY_TOPIC liveliness (1 s lease) + 1 s deadline, transient-local.
inline constexpr const char* kWorkerStatus = "delta.worker_status";
/// Default participant profile (2 s lease, 0.1 s announcements, UDPv4 only: docs/dds.md "Transports").
inline constexpr const char* kParticipant = "delta.participant";
/// UDPv4-only participant profile, as the default (named by the several-hosts scripts).
inline constexpr const char* kParticipantUdp = "delta.participant.udp";
/// Shared-memory-only participant profile (every process on one host; the latency floor; opt-in).
inline constexpr const char* kParticipantShm = "delta.participant.shm";
/// Short-lived clients (deltactl): UDPv4 only, so client churn never touches shared memory.
inline constexpr const char* kParticipantClient = "delta.participant.client";
/// Loopback-only participant profile (UDPv4 on 127.0.0.1).
inline constexpr const char* kParticipantLoopback = "delta.participant.loopback";

}  // namespace delta::dds::profiles
