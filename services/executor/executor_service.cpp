#include "executor_service.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/convert.hpp"
#include "dds/exec_convert.hpp"
#include "dds/status.hpp"
#include "dds/topics.hpp"
#include "planning/config.hpp"
#include "sim/execution.hpp"

namespace delta::exec {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

idl::ExecutionStatus make_status(const idl::RequestHeader& request, idl::ExecutionState state,
                                 idl::Status status, const std::string& message) {
  idl::ExecutionStatus st;
  st.header().request(request);
  st.header().status(status);
  dds::assign_text(st.header().message(), message);
  st.state(state);
  return st;
}

idl::Status status_of(sim::PlanCheckStatus s) {
  switch (s) {
    case sim::PlanCheckStatus::ok:
      return idl::STATUS_OK;
    case sim::PlanCheckStatus::invalid:
      return idl::STATUS_INVALID_ARGUMENT;
    case sim::PlanCheckStatus::unreachable:
      return idl::STATUS_UNREACHABLE;
    case sim::PlanCheckStatus::limits_violated:
      return idl::STATUS_LIMITS_VIOLATED;
  }
  return idl::STATUS_INTERNAL_ERROR;
}

struct PeriodStats {
  double p50 = 0, p99 = 0, max = 0;
};
PeriodStats period_stats(std::vector<double> v) {  // by value: sorted here
  PeriodStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
    return v[std::min(v.size() - 1, i)];
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

// Real-time settings of the streaming thread for the length of one execution.
class StreamThreadSettings {
 public:
  explicit StreamThreadSettings(bool realtime) {
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // wake at the deadline, not 50 us later
    if (!realtime) return;
    pthread_getschedparam(pthread_self(), &old_policy_, &old_param_);
    sched_param p{};
    p.sched_priority = 50;
    applied_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
    if (!applied_)
      std::cerr << "executor: SCHED_FIFO not permitted; streaming at normal priority\n";
  }
  ~StreamThreadSettings() {
    if (applied_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  }
  StreamThreadSettings(const StreamThreadSettings&) = delete;
  StreamThreadSettings& operator=(const StreamThreadSettings&) = delete;

 private:
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  bool applied_ = false;
};

}  // namespace

ExecutorService::ExecutorService(dds::Participant& participant, ExecutorConfig config)
    : participant_(participant),
      config_(config),
      setpoints_(participant, dds::topics::kExecSetpoint, dds::profiles::kStream),
      states_(participant, dds::topics::kExecState, dds::profiles::kStream, dds::ReaderOptions{},
              [this](dds::Received<idl::JointState>&& r) { on_state(std::move(r)); }),
      stops_(participant, dds::topics::kExecStop, dds::profiles::kRequest, dds::ReaderOptions{},
             [this](dds::Received<idl::StopRequest>&& r) { on_stop(std::move(r)); }) {
  dds::ServerOptions so;
  so.threads = 2;  // one streams, the other answers "busy" meanwhile
  server_ = std::make_unique<Server>(
      participant, "executor", dds::topics::kExecRequest, dds::topics::kExecStatus,
      [this](const idl::ExecuteRequest& req, const dds::RequestContext& ctx) {
        return handle(req, ctx);
      },
      so);
}

ExecutorService::~ExecutorService() {
  stop();
}

void ExecutorService::stop() {
  shutting_down_ = true;
  if (server_) server_->stop();  // joins the workers: a running execution first comes to rest
}

void ExecutorService::on_state(dds::Received<idl::JointState>&& r) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  latest_ = r.data;
  latest_at_ = Clock::now();
  if (!running_execution_id_.empty() && r.data.execution_id() == running_execution_id_)
    inbox_.push_back(std::move(r.data));
}

std::optional<idl::JointState> ExecutorService::latest_state() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return latest_;
}

void ExecutorService::on_stop(dds::Received<idl::StopRequest>&& r) {
  const idl::StopRequest& s = r.data;
  // Only the participant a client id is bound to may stop that client's execution.
  if (const std::string why = dds::client_id_problem(dds::str(s.header().client_id()), dds::sender_of(r.info)); !why.empty()) {
    std::cerr << "executor: stop refused: header.client_id = '" << s.header().client_id() << "': " << why << "\n";
    return;
  }
  std::string message;
  idl::ExecutionState state = idl::EXECUTION_REFUSED;
  idl::Status status = idl::STATUS_INVALID_ARGUMENT;
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    const bool match =
        running_ && running_->client_id == s.header().client_id() &&
        (s.target_request_id() == 0 || s.target_request_id() == running_->request_id);
    if (match) {
      stop_requested_ = true;
      state = idl::EXECUTION_RUNNING;
      status = idl::STATUS_OK;
      message = "stop accepted: execution " + running_->execution_id + " comes to rest";
    } else {
      message = "target_request_id = " + std::to_string(s.target_request_id()) +
                ": no running execution of client " + dds::str(s.header().client_id()) + " with that id";
    }
  }
  if (config_.verbose)
    std::cerr << "executor: stop from " << s.header().client_id() << ": " << message << "\n";
  server_->publish(make_status(s.header(), state, status, message));
}

idl::ExecutionStatus ExecutorService::handle(const idl::ExecuteRequest& req,
                                             const dds::RequestContext&) {
  if (const std::string why = dds::bound_problem(req); !why.empty())
    return make_status(req.header(), idl::EXECUTION_REFUSED, idl::STATUS_INVALID_ARGUMENT, why);
  const std::string execution_id =
      dds::str(req.header().client_id()) + "/" + std::to_string(req.header().request_id());
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    if (const auto it = finished_.find(execution_id); it != finished_.end()) {
      idl::ExecutionStatus again = it->second;  // the first execution's final status
      dds::assign_text(again.header().message(), dds::str(again.header().message()) +
                             " (a retried request: this is its first execution's status; the robot "
                             "did not move again)");
      return again;
    }
    if (running_ && running_->execution_id == execution_id)
      return make_status(req.header(), idl::EXECUTION_RUNNING, idl::STATUS_OK,
                         "a retried request: execution " + execution_id +
                             " is running; its statuses follow (not started twice)");
    if (running_ || shutting_down_) {
      const std::string why = shutting_down_
                                  ? "executor is shutting down"
                                  : "executor busy: execution " + running_->execution_id +
                                        " is running; stop it or wait for it to end";
      return make_status(req.header(), idl::EXECUTION_REFUSED, idl::STATUS_BUSY, why);
    }
    running_ = Running{dds::str(req.header().client_id()), req.header().request_id(), execution_id};
    stop_requested_ = false;
  }
  idl::ExecutionStatus final_status;
  try {
    final_status = execute(req, execution_id);
  } catch (...) {
    std::lock_guard<std::mutex> lock(run_mutex_);
    running_.reset();
    throw;  // the server turns it into an internal-error reply
  }
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    running_.reset();
    if (final_status.state() != idl::EXECUTION_REFUSED) {  // it moved (or tried to): remember
      idl::ExecutionStatus kept = final_status;
      kept.trace().clear();
      if (finished_.emplace(execution_id, std::move(kept)).second)
        finished_order_.push_back(execution_id);
      while (finished_order_.size() > std::max<std::size_t>(1, config_.remembered)) {
        finished_.erase(finished_order_.front());
        finished_order_.pop_front();
      }
    }
  }
  if (config_.verbose)
    std::cerr << "executor: " << execution_id << " " << state_name(final_status.state()) << ": "
              << final_status.header().message() << "\n";
  return final_status;
}

std::optional<Vec3> ExecutorService::wait_for_drive(std::string& why) {
  const auto wait_end = Clock::now() + config_.drive_wait;
  std::optional<idl::JointState> now_state;
  while (!(now_state = latest_state()) || setpoints_.matched() == 0) {
    if (Clock::now() >= wait_end || shutting_down_) {
      why = "no drive: nothing answered on " + std::string(dds::topics::kExecState) + " / read " +
            dds::topics::kExecSetpoint + " within " + dds::seconds_text(config_.drive_wait) +
            " on DDS domain " + std::to_string(participant_.domain()) +
            " (start simrobot or a drive bridge)";
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const Vec3 q0 = dds::from_idl(now_state->q_rad());
  if (!q0.allFinite()) {
    why = "the drive reports non-finite joint angles";
    return std::nullopt;
  }
  return q0;
}

void ExecutorService::absorb(sim::Execution& ex, const std::vector<idl::JointState>& states,
                             StreamOutcome& out) {
  for (const idl::JointState& s : states) {
    ex.on_state({s.seq(), dds::from_idl(s.q_rad()), dds::from_idl(s.platform_vibration_acc_m_s2())});
    out.last_seq_answered = std::max(out.last_seq_answered, s.seq());
    out.any_answered = true;
    if (s.fault().size() > 0 && out.drive_fault.empty()) out.drive_fault = s.fault().to_string();
    out.drive_holding = out.drive_holding || s.holding();
  }
}

ExecutorService::StreamOutcome ExecutorService::stream(sim::Execution& ex, double period_s,
                                                       double time_scale,
                                                       const std::string& execution_id,
                                                       const StatusFn& status_now) {
  StreamOutcome out;
  out.periods.reserve(static_cast<std::size_t>((ex.duration() + 10.0) / period_s));
  std::vector<idl::JointState> batch;
  bool stop_sent = false;
  StreamThreadSettings rt(config_.realtime);
  auto period = std::chrono::duration_cast<Clock::duration>(Seconds(period_s * time_scale));
  bool shutdown_pace = false;
  auto t0 = Clock::now();
  auto prev_wake = t0, last_status = t0, last_answer = t0;
  const auto drive_timeout = std::max<Clock::duration>(config_.drive_timeout, 20 * period);
  idl::JointSetpoint msg;
  dds::assign_id(msg.execution_id(), execution_id, "execution_id");
  msg.period_s(period_s);
  for (std::int64_t k = 0;; ++k) {
    const auto deadline = t0 + k * period;
    std::this_thread::sleep_until(deadline);
    const auto wake = Clock::now();
    if (k > 0) out.periods.push_back(Seconds(wake - prev_wake).count());
    prev_wake = wake;
    if (wake - deadline > period) {  // stalled: re-anchor instead of bursting setpoints
      t0 = wake - k * period;
      ++out.overruns;
    }
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      batch.swap(inbox_);
    }
    if (!batch.empty()) last_answer = wake;
    absorb(ex, batch, out);
    batch.clear();
    if (out.drive_holding) break;  // the drive no longer follows: nothing left to stream
    if ((stop_requested_ || shutting_down_ || !out.drive_fault.empty()) && !stop_sent) {
      ex.request_stop();
      stop_sent = true;
    }
    if (shutting_down_ && !shutdown_pace && time_scale > 1) {
      // The service is stopping (SIGTERM): brake in real time, within its exit deadline.
      period = std::chrono::duration_cast<Clock::duration>(Seconds(period_s));
      t0 = wake - k * period;
      shutdown_pace = true;
    }
    const sim::Setpoint sp = ex.next();
    if (sp.phase == sim::Phase::done) break;
    if (shutting_down_ && sp.phase == sim::Phase::residual) break;  // at rest: no observation
    msg.seq(sp.seq);
    msg.t_s(sp.motion_t_s);
    msg.q_rad(dds::to_idl(sp.joints.q));
    msg.qd_rad_s(dds::to_idl(sp.joints.qd));
    msg.qdd_rad_s2(dds::to_idl(sp.joints.qdd));
    msg.final_sample(sp.phase == sim::Phase::motion && sp.motion_t_s >= ex.duration());
    setpoints_.write(msg);
    out.last_seq_sent = sp.seq;
    out.any_sent = true;
    if (wake - last_answer > drive_timeout) {
      out.drive_lost = true;
      break;
    }
    if (wake - last_status >= config_.status_period) {
      last_status = wake;
      const bool settling = ex.phase() == sim::Phase::residual;
      server_->publish(status_now(settling ? idl::EXECUTION_SETTLING : idl::EXECUTION_RUNNING,
                                  idl::STATUS_OK, std::string("phase ") + sim::to_string(ex.phase())));
    }
  }
  return out;
}

void ExecutorService::drain_answers(sim::Execution& ex, StreamOutcome& out) {
  // The answers to the last setpoints are still on their way.
  const auto answers_end = Clock::now() + std::chrono::milliseconds(200);
  while (!out.drive_lost && out.any_sent &&
         (!out.any_answered || out.last_seq_answered < out.last_seq_sent) &&
         Clock::now() < answers_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const idl::JointState& s : inbox_) {  // faults after the stream ended are not reported
      ex.on_state(
          {s.seq(), dds::from_idl(s.q_rad()), dds::from_idl(s.platform_vibration_acc_m_s2())});
      out.last_seq_answered = std::max(out.last_seq_answered, s.seq());
      out.any_answered = true;
    }
    inbox_.clear();
  }
}

idl::ExecutionStatus ExecutorService::final_status(const sim::Execution& ex,
                                                   const StreamOutcome& out,
                                                   double residual_window_s,
                                                   const StatusFn& status_now) const {
  const sim::ExecutionMetrics& m = ex.metrics();
  std::ostringstream summary;
  summary.precision(4);
  summary << "peak tracking error " << rad2deg(m.peak_tracking_error_rad.maxCoeff())
          << " deg, residual vibration peak " << m.residual_peak_m_s2 << " m/s^2 (RMS "
          << m.residual_rms_m_s2 << ") over " << residual_window_s << " s, " << m.states_received
          << "/" << m.setpoints << " states";
  if (!m.settled) summary << ", started before the robot settled";
  if (out.overruns > 0) summary << ", " << out.overruns << " overruns";
  idl::ExecutionStatus st;
  if (!out.drive_fault.empty()) {
    st = status_now(
        idl::EXECUTION_FAILED, idl::STATUS_UNAVAILABLE,
        "drive fault at motion time " + std::to_string(ex.motion_time()) + " s: " +
            out.drive_fault +
            (out.drive_holding ? "; the drive holds position"
                               : "; brought to rest in " + std::to_string(m.stop_duration_s) + " s") +
            "; " + summary.str());
  } else if (out.drive_lost) {
    st = status_now(idl::EXECUTION_FAILED, idl::STATUS_UNAVAILABLE,
                    "the drive stopped answering on " + std::string(dds::topics::kExecState) +
                        " for " + dds::seconds_text(config_.drive_timeout) + " at motion time " +
                        std::to_string(ex.motion_time()) + " s; streaming stopped");
  } else if (m.stopped) {
    st = status_now(idl::EXECUTION_STOPPED, idl::STATUS_CANCELLED,
                    std::string(shutting_down_ ? "executor shutting down" : "stop requested") +
                        ": brought to rest in " + std::to_string(m.stop_duration_s) + " s" +
                        (m.stop_on_path ? " along the planned path, stopping distance " +
                                              std::to_string(1e3 * m.stop_distance_m) + " mm"
                                        : std::string()) +
                        "; " + summary.str());
  } else {
    st = status_now(idl::EXECUTION_DONE, idl::STATUS_OK, "done: " + summary.str());
  }
  const PeriodStats ps = period_stats(out.periods);
  st.setpoint_period_p50_s(ps.p50);
  st.setpoint_period_p99_s(ps.p99);
  st.setpoint_period_max_s(ps.max);
  return st;
}

idl::ExecutionStatus ExecutorService::execute(const idl::ExecuteRequest& req,
                                              const std::string& execution_id) {
  const idl::RequestHeader& header = req.header();
  DecodedRequest d;
  try {
    d = decode_request(req);
  } catch (const std::invalid_argument& e) {  // planning::ConfigError included
    return make_status(header, idl::EXECUTION_REFUSED, idl::STATUS_INVALID_ARGUMENT, e.what());
  }
  // The robot's own configuration rules: its geometry, min(request, robot) limits, its range.
  const sim::CheckedPlan plan = sim::admit_plan(d.plan, config_.robot);
  if (!plan.ok())
    return make_status(header, idl::EXECUTION_REFUSED, status_of(plan.status),
                       "plan refused by the executor's check: " + plan.message);
  // A drive must be there and tell where the robot is.
  std::string no_drive;
  const std::optional<Vec3> q0 = wait_for_drive(no_drive);
  if (!q0) return make_status(header, idl::EXECUTION_FAILED, idl::STATUS_UNAVAILABLE, no_drive);

  sim::Execution ex(plan, d.options, *q0);
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    running_execution_id_ = execution_id;
    inbox_.clear();
  }
  const StatusFn status_now = [&](idl::ExecutionState state, idl::Status status,
                                  const std::string& msg) {
    idl::ExecutionStatus st = make_status(header, state, status, msg);
    st.progress(ex.progress());
    st.elapsed_s(std::max(0.0, ex.motion_time()));
    st.duration_s(ex.duration());
    dds::assign_id(st.phase(), sim::to_string(ex.phase()), "phase");
    fill_metrics(st, ex.metrics());
    return st;
  };
  server_->publish(status_now(idl::EXECUTION_ACCEPTED, idl::STATUS_OK,
                              "accepted: " + std::to_string(ex.duration()) + " s motion" +
                                  (d.label.empty() ? "" : " (" + d.label + ")")));
  StreamOutcome out = stream(ex, d.options.period_s, d.time_scale, execution_id, status_now);
  drain_answers(ex, out);
  ex.finish();
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    running_execution_id_.clear();
    inbox_.clear();
  }
  executions_++;

  idl::ExecutionStatus st = final_status(ex, out, d.options.residual_window_s, status_now);
  if (d.record_trace) {
    std::vector<sim::ExecutionRow> rows = ex.rows();
    std::stable_sort(
        rows.begin(), rows.end(),
        [](const sim::ExecutionRow& a, const sim::ExecutionRow& b) { return a.t_s < b.t_s; });
    // A trace longer than the IDL's bound (long or slowed executions at high rates) keeps every
    // k-th tick and the last one, and the status says so.
    std::size_t k = 1;
    st.trace(exec::trace_to_idl(rows, idl::MAX_SAMPLES, k));
    if (k > 1)
      dds::assign_text(st.header().message(),
                       dds::str(st.header().message()) + "; trace: " +
                           std::to_string(rows.size()) + " ticks, every " + std::to_string(k) +
                           "th kept (at most " + std::to_string(idl::MAX_SAMPLES) +
                           " rows in a status)");
  }
  return st;
}

}  // namespace delta::exec
