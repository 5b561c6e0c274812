#include "client/client.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

#include "ExecutionPubSubTypes.h"
#include "KinematicsPubSubTypes.h"
#include "BeltPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "client/convert.hpp"
#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/convert.hpp"
#include "dds/exec_convert.hpp"
#include "dds/request_reply.hpp"
#include "dds/status.hpp"

namespace delta::client {

// ---- CancelToken ----

struct CancelToken::State {
  std::atomic<bool> flag{false};
  mutable std::mutex mutex;
  std::string reason;
};

CancelToken::CancelToken() : state_(std::make_shared<State>()) {}

void CancelToken::cancel(const std::string& reason) const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  if (state_->flag.load()) return;
  state_->reason = reason.empty() ? "cancelled" : reason;
  state_->flag.store(true);
}

bool CancelToken::cancelled() const {
  return state_->flag.load();
}

std::string CancelToken::reason() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->reason;
}

const char* call_status_name(CallStatus s) {
  switch (s) {
    case CallStatus::ok:
      return "ok";
    case CallStatus::no_service:
      return "no_service";
    case CallStatus::timeout:
      return "timeout";
    case CallStatus::service_lost:
      return "service_lost";
    case CallStatus::send_failed:
      return "send_failed";
    case CallStatus::cancelled:
      return "cancelled";
  }
  return "unknown";
}

namespace {

using Millis = std::chrono::milliseconds;
using Clock = dds::Clock;
using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;
using KinClient = dds::Client<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;
using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;

/// How often a wait looks at the cancel token and the deadline.
constexpr Millis kPoll{50};

Millis millis(double seconds) {
  return Millis(static_cast<long long>(std::ceil(seconds * 1000.0)));
}

/// Checks a call's limits before anything is sent (zero_timeout: 0 means "from the motion").
void check_call(const CallOptions& c, bool zero_timeout = false) {
  if (!((zero_timeout ? c.timeout_s >= 0 : c.timeout_s > 0) && std::isfinite(c.timeout_s)))
    throw std::invalid_argument("timeout_s: got " + std::to_string(c.timeout_s) +
                                "; allowed: a finite number of seconds " +
                                (zero_timeout ? ">= 0 (0: from the motion's length)" : "> 0"));
  if (!(c.discovery_timeout_s >= 0 && std::isfinite(c.discovery_timeout_s)))
    throw std::invalid_argument("discovery_timeout_s: got " +
                                std::to_string(c.discovery_timeout_s) +
                                "; allowed: a finite number of seconds >= 0");
  if (!(c.cancel_grace_s >= 0 && std::isfinite(c.cancel_grace_s)))
    throw std::invalid_argument("cancel_grace_s: got " + std::to_string(c.cancel_grace_s) +
                                "; allowed: a finite number of seconds >= 0");
}

/// How a call's wait ended.
struct Ended {
  CallStatus call = CallStatus::ok;
  std::string error;
};

/// Waits (bounded by discovery_timeout_s, cut short by the cancel token) for a server of `c`.
template <class DdsClient>
Ended find_service(const DdsClient& c, const CallOptions& call, const std::string& request_topic,
                   const std::string& reply_topic, int domain) {
  const auto deadline = Clock::now() + millis(call.discovery_timeout_s);
  for (;;) {
    if (call.cancel.cancelled())
      return {CallStatus::cancelled,
              call.cancel.reason() + " while looking for the " + c.service() + " service"};
    const auto now = Clock::now();
    const Millis left = std::chrono::duration_cast<Millis>(deadline - now);
    if (c.wait_for_service(std::clamp(left, Millis(0), kPoll))) return {};
    if (Clock::now() >= deadline)
      return {CallStatus::no_service, "no " + c.service() + " service found within " +
                                          dds::seconds_text(millis(call.discovery_timeout_s)) +
                                          " (nothing matched " + request_topic + " / " +
                                          reply_topic + " on DDS domain " + std::to_string(domain) +
                                          "; is it running?)"};
  }
}

/// The one wait loop of every call, a single reply or a stream: takes each reply to `id` and hands
/// it to `take` (true: it was the final one); ends on the final reply, the deadline, the loss of
/// the server, or a cancel. On a cancel it calls `send_cancel` once (false: the service has no
/// cancel, so the call ends at once) and then waits cancel_grace_s for the final reply. `tick` runs
/// on every turn (progress). Streaming calls added later use it too.
template <class DdsClient, class Take, class Tick, class SendCancel>
Ended follow(DdsClient& c, std::uint64_t id, const CallOptions& call, Millis timeout,
             const std::string& reply_topic, int domain, Take take, Tick tick,
             SendCancel send_cancel) {
  const auto deadline = Clock::now() + timeout;
  bool cancel_sent = false;
  Clock::time_point cancel_deadline{};
  for (;;) {
    auto r = c.wait(id, kPoll);
    if (r.ok()) {
      if (take(*r.reply)) {
        c.forget(id);
        if (cancel_sent) return {CallStatus::cancelled, call.cancel.reason()};
        return {};
      }
      continue;
    }
    const auto now = Clock::now();
    if (cancel_sent && now >= cancel_deadline) {
      c.forget(id);
      return {CallStatus::cancelled, call.cancel.reason() + ": request " + std::to_string(id) +
                                         " cancelled at the " + c.service() +
                                         " (no final reply within " +
                                         dds::seconds_text(millis(call.cancel_grace_s)) + ")"};
    }
    if (r.error.kind == dds::CallError::Kind::service_lost) {
      c.forget(id);
      return {CallStatus::service_lost, r.error.message};
    }
    if (now >= deadline) {
      c.forget(id);
      return {CallStatus::timeout,
              c.service() + " service did not answer request " + std::to_string(id) + " within " +
                  dds::seconds_text(timeout) + " (no final reply on " + reply_topic +
                  ", DDS domain " + std::to_string(domain) + ")"};
    }
    if (call.cancel.cancelled() && !cancel_sent) {
      if (!send_cancel()) {
        c.forget(id);
        return {CallStatus::cancelled, call.cancel.reason() + " while waiting for the " +
                                           c.service() + " service's reply to request " +
                                           std::to_string(id)};
      }
      cancel_sent = true;
      cancel_deadline = now + millis(call.cancel_grace_s);
    }
    tick();
  }
}

/// Exit code of a call that got no reply.
int exit_code_of(CallStatus s) {
  return s == CallStatus::cancelled ? 130 : 3;
}

}  // namespace

// ---- the client ----

struct Client::Impl {
  explicit Impl(const ClientOptions& o)
      : label(dds::make_client_id(o.label)),
        participant({o.domain, o.participant_name,
                     o.profile.empty() ? dds::client_participant_profile() : o.profile}) {}

  /// The planner's endpoints: requests and replies, progress (by request id), cancel.
  struct Plan {
    explicit Plan(dds::Participant& p, const std::string& label)
        : client(p, "planner", dds::topics::kPlanRequest, dds::topics::kPlanReply, options(),
                 label),
          progress(p, dds::topics::kPlanProgress, dds::profiles::kStream, dds::ReaderOptions{},
                   [this](dds::Received<idl::PlanProgress>&& r) { on_progress(std::move(r)); }),
          cancel(p, dds::topics::kPlanCancel, dds::profiles::kRequest) {}
    static dds::ClientOptions options() {
      dds::ClientOptions co;
      co.request_profile = dds::profiles::kRequestFast;  // a small sample: written synchronously
      return co;
    }
    // Fast DDS's thread: keep the latest sample of each plan this client waits for.
    void on_progress(dds::Received<idl::PlanProgress>&& r) {
      if (dds::str(r.data.header().client_id()) != client.client_id()) return;
      std::lock_guard<std::mutex> lock(mutex);
      auto it = latest.find(r.data.header().request_id());
      if (it != latest.end()) it->second = std::move(r.data);
    }
    PlanClient client;
    std::mutex mutex;
    std::map<std::uint64_t, std::optional<idl::PlanProgress>> latest;  ///< plans in flight
    dds::Reader<idl::PlanProgressPubSubType> progress;
    dds::Writer<idl::CancelRequestPubSubType> cancel;
  };

  /// The kinematics service's endpoints.
  struct Kinematics {
    explicit Kinematics(dds::Participant& p, const std::string& label)
        : client(p, "kinematics", dds::topics::kKinematicsRequest, dds::topics::kKinematicsReply,
                 options(), label) {}
    static dds::ClientOptions options() {
      dds::ClientOptions co;
      co.request_profile = dds::profiles::kRequestFast;
      return co;
    }
    KinClient client;
  };

  /// The executor's endpoints: requests, status stream, stop; the executions in flight.
  struct Exec {
    explicit Exec(dds::Participant& p, const std::string& label)
        : client(p, "executor", dds::topics::kExecRequest, dds::topics::kExecStatus,
                 dds::ClientOptions{}, label),
          stop(p, dds::topics::kExecStop, dds::profiles::kRequest) {}
    bool send_stop(std::uint64_t target) {
      idl::StopRequest s;
      dds::assign_id(s.header().client_id(), client.client_id(), "header.client_id");
      s.header().request_id(client.next_request_id());
      s.target_request_id(target);
      return stop.write(s);
    }
    ExecClient client;
    dds::Writer<idl::StopRequestPubSubType> stop;
    std::mutex mutex;
    std::set<std::uint64_t> running;
  };

  /// The belt's objects (delta/belt/objects), queued as they arrive.
  struct Belt {
    explicit Belt(dds::Participant& p) : reader(p, dds::topics::kBeltObjects, dds::profiles::kReply) {}
    dds::Reader<idl::BeltObjectPubSubType> reader;
  };
  Belt& belt() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!belt_) belt_ = std::make_unique<Belt>(participant);
    return *belt_;
  }

  // Each service's endpoints are made on its first call (a client that only plans never
  // announces executor endpoints) and kept for the client's life.
  Plan& plan() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!plan_) plan_ = std::make_unique<Plan>(participant, label);
    return *plan_;
  }
  Kinematics& kinematics() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!kinematics_) kinematics_ = std::make_unique<Kinematics>(participant, label);
    return *kinematics_;
  }
  Exec& exec() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!exec_) exec_ = std::make_unique<Exec>(participant, label);
    return *exec_;
  }
  Exec* exec_if_made() {
    std::lock_guard<std::mutex> lock(mutex);
    return exec_.get();
  }

  KinematicsOutcome kinematics_call(idl::KinematicsRequest& req, const CallOptions& call);

  /// One plan request to its final reply (handed to `on_reply` on the calling thread), with
  /// progress and cancel: what plan() and plan_pick() share.
  struct PlanCall {
    Ended ended;
    bool replied = false;
    std::string client_id;
    std::uint64_t request_id = 0;
  };
  PlanCall plan_call(idl::PlanRequest& req, const CallOptions& call,
                     const std::function<void(const PlanProgress&)>& on_progress,
                     const std::function<void()>& on_cancel_sent,
                     const std::function<void(const idl::PlanReply&)>& on_reply);

  std::string label;
  dds::Participant participant;
  std::mutex mutex;
  // Declared after the participant: destroyed before it.
  std::unique_ptr<Plan> plan_;
  std::unique_ptr<Kinematics> kinematics_;
  std::unique_ptr<Exec> exec_;
  std::unique_ptr<Belt> belt_;
};

Client::Client(const ClientOptions& options) {
  if (options.domain < -1 || options.domain > 232)
    throw std::invalid_argument("domain: got " + std::to_string(options.domain) +
                                "; allowed: -1 ($DELTA_DOMAIN) or an integer in [0, 232]");
  if (options.label.empty())
    throw std::invalid_argument("label: got ''; allowed: a non-empty name");
  for (char ch : options.label) {
    const bool fine =
        std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
    if (!fine)
      throw std::invalid_argument("label: got '" + options.label +
                                  "'; allowed: letters, digits, '-', '_' and '.'");
  }
  impl_ = std::make_unique<Impl>(options);
}

Client::~Client() = default;

int Client::domain() const {
  return impl_->participant.domain();
}

CallStatus Client::connect(Service service, const CallOptions& call, std::string* error) {
  check_call(call, true);
  const int domain = impl_->participant.domain();
  Ended e;
  switch (service) {
    case Service::planner:
      e = find_service(impl_->plan().client, call, dds::topics::kPlanRequest,
                       dds::topics::kPlanReply, domain);
      break;
    case Service::kinematics:
      e = find_service(impl_->kinematics().client, call, dds::topics::kKinematicsRequest,
                       dds::topics::kKinematicsReply, domain);
      break;
    case Service::executor:
      e = find_service(impl_->exec().client, call, dds::topics::kExecRequest,
                       dds::topics::kExecStatus, domain);
      break;
  }
  if (error) *error = e.error;
  return e.call;
}

Client::Impl::PlanCall Client::Impl::plan_call(
    idl::PlanRequest& req, const CallOptions& call,
    const std::function<void(const PlanProgress&)>& on_progress,
    const std::function<void()>& on_cancel_sent,
    const std::function<void(const idl::PlanReply&)>& on_reply) {
  Plan& p = plan();
  PlanCall out;
  out.client_id = p.client.client_id();
  const int domain = participant.domain();
  if (Ended e =
          find_service(p.client, call, dds::topics::kPlanRequest, dds::topics::kPlanReply, domain);
      e.call != CallStatus::ok) {
    out.ended = std::move(e);
    return out;
  }
  req.header().request_id(p.client.next_request_id());
  const std::uint64_t id = out.request_id = req.header().request_id();
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    p.latest[id];
  }
  struct Untrack {  // the progress slot goes with the call, however it ends
    Plan& p;
    std::uint64_t id;
    ~Untrack() {
      std::lock_guard<std::mutex> lock(p.mutex);
      p.latest.erase(id);
    }
  } untrack{p, id};
  if (dds::CallError e = p.client.send(req)) {
    p.client.forget(id);
    out.ended = {e.kind == dds::CallError::Kind::no_service ? CallStatus::no_service
                                                            : CallStatus::send_failed,
                 e.message};
    return out;
  }
  const auto show_progress = [&] {
    std::optional<idl::PlanProgress> latest;
    {
      std::lock_guard<std::mutex> lock(p.mutex);
      latest.swap(p.latest[id]);
    }
    if (latest && on_progress) on_progress(progress_from_idl(*latest));
  };
  const auto send_cancel = [&] {
    idl::CancelRequest c;
    dds::assign_id(c.header().client_id(), p.client.client_id(), "header.client_id");
    c.header().request_id(p.client.next_request_id());
    c.target_request_id(id);
    p.cancel.write(c);
    if (on_cancel_sent) on_cancel_sent();
    return true;
  };
  out.ended = follow(
      p.client, id, call, millis(call.timeout_s), dds::topics::kPlanReply, domain,
      [&](const idl::PlanReply& rep) {
        out.replied = true;
        on_reply(rep);
        return true;
      },
      show_progress, send_cancel);
  return out;
}

PlanOutcome Client::plan(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                         int pareto_points, const CallOptions& call,
                         const std::function<void(const PlanProgress&)>& on_progress,
                         const std::function<void()>& on_cancel_sent) {
  check_call(call);
  idl::PlanRequest req = plan_request(cfg, options, pareto_points);
  PlanOutcome out;
  Impl::PlanCall c =
      impl_->plan_call(req, call, on_progress, on_cancel_sent,
                       [&](const idl::PlanReply& rep) { plan_from_reply(rep, out); });
  out.client_id = c.client_id;
  out.request_id = c.request_id;
  out.call = c.ended.call;
  if (c.ended.call == CallStatus::cancelled && out.replied) {
    out.exit_code = 130;  // the cancelled reply: the best plan so far
  } else if (c.ended.call != CallStatus::ok) {
    out.error = std::move(c.ended.error);
    out.exit_code = exit_code_of(c.ended.call);
  }
  return out;
}

PickOutcome Client::plan_pick(const planning::TaskConfig& cfg,
                              const planning::BeltPickRequest& pick, const std::string& stream_id,
                              const CallOptions& call,
                              const std::function<void(const PlanProgress&)>& on_progress) {
  check_call(call);
  idl::PlanRequest req = pick_request(cfg, pick, stream_id);
  PickOutcome out;
  const auto sent = Clock::now();
  Impl::PlanCall c = impl_->plan_call(req, call, on_progress, {}, [&](const idl::PlanReply& rep) {
    out.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
    pick_from_reply(rep, out);
  });
  out.request_id = c.request_id;
  out.call = c.ended.call;
  if (c.ended.call == CallStatus::cancelled && out.replied) {
    out.exit_code = 130;
  } else if (c.ended.call != CallStatus::ok) {
    out.error = std::move(c.ended.error);
    out.exit_code = exit_code_of(c.ended.call);
  }
  return out;
}

KinematicsOutcome Client::Impl::kinematics_call(idl::KinematicsRequest& req,
                                                const CallOptions& call) {
  check_call(call);
  KinClient& c = kinematics().client;
  KinematicsOutcome out;
  const int domain = participant.domain();
  Ended e =
      find_service(c, call, dds::topics::kKinematicsRequest, dds::topics::kKinematicsReply, domain);
  if (e.call == CallStatus::ok) {
    req.header().request_id(c.next_request_id());
    out.request_id = req.header().request_id();
    if (dds::CallError s = c.send(req)) {
      c.forget(out.request_id);
      e = {s.kind == dds::CallError::Kind::no_service ? CallStatus::no_service
                                                      : CallStatus::send_failed,
           s.message};
    } else {
      e = follow(
          c, out.request_id, call, millis(call.timeout_s), dds::topics::kKinematicsReply, domain,
          [&](const idl::KinematicsReply& rep) {
            kinematics_from_reply(rep, out);
            return true;
          },
          [] {}, [] { return false; });  // nothing to cancel at the service: stop waiting
    }
  }
  out.call = e.call;
  if (e.call != CallStatus::ok) {
    out.error = std::move(e.error);
    out.exit_code = exit_code_of(e.call);
  }
  return out;
}

namespace {
idl::KinematicsRequest kinematics_request(idl::KinematicsOp op, const DeltaGeometry& g) {
  idl::KinematicsRequest req;
  req.op(op);
  req.geometry(dds::to_idl(g));
  return req;
}
}  // namespace


std::optional<planning::BeltObject> Client::next_belt_object(const std::string& belt,
                                                             double timeout_s) {
  Impl::Belt& b = impl_->belt();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::microseconds(static_cast<long long>(std::max(0.0, timeout_s) * 1e6));
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    auto r = b.reader.take(std::max(left, std::chrono::milliseconds(0)));
    if (!r) return std::nullopt;
    const idl::BeltObject& o = r->data;
    if (!belt.empty() && dds::str(o.belt()) != belt) continue;
    if (!dds::bound_problem(o).empty()) continue;
    try {
      planning::BeltObject out;
      out.id = o.id();
      out.position_m = dds::finite_from_idl(o.position_m(), "position_m");
      out.velocity_m_s = dds::finite_from_idl(o.velocity_m_s(), "velocity_m_s");
      out.stamp_s = o.stamp_s();
      if (!std::isfinite(out.stamp_s) || out.velocity_m_s.z() != 0.0) continue;
      return out;
    } catch (const std::exception&) {
      continue;  // a non-finite number: skipped (documented)
    }
  }
}

KinematicsOutcome Client::ik(const DeltaGeometry& g, const std::vector<Vec3>& points_m,
                             const CallOptions& call) {
  idl::KinematicsRequest req = kinematics_request(idl::KINEMATICS_IK, g);
  for (const Vec3& p : points_m) req.inputs().push_back(dds::to_idl(p));
  return impl_->kinematics_call(req, call);
}

KinematicsOutcome Client::fk(const DeltaGeometry& g, const std::vector<Vec3>& joints_rad,
                             const CallOptions& call) {
  idl::KinematicsRequest req = kinematics_request(idl::KINEMATICS_FK, g);
  for (const Vec3& q : joints_rad) req.inputs().push_back(dds::to_idl(q));
  return impl_->kinematics_call(req, call);
}

KinematicsOutcome Client::verify(const DeltaGeometry& g, const planning::JointLimits& limits,
                                 const std::vector<Vec3>& key_points_m,
                                 const std::vector<double>& intervals_s, double dense_step_s,
                                 const CallOptions& call) {
  idl::KinematicsRequest req = kinematics_request(idl::KINEMATICS_VERIFY, g);
  req.trajectory(dds::to_idl_trajectory(key_points_m, intervals_s));
  req.limits(dds::to_idl(limits));
  req.dense_step_s(dense_step_s);
  return impl_->kinematics_call(req, call);
}

ExecuteOutcome Client::execute(const sim::ExecutionPlan& plan, const ExecuteSettings& s,
                               const CallOptions& call,
                               const std::function<void(const ExecutionUpdate&)>& on_update,
                               const std::function<void()>& on_stop_sent) {
  check_call(call, true);
  Impl::Exec& x = impl_->exec();
  ExecuteOutcome out;
  out.client_id = x.client.client_id();
  const int domain = impl_->participant.domain();
  Ended e =
      find_service(x.client, call, dds::topics::kExecRequest, dds::topics::kExecStatus, domain);
  if (e.call != CallStatus::ok) {
    out.call = e.call;
    out.error = std::move(e.error);
    out.exit_code = exit_code_of(e.call);
    return out;
  }
  idl::ExecuteRequest req =
      exec::make_request(plan, s.time_scale, s.rate_hz, s.residual_s, s.label, s.trace, s.chain_id);
  req.header().request_id(x.client.next_request_id());
  const std::uint64_t id = out.request_id = req.header().request_id();
  {
    std::lock_guard<std::mutex> lock(x.mutex);
    x.running.insert(id);
  }
  struct Untrack {
    Impl::Exec& x;
    std::uint64_t id;
    ~Untrack() {
      std::lock_guard<std::mutex> lock(x.mutex);
      x.running.erase(id);
    }
  } untrack{x, id};
  if (dds::CallError err = x.client.send(req)) {
    x.client.forget(id);
    out.call = err.kind == dds::CallError::Kind::no_service ? CallStatus::no_service
                                                            : CallStatus::send_failed;
    out.error = err.message;
    out.exit_code = 3;
    return out;
  }
  double total_s = plan.belt_pick ? plan.belt_pick->duration_s() : 0.0;
  for (double h : plan.intervals_s) total_s += h;
  // Approach + settle (at most ~10 s of motion time) + motion + residual, scaled, plus slack; a
  // chained one may wait for the queue before it (at most 4 executions).
  const double one_s = (total_s + s.residual_s + 20.0) * s.time_scale;
  const double timeout_s =
      call.timeout_s > 0 ? call.timeout_s : one_s * (s.chain_id.empty() ? 1 : 5) + 30.0;
  e = follow(
      x.client, id, call, millis(timeout_s), dds::topics::kExecStatus, domain,
      [&](const idl::ExecutionStatus& st) {
        if (exec::is_final(st.state())) {
          execute_from_status(st, out);
          return true;
        }
        if (on_update)
          on_update(
              {exec::state_name(st.state()), dds::str(st.phase()), st.progress(), st.duration_s()});
        return false;
      },
      [] {},
      [&] {
        x.send_stop(id);
        out.interrupted = true;
        if (on_stop_sent) on_stop_sent();
        return true;
      });
  out.call = e.call;
  if (e.call == CallStatus::cancelled && out.replied) {
    // the STOPPED status came within the grace: exit code from the state
  } else if (e.call != CallStatus::ok) {
    out.error = std::move(e.error);
    out.exit_code = exit_code_of(e.call);
  }
  return out;
}

int Client::stop() {
  Impl::Exec* x = impl_->exec_if_made();
  if (!x) return 0;
  std::set<std::uint64_t> running;
  {
    std::lock_guard<std::mutex> lock(x->mutex);
    running = x->running;
  }
  int sent = 0;
  for (std::uint64_t id : running) sent += x->send_stop(id) ? 1 : 0;
  return sent;
}

}  // namespace delta::client
