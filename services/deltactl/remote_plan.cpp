// `deltactl plan` over DDS: request, progress (bar on a terminal, plain lines otherwise), cancel
// on Ctrl-C, reply.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <ostream>

#include "dds/bounded.hpp"
#include "dds/request_reply.hpp"
#include "dds/shutdown.hpp"
#include "planning/json.hpp"
#include "PlanPubSubTypes.h"
#include "remote.hpp"
#include "remote_convert.hpp"

namespace delta::deltactl {

namespace {

using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;
using Millis = std::chrono::milliseconds;

Millis millis(double seconds) { return Millis(static_cast<long>(std::ceil(seconds * 1000.0))); }

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Draws progress: one carriage-returned bar on a terminal, or a plain line at most once a second
/// (and at the end) otherwise.
class ProgressView {
 public:
  ProgressView(ProgressStyle style, std::ostream& os) : os_(os) {
    style_ = style == ProgressStyle::automatic ? (isatty(STDERR_FILENO) ? ProgressStyle::bar : ProgressStyle::lines)
                                               : style;
  }
  void show(const idl::PlanProgress& p) {
    if (style_ == ProgressStyle::none) return;
    const int total = std::max(1, static_cast<int>(p.iterations()));
    const double frac = std::clamp(static_cast<double>(p.iteration()) / total, 0.0, 1.0);
    const std::string figures = std::to_string(p.iteration()) + "/" + std::to_string(total) +
                                " iterations, " + std::to_string(p.evaluations()) + " evaluations, best " +
                                planning::format_double(p.best_objective()) + ", " +
                                fixed(p.elapsed_s(), 1) + " s";
    if (style_ == ProgressStyle::bar) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(std::lround(frac * kWidth));
      os_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
          << std::string(static_cast<std::size_t>(kWidth - filled), '-') << "] " << figures << "   "
          << std::flush;
      drawn_ = true;
    } else {
      const auto now = dds::Clock::now();
      if (p.iteration() >= total || now - last_line_ >= std::chrono::seconds(1)) {
        os_ << "progress: " << figures << "\n" << std::flush;
        last_line_ = now;
      }
    }
  }
  /// The final figures, from the reply (progress is best-effort: the last sample may be lost).
  void done(const planning::PlanResult& r) {
    if (style_ == ProgressStyle::none) return;
    if (!r.log.empty()) {
      idl::PlanProgress p;
      p.iteration(r.log.back().iteration);
      p.iterations(r.log.back().iteration);
      p.evaluations(r.evaluations);
      p.best_objective(r.log.back().best);
      p.elapsed_s(r.wall_time_ms / 1000.0);
      show(p);
    }
    finish();
  }
  void note(const std::string& text) {
    if (style_ == ProgressStyle::none) return;
    finish();
    os_ << text << "\n" << std::flush;
  }
  void finish() {
    if (drawn_) os_ << "\n" << std::flush;
    drawn_ = false;
  }

 private:
  std::ostream& os_;
  ProgressStyle style_;
  bool drawn_ = false;
  dds::Clock::time_point last_line_ = dds::Clock::now() - std::chrono::hours(1);
};

}  // namespace

RemotePlan remote_plan(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                       int pareto_points, const RemoteOptions& remote,
                       ProgressStyle style, std::ostream& progress_out) {
  RemotePlan out;
  idl::PlanRequest req = plan_request(cfg, options, pareto_points);
  dds::ShutdownSignal interrupt;  // Ctrl-C during the call cancels the plan
  dds::Participant participant({remote.domain, "deltactl", dds::client_participant_profile()});
  dds::ClientOptions co;
  co.discovery_timeout = millis(remote.discovery_timeout_s);
  co.request_profile = dds::profiles::kRequestFast;  // a small sample: written synchronously
  PlanClient client(participant, "planner", dds::topics::kPlanRequest, dds::topics::kPlanReply, co,
                    dds::make_client_id("deltactl"));
  out.client_id = client.client_id();
  dds::assign_id(req.header().client_id(), client.client_id(), "header.client_id");
  req.header().request_id(client.next_request_id());
  const std::uint64_t id = req.header().request_id();

  std::mutex progress_mutex;
  std::optional<idl::PlanProgress> latest;
  dds::Reader<idl::PlanProgressPubSubType> progress(
      participant, dds::topics::kPlanProgress, dds::profiles::kStream, dds::ReaderOptions{},
      [&](dds::Received<idl::PlanProgress>&& r) {
        if (r.data.header().client_id() != out.client_id || r.data.header().request_id() != id) return;
        std::lock_guard<std::mutex> lock(progress_mutex);
        latest = std::move(r.data);
      });
  dds::Writer<idl::CancelRequestPubSubType> cancel(participant, dds::topics::kPlanCancel,
                                                   dds::profiles::kRequest);
  ProgressView view(style, progress_out);

  const auto discovery_deadline = dds::Clock::now() + co.discovery_timeout;
  while (!client.wait_for_service(Millis(100))) {
    if (interrupt.requested()) {
      out.error = "interrupted while looking for the planner service";
      out.exit_code = 130;
      return out;
    }
    if (dds::Clock::now() < discovery_deadline) continue;
    out.error = "no planner service found within " + dds::seconds_text(co.discovery_timeout) +
                " on DDS domain " + std::to_string(participant.domain()) +
                " (nothing matched " + std::string(dds::topics::kPlanRequest) +
                "; start it with deploy/run-local.sh start, or plan with --local)";
    out.exit_code = 3;
    return out;
  }
  if (dds::CallError e = client.send(req)) {
    out.error = e.message;
    out.exit_code = 3;
    return out;
  }
  const auto deadline = dds::Clock::now() + millis(remote.timeout_s);
  bool cancel_sent = false;
  // After SIGINT/SIGTERM: wait this long for the cancelled reply (best plan so far), then exit 130.
  dds::Clock::time_point cancel_deadline{};
  for (;;) {
    auto r = client.wait(id, Millis(50));
    if (r.ok()) {
      plan_from_reply(*r.reply, out);
      view.done(out.result);
      if (cancel_sent) out.exit_code = 130;
      return out;
    }
    if (cancel_sent && dds::Clock::now() >= cancel_deadline) {
      view.finish();
      out.error = "interrupted: request " + std::to_string(id) +
                  " cancelled at the planner (no cancelled reply within 0.7 s)";
      out.exit_code = 130;
      return out;
    }
    if (r.error.kind != dds::CallError::Kind::timeout) {
      view.finish();
      out.error = r.error.message;
      out.exit_code = 3;
      return out;
    }
    if (dds::Clock::now() >= deadline) {
      view.finish();
      out.error = "planner service did not answer request " + std::to_string(id) + " within " +
                  dds::seconds_text(millis(remote.timeout_s)) + " (DDS domain " +
                  std::to_string(participant.domain()) + ")";
      out.exit_code = 3;
      return out;
    }
    if (interrupt.requested() && !cancel_sent) {
      idl::CancelRequest c;
      dds::assign_id(c.header().client_id(), client.client_id(), "header.client_id");
      c.header().request_id(client.next_request_id());
      c.target_request_id(id);
      cancel.write(c);
      cancel_sent = true;
      cancel_deadline = dds::Clock::now() + Millis(700);
      view.note("interrupted: cancel sent to the planner, waiting for its best plan so far");
    }
    std::optional<idl::PlanProgress> p;
    {
      std::lock_guard<std::mutex> lock(progress_mutex);
      p.swap(latest);
    }
    if (p) view.show(*p);
  }
}

std::string with_remote_members(const std::string& plan_json, const RemotePlan& p) {
  planning::JsonWriter w;
  w.begin_object().member("transport", "dds").member("client_id", p.client_id);
  w.key("verification")
      .begin_object()
      .member("performed", p.verified)
      .member("feasible", p.verification_feasible)
      .member("status", p.verification_status)
      .member("message", p.verification_message)
      .member("samples", static_cast<std::int64_t>(p.verification_samples))
      .end_object();
  // islands, workers_used and faults are plan_json's (PlanResult carries them).
  w.member("time_limited", p.time_limited).end_object();
  // Splice: {plan members} + {remote members} -> one object.
  std::string base = plan_json;
  while (!base.empty() && (base.back() == '\n' || base.back() == ' ')) base.pop_back();
  const std::string extra = w.str();
  if (base.size() < 2 || base.back() != '}') return base;  // not an object: leave it alone
  base.pop_back();
  const bool empty = base.find_last_not_of(" \n\t") == base.find('{');
  return base + (empty ? "" : ",") + extra.substr(1);
}

}  // namespace delta::deltactl
