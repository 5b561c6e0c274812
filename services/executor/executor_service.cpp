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
#include "sim/chain.hpp"
#include "sim/execution.hpp"

namespace delta::exec {
namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

/// The cell's clock: seconds since the Unix epoch (CLOCK_REALTIME), as the belt stamps objects.
double cell_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// Where a belt pick's object is at `t_s` on the cell's clock.
Vec3 object_at(const planning::BeltPickPlan& p, double t_s) {
  return p.touch_m + (t_s - (p.start_time_s + p.touch_time_s())) * p.approach.velocity_m_s;
}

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

sim::StateSample sample_of(const idl::JointState& s) {
  return {s.seq(), dds::from_idl(s.q_rad()), dds::from_idl(s.platform_vibration_acc_m_s2()),
          s.tracking(), s.tracking_error_m()};
}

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
  // One streams, one drains the answers of the execution before it, the queued ones of a chain
  // wait for their turn, and one more answers "busy" meanwhile.
  so.threads = 3 + static_cast<int>(config_.max_queued);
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
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    end_queued_locked(0, idl::EXECUTION_STOPPED, idl::STATUS_CANCELLED,
                      "executor shutting down: ended before it started; the robot did not move "
                      "for it");
  }
  if (server_) server_->stop();  // joins the workers: a running execution first comes to rest
}

void ExecutorService::on_state(dds::Received<idl::JointState>&& r) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  latest_ = r.data;
  latest_at_ = Clock::now();
  const auto it = inboxes_.find(dds::str(r.data.execution_id()));
  if (it != inboxes_.end()) it->second.push_back(std::move(r.data));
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
    const std::uint64_t target = s.target_request_id();
    const bool client = running_ && running_->client_id == s.header().client_id();
    const auto queued_at = std::find_if(queue_.begin(), queue_.end(), [&](const auto& q) {
      return client && q->who.request_id == target;
    });
    const std::size_t waiting = queue_.size();
    if (client && (target == 0 || target == running_->request_id)) {
      stop_requested_ = true;
      end_queued_locked(0, idl::EXECUTION_STOPPED, idl::STATUS_CANCELLED,
                        "stop requested while execution " + running_->execution_id +
                            " ran: ended before it started; the robot did not move for it");
      state = idl::EXECUTION_RUNNING;
      status = idl::STATUS_OK;
      message = "stop accepted: execution " + running_->execution_id + " comes to rest" +
                (waiting > 0 ? "; " + std::to_string(waiting) + " queued end stopped" : "");
    } else if (queued_at != queue_.end()) {
      const auto from = static_cast<std::size_t>(queued_at - queue_.begin());
      end_queued_locked(from, idl::EXECUTION_STOPPED, idl::STATUS_CANCELLED,
                        "stop requested before it started; the robot did not move for it");
      state = idl::EXECUTION_RUNNING;
      status = idl::STATUS_OK;
      message = "stop accepted: " + std::to_string(waiting - from) +
                " queued execution(s) from request " + std::to_string(target) +
                " on end before they start; execution " + running_->execution_id + " runs on";
    } else {
      message = "target_request_id = " + std::to_string(target) +
                ": no running or queued execution of client " + dds::str(s.header().client_id()) +
                " with that id";
    }
  }
  if (config_.verbose)
    std::cerr << "executor: stop from " << s.header().client_id() << ": " << message << "\n";
  server_->publish(make_status(s.header(), state, status, message));
}

std::optional<idl::ExecutionStatus> ExecutorService::known(const idl::ExecuteRequest& req,
                                                           const std::string& execution_id) {
  std::lock_guard<std::mutex> lock(run_mutex_);
  if (const auto it = finished_.find(execution_id); it != finished_.end()) {
    idl::ExecutionStatus again = it->second;  // the first execution's final status
    dds::assign_text(again.header().message(),
                     dds::str(again.header().message()) +
                         " (a retried request: this is its first execution's status; the robot "
                         "did not move again)");
    return again;
  }
  const bool queued = std::any_of(queue_.begin(), queue_.end(), [&](const auto& q) {
    return q->who.execution_id == execution_id;
  });
  if ((running_ && running_->execution_id == execution_id) || queued ||
      ending_.count(execution_id) > 0)
    return make_status(req.header(), idl::EXECUTION_RUNNING, idl::STATUS_OK,
                       "a retried request: execution " + execution_id +
                           (queued ? " is queued" : " is running") +
                           "; its statuses follow (not started twice)");
  return std::nullopt;
}

idl::ExecutionStatus ExecutorService::handle(const idl::ExecuteRequest& req,
                                             const dds::RequestContext&) {
  if (const std::string why = dds::bound_problem(req); !why.empty())
    return make_status(req.header(), idl::EXECUTION_REFUSED, idl::STATUS_INVALID_ARGUMENT, why);
  const std::string execution_id =
      dds::str(req.header().client_id()) + "/" + std::to_string(req.header().request_id());
  if (std::optional<idl::ExecutionStatus> again = known(req, execution_id)) return *again;
  if (req.chain_id().size() > 0) return handle_chained(req, execution_id);
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    if (running_ || shutting_down_) {
      const std::string why = shutting_down_
                                  ? "executor is shutting down"
                                  : "executor busy: execution " + running_->execution_id +
                                        " is running; stop it or wait for it to end";
      return make_status(req.header(), idl::EXECUTION_REFUSED, idl::STATUS_BUSY, why);
    }
    running_ = Running{dds::str(req.header().client_id()), req.header().request_id(), execution_id,
                       "", JointJet{}};
    stop_requested_ = false;
  }
  idl::ExecutionStatus refused;
  const std::optional<Prepared> p = prepare(req, refused);
  if (!p) {
    std::lock_guard<std::mutex> lock(run_mutex_);
    running_.reset();
    return refused;
  }
  return run(req, execution_id, *p, Turn{});
}

std::optional<ExecutorService::Prepared> ExecutorService::prepare(const idl::ExecuteRequest& req,
                                                                  idl::ExecutionStatus& refused) {
  Prepared p;
  try {
    p.d = decode_request(req);
  } catch (const std::invalid_argument& e) {  // planning::ConfigError included
    refused =
        make_status(req.header(), idl::EXECUTION_REFUSED, idl::STATUS_INVALID_ARGUMENT, e.what());
    return std::nullopt;
  }
  // The robot's own configuration rules: its geometry, min(request, robot) limits, its range.
  p.plan = sim::admit_plan(p.d.plan, config_.robot);
  if (!p.plan.ok()) {
    refused = make_status(req.header(), idl::EXECUTION_REFUSED, status_of(p.plan.status),
                          "plan refused by the executor's check: " + p.plan.message);
    return std::nullopt;
  }
  return p;
}

idl::ExecutionStatus ExecutorService::handle_chained(const idl::ExecuteRequest& req,
                                                     const std::string& execution_id) {
  idl::ExecutionStatus refused;
  const std::optional<Prepared> p = prepare(req, refused);
  if (!p) return refused;
  const std::string& chain = p->d.chain_id;
  const Running who{dds::str(req.header().client_id()), req.header().request_id(), execution_id,
                    chain, sim::plan_end(p->plan)};
  const auto refuse = [&](idl::Status status, const std::string& why) {
    return make_status(req.header(), idl::EXECUTION_REFUSED, status, why);
  };
  std::shared_ptr<Queued> q;
  std::string behind;
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    if (shutting_down_) return refuse(idl::STATUS_BUSY, "executor is shutting down");
    if (!running_) {
      running_ = who;  // leads the chain: starts as any execution does
      stop_requested_ = false;
    } else {
      if (running_->chain_id != chain || running_->client_id != who.client_id)
        return refuse(
            idl::STATUS_BUSY,
            "executor busy: execution " + running_->execution_id +
                (running_->chain_id.empty() ? "" : " of chain '" + running_->chain_id + "'") +
                " is running; chain '" + chain + "' can start when it ends");
      if (stop_requested_)
        return refuse(idl::STATUS_BUSY, "chain '" + chain + "': its execution " +
                                            running_->execution_id + " is stopping");
      if (queue_.size() >= config_.max_queued)
        return refuse(idl::STATUS_BUSY, "chain '" + chain + "': " + std::to_string(queue_.size()) +
                                            " executions queued already (at most " +
                                            std::to_string(config_.max_queued) + ")");
      const JointJet& end = queue_.empty() ? running_->end : queue_.back()->who.end;
      const std::string why =
          sim::chain_mismatch(config_.robot.geometry, end, sim::plan_start(p->plan));
      if (!why.empty())
        return refuse(idl::STATUS_INVALID_ARGUMENT, "chain '" + chain + "': " + why);
      behind = queue_.empty() ? running_->execution_id : queue_.back()->who.execution_id;
      q = std::make_shared<Queued>();
      q->who = who;
      q->header = req.header();
      queue_.push_back(q);
      queued_ = queue_.size();
    }
  }
  if (!q) return run(req, execution_id, *p, Turn{});
  server_->publish(make_status(req.header(), idl::EXECUTION_ACCEPTED, idl::STATUS_OK,
                               "queued in chain '" + chain + "' behind execution " + behind +
                                   ": starts at the tick after its last setpoint"));
  return wait_turn(req, q, *p);
}

idl::ExecutionStatus ExecutorService::wait_turn(const idl::ExecuteRequest& req,
                                                const std::shared_ptr<Queued>& q,
                                                const Prepared& p) {
  Turn turn;
  {
    std::unique_lock<std::mutex> lock(run_mutex_);
    queue_cv_.wait(lock, [&] { return q->go || q->ended.has_value(); });
    if (q->ended) {
      remember_locked(q->who.execution_id, *q->ended);
      if (config_.verbose)
        std::cerr << "executor: " << q->who.execution_id << " " << state_name(q->ended->state())
                  << ": " << q->ended->header().message() << "\n";
      return *q->ended;
    }
    turn = q->turn;
  }
  return run(req, q->who.execution_id, p, turn);
}

void ExecutorService::end_queued_locked(std::size_t from, idl::ExecutionState state,
                                        idl::Status status, const std::string& why) {
  if (from >= queue_.size()) return;
  for (std::size_t i = from; i < queue_.size(); ++i)
    queue_[i]->ended = make_status(queue_[i]->header, state, status,
                                   "chain '" + queue_[i]->who.chain_id + "': " + why);
  queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(from), queue_.end());
  queued_ = queue_.size();
  queue_cv_.notify_all();
}

void ExecutorService::hand_over(const sim::Execution* ex, bool clean, const std::string& why_not,
                                Clock::time_point next_deadline) {
  std::lock_guard<std::mutex> lock(run_mutex_);
  if (!running_) return;
  ending_.insert(running_->execution_id);
  if (clean && !queue_.empty()) {
    std::shared_ptr<Queued> q = queue_.front();
    queue_.pop_front();
    queued_ = queue_.size();
    q->go = true;
    q->turn.seamless = ex != nullptr && ex->chained_on();
    q->turn.first_deadline = next_deadline;
    running_ = q->who;
    stop_requested_ = false;
    queue_cv_.notify_all();
    return;
  }
  const bool stopped = ex != nullptr && ex->metrics().stopped;
  end_queued_locked(0, stopped ? idl::EXECUTION_STOPPED : idl::EXECUTION_FAILED,
                    stopped ? idl::STATUS_CANCELLED : idl::STATUS_UNAVAILABLE,
                    "execution " + running_->execution_id + " before it " + why_not +
                        ": ended before it started; the robot did not move for it");
  running_.reset();
}

void ExecutorService::remember_locked(const std::string& execution_id,
                                      const idl::ExecutionStatus& st) {
  idl::ExecutionStatus kept = st;
  kept.trace().clear();
  if (finished_.emplace(execution_id, std::move(kept)).second)
    finished_order_.push_back(execution_id);
  while (finished_order_.size() > std::max<std::size_t>(1, config_.remembered)) {
    finished_.erase(finished_order_.front());
    finished_order_.pop_front();
  }
}

idl::ExecutionStatus ExecutorService::run(const idl::ExecuteRequest& req,
                                          const std::string& execution_id, const Prepared& p,
                                          const Turn& turn) {
  idl::ExecutionStatus st;
  try {
    st = stream_and_report(req, p, execution_id, turn);
  } catch (...) {
    std::lock_guard<std::mutex> lock(run_mutex_);
    if (running_ && running_->execution_id == execution_id) {
      end_queued_locked(0, idl::EXECUTION_FAILED, idl::STATUS_INTERNAL_ERROR,
                        "execution " + execution_id + " before it failed (internal error)");
      running_.reset();
    }
    ending_.erase(execution_id);
    throw;  // the server turns it into an internal-error reply
  }
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    ending_.erase(execution_id);
    if (st.state() != idl::EXECUTION_REFUSED) remember_locked(execution_id, st);  // it moved
  }
  if (config_.verbose)
    std::cerr << "executor: " << execution_id << " " << state_name(st.state()) << ": "
              << st.header().message() << "\n";
  return st;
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
    ex.on_state(sample_of(s));
    out.last_seq_answered = std::max(out.last_seq_answered, s.seq());
    out.any_answered = true;
    if (s.fault().size() > 0 && out.drive_fault.empty()) out.drive_fault = s.fault().to_string();
    out.drive_holding = out.drive_holding || s.holding();
  }
}

ExecutorService::StreamOutcome ExecutorService::stream(sim::Execution& ex, double period_s,
                                                       double time_scale,
                                                       const std::string& execution_id,
                                                       const StatusFn& status_now, const Turn& turn,
                                                       bool chained, Clock::time_point t0,
                                                       const planning::BeltPickPlan* on_cell_clock) {
  StreamOutcome out;
  out.periods.reserve(static_cast<std::size_t>((ex.duration() + 10.0) / period_s));
  std::vector<idl::JointState> batch;
  bool stop_sent = false;
  StreamThreadSettings rt(config_.realtime);
  auto period = std::chrono::duration_cast<Clock::duration>(Seconds(period_s * time_scale));
  bool shutdown_pace = false;
  auto prev_wake = Clock::now(), last_status = prev_wake, last_answer = prev_wake;
  const auto drive_timeout = std::max<Clock::duration>(config_.drive_timeout, 20 * period);
  idl::JointSetpoint msg;
  dds::assign_id(msg.execution_id(), execution_id, "execution_id");
  msg.period_s(period_s);
  for (std::int64_t k = 0;; ++k) {
    const auto deadline = t0 + k * period;
    std::this_thread::sleep_until(deadline);
    const auto wake = Clock::now();
    if (k > 0) out.periods.push_back(Seconds(wake - prev_wake).count());
    if (k == 0 && turn.seamless) out.handover_late_s = Seconds(wake - deadline).count();
    prev_wake = wake;
    std::int64_t skipped = 0;
    if (wake - deadline > period) {  // stalled
      if (on_cell_clock && ex.phase() == sim::Phase::motion) {
        // A belt pick keeps to the cell's clock (its object does): skip the lost ticks.
        skipped = static_cast<std::int64_t>((wake - deadline) / period);
        k += skipped;
        ex.skip_ticks(skipped);
      } else {
        t0 = wake - k * period;  // re-anchor instead of bursting setpoints
      }
      ++out.overruns;
    }
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      batch.swap(inboxes_[execution_id]);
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
    // The chain goes on: no residual window when the next is queued before the motion's end (or
    // within the grace time of the window).
    const bool open =
        ex.phase() == sim::Phase::motion ||
        (ex.phase() == sim::Phase::residual && ex.residual_time() < config_.chain_grace_s);
    if (chained && !stop_sent && open && queued_ > 0) ex.continue_chain();
    const double cell_now = on_cell_clock ? cell_clock_s() : 0.0;
    if (on_cell_clock)  // the ticks lost to overruns do not delay the start
      ex.set_motion_not_before_s(on_cell_clock->start_time_s - cell_now + ex.next_time_s());
    const double caught_before_s = ex.metrics().start_caught_up_s;
    const sim::Setpoint sp = ex.next();
    // The motion's first sample after a catch-up jumps that many ticks ahead of sample 0.
    const auto caught_up = static_cast<std::int64_t>(
        std::llround((ex.metrics().start_caught_up_s - caught_before_s) / period_s));
    if (sp.phase == sim::Phase::done) {
      out.next_deadline = deadline;  // its tick is free: the next of the chain sends at once
      break;
    }
    if (shutting_down_ && sp.phase == sim::Phase::residual) break;  // at rest: no observation
    msg.seq(sp.seq);
    // The drive spans the skip, or the catch-up's jump, too.
    msg.period_s(period_s * static_cast<double>(1 + std::max(skipped, caught_up)));
    msg.t_s(sp.motion_t_s);
    msg.q_rad(dds::to_idl(sp.joints.q));
    msg.qd_rad_s(dds::to_idl(sp.joints.qd));
    msg.qdd_rad_s2(dds::to_idl(sp.joints.qdd));
    msg.final_sample(sp.phase == sim::Phase::motion && sp.motion_t_s >= ex.duration());
    msg.tracking(sp.tracking);
    // On the cell's clock the target is where the object is now, whatever the schedule lost.
    msg.target_m(dds::to_idl(on_cell_clock && sp.tracking ? object_at(*on_cell_clock, cell_now)
                                                          : sp.target_m));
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

void ExecutorService::drain_answers(sim::Execution& ex, StreamOutcome& out,
                                    const std::string& execution_id) {
  // The answers to the last setpoints are still on their way.
  const auto answers_end = Clock::now() + std::chrono::milliseconds(200);
  while (!out.drive_lost && out.any_sent &&
         (!out.any_answered || out.last_seq_answered < out.last_seq_sent) &&
         Clock::now() < answers_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(state_mutex_);
    std::vector<idl::JointState>& inbox = inboxes_[execution_id];
    for (const idl::JointState& s : inbox) {  // faults after the stream ended are not reported
      ex.on_state(sample_of(s));
      out.last_seq_answered = std::max(out.last_seq_answered, s.seq());
      out.any_answered = true;
    }
    inbox.clear();
  }
}

idl::ExecutionStatus ExecutorService::final_status(const sim::Execution& ex,
                                                   const StreamOutcome& out,
                                                   double residual_window_s,
                                                   const StatusFn& status_now) const {
  const sim::ExecutionMetrics& m = ex.metrics();
  std::ostringstream summary;
  summary.precision(4);
  summary << "peak tracking error " << rad2deg(m.peak_tracking_error_rad.maxCoeff()) << " deg, ";
  if (m.residual_skipped)
    summary << "no residual window: the chain went on, ";
  else if (m.chain_continued)
    summary << "residual window cut at " << m.residual_time_s << " s: the chain went on, ";
  else
    summary << "residual vibration peak " << m.residual_peak_m_s2 << " m/s^2 (RMS "
            << m.residual_rms_m_s2 << ") over " << residual_window_s << " s, ";
  summary << m.states_received << "/" << m.setpoints << " states";
  if (m.tracking_samples > 0)
    summary << ", tracking error p50 " << 1e3 * m.tracking_error_p50_m << " mm, max "
            << 1e3 * m.tracking_error_max_m << " mm over " << m.tracking_samples << " states";
  if (out.handover_late_s >= 0)
    summary << ", first setpoint " << 1e3 * out.handover_late_s
            << " ms after its tick (the one after the previous plan's last)";
  if (!m.settled) summary << ", started before the robot settled";
  if (m.start_hold_s > 0) summary << ", held " << m.start_hold_s << " s for the plan's start time";
  if (std::abs(m.start_late_s) > 1e-3)
    summary << ", started " << 1e3 * m.start_late_s
            << " ms after the plan's start time (tracked against where the object was then)";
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

idl::ExecutionStatus ExecutorService::stream_and_report(const idl::ExecuteRequest& req,
                                                        const Prepared& p,
                                                        const std::string& execution_id,
                                                        const Turn& turn) {
  const idl::RequestHeader& header = req.header();
  const DecodedRequest& d = p.d;
  // A drive must be there and tell where the robot is (a seamless turn: it just answered).
  std::string no_drive;
  const std::optional<Vec3> q0 =
      turn.seamless ? std::optional<Vec3>(sim::plan_start(p.plan).q) : wait_for_drive(no_drive);
  if (!q0) {
    hand_over(nullptr, false, "found no drive", {});
    return make_status(header, idl::EXECUTION_FAILED, idl::STATUS_UNAVAILABLE, no_drive);
  }
  sim::ExecutionOptions options = d.options;
  options.chained_start = turn.seamless;
  const Clock::time_point t0 = turn.seamless ? turn.first_deadline : Clock::now();  // seq 0
  const planning::BeltPickPlan* on_cell_clock = nullptr;
  // A belt pick whose start time is on the cell's clock (a Unix time, as the belt stamps its
  // objects: >= 1e9 s) meets its object only then: its motion starts at the tick nearest to it
  // (docs/executor.md, "Start time"). Smaller start times are a plan's own clock (tests, plans
  // made offline): such a pick starts when it is ready. Only in real time (time scale 1).
  if (p.plan.plan.belt_pick && p.plan.plan.belt_pick->start_time_s >= 1e9 &&
      d.time_scale == 1.0) {
    const double t0_cell_s = cell_clock_s() + Seconds(t0 - Clock::now()).count();
    options.motion_not_before_s = p.plan.plan.belt_pick->start_time_s - t0_cell_s;
    on_cell_clock = &*p.plan.plan.belt_pick;
  }
  sim::Execution ex(p.plan, options, *q0);
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    inboxes_[execution_id].clear();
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
  server_->publish(status_now(
      idl::EXECUTION_ACCEPTED, idl::STATUS_OK,
      "accepted: " + std::to_string(ex.duration()) + " s motion" +
          (d.label.empty() ? "" : " (" + d.label + ")") +
          (turn.seamless ? " following the previous plan of chain '" + d.chain_id + "'" : "")));
  StreamOutcome out = stream(ex, d.options.period_s, d.time_scale, execution_id, status_now, turn,
                             !d.chain_id.empty(), t0, on_cell_clock);
  const bool clean = out.drive_fault.empty() && !out.drive_lost && !out.drive_holding &&
                     !ex.metrics().stopped && !shutting_down_;
  hand_over(&ex, clean,
            out.drive_fault.empty() ? (out.drive_lost ? "lost the drive" : "was stopped")
                                    : "failed (drive fault: " + out.drive_fault + ")",
            out.next_deadline);
  drain_answers(ex, out, execution_id);
  ex.finish();
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    inboxes_.erase(execution_id);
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
