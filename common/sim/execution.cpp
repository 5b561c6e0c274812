#include "sim/execution.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "math/kinematics.hpp"
#include "planning/belt_pick.hpp"
#include "planning/safe_files.hpp"

namespace delta::sim {
namespace {

constexpr double kMaxDurationS = 60.0;  // longest plan the executor accepts [s]

CheckedPlan refuse(CheckedPlan out, PlanCheckStatus status, std::string field, std::string msg) {
  out.status = status;
  out.field = std::move(field);
  out.message = std::move(msg);
  return out;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

// The first limit that is not a positive number, as a refusal; nullopt if all are.
std::optional<CheckedPlan> limits_problem(const CheckedPlan& out, const planning::JointLimits& l) {
  const Vec3* lims[3] = {&l.velocity_rad_s, &l.acceleration_rad_s2, &l.jerk_rad_s3};
  const char* lim_names[3] = {"limits.velocity", "limits.acceleration", "limits.jerk"};
  for (int o = 0; o < 3; ++o)
    for (int j = 0; j < 3; ++j)
      if (!(std::isfinite((*lims[o])[j]) && (*lims[o])[j] > 0)) {
        const std::string f = std::string(lim_names[o]) + "[" + std::to_string(j) + "]";
        return refuse(out, PlanCheckStatus::invalid, f,
                      f + " = " + fmt((*lims[o])[j]) + ": allowed > 0");
      }
  return std::nullopt;
}

// The belt pick's samples at every dense step (and at its end), IK of MotionPath::evaluate.
std::vector<planning::TrajectorySample> dense_samples(const DeltaGeometry& g, const MotionPath& m,
                                                      double step_s) {
  const int n = planning::dense_sample_count(m.duration(), step_s);
  std::vector<planning::TrajectorySample> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    planning::TrajectorySample& s = out[static_cast<std::size_t>(k)];
    s.t_s = std::min(m.duration(), k * step_s);
    s.cart = m.evaluate(s.t_s);
    s.reachable = joint_jet(g, s.cart, s.joints) < 0;
  }
  return out;
}

// check_plan of a belt pick: the segments rebuilt, every dense step's IK against the limits.
CheckedPlan check_belt_pick(CheckedPlan out, double dense_step_s) {
  const ExecutionPlan& plan = out.plan;
  if (!plan.key_points_m.empty() || !plan.intervals_s.empty())
    return refuse(out, PlanCheckStatus::invalid, "trajectory",
                  "trajectory: " + std::to_string(plan.key_points_m.size()) +
                      " key points with belt_pick.enabled; allowed: none (the pick plan is "
                      "executed instead)");
  if (plan.path.enabled)
    return refuse(out, PlanCheckStatus::invalid, "path.enabled",
                  "path.enabled: got true with belt_pick.enabled; allowed: false (a belt pick's "
                  "corridor is checked by its planner)");
  if (auto bad = limits_problem(out, plan.limits)) return *bad;
  try {
    out.motion = MotionPath(*plan.belt_pick);
  } catch (const std::invalid_argument& e) {
    return refuse(out, PlanCheckStatus::invalid, "belt_pick",
                  std::string("belt_pick: ") + e.what());
  }
  if (out.motion.duration() > kMaxDurationS)
    return refuse(out, PlanCheckStatus::invalid, "belt_pick",
                  "belt_pick: duration " + fmt(out.motion.duration()) + " s exceeds " +
                      fmt(kMaxDurationS) + " s");
  const auto samples = dense_samples(plan.geometry, out.motion, dense_step_s);
  for (const planning::TrajectorySample& s : samples)
    if (!s.reachable)
      return refuse(out, PlanCheckStatus::unreachable, "belt_pick",
                    "belt_pick: the tool at t = " + fmt(s.t_s) + " s (" + fmt(s.cart.p.x()) + ", " +
                        fmt(s.cart.p.y()) + ", " + fmt(s.cart.p.z()) +
                        ") m is out of reach (dense check)");
  out.metrics = planning::check_samples(samples, plan.limits);
  out.metrics.duration_s = out.motion.duration();
  if (out.metrics.violation > 0)
    return refuse(out, PlanCheckStatus::limits_violated, "limits",
                  "limits: belt_pick: " + planning::worst_violation(out.metrics, plan.limits) +
                      " (dense check every " + fmt(dense_step_s) + " s)");
  out.status = PlanCheckStatus::ok;
  return out;
}

void require(bool ok, const char* field, double value, const char* allowed) {
  if (ok) return;
  std::ostringstream os;
  os << field << " = " << value << " is invalid: allowed " << allowed;
  throw std::invalid_argument(os.str());
}

}  // namespace

const char* to_string(PlanCheckStatus s) {
  switch (s) {
    case PlanCheckStatus::ok:
      return "ok";
    case PlanCheckStatus::invalid:
      return "invalid";
    case PlanCheckStatus::unreachable:
      return "unreachable";
    case PlanCheckStatus::limits_violated:
      return "limits_violated";
  }
  return "?";
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::approach:
      return "approach";
    case Phase::settle:
      return "settle";
    case Phase::motion:
      return "motion";
    case Phase::residual:
      return "residual";
    case Phase::stopping:
      return "stop";
    case Phase::done:
      return "done";
  }
  return "?";
}

CheckedPlan check_plan(const ExecutionPlan& plan, double dense_step_s) {
  CheckedPlan out;
  out.plan = plan;
  if (plan.belt_pick) return check_belt_pick(out, dense_step_s);
  const auto& kp = plan.key_points_m;
  const auto& h = plan.intervals_s;
  if (kp.size() < 3)
    return refuse(out, PlanCheckStatus::invalid, "key_points",
                  "key_points: " + std::to_string(kp.size()) + " points, at least 3 needed");
  static const char* axes[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < kp.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(kp[i][a])) {
        const std::string f = "key_points[" + std::to_string(i) + "]." + axes[a];
        return refuse(out, PlanCheckStatus::invalid, f,
                      f + " = " + fmt(kp[i][a]) + " is not finite");
      }
  if (h.size() != kp.size() - 1)
    return refuse(out, PlanCheckStatus::invalid, "intervals",
                  "intervals: " + std::to_string(h.size()) + " values for " +
                      std::to_string(kp.size()) + " key points, " + std::to_string(kp.size() - 1) +
                      " needed");
  double total = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(std::isfinite(h[i]) && h[i] > 0)) {
      const std::string f = "intervals[" + std::to_string(i) + "]";
      return refuse(out, PlanCheckStatus::invalid, f, f + " = " + fmt(h[i]) + " s: allowed > 0");
    }
    total += h[i];
  }
  if (total > kMaxDurationS)
    return refuse(
        out, PlanCheckStatus::invalid, "intervals",
        "intervals: total duration " + fmt(total) + " s exceeds " + fmt(kMaxDurationS) + " s");
  if (auto bad = limits_problem(out, plan.limits)) return *bad;
  for (std::size_t i = 0; i < kp.size(); ++i) {
    const IkResult ik = inverse_kinematics(plan.geometry, kp[i]);
    if (!ik.ok())
      return refuse(out, PlanCheckStatus::unreachable, "key_points[" + std::to_string(i) + "]",
                    "key_points[" + std::to_string(i) + "]: " + ik.message);
  }
  try {
    out.curve = planning::build_curve(kp, h);
    out.motion = out.curve;
  } catch (const std::invalid_argument& e) {
    return refuse(out, PlanCheckStatus::invalid, "key_points", e.what());
  }
  out.metrics =
      planning::verify_dense(plan.geometry, out.curve, plan.limits, dense_step_s, plan.path);
  // Every broken limit and path constraint is named, worst first (docs/design.md §3).
  const std::string path_text =
      out.metrics.path.violation > 0
          ? "; path constraints: " + planning::worst_path_violation(out.metrics.path, plan.path)
          : "";
  if (!out.metrics.reachable)
    return refuse(
        out, PlanCheckStatus::unreachable, "trajectory",
        "trajectory: a point between the key points is out of reach (dense check)" + path_text);
  if (out.metrics.violation > 0)
    return refuse(out, PlanCheckStatus::limits_violated, "limits",
                  "limits: " + planning::worst_violation(out.metrics, plan.limits) + path_text +
                      " (dense check every " + fmt(dense_step_s) + " s)");
  if (out.metrics.path.violation > 0)  // reported like a limit (docs/design.md §3)
    return refuse(
        out, PlanCheckStatus::limits_violated, "path",
        "path constraints: " + planning::worst_path_violation(out.metrics.path, plan.path) +
            " (dense check every " + fmt(dense_step_s) + " s)");
  out.status = PlanCheckStatus::ok;
  return out;
}

void validate(const ExecutionOptions& o) {
  require(std::isfinite(o.period_s) && o.period_s >= 1e-4 && o.period_s <= 1e-2, "period_s",
          o.period_s, "[1e-4, 1e-2] s");
  require(
      std::isfinite(o.residual_window_s) && o.residual_window_s >= 0 && o.residual_window_s <= 10,
      "residual_window_s", o.residual_window_s, "[0, 10] s");
  require(o.approach_fraction > 0 && o.approach_fraction <= 1, "approach_fraction",
          o.approach_fraction, "(0, 1]");
  require(std::isfinite(o.start_tolerance_rad) && o.start_tolerance_rad > 0, "start_tolerance_rad",
          o.start_tolerance_rad, "> 0 rad");
  require(std::isfinite(o.settle_threshold_m_s2) && o.settle_threshold_m_s2 > 0,
          "settle_threshold_m_s2", o.settle_threshold_m_s2, "> 0 m/s^2");
  require(std::isfinite(o.settle_quiet_s) && o.settle_quiet_s >= 0 && o.settle_quiet_s <= 10,
          "settle_quiet_s", o.settle_quiet_s, "[0, 10] s");
  require(std::isfinite(o.max_settle_s) && o.max_settle_s >= 0 && o.max_settle_s <= 60,
          "max_settle_s", o.max_settle_s, "[0, 60] s");
}

Execution::Execution(const CheckedPlan& plan, const ExecutionOptions& options,
                     const Vec3& measured_q_rad)
    : geometry_(plan.plan.geometry), curve_(plan.motion), limits_(plan.plan.limits), opt_(options) {
  if (!plan.ok())
    throw std::invalid_argument("Execution: the plan did not pass its check: " + plan.message);
  validate(opt_);
  if (!measured_q_rad.allFinite())
    throw std::invalid_argument("Execution: measured joints not finite");
  duration_ = curve_.duration();
  start_ = motion_sample(0.0);
  end_ = motion_sample(duration_);
  motion_ticks_ = static_cast<std::int64_t>(std::ceil(duration_ / opt_.period_s - 1e-9));
  residual_ticks_ =
      static_cast<std::int64_t>(std::ceil(opt_.residual_window_s / opt_.period_s - 1e-9));
  not_before_s_ = opt_.motion_not_before_s;
  if (opt_.chained_start) {
    phase_ = Phase::motion;  // the first sample is the previous plan's last one
    phase_tick_ = first_motion_tick_ = 1;
    last_.joints = start_;
    return;
  }
  if ((measured_q_rad - start_.q).cwiseAbs().maxCoeff() > opt_.start_tolerance_rad) {
    approach_ = std::make_unique<ApproachProfile>(measured_q_rad, start_.q, limits_,
                                                  opt_.approach_fraction);
    phase_ = Phase::approach;
    metrics_.approach_duration_s = approach_->duration();
  } else {
    phase_ = Phase::settle;
  }
  last_.joints.q = measured_q_rad;
}

JointJet Execution::motion_sample(double t_s) const {
  const CartesianJet cart = curve_.evaluate(std::clamp(t_s, 0.0, duration_));
  JointJet jj;
  if (joint_jet(geometry_, cart, jj) >= 0)  // cannot happen for a checked plan
    throw std::logic_error("Execution: checked trajectory became unreachable");
  if (t_s >= duration_) jj.qd.setZero(), jj.qdd.setZero(), jj.qddd.setZero();  // at rest
  return jj;
}

Setpoint Execution::make(Phase phase, double motion_t_s, const JointJet& joints) {
  Setpoint sp;
  sp.seq = next_seq_++;
  sp.t_s = static_cast<double>(sp.seq) * opt_.period_s;
  sp.motion_t_s = motion_t_s;
  sp.phase = phase;
  sp.joints = joints;
  const auto& window = curve_.window();
  if (phase == Phase::motion && window && window->contains(motion_t_s)) {
    sp.tracking = true;
    sp.target_m = window->target(motion_t_s + metrics_.start_late_s);  // where the object is
  }
  log_.push_back(sp);
  seen_.push_back(false);
  ++metrics_.setpoints;
  last_ = sp;
  return sp;
}

Setpoint Execution::next() {
  process_pending(false);
  const double dt = opt_.period_s;
  if (stop_requested_ && (phase_ == Phase::approach || phase_ == Phase::settle ||
                          phase_ == Phase::motion)) {
    if (phase_ == Phase::motion) {  // brake along the planned path
      auto path_stop =
          std::make_unique<PathStopProfile>(geometry_, curve_, last_.motion_t_s, limits_);
      metrics_.stop_distance_m = path_stop->distance_m();
      metrics_.stop_on_path = true;
      stop_ = std::move(path_stop);
    } else {
      stop_ = std::make_unique<StopProfile>(last_.joints, limits_);
    }
    if (phase_ == Phase::motion) metrics_.motion_duration_s = last_.motion_t_s;
    stop_start_t_ = last_.motion_t_s;
    metrics_.stopped = true;
    metrics_.stop_duration_s = stop_->duration();
    stop_progress_ = progress();
    phase_ = Phase::stopping;
    phase_tick_ = 0;
    stop_requested_ = false;
  } else if (stop_requested_ && phase_ == Phase::residual) {
    metrics_.stopped = true;  // already at rest: end the residual window early
    metrics_.residual_time_s = static_cast<double>(phase_tick_) * opt_.period_s;
    stop_progress_ = 1.0;
    phase_ = Phase::done;
    stop_requested_ = false;
  }
  // Advance the schedule: each branch either emits this tick's setpoint or changes phase.
  for (;;) {
    switch (phase_) {
      case Phase::approach: {
        const double t = static_cast<double>(phase_tick_ + 1) * dt;
        if (t - dt >= approach_->duration()) {
          phase_ = Phase::settle, phase_tick_ = 0, quiet_states_ = 0;
          continue;
        }
        ++phase_tick_;
        return make(Phase::approach, 0.0, approach_->evaluate(std::min(t, approach_->duration())));
      }
      case Phase::settle: {
        const bool quiet = static_cast<double>(quiet_states_) * dt >= opt_.settle_quiet_s - 1e-12;
        const bool timed_out = static_cast<double>(phase_tick_) * dt >= opt_.max_settle_s - 1e-12;
        // A motion with a start time does not wait for the robot to settle past it (an object on
        // a belt does not wait either): settling ends when the motion is due.
        const bool due = std::isfinite(not_before_s_) &&
                         next_time_s() >= not_before_s_ - 0.5 * dt - 1e-9;
        if (quiet || timed_out || due) {
          metrics_.settled = quiet;
          metrics_.settle_duration_s = static_cast<double>(phase_tick_) * dt;
          phase_ = Phase::motion, phase_tick_ = 0;
          continue;
        }
        ++phase_tick_;
        return make(Phase::settle, 0.0, start_);
      }
      case Phase::motion: {
        if (phase_tick_ == first_motion_tick_) {
          // The execution time of the motion's sample 0 if this tick streams the first one due
          // (chained: sample 0 was the previous plan's last setpoint, one tick earlier).
          const double now_s = next_time_s() - static_cast<double>(first_motion_tick_) * dt;
          if (now_s < not_before_s_ - 0.5 * dt - 1e-9) {  // hold: the nearest tick
            metrics_.start_hold_s += dt;
            return make(Phase::settle, 0.0, start_);
          }
          if (std::isfinite(not_before_s_)) {
            // A few ticks late (a chained start after a motion whose length is not a whole number
            // of ticks, a hand-over that came late): start at the sample due now, so that the
            // motion keeps to its clock and the lateness does not add up along a chain. More
            // than kMaxCatchUpTicks late: start at the beginning, late (the targets show it).
            const double late_s = now_s - not_before_s_;
            const auto behind = static_cast<std::int64_t>(std::floor(late_s / dt + 0.5));
            if (behind > 0 && behind <= kMaxCatchUpTicks) {
              phase_tick_ += behind;
              metrics_.start_caught_up_s = static_cast<double>(behind) * dt;
            }
            metrics_.start_late_s = late_s - metrics_.start_caught_up_s;
          }
        }
        if (phase_tick_ > motion_ticks_) {
          metrics_.motion_duration_s = duration_;
          metrics_.residual_skipped = metrics_.chain_continued = chain_next_;
          phase_ = chain_next_ ? Phase::done : Phase::residual, phase_tick_ = 0;
          continue;
        }
        const double t = static_cast<double>(phase_tick_) * dt;
        ++phase_tick_;
        return make(Phase::motion, t, motion_sample(t));
      }
      case Phase::stopping: {
        const double t = static_cast<double>(phase_tick_ + 1) * dt;
        if (t - dt >= stop_->duration()) {
          end_ = stop_->evaluate(stop_->duration());
          phase_ = Phase::residual, phase_tick_ = 0;
          continue;
        }
        ++phase_tick_;
        return make(Phase::stopping, stop_start_t_ + t, stop_->evaluate(t));
      }
      case Phase::residual: {
        if (phase_tick_ >= residual_ticks_ || chain_next_) {
          metrics_.chain_continued = chain_next_;  // the window cut short: the chain went on
          metrics_.residual_time_s = static_cast<double>(phase_tick_) * dt;
          phase_ = Phase::done;
          continue;
        }
        ++phase_tick_;
        return make(Phase::residual, last_.motion_t_s + dt, end_);
      }
      case Phase::done: {
        Setpoint sp = last_;
        sp.phase = Phase::done;
        return sp;  // the final hold, not logged
      }
    }
  }
}

void Execution::skip_ticks(std::int64_t n) {
  if (n <= 0) return;
  skipped_ += n;
  if (phase_ == Phase::motion && phase_tick_ > first_motion_tick_)
    phase_tick_ = std::min(phase_tick_ + n, motion_ticks_);
}

void Execution::request_stop() {
  stop_requested_ = true;
  chain_next_ = false;  // the residual window follows a stop
}

void Execution::continue_chain() {
  if (!stop_requested_ && !metrics_.stopped) chain_next_ = true;
}

double Execution::progress() const {
  switch (phase_) {
    case Phase::approach:
    case Phase::settle:
      return 0.0;
    case Phase::motion:
      return motion_ticks_ > 0 ? std::min(1.0, static_cast<double>(phase_tick_) /
                                                   static_cast<double>(motion_ticks_ + 1))
                               : 1.0;
    case Phase::stopping:
    case Phase::residual:
    case Phase::done:
      return metrics_.stopped ? stop_progress_ : 1.0;
  }
  return 1.0;
}

void Execution::on_state(const StateSample& s) {
  if (s.seq >= log_.size() || seen_[s.seq]) return;
  if (!s.q_rad.allFinite() || !s.vib_acc_m_s2.allFinite()) return;
  if (s.tracking && !(std::isfinite(s.tracking_error_m) && s.tracking_error_m >= 0)) return;
  pending_.push_back(s);
}

void Execution::finish() {
  process_pending(true);
}

void Execution::process_pending(bool all) {
  std::size_t kept = 0;
  for (const StateSample& s : pending_) {
    if (seen_[s.seq]) continue;
    if (s.seq + 1 < log_.size()) {
      pair(s, log_[s.seq + 1]);
    } else if (all) {
      Setpoint hold = log_[s.seq];  // nothing followed: the command was held
      hold.motion_t_s +=
          (hold.phase == Phase::approach || hold.phase == Phase::settle) ? 0.0 : opt_.period_s;
      hold.joints.qd.setZero(), hold.joints.qdd.setZero();
      pair(s, hold);
    } else {
      pending_[kept++] = s;
      continue;
    }
  }
  pending_.resize(kept);
}

void Execution::pair(const StateSample& s, const Setpoint& cmd) {
  seen_[s.seq] = true;
  ++metrics_.states_received;
  const double vib = s.vib_acc_m_s2.norm();
  const Vec3 err = cmd.joints.q - s.q_rad;
  const Phase answered = log_[s.seq].phase;  // the phase the state's setpoint belonged to
  if (s.tracking && log_[s.seq].tracking) add_tracking(s.tracking_error_m);
  if (answered == Phase::settle) {
    const bool quiet =
        vib < opt_.settle_threshold_m_s2 && err.cwiseAbs().maxCoeff() < opt_.start_tolerance_rad;
    quiet_states_ = quiet ? quiet_states_ + 1 : 0;
  }
  if (answered == Phase::approach || answered == Phase::settle) return;
  if (answered == Phase::motion || answered == Phase::stopping) {
    metrics_.peak_tracking_error_rad = metrics_.peak_tracking_error_rad.cwiseMax(err.cwiseAbs());
    metrics_.motion_peak_vibration_m_s2 = std::max(metrics_.motion_peak_vibration_m_s2, vib);
  } else if (answered == Phase::residual) {
    metrics_.residual_peak_m_s2 = std::max(metrics_.residual_peak_m_s2, vib);
    metrics_.residual_peak_axis_m_s2 =
        metrics_.residual_peak_axis_m_s2.cwiseMax(s.vib_acc_m_s2.cwiseAbs());
    residual_sq_sum_ += vib * vib;
    ++residual_count_;
    metrics_.residual_rms_m_s2 = std::sqrt(residual_sq_sum_ / static_cast<double>(residual_count_));
  }
  ExecutionRow row;
  row.t_s = cmd.motion_t_s;
  row.q_cmd_rad = cmd.joints.q;
  row.q_rad = s.q_rad;
  row.err_rad = err;
  row.vib_m_s2 = s.vib_acc_m_s2;
  row.phase = answered;
  rows_.push_back(row);
}

void Execution::add_tracking(double error_m) {
  tracking_m_.push_back(error_m);
  metrics_.tracking_samples = static_cast<std::int64_t>(tracking_m_.size());
  metrics_.tracking_error_max_m = std::max(metrics_.tracking_error_max_m, error_m);
  std::vector<double> v = tracking_m_;  // tens per pick: a copy per sample is cheap
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>((v.size() - 1) / 2);
  std::nth_element(v.begin(), mid, v.end());
  metrics_.tracking_error_p50_m = *mid;
}

void write_execution_csv(const std::string& path, std::vector<ExecutionRow> rows) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ExecutionRow& a, const ExecutionRow& b) { return a.t_s < b.t_s; });
  std::ostringstream f;
  f << kExecutionCsvHeader << '\n' << std::setprecision(10);
  for (const ExecutionRow& r : rows) {
    f << r.t_s;
    for (const Vec3* v : {&r.q_cmd_rad, &r.q_rad, &r.err_rad, &r.vib_m_s2})
      for (int i = 0; i < 3; ++i) f << ',' << (*v)[i];
    f << ','
      << (r.phase == Phase::residual   ? "residual"
          : r.phase == Phase::stopping ? "stop"
                                       : "motion")
      << '\n';
  }
  planning::write_file_safely(path, f.str());  // temporary + rename; IoError naming the path
}

OfflineResult simulate_execution(const CheckedPlan& plan, const ExecutionOptions& options,
                                 const SimParams& sim) {
  const CartesianJet c0 = plan.motion.evaluate(0.0);
  JointJet j0;
  if (joint_jet(plan.plan.geometry, c0, j0) >= 0)
    throw std::invalid_argument("simulate_execution: plan start unreachable");
  SimRobot robot(plan.plan.geometry, sim, j0.q);
  Execution ex(plan, options, j0.q);
  for (;;) {
    const Setpoint sp = ex.next();
    if (sp.phase == Phase::done) break;
    // The tool against the target at the setpoint's instant, as the simulated robot measures it.
    const double err = sp.tracking ? tracking_error_m(robot.state(), sp.target_m) : 0.0;
    robot.advance({sp.joints.q, sp.joints.qd, sp.joints.qdd}, options.period_s);
    ex.on_state({sp.seq, robot.state().q, robot.state().vib_acc, sp.tracking, err});
  }
  ex.finish();
  return {ex.metrics(), ex.rows()};
}

}  // namespace delta::sim
