#pragma once
// IDL <-> math conversions shared by every service and deltactl (the message types that more
// than one service exchanges). Conversions from IDL validate every field and throw
// planning::ConfigError naming the field (with its IDL path), the value and what is allowed.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "Common.h"
#include "Island.h"
#include "Plan.h"
#include "math/geometry.hpp"
#include "optim/optimizer.hpp"
#include "planning/belt_pick.hpp"
#include "planning/config.hpp"
#include "planning/planner.hpp"
#include "planning/trajectory.hpp"

namespace delta::dds {

/// A plan's status as the IDL's Status.
idl::Status to_idl(planning::PlanStatus s);
/// The plan status of a reply's Status; false for a status no plan ends with (the reply then
/// carries no plan: invalid_argument, busy, timeout, ...).
bool plan_status_from_idl(idl::Status s, planning::PlanStatus& out);

/// Shortest round-trip text of a number ("nan", "inf" included), for messages.
std::string number_text(double v);

idl::Vector3 to_idl(const Vec3& v);
Vec3 from_idl(const idl::Vector3& v);
/// Throws ConfigError(field...) unless every component is finite.
Vec3 finite_from_idl(const idl::Vector3& v, const std::string& field);

idl::Geometry to_idl(const DeltaGeometry& g);
/// Validates each length (finite, > 0, r_t < r, ...) and builds the geometry.
DeltaGeometry geometry_from_idl(const idl::Geometry& g, const std::string& field = "geometry");

idl::JointLimits to_idl(const planning::JointLimits& l);
/// Validates each bound (finite, > 0).
planning::JointLimits limits_from_idl(const idl::JointLimits& l, const std::string& field = "limits");

idl::TrajectoryMetrics to_idl(const planning::TrajectoryMetrics& m);
planning::TrajectoryMetrics from_idl(const idl::TrajectoryMetrics& m);

idl::Trajectory to_idl_trajectory(const std::vector<Vec3>& key_points_m,
                                  const std::vector<double>& intervals_s);
/// A trajectory's key points and intervals, validated (>= 3 points, n intervals, finite, h > 0).
struct TrajectoryValue {
  std::vector<Vec3> key_points_m;   ///< n+1 key points [m]
  std::vector<double> intervals_s;  ///< h_1..h_n [s]
};
TrajectoryValue trajectory_from_idl(const idl::Trajectory& t, const std::string& field = "trajectory");

/// A belt pick's plan (idl::BeltPickPlan, enabled = true). Its dense metrics stay out: a receiver
/// that needs them verifies the plan itself.
idl::BeltPickPlan to_idl(const planning::BeltPickPlan& p);
/// Decodes and validates a belt pick's plan (both trajectories as trajectory_from_idl, finite
/// numbers, a horizontal belt velocity, dwell_s >= 0), naming fields under `field`
/// ("pick.approach.intervals_s[2]", ...). Metrics, feasible and optimized are left at their defaults.
planning::BeltPickPlan belt_pick_from_idl(const idl::BeltPickPlan& p,
                                          const std::string& field = "belt_pick");

idl::PickRequest to_idl(const planning::PickRequest& p);
/// Validates the pick request against the geometry (planning::validate_pick), field names under
/// `field` (e.g. "task.pick.lift_m").
planning::PickRequest pick_from_idl(const idl::PickRequest& p, const DeltaGeometry& g,
                                    const std::string& field = "pick");

/// A planning task as the math wants it: the config and the algorithm options.
struct TaskValue {
  planning::TaskConfig config;
  optim::AlgorithmOptions algorithm;
};
idl::PlanTask to_idl(const planning::TaskConfig& cfg, const optim::AlgorithmOptions& algorithm);
/// Decodes the task (shapes, names) and validates it with planning::validate and the range table
/// (planning/fields.hpp), naming fields by their IDL paths ("task.optimizer.population", ...).
TaskValue task_from_idl(const idl::PlanTask& task, const std::string& field = "task");
/// Every AlgorithmOptions field as the IDL carries it (not validated).
optim::AlgorithmOptions algorithm_options_from_idl(const idl::OptimizerSettings& s);

/// Most key points of a trajectory to check (the kinematics service's VERIFY).
inline constexpr std::size_t kMaxKeyPoints = idl::MAX_KEY_POINTS;

idl::IterationRecord to_idl(const optim::IterationLog& l);
optim::IterationLog from_idl(const idl::IterationRecord& r);

idl::Matrix to_idl(const Eigen::MatrixXd& m);
/// Validates rows * cols == data size (and the expected shape when rows/cols >= 0).
Eigen::MatrixXd matrix_from_idl(const idl::Matrix& m, const std::string& field, long rows = -1,
                                long cols = -1);

idl::EvaluationValue to_idl(const optim::Evaluation& e);
optim::Evaluation from_idl(const idl::EvaluationValue& e);

idl::PopulationStateValue to_idl(const optim::PopulationState& s);
/// Validates shapes against `dimension` and consistency of sizes; NaN values are NOT rejected
/// here (the island coordinator checks finiteness itself and reports it as a fault).
optim::PopulationState state_from_idl(const idl::PopulationStateValue& s, int dimension,
                                      const std::string& field = "state");

}  // namespace delta::dds
