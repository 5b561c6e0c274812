#pragma once
// Files of a plan: plan.yaml (the request and the decision vector, re-loadable), plan.json (the
// result as `deltactl plan --json` prints it), trajectory.csv / baseline.csv (1 ms samples, SI)
// and convergence.csv (the optimizer's log). The report tools rely on these names and columns.

#include <stdexcept>
#include <string>
#include <vector>

#include "planning/planner.hpp"
#include "planning/safe_files.hpp"

namespace delta::planning {

/// A file could not be read or written; the message names the path.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Header of trajectory.csv and baseline.csv (16 columns, SI units).
inline constexpr const char* kTrajectoryCsvHeader =
    "t_s,x_m,y_m,z_m,q1_rad,q2_rad,q3_rad,dq1_rad_s,dq2_rad_s,dq3_rad_s,ddq1_rad_s2,ddq2_rad_s2,"
    "ddq3_rad_s2,dddq1_rad_s3,dddq2_rad_s3,dddq3_rad_s3";
/// Header of convergence.csv.
inline constexpr const char* kConvergenceCsvHeader =
    "iteration,evaluations,best,mean,feasible_fraction";
/// Sample spacing of the CSV files [s].
inline constexpr double kCsvStep_s = 1e-3;

/// The plan result as one JSON object (the fields of `deltactl plan --json`).
std::string plan_json(const PlanResult& r, const TaskConfig& cfg);
/// plan.yaml: `task:` (the full config, loadable by parse_config), `plan:` (algorithm, seed,
/// decision vector, time intervals, key points), `result:` and `baseline:` (figures).
std::string plan_yaml(const PlanResult& r, const TaskConfig& cfg);
/// CSV text of samples (kTrajectoryCsvHeader; unreachable samples have nan joints).
std::string trajectory_csv(const std::vector<TrajectorySample>& samples);
/// CSV text of a convergence log.
std::string convergence_csv(const std::vector<optim::IterationLog>& log);

/// The entries of a plan folder that say it holds a plan: the files write_plan_dir writes and
/// the report/ folder that belongs to them (for planning::check_output before planning).
std::vector<std::string> plan_dir_entries();

/// Writes plan.yaml, plan.json, trajectory.csv, baseline.csv and convergence.csv into the
/// staging folder of a plan folder (planning/safe_files.hpp). Throws IoError.
void stage_plan_files(OutputFolder& out, const PlanResult& r, const TaskConfig& cfg);

/// Writes a plan folder whole (stage_plan_files, then OutputFolder::commit): the folder is new, or
/// is replaced at once with nothing of the older plan left (its report/ and executions described
/// that plan); on a failure the old folder stays as it was. Whether an existing plan may be
/// replaced is the caller's check (check_output with --force). Throws IoError.
void write_plan_dir(const std::string& dir, const PlanResult& r, const TaskConfig& cfg);

/// A plan read back from plan.yaml.
struct PlanFile {
  TaskConfig task;                  ///< the request
  std::vector<double> intervals_s;  ///< the answer's h_1..h_n [s]
  std::vector<Vec3> key_points_m;   ///< the answer's key points [m]
};
/// Reads plan.yaml (IoError if unreadable, ConfigError naming the field if malformed).
PlanFile load_plan_file(const std::string& path);

/// Reads a trajectory CSV written by write_plan_dir (IoError / std::invalid_argument naming the
/// line on malformed content).
std::vector<TrajectorySample> read_trajectory_csv(const std::string& path);

/// Result of checking sampled data against a geometry and limits.
struct SampleCheck {
  TrajectoryMetrics metrics;    ///< peaks of the sampled values
  int rows = 0;                 ///< samples checked
  double max_step_s = 0;        ///< largest spacing between samples [s]
  double max_ik_error_rad = 0;  ///< max |q - IK(x, y, z)| over the samples [rad]
};
/// Checks samples (as read from a CSV): limits on the sampled q', q'', q''' and consistency of
/// each sample's joints with the inverse kinematics of its point.
SampleCheck check_trajectory_samples(const std::vector<TrajectorySample>& samples,
                                     const DeltaGeometry& g, const JointLimits& limits);

/// Reads a whole text file; throws IoError naming the path.
std::string read_text_file(const std::string& path);
/// Writes a whole text file (replacing it); throws IoError naming the path.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace delta::planning
