#pragma once
// The executor service: serves ExecuteRequest with a stream of ExecutionStatus, checks each plan
// itself (sim::check_plan), streams JointSetpoint at the control rate with absolute deadlines on
// a steady clock (time-scaled if asked), pairs the JointState answers, and brings the robot to
// rest with a jerk-limited stop on a StopRequest or on shutdown. One execution at a time: a
// request while one runs is refused with STATUS_BUSY, unless it continues the running execution's
// chain (same client, same chain_id): then it is queued (at most ExecutorConfig::max_queued) and
// starts at the tick after the previous plan's last setpoint (docs/executor.md, "Chains").

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "Execution.h"
#include "ExecutionPubSubTypes.h"
#include "dds/endpoint.hpp"
#include "dds/exec_convert.hpp"
#include "dds/participant.hpp"
#include "dds/request_reply.hpp"
#include "sim/execution.hpp"
#include "sim/robot_config.hpp"

namespace delta::exec {

struct ExecutorConfig {
  std::chrono::milliseconds drive_wait{2000};  ///< wait for a first JointState before starting
  std::chrono::milliseconds drive_timeout{
      500};                                     ///< no JointState this long while streaming = fault
  std::chrono::milliseconds status_period{50};  ///< RUNNING status every this much wall time
  bool realtime = false;                        ///< try SCHED_FIFO for the streaming thread
  bool verbose = true;                          ///< one log line per execution on stderr
  sim::RobotConfig robot;                       ///< the robot's own geometry, limits and range
  std::size_t remembered = 256;                 ///< final statuses kept for retried requests
  std::size_t max_queued = 4;                   ///< chained executions waiting, at most
  /// A chained execution that arrives within this much of the previous plan's residual window
  /// ends the window and follows at the next tick [s of plan time] (docs/executor.md, "Chains").
  double chain_grace_s = 0.1;
};

class ExecutorService {
 public:
  ExecutorService(dds::Participant& participant, ExecutorConfig config = {});
  ~ExecutorService();
  ExecutorService(const ExecutorService&) = delete;
  ExecutorService& operator=(const ExecutorService&) = delete;

  /// Brings a running execution to rest (jerk-limited stop), then stops serving.
  void stop();
  /// Executions finished (any final state but refused).
  long executions() const { return executions_.load(); }

 private:
  using Server = dds::Server<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;
  struct Running {
    std::string client_id;
    std::uint64_t request_id = 0;
    std::string execution_id;
    std::string chain_id;  ///< "" = standalone
    JointJet end;          ///< where its plan ends (a chained plan must start there)
  };
  /// How an execution starts: after the previous one of its chain without a pause (seamless:
  /// chained_start, its first setpoint at first_deadline), or on its own (approach, settle).
  struct Turn {
    bool seamless = false;
    std::chrono::steady_clock::time_point first_deadline{};
  };
  /// A chained execution waiting for its turn (under run_mutex_).
  struct Queued {
    Running who;
    idl::RequestHeader header;
    bool go = false;  ///< its turn: `turn` says how it starts
    Turn turn;
    std::optional<idl::ExecutionStatus> ended;  ///< ended before it started (stop, fault)
  };
  /// A request decoded and admitted (sim::admit_plan).
  struct Prepared {
    DecodedRequest d;
    sim::CheckedPlan plan;
  };

  idl::ExecutionStatus handle(const idl::ExecuteRequest& req, const dds::RequestContext& ctx);
  /// The status of a request already known (finished: its final status; running, queued or
  /// ending: "not started twice"), or nullopt.
  std::optional<idl::ExecutionStatus> known(const idl::ExecuteRequest& req,
                                            const std::string& execution_id);
  /// Decodes and admits the request; nullopt with the refusal in `refused`.
  std::optional<Prepared> prepare(const idl::ExecuteRequest& req, idl::ExecutionStatus& refused);
  /// A request with a chain id: leads the chain when idle, else queued behind the chain's last.
  idl::ExecutionStatus handle_chained(const idl::ExecuteRequest& req,
                                      const std::string& execution_id);
  /// Waits for a queued execution's turn and runs it (or returns how it ended before starting).
  idl::ExecutionStatus wait_turn(const idl::ExecuteRequest& req, const std::shared_ptr<Queued>& q,
                                 const Prepared& p);
  /// Runs an admitted execution (the caller made it running_) and records its final status.
  idl::ExecutionStatus run(const idl::ExecuteRequest& req, const std::string& execution_id,
                           const Prepared& p, const Turn& turn);
  /// Streams it (drive, Execution, stream, hand-over, answers) and builds its final status.
  idl::ExecutionStatus stream_and_report(const idl::ExecuteRequest& req, const Prepared& p,
                                         const std::string& execution_id, const Turn& turn);
  /// After the stream: the next queued execution of the chain gets its turn, or the chain ends
  /// (its queued executions end STOPPED or FAILED, never silently dropped).
  void hand_over(const sim::Execution* ex, bool clean, const std::string& why_not,
                 std::chrono::steady_clock::time_point next_deadline);
  /// Ends queued executions from index `from` on with `state` (run_mutex_ held).
  void end_queued_locked(std::size_t from, idl::ExecutionState state, idl::Status status,
                         const std::string& why);
  void remember_locked(const std::string& execution_id, const idl::ExecutionStatus& st);
  /// What streaming one execution saw (for its final status).
  struct StreamOutcome {
    std::vector<double> periods;  ///< wall time between setpoints [s]
    std::uint64_t last_seq_sent = 0, last_seq_answered = 0;
    bool any_sent = false, any_answered = false;
    bool drive_lost = false;     ///< no state for longer than the drive timeout
    std::string drive_fault;     ///< the first fault a drive reported during this execution
    bool drive_holding = false;  ///< the drive holds position: streaming ended
    long overruns = 0;           ///< periods the streaming thread woke a whole period late
    std::chrono::steady_clock::time_point next_deadline{};  ///< of the tick after the last
    double handover_late_s = -1;  ///< a chained start: its first setpoint after its tick [s]
  };
  using StatusFn = std::function<idl::ExecutionStatus(idl::ExecutionState, idl::Status,
                                                      const std::string&)>;
  /// Waits for a drive (a state and a matched setpoint reader); the robot's joints, or nullopt
  /// with `why`.
  std::optional<Vec3> wait_for_drive(std::string& why);
  /// Streams the execution's setpoints until done, a stop, a drive fault or a lost drive.
  /// Streams `ex` from `t0`, the deadline of its seq 0 (steady clock). `on_cell_clock`: a belt
  /// pick whose start time is on the cell's clock (its motion's start and its tracking targets
  /// follow that clock tick by tick), else null.
  StreamOutcome stream(sim::Execution& ex, double period_s, double time_scale,
                       const std::string& execution_id, const StatusFn& status_now,
                       const Turn& turn, bool chained, std::chrono::steady_clock::time_point t0,
                       const planning::BeltPickPlan* on_cell_clock);
  /// Takes the drive's states into the execution (faults, holding, the answered sequence).
  static void absorb(sim::Execution& ex, const std::vector<idl::JointState>& states,
                     StreamOutcome& out);
  /// Waits briefly for the answers to the last setpoints.
  void drain_answers(sim::Execution& ex, StreamOutcome& out, const std::string& execution_id);
  /// The execution's final status: done, stopped, or failed (drive fault, drive lost).
  idl::ExecutionStatus final_status(const sim::Execution& ex, const StreamOutcome& out,
                                    double residual_window_s, const StatusFn& status_now) const;
  void on_state(dds::Received<idl::JointState>&& r);
  void on_stop(dds::Received<idl::StopRequest>&& r);
  std::optional<idl::JointState> latest_state() const;

  dds::Participant& participant_;
  ExecutorConfig config_;
  dds::Writer<idl::JointSetpointPubSubType> setpoints_;

  mutable std::mutex state_mutex_;
  std::optional<idl::JointState> latest_;  // last state from any drive
  std::chrono::steady_clock::time_point latest_at_{};
  // States of the executions streaming or draining, by execution id.
  std::map<std::string, std::vector<idl::JointState>> inboxes_;

  std::mutex run_mutex_;
  std::optional<Running> running_;
  std::deque<std::shared_ptr<Queued>> queue_;  // the running chain's next executions, in order
  std::condition_variable queue_cv_;
  std::atomic<std::size_t> queued_{0};  // queue_.size(), read by the streaming thread
  std::set<std::string> ending_;        // streamed, final status not yet recorded
  std::atomic<bool> busy_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> shutting_down_{false};
  std::atomic<long> executions_{0};
  // Final statuses by execution id "client/request" (without the trace), oldest first: a retried
  // request gets its first execution's status and never moves the robot twice.
  std::map<std::string, idl::ExecutionStatus> finished_;
  std::deque<std::string> finished_order_;

  dds::Reader<idl::JointStatePubSubType> states_;
  dds::Reader<idl::StopRequestPubSubType> stops_;
  std::unique_ptr<Server> server_;  // last: its threads use everything above
};

}  // namespace delta::exec
