#include "convert.hpp"

#include <cmath>

#include "dds/bounded.hpp"
#include "dds/island_convert.hpp"
#include "planning/fields.hpp"

namespace delta::planner_service {

using planning::ConfigError;

PlanJob job_from_request(const idl::PlanRequest& req) {
  PlanJob job;
  dds::TaskValue task = dds::task_from_idl(req.task(), "task");
  job.config = std::move(task.config);
  job.options.algorithm = task.algorithm;
  job.options.algorithm.population = job.config.optimizer.population;

  planning::FieldNaming naming;
  naming.spelling = planning::Spelling::idl;
  planning::check_field(planning::field_spec("time_limit_s"), req.time_limit_s(), naming);
  job.options.time_limit_s = req.time_limit_s();
  if (req.pareto_points() != 0)  // 0 = one plan
    planning::check_field(planning::field_spec("pareto_points"),
                          static_cast<std::int64_t>(req.pareto_points()), naming);
  job.pareto_points = req.pareto_points();

  // Island model: the same rules as planning::plan (K in [1, population], E >= 1, W >= 0).
  const idl::IslandSettings& is = req.islands();
  job.options.islands = {is.islands(), is.migration_interval(), is.max_workers()};
  planning::check_island_options(job.options.islands, job.config.optimizer.population, naming);
  return job;
}

idl::PlanReply reply_from_result(const planning::PlanResult& r,
                                 const optim::IslandSettings& islands) {
  idl::PlanReply rep;
  // The in-process plan's status: "limits_violated" for an answer that fails a limit,
  // "infeasible" for an objective.max_duration_s below the shortest feasible duration.
  rep.header().status(dds::to_idl(r.status));
  dds::assign_text(rep.header().message(), r.message);
  dds::assign_id(rep.algorithm(), r.algorithm, "algorithm");
  rep.seed(r.seed);
  dds::assign_id(rep.objective(), r.objective, "objective");
  rep.feasible(r.feasible);
  rep.objective_value(r.objective_value);
  rep.metrics(dds::to_idl(r.metrics));
  rep.trajectory(dds::to_idl_trajectory(r.key_points_m, r.intervals_s));
  rep.decision().assign(r.decision.data(), r.decision.data() + r.decision.size());
  rep.baseline_intervals_s(r.baseline.intervals_s);
  rep.baseline_metrics(dds::to_idl(r.baseline.metrics));
  for (const auto& l : r.log) rep.log().push_back(dds::to_idl(l));
  rep.evaluations(r.evaluations);
  rep.wall_time_ms(r.wall_time_ms);
  rep.cancelled(false);
  rep.time_limited(false);
  rep.islands(islands.islands);
  rep.workers_used(r.workers_used);
  for (const optim::IslandFault& f : r.faults) rep.faults().push_back(dds::to_idl(f));
  rep.pareto_chosen(-1);
  return rep;
}

void add_pareto(idl::PlanReply& rep, const planning::ParetoResult& pr) {
  for (const planning::ParetoPoint& p : pr.points) {
    idl::ParetoPointRecord rec;
    rec.objective_value(p.objective_value);
    rec.metrics(dds::to_idl(p.metrics));
    rec.trajectory(dds::to_idl_trajectory(p.key_points_m, p.intervals_s));
    rep.pareto().push_back(rec);
  }
  rep.pareto_chosen(pr.chosen);
}

idl::KinematicsRequest verify_request(const planning::TaskConfig& cfg, const planning::PlanResult& r) {
  idl::KinematicsRequest req;
  req.op(idl::KINEMATICS_VERIFY);
  req.geometry(dds::to_idl(cfg.geometry));
  req.trajectory(dds::to_idl_trajectory(r.key_points_m, r.intervals_s));
  req.limits(dds::to_idl(cfg.limits));
  req.dense_step_s(cfg.sampling.dense_step_s);
  req.path(dds::to_idl(cfg.pick));
  return req;
}

idl::Verification verification_from_reply(const idl::KinematicsReply& rep) {
  idl::Verification v;
  v.performed(true);
  v.status(rep.header().status());
  v.message(rep.header().message());
  v.feasible(rep.feasible());
  v.metrics(rep.metrics());
  v.samples(rep.samples());
  return v;
}

}  // namespace delta::planner_service
