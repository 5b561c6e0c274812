#include "simrobot_node.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "dds/bounded.hpp"
#include "dds/convert.hpp"
#include "dds/topics.hpp"
#include "planning/json.hpp"

namespace delta::simrobot {
namespace {

std::string deg(double rad) {
  return planning::format_double(rad * 180.0 / kPi);
}

}  // namespace

SimRobotNode::SimRobotNode(dds::Participant& participant, const sim::RobotConfig& robot,
                           const sim::SimParams& params, const Vec3& home_q_rad)
    : participant_(participant),
      config_(robot),
      robot_(robot.geometry, params, home_q_rad),
      states_(participant, dds::topics::kExecState, dds::profiles::kStream),
      setpoints_(participant, dds::topics::kExecSetpoint, dds::profiles::kStream) {
  last_ref_.q = home_q_rad;
  hold_q_ = home_q_rad;
}

void SimRobotNode::run(dds::ShutdownSignal& shutdown) {
  while (!shutdown.requested()) {
    auto r = setpoints_.take(std::chrono::milliseconds(50));
    if (!r) {
      if (holding_) hold_tick(last_period_s_ * 50);  // keep braking to the held position
      publish_state("", last_seq_);                  // idle: where the robot is
      continue;
    }
    take(*r);
  }
}

void SimRobotNode::take(const dds::Received<idl::JointSetpoint>& r) {
  const dds::WriterIdentity who = dds::writer_identity(participant_, r.info);
  if (bound_ && !bound_->same_writer(who) && !bound_->participant_prefix.empty() &&
      participant_.participant_name(bound_->participant_prefix).empty())
    bound_.reset();  // the bound executor is gone: the next one may bind
  if (!bound_ && who.participant_name == config_.executor) bound_ = who;
  if (!bound_ || !bound_->same_writer(who)) {
    ++rejected_;
    // Not followed; the fault is reported (the bound execution, if any, then comes to rest).
    fault("refused a setpoint of '" + dds::str(r.data.execution_id()) + "' from writer " + who.writer +
              " (participant '" + who.participant_name + "'): this drive follows only executor '" +
              config_.executor + "'" + (bound_ ? " writer " + bound_->writer : ""),
          false);
    publish_state(execution_id_, last_seq_);
    return;
  }
  if (const std::string why = dds::id_problem(r.data.execution_id(), "execution_id"); !why.empty()) {
    ++rejected_;  // a longer id arrives cut to the bound: not an execution of the bound executor
    fault("refused a setpoint: " + why, false);
    publish_state(execution_id_, last_seq_);
    return;
  }
  apply(r.data);
}

std::string SimRobotNode::guard(const idl::JointSetpoint& sp, bool new_execution) const {
  const Vec3 q = dds::from_idl(sp.q_rad()), qd = dds::from_idl(sp.qd_rad_s()),
             qdd = dds::from_idl(sp.qdd_rad_s2());
  const double dt = sp.period_s();
  const double tol = 1.0 + config_.rate_tolerance;
  const planning::JointLimits& l = config_.limits;
  std::ostringstream os;
  for (int j = 0; j < 3; ++j) {
    const std::string joint = "joint " + std::to_string(j + 1);
    if (q[j] < config_.q_min_rad || q[j] > config_.q_max_rad) {
      os << joint << " setpoint " << deg(q[j]) << " deg outside the range ["
         << deg(config_.q_min_rad) << ", " << deg(config_.q_max_rad) << "] deg";
      return os.str();
    }
    if (std::abs(qd[j]) > tol * l.velocity_rad_s[j]) {
      os << joint << " velocity " << deg(qd[j]) << " deg/s above the limit "
         << deg(l.velocity_rad_s[j]);
      return os.str();
    }
    if (std::abs(qdd[j]) > tol * l.acceleration_rad_s2[j]) {
      os << joint << " acceleration " << deg(qdd[j]) << " deg/s^2 above the limit "
         << deg(l.acceleration_rad_s2[j]);
      return os.str();
    }
    if (new_execution) {
      const double step = std::abs(q[j] - robot_.state().q[j]);
      if (step > config_.jump_rad) {
        os << joint << " jump: a new execution starts " << deg(step)
           << " deg from the robot (at most " << deg(config_.jump_rad) << " deg)";
        return os.str();
      }
    } else {
      // The step from the last setpoint applied implies a velocity and an acceleration over the
      // time between them: the trajectory time when both are in the motion (exact over lost
      // setpoints and ticks the executor skipped), else a period per setpoint since.
      const double gap = static_cast<double>(std::max<std::uint64_t>(1, sp.seq() - last_seq_));
      const double span = sp.t_s() - last_t_s_ > 0.5 * dt ? sp.t_s() - last_t_s_ : dt * gap;
      const double v = (q[j] - last_ref_.q[j]) / span;
      const double a = (v - last_ref_.qd[j]) / span;
      if (std::abs(v) > tol * l.velocity_rad_s[j] + 1e-9) {
        os << joint << " jump of " << deg(q[j] - last_ref_.q[j]) << " deg in " << span * 1e3
           << " ms implies " << deg(v) << " deg/s, above the limit " << deg(l.velocity_rad_s[j]);
        return os.str();
      }
      if (std::abs(a) > 2.0 * tol * l.acceleration_rad_s2[j] + 0.5 * span * l.jerk_rad_s3[j] * 2.0) {
        os << joint << " step implies " << deg(a) << " deg/s^2, above the limit "
           << deg(l.acceleration_rad_s2[j]);
        return os.str();
      }
    }
  }
  return {};
}

void SimRobotNode::fault(const std::string& what, bool hold) {
  if (fault_ != what)
    std::cerr << "simrobot: FAULT: " << what << (hold ? "; holding position" : "") << "\n";
  fault_ = what.size() > 250 ? what.substr(0, 250) : what;
  if (hold && !holding_) {
    holding_ = true;
    hold_q_ = robot_.state().q;
  }
}

void SimRobotNode::hold_tick(double dt) {
  sim::JointReference ref;
  ref.q = hold_q_;
  ref.qd.setZero();
  ref.qdd.setZero();
  const int n = std::max(1, static_cast<int>(std::round(dt / last_period_s_)));
  for (int i = 0; i < n; ++i) robot_.advance(ref, last_period_s_);
}

void SimRobotNode::apply(const idl::JointSetpoint& sp) {
  const Vec3 q = dds::from_idl(sp.q_rad()), qd = dds::from_idl(sp.qd_rad_s()),
             qdd = dds::from_idl(sp.qdd_rad_s2());
  const double dt = sp.period_s();
  const bool bad_target = sp.tracking() && !dds::from_idl(sp.target_m()).allFinite();
  if (!q.allFinite() || !qd.allFinite() || !qdd.allFinite() || !(dt >= 1e-4 && dt <= 0.1) ||
      bad_target) {
    if (rejected_++ == 0)
      std::cerr << "simrobot: ignoring malformed setpoint " << sp.seq() << " of '"
                << sp.execution_id() << "' (non-finite joints or target_m, or period_s = " << dt
                << " outside [1e-4, 0.1] s)\n";
    return;
  }
  const bool same = sp.execution_id() == execution_id_;
  if (same && sp.seq() <= last_seq_) return;  // stale or repeated
  if (holding_ && same) {                     // a faulted execution is not followed any more
    ++rejected_;
    last_seq_ = sp.seq();
    hold_tick(dt);
    publish_state(execution_id_, last_seq_);
    return;
  }
  const std::string why = guard(sp, !same);
  if (!why.empty()) {
    ++rejected_;
    fault(
        "refused setpoint " + std::to_string(sp.seq()) + " of '" + dds::str(sp.execution_id()) + "': " + why,
        true);
    execution_id_ = sp.execution_id();
    last_seq_ = sp.seq();
    hold_tick(dt);
    publish_state(execution_id_, last_seq_);
    return;
  }
  if (!same) {  // a new execution from the bound executor, from where the robot is: healthy again
    fault_.clear();
    holding_ = false;
  }
  if (same && sp.seq() > last_seq_ + 1) {
    // Lost setpoints (best effort): keep following the last one, as a drive interpolates.
    const auto gap = sp.seq() - last_seq_ - 1;
    missed_ += static_cast<long>(gap);
    for (std::uint64_t g = 1; g <= gap; ++g) {
      const double s = static_cast<double>(g) * last_period_s_;
      sim::JointReference ref = last_ref_;
      ref.q = last_ref_.q + last_ref_.qd * s + 0.5 * last_ref_.qdd * s * s;
      ref.qd = last_ref_.qd + last_ref_.qdd * s;
      robot_.advance(ref, last_period_s_);
    }
  }
  double step_s = dt;
  if (same && dt > 1.5 * base_period_s_) {
    // A setpoint that spans several periods: the executor skipped ticks to keep a belt pick on
    // the cell's clock. Follow the previous reference over the skipped ones, as a drive
    // interpolates, so that this setpoint's instant is reached before it is applied.
    const int skipped = static_cast<int>(std::round(dt / base_period_s_)) - 1;
    for (int g = 1; g <= skipped; ++g) {
      const double s = static_cast<double>(g) * base_period_s_;
      sim::JointReference ref = last_ref_;
      ref.q = last_ref_.q + last_ref_.qd * s + 0.5 * last_ref_.qdd * s * s;
      ref.qd = last_ref_.qd + last_ref_.qdd * s;
      robot_.advance(ref, base_period_s_);
    }
    step_s = base_period_s_;
  } else {
    base_period_s_ = dt;
  }
  // The tool against the object at this setpoint's instant: the robot as the setpoint arrives.
  const double tracking =
      sp.tracking() ? sim::tracking_error_m(robot_.state(), dds::from_idl(sp.target_m())) : -1.0;
  last_ref_ = {q, qd, qdd};
  last_t_s_ = sp.t_s();
  last_period_s_ = step_s;
  robot_.advance(last_ref_, step_s);
  execution_id_ = sp.execution_id();
  last_seq_ = sp.seq();
  ++applied_;
  publish_state(execution_id_, last_seq_, tracking);
}

void SimRobotNode::publish_state(const std::string& execution_id, std::uint64_t seq,
                                 double tracking_error_m) {
  const sim::RobotState& s = robot_.state();
  idl::JointState st;
  dds::assign_id(st.execution_id(), execution_id, "execution_id");
  st.seq(seq);
  st.t_s(s.t_s);
  st.q_rad(dds::to_idl(s.q));
  st.qd_rad_s(dds::to_idl(s.qd));
  st.platform_vibration_m(dds::to_idl(s.vib_m));
  st.platform_vibration_acc_m_s2(dds::to_idl(s.vib_acc));
  dds::assign_text(st.fault(), fault_);
  st.holding(holding_);
  st.tracking(tracking_error_m >= 0);
  st.tracking_error_m(std::max(0.0, tracking_error_m));
  states_.write(st);
}

}  // namespace delta::simrobot
