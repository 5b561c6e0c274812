#include "client/convert.hpp"

#include <stdexcept>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/convert.hpp"
#include "dds/exec_convert.hpp"
#include "dds/island_convert.hpp"
#include "dds/status.hpp"

namespace delta::client {

idl::PlanRequest plan_request(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                              int pareto_points) {
  planning::TaskConfig c = cfg;
  if (options.algorithm.population > 0) c.optimizer.population = options.algorithm.population;
  optim::AlgorithmOptions a = options.algorithm;
  a.population = c.optimizer.population;
  idl::PlanRequest req;
  req.task(dds::to_idl(c, a));
  req.islands().islands(options.islands.islands);
  req.islands().migration_interval(options.islands.migration_interval);
  req.islands().max_workers(options.islands.max_workers);
  req.pareto_points(pareto_points);
  req.time_limit_s(options.time_limit_s);
  return req;
}

idl::PlanRequest pick_request(const planning::TaskConfig& cfg,
                              const planning::BeltPickRequest& pick, const std::string& stream_id) {
  planning::TaskConfig c = cfg;
  c.pick = pick.pick;
  c.pick.enabled = true;
  c.key_points.clear();
  optim::AlgorithmOptions a;
  a.population = c.optimizer.population;
  idl::PlanRequest req;
  req.task(dds::to_idl(c, a));
  req.islands().islands(1);
  req.islands().migration_interval(1);
  idl::BeltPickTask& b = req.belt();
  b.enabled(true);
  b.object_id(pick.object.id);
  b.object_position_m(dds::to_idl(pick.object.position_m));
  b.object_stamp_s(pick.object.stamp_s);
  b.object_velocity_m_s(dds::to_idl(pick.object.velocity_m_s));
  b.start_m(dds::to_idl(pick.start_m));
  b.start_time_s(pick.start_time_s);
  b.dwell_s(pick.dwell_s);
  dds::assign_id(b.stream_id(), stream_id, "stream_id");
  return req;
}

void pick_from_reply(const idl::PlanReply& rep, PickOutcome& out) {
  if (const std::string why = dds::bound_problem(rep); !why.empty())
    throw std::runtime_error("the planner's reply: " + why);
  out.replied = true;
  out.status = dds::status_name(rep.header().status());
  out.message = rep.header().message();
  out.planner_ms = rep.wall_time_ms();
  out.time_limited = rep.time_limited();
  out.exit_code = exit_code_of(rep.header().status());
  if (!rep.belt_pick().enabled()) return;  // a rejection: no plan
  planning::BeltPickPlan& p = out.plan;
  p = dds::belt_pick_from_idl(rep.belt_pick());
  const idl::BeltPickMetrics& m = rep.belt_metrics();
  p.approach_metrics = dds::from_idl(m.approach());
  p.dwell_metrics = dds::from_idl(m.dwell());
  p.lift_metrics = dds::from_idl(m.lift());
  p.feasible = rep.feasible();
  p.optimized = m.optimized();
  p.warm_started = m.warm_started();
  p.objective_value = rep.objective_value();
  p.evaluations = rep.evaluations();
  out.warm_shapes = m.warm_shapes();
}

int exit_code_of(idl::Status status) {
  switch (status) {
    case idl::STATUS_OK:
      return 0;
    case idl::STATUS_INVALID_ARGUMENT:
      return 2;
    case idl::STATUS_CANCELLED:
      return 130;
    case idl::STATUS_TIMEOUT:
    case idl::STATUS_UNAVAILABLE:
      return 3;
    default:
      return 1;
  }
}

void plan_from_reply(const idl::PlanReply& rep, PlanOutcome& out) {
  if (const std::string why = dds::bound_problem(rep); !why.empty())
    throw std::runtime_error("the planner's reply: " + why);
  out.replied = true;
  out.status = dds::status_name(rep.header().status());
  out.message = rep.header().message();
  planning::PlanResult& r = out.result;
  const bool has_plan = dds::plan_status_from_idl(rep.header().status(), r.status);
  r.message = out.message;
  r.algorithm = rep.algorithm();
  r.seed = rep.seed();
  r.objective = rep.objective();
  r.feasible = rep.feasible();
  r.objective_value = rep.objective_value();
  r.metrics = dds::from_idl(rep.metrics());
  r.intervals_s = rep.trajectory().intervals_s();
  r.key_points_m.clear();
  for (const auto& p : rep.trajectory().key_points_m()) r.key_points_m.push_back(dds::from_idl(p));
  if (!has_plan) r.key_points_m.clear();  // a rejection (invalid_argument, busy, ...): no plan
  r.decision = Eigen::Map<const Eigen::VectorXd>(rep.decision().data(),
                                                 static_cast<Eigen::Index>(rep.decision().size()));
  r.baseline.intervals_s = rep.baseline_intervals_s();
  r.baseline.metrics = dds::from_idl(rep.baseline_metrics());
  r.log.clear();
  for (const auto& l : rep.log()) r.log.push_back(dds::from_idl(l));
  r.evaluations = rep.evaluations();
  r.wall_time_ms = rep.wall_time_ms();
  r.cancelled = rep.cancelled() || rep.time_limited();
  out.time_limited = rep.time_limited();
  const idl::Verification& v = rep.verification();
  out.verified = v.performed();
  out.verification_feasible = v.feasible();
  out.verification_status = dds::status_name(v.status());
  out.verification_message = v.message();
  out.verification_samples = v.samples();
  out.islands = rep.islands();
  out.workers_used = rep.workers_used();
  r.islands = rep.islands();  // plan_json prints islands, workers_used and faults
  r.workers_used = rep.workers_used();
  r.faults.clear();
  for (const auto& f : rep.faults()) r.faults.push_back(dds::from_idl(f));
  out.faults.clear();
  for (const auto& f : rep.faults())
    out.faults.push_back(
        {dds::str(f.worker_id()), dds::str(f.kind()), dds::str(f.action()), f.island(), f.epoch()});
  out.pareto.clear();
  for (const auto& p : rep.pareto()) {
    planning::ParetoPoint q;
    q.objective_value = p.objective_value();
    q.metrics = dds::from_idl(p.metrics());
    q.duration_s = q.metrics.duration_s;
    q.jerk_rms_sum = q.metrics.jerk_rms_sum;
    q.intervals_s = p.trajectory().intervals_s();
    for (const auto& k : p.trajectory().key_points_m()) q.key_points_m.push_back(dds::from_idl(k));
    out.pareto.push_back(std::move(q));
  }
  out.pareto_chosen = rep.pareto_chosen();
  out.exit_code = exit_code_of(rep.header().status());
  if (out.exit_code == 0 && v.performed() && !v.feasible()) out.exit_code = 1;
}

void kinematics_from_reply(const idl::KinematicsReply& rep, KinematicsOutcome& out) {
  if (const std::string why = dds::bound_problem(rep); !why.empty())
    throw std::runtime_error("the kinematics service's reply: " + why);
  out.replied = true;
  out.status = dds::status_name(rep.header().status());
  out.message = rep.header().message();
  out.points.clear();
  for (const auto& p : rep.results()) {
    out.points.push_back(
        {p.status() == idl::STATUS_OK, dds::from_idl(p.value()), dds::str(p.message())});
  }
  out.metrics = dds::from_idl(rep.metrics());
  out.feasible = rep.feasible();
  out.samples = rep.samples();
  out.exit_code = exit_code_of(rep.header().status());
}

void execute_from_status(const idl::ExecutionStatus& st, ExecuteOutcome& out) {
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
  out.tracking_samples = st.tracking_samples();
  out.tracking_error_p50_m = st.tracking_error_p50_m();
  out.tracking_error_max_m = st.tracking_error_max_m();
  out.chain_continued = st.chain_continued();
  out.rows = exec::rows_from_trace(st.trace());
  switch (st.state()) {
    case idl::EXECUTION_DONE:
      out.exit_code = 0;
      break;
    case idl::EXECUTION_STOPPED:
      out.exit_code = out.interrupted ? 130 : 1;
      break;
    case idl::EXECUTION_REFUSED:
      out.exit_code = st.header().status() == idl::STATUS_INVALID_ARGUMENT ? 2 : 1;
      break;
    default:
      out.exit_code = 1;
  }
}

PlanProgress progress_from_idl(const idl::PlanProgress& p) {
  PlanProgress q;
  q.iteration = static_cast<int>(p.iteration());
  q.iterations = static_cast<int>(p.iterations());
  q.evaluations = static_cast<long long>(p.evaluations());
  q.best_objective = p.best_objective();
  q.elapsed_s = p.elapsed_s();
  return q;
}

}  // namespace delta::client
