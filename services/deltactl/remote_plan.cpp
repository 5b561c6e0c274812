// `deltactl plan` over DDS (client library): progress (bar on a terminal, plain lines otherwise),
// cancel on Ctrl-C, reply.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "planning/json.hpp"
#include "remote.hpp"
#include "remote_session.hpp"

namespace delta::deltactl {

namespace {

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
  void show(const client::PlanProgress& p) {
    if (style_ == ProgressStyle::none) return;
    const int total = std::max(1, p.iterations);
    const double frac = std::clamp(static_cast<double>(p.iteration) / total, 0.0, 1.0);
    const std::string figures = std::to_string(p.iteration) + "/" + std::to_string(total) +
                                " iterations, " + std::to_string(p.evaluations) + " evaluations, best " +
                                planning::format_double(p.best_objective) + ", " +
                                fixed(p.elapsed_s, 1) + " s";
    if (style_ == ProgressStyle::bar) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(std::lround(frac * kWidth));
      os_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
          << std::string(static_cast<std::size_t>(kWidth - filled), '-') << "] " << figures << "   "
          << std::flush;
      drawn_ = true;
    } else {
      const auto now = std::chrono::steady_clock::now();
      if (p.iteration >= total || now - last_line_ >= std::chrono::seconds(1)) {
        os_ << "progress: " << figures << "\n" << std::flush;
        last_line_ = now;
      }
    }
  }
  /// The final figures, from the reply (progress is best-effort: the last sample may be lost).
  void done(const planning::PlanResult& r) {
    if (style_ == ProgressStyle::none) return;
    if (!r.log.empty()) {
      client::PlanProgress p;
      p.iteration = r.log.back().iteration;
      p.iterations = r.log.back().iteration;
      p.evaluations = static_cast<long long>(r.evaluations);
      p.best_objective = r.log.back().best;
      p.elapsed_s = r.wall_time_ms / 1000.0;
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
  std::chrono::steady_clock::time_point last_line_ = std::chrono::steady_clock::now() - std::chrono::hours(1);
};

}  // namespace

RemotePlan remote_plan(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                       int pareto_points, const RemoteOptions& remote,
                       ProgressStyle style, std::ostream& progress_out) {
  Session session(remote.domain);  // Ctrl-C during the call cancels the plan
  ProgressView view(style, progress_out);
  RemotePlan out = session.client().plan(
      cfg, options, pareto_points, session.call(remote.timeout_s, remote.discovery_timeout_s),
      [&](const client::PlanProgress& p) { view.show(p); },
      [&] { view.note("interrupted: cancel sent to the planner, waiting for its best plan so far"); });
  if (out.replied) {
    view.done(out.result);
  } else {
    view.finish();
    if (out.call == client::CallStatus::no_service)
      out.error += "; start it with deploy/run-local.sh start, or plan with --local";
  }
  return out;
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
