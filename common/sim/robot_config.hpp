#pragma once
// The robot's own configuration (deploy/config/robot.yaml): geometry, joint limits, joint range
// and the drives' guard settings. It belongs to the executor and the drives, never to a request
// (docs/executor.md, "Robot configuration").

#include <string>

#include "math/geometry.hpp"
#include "planning/config.hpp"
#include "sim/execution.hpp"

namespace delta::sim {

struct RobotConfig {
  DeltaGeometry geometry = DeltaGeometry::paper_default();
  planning::JointLimits limits;         ///< the robot's joint limits [rad/s, rad/s^2, rad/s^3]
  double q_min_rad = 0, q_max_rad = 0;  ///< every joint angle in [q_min, q_max] [rad]
  std::string executor = "executor";    ///< participant name of the executor the drives follow
  double jump_rad = 0;                  ///< largest step to a new execution's first setpoint [rad]
  double rate_tolerance = 0.05;         ///< a setpoint may imply limit x (1 + this)
  std::string source;                   ///< the file it was read from (for messages)
};

/// Loads and validates a robot config (strict YAML). Throws planning::ConfigError naming the field.
RobotConfig load_robot_config(const std::string& path);

/// The robot config file: $DELTA_ROBOT_CONFIG if set, else this source tree's
/// deploy/config/robot.yaml.
std::string default_robot_config_path();

/// min(request, robot) per joint and order.
planning::JointLimits effective_limits(const planning::JointLimits& request,
                                       const RobotConfig& robot);

/// "" if the request's geometry is the robot's (to 1e-9 m), else a message naming the field.
std::string geometry_mismatch(const DeltaGeometry& request, const RobotConfig& robot);

/// "" if every joint of the checked plan stays in the robot's range (dense, every 1 ms), else a
/// message naming the joint, the time and the angle.
std::string joint_range_violation(const CheckedPlan& plan, const RobotConfig& robot);

/// The executor's admission of a plan, in this order: the robot's geometry (else invalid), the
/// plan checked against min(request, robot) limits (check_plan), every joint in the robot's range
/// (else limits_violated). The executor and the property tests use this one function.
CheckedPlan admit_plan(ExecutionPlan plan, const RobotConfig& robot);

}  // namespace delta::sim
