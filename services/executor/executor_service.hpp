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
