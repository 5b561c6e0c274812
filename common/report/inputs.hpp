#pragma once
// The files a plan, a study or an execution writes, read into plain SI data (degrees only where
// the file itself is in degrees, and then the name says so). Missing optional files are absent
// members; a file that is present but malformed throws DataError naming file, line and column.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "planning/config.hpp"

namespace delta::report {

using Series = std::vector<double>;
using Series3 = std::array<Series, 3>;

/// A sampled trajectory (trajectory.csv or baseline.csv), SI.
struct TrajectoryData {
  std::string path;
  Series t_s;           ///< sample times [s], non-decreasing
  Series3 p_m;          ///< platform position x, y, z [m]
  Series3 q_rad;        ///< joint angles [rad]
  Series3 dq_rad_s;     ///< joint velocities [rad/s]
  Series3 ddq_rad_s2;   ///< joint accelerations [rad/s^2]
  Series3 dddq_rad_s3;  ///< joint jerks [rad/s^3]
};
/// The columns of trajectory.csv, in order.
const std::vector<std::string>& trajectory_columns();
TrajectoryData load_trajectory(const std::string& path);

/// An optimizer's per-iteration log (convergence.csv).
struct ConvergenceData {
  std::string path;
  Series iteration;          ///< 0 = the initial population
  Series evaluations;        ///< cumulative objective evaluations
  Series best;               ///< best objective so far
  Series mean;               ///< mean merit of the population
  Series feasible_fraction;  ///< in [0, 1]
};
const std::vector<std::string>& convergence_columns();
ConvergenceData load_convergence(const std::string& path);

/// One execution on the (simulated) robot (execution.csv or baseline_execution.csv), SI.
struct ExecutionData {
  std::string path;
  Series t_s;                      ///< [s]
  Series3 q_cmd_rad;               ///< commanded joint angles [rad]
  Series3 q_rad;                   ///< measured joint angles [rad]
  Series3 err_rad;                 ///< tracking error per joint [rad]
  Series3 vib_m_s2;                ///< platform vibration acceleration x, y, z [m/s^2]
  std::vector<std::string> phase;  ///< phase label per row (motion first, then settling)
  /// Index of the first row of the residual window: the first "residual" row, else the first
  /// whose phase differs from the first row's; rows() when there is none.
  std::size_t settle_begin = 0;
};
const std::vector<std::string>& execution_columns();
ExecutionData load_execution(const std::string& path);

/// Joint limits as the task file gives them [deg/s, deg/s^2, deg/s^3], per joint.
struct LimitsDeg {
  std::array<double, 3> velocity{};
  std::array<double, 3> acceleration{};
  std::array<double, 3> jerk{};
};

/// The request (plan.yaml): what the report needs of it.
struct TaskInfo {
  std::string path;
  std::vector<std::array<double, 3>> key_points_m;  ///< as requested [m]
  std::optional<LimitsDeg> limits;
  std::array<double, 3> offset_box_m{};  ///< half-width of each intermediate key point's box [m]
  std::string algorithm;                 ///< "" when the file does not say
  int population = 0;                    ///< 0 when the file does not say
  int iterations = 0;
  std::optional<std::uint64_t> seed;
  std::string objective;  ///< "weighted" / "min-jerk" / ""
  std::optional<double> time_weight, jerk_weight, max_duration_s;
  /// A pick request's whole task (its key points generated): the path-constraint overlays and
  /// the margin figure use it. Empty for explicit key points.
  std::optional<planning::TaskConfig> pick_task;
};
TaskInfo load_task(const std::string& path);

/// Peaks and costs as plan.json reports them, in the file's units.
struct PlanFigures {
  std::optional<double> duration_s;
  std::optional<double> jerk_rms_sum_deg_s3;  ///< kappa_2 [deg/s^3]
  std::optional<double> max_velocity_deg_s;
  std::optional<double> max_acceleration_deg_s2;
  std::optional<double> max_jerk_deg_s3;
};

/// The result (plan.json).
struct PlanInfo {
  std::string path;
  std::string status;
  std::string message;
  std::string algorithm;
  std::optional<std::uint64_t> seed;
  std::string objective;
  std::optional<bool> feasible;
  std::optional<double> objective_value;
  std::optional<std::int64_t> evaluations;
  std::optional<double> wall_time_ms;
  PlanFigures optimized;
  std::optional<PlanFigures> baseline;
  std::vector<double> time_intervals_s;
  std::vector<std::array<double, 3>> key_points_m;  ///< the answer's key points [m]
  std::optional<LimitsDeg> limits;                  ///< the limits it was planned against
  std::optional<double> cycle_time_s;               ///< pick requests: the full cycle [s]
  std::optional<double> picks_per_min;              ///< pick requests: 60 / cycle_time_s
};
PlanInfo load_plan_info(const std::string& path);

/// One contender on one problem of a study (common/study's runs.csv and curves.csv).
struct StudyCell {
  std::string contender;
  Series runs_value;        ///< best objective of each run (runs.csv `value`; nan runs left out)
  int feasible_runs = 0;    ///< runs.csv `feasible` = 1
  Series row;               ///< curves.csv `row`: log row, 0 = the initial population
  Series mean_evaluations;  ///< mean evaluations over runs at that row
  Series mean_best;         ///< mean over runs of the best so far
  Series median_best;       ///< median over runs of the best so far
};
/// One problem of a study, its contenders in the file's order.
struct StudyProblem {
  std::string name;
  std::vector<StudyCell> cells;
};
/// One run of a trajectory study (deltactl study's trajectory.csv: Tables 7 and 8 per run).
struct StudyTrajectoryRun {
  std::string contender;
  int run = 0;
  bool feasible_dense = false;  ///< the run's answer passed the dense verification
  double kappa1_s = 0;          ///< duration of the answer [s]
  double kappa2_deg_s3 = 0;     ///< kappa_2 of the answer [deg/s^3]
};
/// A study directory as common/study writes it (runs.csv, curves.csv): any problems and any
/// contenders, in the order the files give them.
struct StudyData {
  std::string runs_path;        ///< "" when absent
  std::string curves_path;      ///< "" when absent
  std::string trajectory_path;  ///< "" when absent (trajectory studies write it)
  std::vector<StudyTrajectoryRun> trajectory_runs;
  double baseline_kappa1_s = 0;         ///< the baseline's duration [s] (trajectory studies)
  double baseline_kappa2_deg_s3 = 0;    ///< the baseline's kappa_2 [deg/s^3]
  std::vector<std::string> contenders;  ///< every contender, first appearance order
  std::vector<StudyProblem> problems;
  /// The cell of (problem, contender), nullptr if none.
  const StudyCell* cell(const std::string& problem, const std::string& contender) const;
};
/// The columns read from runs.csv and curves.csv.
const std::vector<std::string>& study_runs_columns();
const std::vector<std::string>& study_curves_columns();
const std::vector<std::string>& study_trajectory_columns();
/// Reads a study directory; std::nullopt when it holds neither runs.csv nor curves.csv. Its
/// trajectory.csv, when present, is the per-run table of a trajectory study (not a plan's samples).
std::optional<StudyData> load_study(const std::string& dir);

/// Everything found in one directory.
struct ReportInput {
  std::string dir;
  std::optional<TaskInfo> task;                     ///< plan.yaml
  std::optional<PlanInfo> plan;                     ///< plan.json
  std::optional<TrajectoryData> optimized;          ///< trajectory.csv
  std::optional<TrajectoryData> baseline;           ///< baseline.csv
  std::optional<ConvergenceData> convergence;       ///< convergence.csv
  std::optional<ExecutionData> execution;           ///< execution.csv
  std::optional<ExecutionData> baseline_execution;  ///< baseline_execution.csv
  std::optional<StudyData> study;
};
/// The joint limits: plan.yaml's, else plan.json's, else none.
std::optional<LimitsDeg> limits_of(const ReportInput& in);

/// Reads every known file in dir. Throws DataError when dir holds none of them, or when a plan
/// (plan.json / plan.yaml) lacks trajectory.csv, or when any present file is malformed.
ReportInput load_input(const std::string& dir);

}  // namespace delta::report
