#pragma once
// The executor's logic without DDS or clocks (docs/executor.md): the plan check, the setpoint
// schedule (approach, settle, motion, residual window, jerk-limited stop) at the control period,
// the pairing of measured joint states with the commands, and the execution metrics.
// services/executor drives it from its 1 kHz loop; tests drive it tick by tick.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "math/geometry.hpp"
#include "math/nurbs.hpp"
#include "planning/belt_pick.hpp"
#include "planning/config.hpp"
#include "planning/trajectory.hpp"
#include "sim/motion_path.hpp"
#include "sim/profiles.hpp"
#include "sim/robot_model.hpp"

namespace delta::sim {

/// A plan as the executor receives it: what it needs to rebuild and re-check the trajectory.
struct ExecutionPlan {
  DeltaGeometry geometry = DeltaGeometry::paper_default();
  std::vector<Vec3> key_points_m;    ///< n+1 key points [m]
  std::vector<double> intervals_s;   ///< h_1..h_n [s]
  planning::JointLimits limits;      ///< limits the plan must meet [rad/s, rad/s^2, rad/s^3]
  planning::PickRequest path;        ///< path constraints it must meet (enabled = false: none)
  /// A belt pick's plan: executed instead of the key points (which stay empty).
  std::optional<planning::BeltPickPlan> belt_pick;
};

/// Outcome of the executor's own check of a plan.
enum class PlanCheckStatus {
  ok,
  invalid,          ///< malformed field (count, NaN, non-positive interval or limit)
  unreachable,      ///< a point of the trajectory has no IK solution
  limits_violated,  ///< dense check found |q'|, |q''| or |q'''| above its limit
};
const char* to_string(PlanCheckStatus s);

/// A plan that passed (or failed) the check, with the rebuilt curve and its dense metrics.
struct CheckedPlan {
  PlanCheckStatus status = PlanCheckStatus::invalid;
  std::string field;     ///< the offending field when invalid (e.g. "intervals_s[2]")
  std::string message;   ///< names the field / joint, the value and the limit
  ExecutionPlan plan;
  QuinticNurbs curve;  ///< the rebuilt NURBS of a plain plan (empty for a belt pick)
  MotionPath motion;   ///< the path the execution follows (the NURBS or the belt pick)
  planning::TrajectoryMetrics metrics;  ///< dense verification at dense_step_s
  bool ok() const { return status == PlanCheckStatus::ok; }
};

/// Validates every field, rebuilds the NURBS and verifies it densely with planning::verify_dense;
/// a belt pick: rebuilds its segments and checks the IK of BeltPickPlan::evaluate at every dense
/// step against the limits (check_belt_pick). Never throws for bad plan data: the reason is in the
/// result.
CheckedPlan check_plan(const ExecutionPlan& plan, double dense_step_s = 1e-4);

/// Executor settings (defaults in docs/executor.md).
struct ExecutionOptions {
  double period_s = 1e-3;                 ///< control period in trajectory time [s], [1e-4, 1e-2]
  double residual_window_s = 0.5;         ///< hold after the motion in which vibration is measured [s]
  double approach_fraction = 0.5;         ///< approach move runs at this fraction of the limits, (0, 1]
  double start_tolerance_rad = 1e-4;      ///< |q - q_start| below which no approach is needed [rad]
  double settle_threshold_m_s2 = 0.01;    ///< vibration below which the robot counts as settled [m/s^2]
  double settle_quiet_s = 0.1;            ///< how long it must stay below the threshold [s]
  double max_settle_s = 5.0;              ///< settle gives up waiting after this [s] and starts anyway
  /// Continues a chain (docs/executor.md, "Chains"): no approach, no settle; the motion starts
  /// with its second sample (its first is the previous plan's last, already streamed).
  bool chained_start = false;
  /// The motion's sample 0 is due at this execution time [s] (seq * period): the robot holds at
  /// the plan's start until the tick nearest to it. A belt pick's executor sets it from the
  /// plan's start time on the cell's clock (docs/executor.md, "Start time"); -inf: at once.
  double motion_not_before_s = -std::numeric_limits<double>::infinity();
};
/// Throws std::invalid_argument naming the field, the value and the allowed range.
void validate(const ExecutionOptions& o);

/// Phase of an execution.
enum class Phase { approach, settle, motion, residual, stopping, done };
const char* to_string(Phase p);

/// One setpoint of the stream.
struct Setpoint {
  std::uint64_t seq = 0;  ///< tick index within this execution, from 0
  double t_s = 0;         ///< execution time seq * period [s]
  double motion_t_s = 0;  ///< motion time [s]: 0 at the motion's start (and before it)
  Phase phase = Phase::approach;
  JointJet joints;        ///< commanded q, q', q'', q''' [rad, rad/s, rad/s^2, rad/s^3]
  bool tracking = false;  ///< in the pick window: the tool must be on target_m at this instant
  Vec3 target_m = Vec3::Zero();  ///< the object's position at this instant [m]
};

/// A measured joint state, answering setpoint `seq` (the state one period after it).
struct StateSample {
  std::uint64_t seq = 0;       ///< the setpoint this state follows
  Vec3 q_rad = Vec3::Zero();   ///< measured joints [rad]
  Vec3 vib_acc_m_s2 = Vec3::Zero();  ///< platform vibration acceleration [m/s^2]
  bool tracking = false;             ///< the drive measured the tool against setpoint seq's target
  double tracking_error_m = 0;       ///< |FK(q) - target| at setpoint seq's instant [m]
};

/// One row of execution.csv (a state paired with the command at the same instant).
struct ExecutionRow {
  double t_s = 0;                  ///< motion time [s]
  Vec3 q_cmd_rad = Vec3::Zero();
  Vec3 q_rad = Vec3::Zero();
  Vec3 err_rad = Vec3::Zero();     ///< q_cmd - q [rad]
  Vec3 vib_m_s2 = Vec3::Zero();    ///< vibration acceleration per axis [m/s^2]
  Phase phase = Phase::motion;     ///< motion, stopping or residual
};

/// Metrics of an execution.
struct ExecutionMetrics {
  Vec3 peak_tracking_error_rad = Vec3::Zero();  ///< max |q_cmd - q| per joint over motion/stop [rad]
  double motion_peak_vibration_m_s2 = 0;    ///< max |x''| during the motion [m/s^2]
  double residual_peak_m_s2 = 0;            ///< max |x''| over the residual window [m/s^2]
  double residual_rms_m_s2 = 0;             ///< RMS of |x''| over the residual window [m/s^2]
  Vec3 residual_peak_axis_m_s2 = Vec3::Zero();  ///< max |x''_axis| over the window [m/s^2]
  double motion_duration_s = 0;             ///< planned duration, or until the stop began [s]
  double stop_duration_s = 0;               ///< length of the stop profile, 0 if none [s]
  double stop_distance_m = 0;               ///< path length travelled while braking (motion) [m]
  bool stop_on_path = false;                ///< the stop re-timed the rest of the planned path
  double approach_duration_s = 0;           ///< approach move to the plan's start [s]
  double settle_duration_s = 0;             ///< hold before the motion [s]
  bool settled = true;                      ///< the settle criterion was met (not timed out)
  bool stopped = false;                     ///< a stop request ended the motion early
  std::int64_t setpoints = 0;               ///< setpoints produced
  std::int64_t states_received = 0;         ///< states paired with a setpoint
  std::int64_t tracking_samples = 0;        ///< states of the pick window with a tracking error
  double tracking_error_p50_m = 0;          ///< median |FK(q) - object| in the pick window [m]
  double tracking_error_max_m = 0;          ///< largest |FK(q) - object| in the pick window [m]
  bool residual_skipped = false;            ///< a chained execution followed at once (no window)
  bool chain_continued = false;             ///< the next of its chain followed at the next tick
  double start_hold_s = 0;                  ///< held at the start for motion_not_before_s [s]
  /// How late the motion's sample 0 came after motion_not_before_s [s]: within half a period
  /// either way when it held, more when the approach, the settling or the hand-over ran late; 0
  /// without one. A belt pick's tracking targets are where the object is then, this much later.
  double start_late_s = 0;
  /// Samples skipped at the start to catch up with the start time, when it came a few ticks late
  /// (at most Execution::kMaxCatchUpTicks) [s].
  double start_caught_up_s = 0;
  double residual_time_s = 0;               ///< how long the residual window lasted [s]
};

/// One execution: produces the setpoint of every tick and digests the measured states.
/// Not thread-safe: the executor calls it from one thread (or under one lock).
class Execution {
 public:
  /// `plan` must be ok(); `measured_q_rad` is where the robot is now. Throws on invalid options.
  Execution(const CheckedPlan& plan, const ExecutionOptions& options, const Vec3& measured_q_rad);

  /// The setpoint of the next tick; Phase::done once the schedule is over (then repeats the
  /// final hold). The first call returns seq 0.
  Setpoint next();
  /// Queues a state; it is paired with the command one period after its setpoint (the same
  /// instant) once that command exists. Unknown or repeated seqs are ignored.
  void on_state(const StateSample& s);
  /// Pairs every queued state (the last ones with the final hold). Call when streaming ended.
  void finish();
  /// Ends the motion with a stop from the current command (no-op once resting): during the
  /// motion a path-preserving stop (PathStopProfile: the rest of the path re-timed within the
  /// limits); during the approach or settle a jerk-limited stop per joint.
  void request_stop();
  /// Chains the next execution on (docs/executor.md, "Chains"): the motion ends without the
  /// residual window (Phase::done right after its last sample); during the residual window it ends
  /// the window at the next tick. Undone by a stop (the residual window then follows the stop).
  void continue_chain();
  /// Moves the motion's start (ExecutionOptions::motion_not_before_s) while it holds: a service
  /// on a real clock corrects it every tick for the ticks its loop lost (overruns).
  void set_motion_not_before_s(double t_s) { not_before_s_ = t_s; }
  /// Skips `n` ticks of a running motion: a service whose loop lost them keeps the motion on its
  /// clock (the next sample is the one due now) instead of delaying it. Counted in the execution
  /// time (next_time_s); no-op for the motion before its first sample and for the other phases.
  void skip_ticks(std::int64_t n);
  /// The most ticks a motion with a start time skips to catch up with it: what a chained start
  /// after a motion of a fractional number of ticks loses, or a hand-over that stalled the loop
  /// for a few milliseconds. Its samples jump that far in one tick (from rest: micrometres); the
  /// setpoint says so (the service sends it with the period it spans, JointSetpoint.period_s), so
  /// that the drive's guard measures the step over that time.
  static constexpr std::int64_t kMaxCatchUpTicks = 20;
  /// The execution time of the next setpoint [s]: (setpoints so far + ticks skipped) * period.
  double next_time_s() const {
    return static_cast<double>(static_cast<std::int64_t>(next_seq_) + skipped_) * opt_.period_s;
  }
  /// True once continue_chain() took effect or will (no stop since).
  bool chained_on() const { return chain_next_; }

  Phase phase() const { return phase_; }
  bool done() const { return phase_ == Phase::done; }
  /// Fraction of the motion streamed, in [0, 1] (after a stop: the fraction when it began).
  double progress() const;
  /// Motion time of the last setpoint [s].
  double motion_time() const { return last_.motion_t_s; }
  double duration() const { return duration_; }  ///< planned motion duration T [s]
  /// The plan's first and last samples (where a chained plan must start, and where it ends).
  const JointJet& start_jet() const { return start_; }
  const JointJet& end_jet() const { return end_; }
  /// Time spent in the residual window so far [s].
  double residual_time() const {
    return phase_ == Phase::residual ? static_cast<double>(phase_tick_) * opt_.period_s : 0.0;
  }
  const ExecutionMetrics& metrics() const { return metrics_; }
  /// Rows of the motion, stop and residual phases, in the order their states arrived.
  const std::vector<ExecutionRow>& rows() const { return rows_; }
  const ExecutionOptions& options() const { return opt_; }
  /// Number of states expected for the setpoints streamed so far (for the final wait).
  std::int64_t states_expected() const { return static_cast<std::int64_t>(log_.size()) - 1; }

 private:
  Setpoint make(Phase phase, double motion_t_s, const JointJet& joints);
  JointJet motion_sample(double t_s) const;
  void pair(const StateSample& s, const Setpoint& cmd);
  void process_pending(bool all);
  void add_tracking(double error_m);

  const DeltaGeometry geometry_;
  const MotionPath curve_;
  const planning::JointLimits limits_;
  const ExecutionOptions opt_;
  double duration_ = 0;
  JointJet start_, end_;  // the motion's first and last samples
  std::unique_ptr<ApproachProfile> approach_;
  std::unique_ptr<JointProfile> stop_;  // PathStopProfile in the motion, StopProfile before it
  Phase phase_ = Phase::approach;
  std::int64_t phase_tick_ = 0;  // ticks since the current phase began
  std::int64_t motion_ticks_ = 0, residual_ticks_ = 0;
  double stop_start_t_ = 0;
  double stop_progress_ = 1.0;
  bool stop_requested_ = false;
  bool chain_next_ = false;
  double not_before_s_ = 0;
  std::int64_t skipped_ = 0;  // ticks skipped by skip_ticks  // opt_.motion_not_before_s, moved by set_motion_not_before_s
  std::int64_t first_motion_tick_ = 0;  // the motion's first streamed sample (1 when chained)
  Setpoint last_;
  std::uint64_t next_seq_ = 0;
  std::vector<Setpoint> log_;          // every setpoint, indexed by seq
  std::vector<StateSample> pending_;   // states whose partner command does not exist yet
  std::vector<bool> seen_;             // states already paired, by seq
  std::int64_t quiet_states_ = 0;      // consecutive quiet states answering settle setpoints
  std::vector<double> tracking_m_;     // tracking errors of the pick window [m]
  double residual_sq_sum_ = 0;
  std::int64_t residual_count_ = 0;
  ExecutionMetrics metrics_;
  std::vector<ExecutionRow> rows_;
};

/// Header of execution.csv.
inline constexpr const char* kExecutionCsvHeader =
    "t_s,q1_cmd_rad,q2_cmd_rad,q3_cmd_rad,q1_rad,q2_rad,q3_rad,err1_rad,err2_rad,err3_rad,"
    "vib_x_m_s2,vib_y_m_s2,vib_z_m_s2,phase";
/// Writes rows (sorted by time) to path. Throws std::runtime_error naming the path on failure.
void write_execution_csv(const std::string& path, std::vector<ExecutionRow> rows);

/// Residual vibration of a commanded joint trajectory on the simulated robot, offline (no
/// streaming): the tool the tests and the reports use to compare plans.
struct OfflineResult {
  ExecutionMetrics metrics;
  std::vector<ExecutionRow> rows;
};
/// Runs `plan` through an Execution against a SimRobot that starts at the plan's start; the
/// tracking error of the pick window is measured as the simulated robot does (tracking_error_m).
OfflineResult simulate_execution(const CheckedPlan& plan, const ExecutionOptions& options,
                                 const SimParams& sim);

}  // namespace delta::sim
