#include "remote_execute.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/convert.hpp"
#include "dds/exec_convert.hpp"
#include "dds/request_reply.hpp"
#include "dds/shutdown.hpp"
#include "dds/status.hpp"
#include "ExecutionPubSubTypes.h"

namespace delta::deltactl {
namespace {

using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;
using Millis = std::chrono::milliseconds;

Millis ms(double s) { return Millis(static_cast<long long>(std::ceil(s * 1000.0))); }

void take_final(ExecuteOutcome& out, const idl::ExecutionStatus& st) {
  if (const std::string why = dds::bound_problem(st); !why.empty())
    throw std::runtime_error("the executor's status: " + why);
  out.replied = true;
  out.state = exec::state_name(st.state());
  out.status = dds::status_name(st.header().status());
  out.message = st.header().message();
  out.progress = st.progress();
  out.duration_s = st.duration_s();
  out.elapsed_s = st.elapsed_s();
  out.peak_tracking_error_rad = dds::from_idl(st.peak_tracking_error_rad());
  out.residual_peak_m_s2 = st.residual_vibration_peak_m_s2();
  out.residual_rms_m_s2 = st.residual_vibration_rms_m_s2();
  out.motion_peak_m_s2 = st.motion_vibration_peak_m_s2();
  out.period_p50_s = st.setpoint_period_p50_s();
  out.period_p99_s = st.setpoint_period_p99_s();
  out.period_max_s = st.setpoint_period_max_s();
  out.setpoints = st.setpoints_sent();
  out.states = st.states_received();
  out.rows = exec::rows_from_trace(st.trace());
  switch (st.state()) {
    case idl::EXECUTION_DONE: out.exit_code = 0; break;
    case idl::EXECUTION_STOPPED: out.exit_code = out.interrupted ? 130 : 1; break;
    case idl::EXECUTION_REFUSED:
      out.exit_code = st.header().status() == idl::STATUS_INVALID_ARGUMENT ? 2 : 1;
      break;
    default: out.exit_code = 1;
  }
}

}  // namespace

ExecuteOutcome execute_remote(const sim::ExecutionPlan& plan, const ExecuteOptions& o,
                              std::ostream* progress_out) {
  dds::ShutdownSignal interrupt;  // Ctrl-C: send a stop, then wait for the STOPPED status
  ExecuteOutcome out;
  dds::Participant participant({o.domain, "deltactl-execute", dds::client_participant_profile()});
  dds::ClientOptions co;
  co.discovery_timeout = ms(o.discovery_timeout_s);
  ExecClient client(participant, "executor", dds::topics::kExecRequest, dds::topics::kExecStatus, co,
                    dds::make_client_id("deltactl"));
  dds::Writer<idl::StopRequestPubSubType> stop_writer(participant, dds::topics::kExecStop,
                                                      dds::profiles::kRequest);
  out.client_id = client.client_id();
  const auto discovery_deadline = std::chrono::steady_clock::now() + co.discovery_timeout;
  bool found = false;
  while (!(found = client.wait_for_service(Millis(100)))) {
    if (interrupt.requested() || std::chrono::steady_clock::now() >= discovery_deadline) break;
  }
  if (!found && interrupt.requested()) {
    out.error = "interrupted while looking for the executor service";
    out.exit_code = 130;
    return out;
  }
  if (!found) {
    out.error = "no executor service found within " + dds::seconds_text(co.discovery_timeout) +
                " (nothing matched " + std::string(dds::topics::kExecRequest) + " / " +
                dds::topics::kExecStatus + " on DDS domain " + std::to_string(participant.domain()) +
                "; is delta-executor running?)";
    out.exit_code = 3;
    return out;
  }
  idl::ExecuteRequest req = exec::make_request(plan, o.time_scale, o.rate_hz, o.residual_s, o.label, o.trace);
  if (dds::CallError e = client.send(req)) {
    out.error = e.message;
    out.exit_code = 3;
    return out;
  }
  const std::uint64_t id = req.header().request_id();
  double total_s = 0;
  for (double h : plan.intervals_s) total_s += h;
  // Approach + settle (at most ~10 s of motion time) + motion + residual, scaled, plus slack.
  const double timeout_s = o.timeout_s > 0 ? o.timeout_s : (total_s + o.residual_s + 20.0) * o.time_scale + 30.0;
  const auto deadline = std::chrono::steady_clock::now() + ms(timeout_s);
  std::string last_phase;
  int last_decile = -1;
  bool stop_sent = false;
  // After SIGINT/SIGTERM: wait this long for the STOPPED status, then exit 130 anyway.
  std::chrono::steady_clock::time_point stop_deadline{};
  while (std::chrono::steady_clock::now() < deadline) {
    if (interrupt.requested() && !stop_sent) {
      idl::StopRequest stop;
      dds::assign_id(stop.header().client_id(), client.client_id(), "header.client_id");
      stop.header().request_id(client.next_request_id());
      stop.target_request_id(id);
      stop_writer.write(stop);
      stop_sent = out.interrupted = true;
      stop_deadline = std::chrono::steady_clock::now() + Millis(700);
      if (progress_out) *progress_out << "interrupted: asking the executor to stop\n";
    }
    if (stop_sent && std::chrono::steady_clock::now() >= stop_deadline) {
      out.error = "interrupted: stop sent to the executor for request " + std::to_string(id) +
                  " (no STOPPED status within 0.7 s)";
      out.exit_code = 130;
      return out;
    }
    dds::CallResult<idl::ExecutionStatus> r = client.wait(id, Millis(50));
    if (!r.ok()) {
      if (r.error.kind == dds::CallError::Kind::service_lost) {
        out.error = r.error.message;
        out.exit_code = 3;
        return out;
      }
      continue;
    }
    const idl::ExecutionStatus& st = *r.reply;
    if (exec::is_final(st.state())) {
      take_final(out, st);
      return out;
    }
    const int decile = static_cast<int>(std::floor(st.progress() * 10));
    if (progress_out && (st.phase() != last_phase || decile != last_decile)) {
      *progress_out << "executor: " << exec::state_name(st.state()) << ", phase " << st.phase() << ", "
                    << static_cast<int>(std::round(st.progress() * 100)) << "% of "
                    << st.duration_s() << " s\n";
      progress_out->flush();
      last_phase = st.phase();
      last_decile = decile;
    }
  }
  client.forget(id);
  out.error = "executor service did not finish request " + std::to_string(id) + " within " +
              dds::seconds_text(ms(timeout_s)) + " (no final status on " + dds::topics::kExecStatus + ")";
  out.exit_code = 3;
  return out;
}

}  // namespace delta::deltactl
