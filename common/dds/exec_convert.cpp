#include "dds/exec_convert.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dds/bounded.hpp"
#include "dds/convert.hpp"
#include "planning/config.hpp"

namespace delta::exec {
namespace {

using planning::ConfigError;

double ranged(double v, double lo, double hi, const char* field, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw ConfigError(field, dds::number_text(v),
                      "0 (default) or a number in [" + dds::number_text(lo) + ", " +
                          dds::number_text(hi) + "] " + unit);
  return v;
}

std::string chain_id_from_idl(const idl::ExecuteRequest& req) {
  if (const std::string why = dds::id_problem(req.chain_id(), "chain_id"); !why.empty())
    throw ConfigError("chain_id", std::to_string(req.chain_id().size()) + " characters",
                      "fewer than " + std::to_string(idl::MAX_ID) + " characters");
  const std::string id = dds::str(req.chain_id());
  for (const char c : id)
    if (c <= ' ' || c > '~')
      throw ConfigError("chain_id", "'" + dds::shorten(id, 64) + "'",
                        "printable ASCII characters without spaces");
  return id;
}

// The plan: the trajectory, or a belt pick's plan (then the trajectory stays empty).
void plan_from_idl(const idl::ExecuteRequest& req, DecodedRequest& d) {
  if (req.belt_pick().enabled()) {
    const std::size_t n = req.trajectory().key_points_m().size();
    if (n > 0 || !req.trajectory().intervals_s().empty())
      throw ConfigError("trajectory", std::to_string(n) + " key points",
                        "empty when belt_pick.enabled (the pick plan is executed instead)");
    d.plan.belt_pick = dds::belt_pick_from_idl(req.belt_pick(), "belt_pick");
    return;
  }
  const dds::TrajectoryValue t = dds::trajectory_from_idl(req.trajectory(), "trajectory");
  d.plan.key_points_m = t.key_points_m;
  d.plan.intervals_s = t.intervals_s;
}

}  // namespace

DecodedRequest decode_request(const idl::ExecuteRequest& req) {
  DecodedRequest d;
  d.plan.geometry = dds::geometry_from_idl(req.geometry(), "geometry");
  d.plan.limits = dds::limits_from_idl(req.limits(), "limits");
  if (!req.samples().empty())
    throw ConfigError("samples", std::to_string(req.samples().size()) + " samples",
                      "empty: the executor samples the trajectory itself from "
                      "trajectory.key_points_m and trajectory.intervals_s");
  plan_from_idl(req, d);
  d.plan.path = dds::pick_from_idl(req.path(), d.plan.geometry, "path");
  if (d.plan.belt_pick && d.plan.path.enabled)
    throw ConfigError(
        "path.enabled", "true",
        "false with belt_pick.enabled (a belt pick's corridor is its planner's check)");
  d.chain_id = chain_id_from_idl(req);
  const double rate = req.control_rate_hz() == 0.0 ? 1000.0
                                                   : ranged(req.control_rate_hz(), kMinRateHz,
                                                            kMaxRateHz, "control_rate_hz", "Hz");
  d.options.period_s = 1.0 / rate;
  d.time_scale = req.time_scale() == 0.0
                     ? 1.0
                     : ranged(req.time_scale(), kMinTimeScale, kMaxTimeScale, "time_scale", "");
  d.options.residual_window_s = req.settle_time_s() == 0.0
                                    ? kDefaultResidualWindowS
                                    : ranged(req.settle_time_s(), 0.0, 10.0, "settle_time_s", "s");
  d.record_trace = req.record_trace();
  d.label = req.label();
  if (d.label.size() > 256)
    throw ConfigError("label", std::to_string(d.label.size()) + " characters", "at most 256");
  return d;
}

idl::ExecuteRequest make_request(const sim::ExecutionPlan& plan, double time_scale, double rate_hz,
                                 double residual_window_s, const std::string& label,
                                 bool record_trace, const std::string& chain_id) {
  idl::ExecuteRequest r;
  r.geometry(dds::to_idl(plan.geometry));
  r.limits(dds::to_idl(plan.limits));
  r.path(dds::to_idl(plan.path));
  if (plan.belt_pick)
    r.belt_pick(dds::to_idl(*plan.belt_pick));
  else
    r.trajectory(dds::to_idl_trajectory(plan.key_points_m, plan.intervals_s));
  dds::assign_id(r.chain_id(), chain_id, "chain_id");
  r.control_rate_hz(rate_hz);
  r.time_scale(time_scale);
  r.settle_time_s(residual_window_s);
  dds::assign_text(r.label(), label);
  r.record_trace(record_trace);
  return r;
}

void fill_metrics(idl::ExecutionStatus& st, const sim::ExecutionMetrics& m) {
  st.setpoints_sent(static_cast<unsigned long long>(m.setpoints));
  st.states_received(static_cast<unsigned long long>(m.states_received));
  st.peak_tracking_error_rad(dds::to_idl(m.peak_tracking_error_rad));
  st.residual_vibration_peak_m_s2(m.residual_peak_m_s2);
  st.residual_vibration_rms_m_s2(m.residual_rms_m_s2);
  st.motion_vibration_peak_m_s2(m.motion_peak_vibration_m_s2);
  st.tracking_samples(static_cast<unsigned long long>(m.tracking_samples));
  st.tracking_error_p50_m(m.tracking_error_p50_m);
  st.tracking_error_max_m(m.tracking_error_max_m);
  st.chain_continued(m.chain_continued);
}

idl::ExecutionSample to_idl(const sim::ExecutionRow& r) {
  idl::ExecutionSample s;
  s.t_s(r.t_s);
  s.q_cmd_rad(dds::to_idl(r.q_cmd_rad));
  s.q_rad(dds::to_idl(r.q_rad));
  s.vib_acc_m_s2(dds::to_idl(r.vib_m_s2));
  dds::assign_id(s.phase(), sim::to_string(r.phase), "phase");
  return s;
}

std::vector<idl::ExecutionSample> trace_to_idl(const std::vector<sim::ExecutionRow>& rows,
                                               std::size_t bound, std::size_t& every) {
  const std::size_t n = rows.size();
  every = n <= bound || bound < 2 ? 1 : (n + bound - 2) / (bound - 1);
  std::vector<idl::ExecutionSample> trace;
  trace.reserve(std::min(n, bound));
  for (std::size_t i = 0; i < n && trace.size() < bound; ++i)
    if (i % every == 0 || i + 1 == n) trace.push_back(to_idl(rows[i]));
  return trace;
}

sim::ExecutionRow from_idl(const idl::ExecutionSample& s) {
  sim::ExecutionRow r;
  r.t_s = s.t_s();
  r.q_cmd_rad = dds::from_idl(s.q_cmd_rad());
  r.q_rad = dds::from_idl(s.q_rad());
  r.err_rad = r.q_cmd_rad - r.q_rad;
  r.vib_m_s2 = dds::from_idl(s.vib_acc_m_s2());
  if (s.phase() == "motion")
    r.phase = sim::Phase::motion;
  else if (s.phase() == "residual")
    r.phase = sim::Phase::residual;
  else if (s.phase() == "stop")
    r.phase = sim::Phase::stopping;
  else
    throw std::invalid_argument("trace phase '" + dds::str(s.phase()) +
                                "': expected motion, stop or residual");
  return r;
}

std::vector<sim::ExecutionRow> rows_from_trace(const std::vector<idl::ExecutionSample>& trace) {
  std::vector<sim::ExecutionRow> rows;
  rows.reserve(trace.size());
  for (const auto& s : trace) rows.push_back(from_idl(s));
  return rows;
}

const char* state_name(idl::ExecutionState s) {
  switch (s) {
    case idl::EXECUTION_ACCEPTED:
      return "accepted";
    case idl::EXECUTION_REFUSED:
      return "refused";
    case idl::EXECUTION_RUNNING:
      return "running";
    case idl::EXECUTION_SETTLING:
      return "settling";
    case idl::EXECUTION_DONE:
      return "done";
    case idl::EXECUTION_STOPPED:
      return "stopped";
    case idl::EXECUTION_FAILED:
      return "failed";
  }
  return "?";
}

bool is_final(idl::ExecutionState s) {
  return s == idl::EXECUTION_REFUSED || s == idl::EXECUTION_DONE || s == idl::EXECUTION_STOPPED ||
         s == idl::EXECUTION_FAILED;
}

}  // namespace delta::exec
