#pragma once
// The executor service: serves ExecuteRequest with a stream of ExecutionStatus, checks each plan
// itself (sim::check_plan), streams JointSetpoint at the control rate with absolute deadlines on
// a steady clock (time-scaled if asked), pairs the JointState answers, and brings the robot to
// rest with a jerk-limited stop on a StopRequest or on shutdown. One execution at a time: a
// request while one runs is refused with STATUS_BUSY.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "Execution.h"
#include "ExecutionPubSubTypes.h"
#include "dds/endpoint.hpp"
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
  };

  idl::ExecutionStatus handle(const idl::ExecuteRequest& req, const dds::RequestContext& ctx);
  idl::ExecutionStatus execute(const idl::ExecuteRequest& req, const std::string& execution_id);
  /// What streaming one execution saw (for its final status).
  struct StreamOutcome {
    std::vector<double> periods;  ///< wall time between setpoints [s]
    std::uint64_t last_seq_sent = 0, last_seq_answered = 0;
    bool any_sent = false, any_answered = false;
    bool drive_lost = false;     ///< no state for longer than the drive timeout
    std::string drive_fault;     ///< the first fault a drive reported during this execution
    bool drive_holding = false;  ///< the drive holds position: streaming ended
    long overruns = 0;           ///< periods the streaming thread woke a whole period late
  };
  using StatusFn = std::function<idl::ExecutionStatus(idl::ExecutionState, idl::Status,
                                                      const std::string&)>;
  /// Waits for a drive (a state and a matched setpoint reader); the robot's joints, or nullopt
  /// with `why`.
  std::optional<Vec3> wait_for_drive(std::string& why);
  /// Streams the execution's setpoints until done, a stop, a drive fault or a lost drive.
  StreamOutcome stream(sim::Execution& ex, double period_s, double time_scale,
                       const std::string& execution_id, const StatusFn& status_now);
  /// Takes the drive's states into the execution (faults, holding, the answered sequence).
  static void absorb(sim::Execution& ex, const std::vector<idl::JointState>& states,
                     StreamOutcome& out);
  /// Waits briefly for the answers to the last setpoints.
  void drain_answers(sim::Execution& ex, StreamOutcome& out);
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
  std::vector<idl::JointState> inbox_;  // states of the running execution
  std::string running_execution_id_;    // "" when idle

  std::mutex run_mutex_;
  std::optional<Running> running_;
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
