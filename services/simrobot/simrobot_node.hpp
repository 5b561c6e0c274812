#pragma once
// The simulated robot as a DDS process: takes JointSetpoint, integrates sim::SimRobot for one
// control period per setpoint (simulated time advances with the setpoint stream, so results do
// not depend on wall-clock timing or time scaling), answers each with a JointState. A real drive
// bridge would subscribe and publish the same topics.
//
// Like a servo drive it guards itself (docs/executor.md, "Drive guard"): it follows only the one
// executor writer it is bound to (the first writer of the participant named in the robot config),
// and refuses, reporting a fault in JointState, a setpoint outside the joint range, one implying a
// velocity or acceleration above the robot's limits, or a jump. On such a fault it holds position.
//
// In a pick window (setpoint.tracking) it measures the tool against the setpoint's target with
// the geometry it simulates: |FK(q) - target_m| with q as the setpoint arrives (the same instant),
// and reports it in the answering JointState (docs/executor.md, "Tracking error").

#include <cstdint>
#include <optional>
#include <string>

#include "ExecutionPubSubTypes.h"
#include "dds/endpoint.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "sim/robot_config.hpp"
#include "sim/robot_model.hpp"

namespace delta::simrobot {

class SimRobotNode {
 public:
  SimRobotNode(dds::Participant& participant, const sim::RobotConfig& robot,
               const sim::SimParams& params, const Vec3& home_q_rad);
  SimRobotNode(const SimRobotNode&) = delete;
  SimRobotNode& operator=(const SimRobotNode&) = delete;

  /// Serves setpoints until shutdown is requested; publishes the idle state every 50 ms.
  void run(dds::ShutdownSignal& shutdown);

  long setpoints_applied() const { return applied_; }
  long setpoints_missed() const { return missed_; }      ///< gaps in seq (best-effort losses)
  long setpoints_rejected() const { return rejected_; }  ///< malformed or refused setpoints

 private:
  void take(const dds::Received<idl::JointSetpoint>& r);
  void apply(const idl::JointSetpoint& sp);
  /// "" if the setpoint is within the robot's numbers, else why not.
  std::string guard(const idl::JointSetpoint& sp, bool new_execution) const;
  void fault(const std::string& what, bool hold);
  void hold_tick(double dt);
  /// tracking_error_m < 0: the setpoint answered had no target (not in a pick window).
  void publish_state(const std::string& execution_id, std::uint64_t seq,
                     double tracking_error_m = -1);

  dds::Participant& participant_;
  sim::RobotConfig config_;
  sim::SimRobot robot_;
  dds::Writer<idl::JointStatePubSubType> states_;
  dds::Reader<idl::JointSetpointPubSubType> setpoints_;
  std::optional<dds::WriterIdentity> bound_;  // the executor writer followed
  std::string execution_id_;
  std::uint64_t last_seq_ = 0;
  sim::JointReference last_ref_;
  double last_period_s_ = 1e-3;
  double base_period_s_ = 1e-3;
  double last_t_s_ = 0;  // trajectory time of the last setpoint applied  // the control period of a setpoint that spans one (no skip)
  std::string fault_;     // "" when healthy
  bool holding_ = false;  // holds position until the bound executor starts a new execution
  Vec3 hold_q_ = Vec3::Zero();
  long applied_ = 0, missed_ = 0, rejected_ = 0;
};

}  // namespace delta::simrobot
