#pragma once
// delta::client: a long-lived client of the running system (planner, kinematics, executor) over
// DDS. One participant for the client's life; each service's endpoints are created on its first
// call and kept, so the second call to a service pays no discovery. Every call takes a timeout
// and a CancelToken that any thread may trigger. Built on the project's request/reply layer
// (common/dds/request_reply.hpp: service presence, exactly-once request ids, replies filtered by
// client id); this header itself includes no DDS header, so a program links delta::client and
// never sees Fast DDS.
//
// A call never throws for a remote failure: the outcome says why there is no reply (`call`) or
// what the service answered (`status`, `message`). It throws std::invalid_argument only for an
// argument it cannot encode, std::runtime_error from the constructor when DDS cannot start (a
// missing QoS profile, a bad keystore), and std::runtime_error for a reply that breaks the IDL's
// bounds (a sequence longer than its bound, named by its path: a broken contract, not an outcome).
//
//   delta::client::Client c({.domain = 0, .label = "cell"});
//   auto ik = c.ik(delta::DeltaGeometry::paper_default(), {delta::Vec3(0, 0, -0.9)});
//   auto plan = c.plan(task, options);            // planning::TaskConfig, planning::PlanOptions
//
// examples/client/main.cpp is a complete program (IK, a plan, its cold-start time).
//
// Streaming calls (a sequence of replies to one request) follow one loop in client.cpp, the one
// `execute` uses for the executor's status stream: new streaming calls (a pick stream) are added
// as members that reuse it, with an update callback of their own.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/belt_pick.hpp"
#include "planning/config.hpp"
#include "planning/pareto.hpp"
#include "planning/planner.hpp"
#include "sim/execution.hpp"

namespace delta::client {

/// A cancel that any thread can trigger. Copies share one flag: hand a copy to the call
/// (CallOptions::cancel) and keep one to cancel with. A token cancels every call that holds it,
/// now and later; use a fresh token per call that must be cancellable on its own.
class CancelToken {
 public:
  CancelToken();
  /// Ends the calls holding this token (thread-safe, idempotent). `reason` starts the call's
  /// error message ("cancelled", or e.g. "interrupted" for a signal); the first reason wins.
  void cancel(const std::string& reason = "cancelled") const;
  /// True once cancel() was called on any copy.
  bool cancelled() const;
  /// The reason given to the first cancel() ("" before).
  std::string reason() const;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

/// How a call ended, as far as the transport goes (what the service answered is the outcome's
/// `status`).
enum class CallStatus {
  ok,            ///< the service replied (its status may still be an error)
  no_service,    ///< no server of the service appeared within discovery_timeout_s
  timeout,       ///< sent, but no (final) reply within timeout_s
  service_lost,  ///< the server went away (stopped, killed, cut off) while the call was pending
  send_failed,   ///< DDS refused to write the request
  cancelled,     ///< CallOptions::cancel was triggered (plan: cancelled at the planner, and a
                 ///< cancelled reply that came within cancel_grace_s is in the outcome)
};
/// "ok", "no_service", "timeout", "service_lost", "send_failed", "cancelled".
const char* call_status_name(CallStatus s);

/// Limits of one call.
struct CallOptions {
  /// Longest wait for the (final) reply once sent [s], > 0 (execute: >= 0, 0 = from the motion).
  double timeout_s = 60;
  double discovery_timeout_s = 10;  ///< longest wait for the service to appear [s], >= 0
  CancelToken cancel;               ///< trigger it to end the call (see CallStatus::cancelled)
  /// After a cancel: how long to wait for the service's last word (the planner's best plan so
  /// far, the executor's STOPPED status) [s], >= 0.
  double cancel_grace_s = 0.7;
};

/// The client's participant.
struct ClientOptions {
  int domain = -1;               ///< DDS domain in [0, 232]; -1 = $DELTA_DOMAIN (default 0)
  std::string label = "client";  ///< readable start of the client id (letters, digits, -_.)
  std::string participant_name = "delta-client";  ///< the name discovery tools show
  /// Participant profile of deploy/qos/delta_qos.xml; "" = $DELTA_DDS_PROFILE, else
  /// "delta.participant.client" (UDPv4, quick discovery; docs/dds.md, "Client library").
  std::string profile;
};

/// Progress of a plan, as the planner publishes it (best effort: some are skipped).
struct PlanProgress {
  int iteration = 0, iterations = 0;
  long long evaluations = 0;
  double best_objective = 0;
  double elapsed_s = 0;  ///< since the planner started the plan [s]
};

/// Something the island coordinator handled (from the plan's reply).
struct PlanFault {
  std::string worker_id, kind, action;
  int island = -1, epoch = -1;
};

/// Outcome of plan().
struct PlanOutcome {
  CallStatus call = CallStatus::ok;
  bool replied = false;         ///< a reply arrived (else `error` says why, naming the service)
  std::string error;            ///< no reply: no planner, timeout, planner went away, cancelled
  std::string status = "ok";    ///< the reply's status ("ok", "invalid_argument", ...)
  std::string message;          ///< the reply's message
  planning::PlanResult result;  ///< the plan, as planning::plan() returns it
  bool time_limited = false;    ///< stopped at the allowed planning time
  bool verified = false;        ///< the kinematics service checked it
  bool verification_feasible = false;
  std::string verification_status, verification_message;
  unsigned verification_samples = 0;
  int islands = 1, workers_used = 0;
  std::vector<PlanFault> faults;
  std::vector<planning::ParetoPoint> pareto;  ///< with pareto_points > 0
  int pareto_chosen = -1;
  std::string client_id;  ///< this client's id on the plan topics
  std::uint64_t request_id = 0;
  /// deltactl's exit code of this outcome: 0 ok, 1 no feasible plan / rejected by verification,
  /// 2 invalid request, 3 no reply (service missing, timeout, lost), 130 cancelled.
  int exit_code = 0;
};

/// Outcome of plan_pick(): the pick's plan and what the planner measured of it.
struct PickOutcome {
  CallStatus call = CallStatus::ok;
  bool replied = false;       ///< a reply arrived (else `error` says why)
  std::string error;          ///< no reply: no planner, timeout, planner went away, cancelled
  std::string status = "ok";  ///< the reply's status ("ok", "invalid_argument", "infeasible", ...)
  std::string message;
  /// The plan (dds::belt_pick_from_idl, with the reply's dense metrics, feasible, optimized,
  /// warm_started, objective_value and evaluations); empty segments when the reply has no plan.
  planning::BeltPickPlan plan;
  int warm_shapes = 0;       ///< previous shapes of the stream the search started from
  double planner_ms = 0;     ///< the planner's wall time for the pick [ms]
  double latency_ms = 0;     ///< request written -> reply taken on this client [ms]
  bool time_limited = false; ///< the search stopped at the allowed planning time
  std::uint64_t request_id = 0;
  int exit_code = 0;  ///< as PlanOutcome::exit_code
};

/// One IK or FK answer.
struct PointResult {
  bool ok = false;
  Vec3 value = Vec3::Zero();  ///< IK: joints [rad]; FK: point [m]
  std::string message;        ///< why not, naming the point and the arm
};

/// Outcome of ik(), fk() and verify().
struct KinematicsOutcome {
  CallStatus call = CallStatus::ok;
  bool replied = false;
  std::string error;  ///< no reply (names the kinematics service)
  std::string status = "ok";
  std::string message;
  std::vector<PointResult> points;      ///< IK / FK, one per input
  planning::TrajectoryMetrics metrics;  ///< verify
  bool feasible = false;                ///< verify
  unsigned samples = 0;                 ///< verify
  std::uint64_t request_id = 0;
  int exit_code =
      0;  ///< 0 ok, 1 unreachable / limits violated, 2 invalid, 3 no reply, 130 cancelled
};

/// How to run an execution.
struct ExecuteSettings {
  double time_scale = 1.0;  ///< wall period = period * time_scale, in [0.05, 100]
  double rate_hz = 1000.0;  ///< control rate [Hz], in [100, 10000]
  double residual_s = 0.5;  ///< residual window after the motion [s], in (0, 10]
  bool trace = false;       ///< ask for the per-tick trace (execution.csv)
  std::string label;        ///< free text ("baseline", "optimized")
  /// "" = standalone; else the chain it continues: it runs right after the previous execution of
  /// this client with the same chain id, which must end where it starts (docs/executor.md,
  /// "Chains"). Printable ASCII without spaces, fewer than 192 characters.
  std::string chain_id;
};

/// A status of a running execution (execute()'s update callback).
struct ExecutionUpdate {
  std::string state;    ///< accepted, running, settling
  std::string phase;    ///< the executor's phase name
  double progress = 0;  ///< fraction of the motion done, [0, 1]
  double duration_s = 0;
};

/// The final status of an execution, or why there is none.
struct ExecuteOutcome {
  CallStatus call = CallStatus::ok;
  bool replied = false;       ///< a final status arrived (else `error` says why)
  std::string error;          ///< no executor, timeout, executor went away, cancelled
  std::string state;          ///< done, stopped, refused, failed
  std::string status = "ok";  ///< the reply's status code name
  std::string message;
  bool interrupted = false;  ///< the cancel token sent a stop
  double progress = 0, duration_s = 0, elapsed_s = 0;
  Vec3 peak_tracking_error_rad = Vec3::Zero();
  double residual_peak_m_s2 = 0, residual_rms_m_s2 = 0, motion_peak_m_s2 = 0;
  double period_p50_s = 0, period_p99_s = 0, period_max_s = 0;
  unsigned long long setpoints = 0, states = 0;
  /// Tracking error in a belt pick's pick window (touch to the end of the dwell): |FK(q_measured)
  /// - object| as the drive measured it, over `tracking_samples` states [m].
  unsigned long long tracking_samples = 0;
  double tracking_error_p50_m = 0, tracking_error_max_m = 0;
  bool chain_continued = false;  ///< the chain's next execution followed at once (no residual window)
  std::vector<sim::ExecutionRow> rows;  ///< the trace, when asked for
  std::string client_id;
  std::uint64_t request_id = 0;
  /// 0 done, 1 refused for limits/reach or failed, 2 invalid request, 3 no reply, 130 stopped by
  /// the cancel token.
  int exit_code = 0;
};

/// The services a client talks to.
enum class Service { planner, kinematics, executor };

/// The client. Thread-safe: several threads may call at once (each call has its own request id
/// and its own replies). Non-copyable; destroy it after the calls have returned.
class Client {
 public:
  /// Creates the participant. Throws std::invalid_argument for a domain outside [-1, 232] or an
  /// empty label, std::runtime_error if DDS cannot start.
  explicit Client(const ClientOptions& options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// The DDS domain in use.
  int domain() const;

  /// Creates the service's endpoints (once) and waits for a server of it, at most
  /// call.discovery_timeout_s, cut short by call.cancel: ok, no_service or cancelled (then
  /// `error`, if given, says why). Every call does this itself; a program may connect first so
  /// that its first call pays no discovery.
  CallStatus connect(Service service, const CallOptions& call = {}, std::string* error = nullptr);

  /// Plans `cfg` on the planning service (options as for planning::plan; pareto_points > 0: a
  /// Pareto front of that many points). `on_progress` is called on the calling thread with each
  /// new progress sample (may be empty). A cancel sends a CancelRequest to the planner and waits
  /// cancel_grace_s for its cancelled reply (the best plan so far), then returns `cancelled`.
  PlanOutcome plan(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                   int pareto_points = 0, const CallOptions& call = {},
                   const std::function<void(const PlanProgress&)>& on_progress = {},
                   const std::function<void()>& on_cancel_sent = {});

  /// Plans one pick from a moving belt on the planning service (PlanRequest.belt). `cfg` gives
  /// the robot, the limits, the objective, the budget (a warm-started pick needs only a small
  /// one: docs/design.md "Warm start of a pick stream") and the seed; `pick` the object, the
  /// start and the dwell, and in pick.pick the place, the heights and the tolerances (its pick_m
  /// a point of the belt's pick area, validated as a static pick's). A non-empty `stream_id`
  /// starts the search from that stream's previous answers at the planner and adds this one to
  /// them; the same requests in the same order on a fresh planner give the same plans.
  /// `on_progress` as for plan() (a warm pick takes milliseconds: it may see none).
  PickOutcome plan_pick(const planning::TaskConfig& cfg, const planning::BeltPickRequest& pick,
                        const std::string& stream_id = "", const CallOptions& call = {},
                        const std::function<void(const PlanProgress&)>& on_progress = {});

  /// The next object reported on delta/belt/objects by the belt named `belt` ("" = any belt),
  /// in the order the client received them; waits at most timeout_s (0: only what has arrived),
  /// empty when none came. The client subscribes on its first call and keeps every object from
  /// then on (the topic is transient-local: a belt's last 32 objects before it, too). An object
  /// with a non-finite number or a non-horizontal velocity is skipped (its id then never comes:
  /// belts number their objects 1, 2, ...).
  std::optional<planning::BeltObject> next_belt_object(const std::string& belt,
                                                       double timeout_s);

  /// IK of points [m] → joints [rad] by the kinematics service.
  KinematicsOutcome ik(const DeltaGeometry& g, const std::vector<Vec3>& points_m,
                       const CallOptions& call = {});
  /// FK of joints [rad] → points [m].
  KinematicsOutcome fk(const DeltaGeometry& g, const std::vector<Vec3>& joints_rad,
                       const CallOptions& call = {});
  /// Dense verification of a trajectory against the limits (dense_step_s 0 = 1e-4 s).
  KinematicsOutcome verify(const DeltaGeometry& g, const planning::JointLimits& limits,
                           const std::vector<Vec3>& key_points_m,
                           const std::vector<double>& intervals_s, double dense_step_s = 0,
                           const CallOptions& call = {});

  /// Runs `plan` (key points and intervals, or a belt pick's plan in plan.belt_pick) on the
  /// executor and follows its status stream to the final status; with settings.chain_id it is
  /// queued behind the chain's running execution (the executor refuses it if it does not start
  /// where the previous ends). A CallOptions::timeout_s of 0 waits for the motion's own length
  /// plus margins (approach, settle, residual window, all scaled; a chained one also the wait for
  /// up to four executions before it, each taken as long as this one). `on_update` is called on the
  /// calling thread for every non-final status. A cancel sends a StopRequest (the robot brakes
  /// along the path) and waits cancel_grace_s for the STOPPED status.
  ExecuteOutcome execute(const sim::ExecutionPlan& plan, const ExecuteSettings& settings = {},
                         const CallOptions& call = {},
                         const std::function<void(const ExecutionUpdate&)>& on_update = {},
                         const std::function<void()>& on_stop_sent = {});

  /// Sends a StopRequest for every execution of this client still running (execute() calls on
  /// other threads then end with the STOPPED status). Returns how many stops were sent.
  int stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace delta::client
