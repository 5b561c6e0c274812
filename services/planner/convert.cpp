#include "convert.hpp"

#include <cmath>

#include "dds/bounded.hpp"
#include "dds/island_convert.hpp"
#include "planning/fields.hpp"

namespace delta::planner_service {

using planning::ConfigError;

namespace {

// A belt pick's job: task.pick enabled (its place, heights, tolerances), one plan, no islands.
void belt_job(const idl::PlanRequest& req, PlanJob& job) {
  if (!job.config.pick.enabled)
    throw ConfigError("task.pick.enabled", "false",
                      "true with belt.enabled (the place, the heights and the tolerances)");
  if (req.pareto_points() != 0)
    throw ConfigError("pareto_points", std::to_string(req.pareto_points()),
                      "0 with belt.enabled (one pick)");
  if (job.options.islands.islands != 1)
    throw ConfigError("islands.islands", std::to_string(job.options.islands.islands),
                      "1 with belt.enabled (a pick is planned in-process)");
  if (const std::string why = dds::id_problem(req.belt().stream_id(), "belt.stream_id");
      !why.empty())
    throw ConfigError("belt.stream_id", std::to_string(req.belt().stream_id().size()) +
                                            " characters",
                      "fewer than " + std::to_string(idl::MAX_ID) + " characters");
  job.belt = true;
  job.belt_request = belt_from_idl(req.belt(), job.config.pick, job.config.geometry);
  job.stream_id = dds::str(req.belt().stream_id());
}

}  // namespace

planning::BeltPickRequest belt_from_idl(const idl::BeltPickTask& b,
                                        const planning::PickRequest& pick,
                                        const DeltaGeometry& g) {
  planning::BeltPickRequest r;
  r.pick = pick;
  r.object.id = b.object_id();
  r.object.position_m = dds::finite_from_idl(b.object_position_m(), "belt.object_position_m");
  r.object.stamp_s = b.object_stamp_s();
  r.object.velocity_m_s =
      dds::finite_from_idl(b.object_velocity_m_s(), "belt.object_velocity_m_s");
  r.start_m = dds::finite_from_idl(b.start_m(), "belt.start_m");
  r.start_time_s = b.start_time_s();
  r.dwell_s = b.dwell_s();
  planning::FieldNaming naming;
  naming.spelling = planning::Spelling::idl;
  try {
    planning::validate_belt_pick(g, r);
  } catch (const ConfigError& e) {
    throw planning::respelled(e, naming);
  }
  return r;
}

idl::PlanReply reply_from_belt_pick(const planning::BeltPickPlan& p, int warm_shapes,
                                    const planning::TaskConfig& cfg) {
  idl::PlanReply rep;
  rep.header().status(p.feasible ? idl::STATUS_OK : idl::STATUS_LIMITS_VIOLATED);
  dds::assign_text(rep.header().message(),
                   std::string(p.feasible ? "belt pick planned" : "belt pick FAILS the dense check") +
                       (p.warm_started  ? " (warm start from " + std::to_string(warm_shapes) +
                                                 " shapes of the stream)"
                        : warm_shapes > 0 ? " (cold: the stream's shapes did not give a plan that "
                                            "passes the dense check)"
                                          : " (cold)"));
  dds::assign_id(rep.algorithm(), cfg.optimizer.algorithm, "algorithm");
  rep.seed(cfg.optimizer.seed);
  dds::assign_id(rep.objective(), planning::to_string(cfg.objective.mode), "objective");
  rep.feasible(p.feasible);
  rep.objective_value(p.objective_value);
  rep.evaluations(p.evaluations);
  rep.islands(1);
  rep.pareto_chosen(-1);
  rep.belt_pick(dds::to_idl(p));
  idl::BeltPickMetrics& m = rep.belt_metrics();
  m.touch_time_s(p.touch_time_s());
  m.duration_s(p.duration_s());
  m.approach(dds::to_idl(p.approach_metrics));
  m.dwell(dds::to_idl(p.dwell_metrics));
  m.lift(dds::to_idl(p.lift_metrics));
  m.optimized(p.optimized);
  m.warm_started(p.warm_started);
  m.warm_shapes(warm_shapes);
  idl::Verification v;
  v.performed(false);
  v.status(idl::STATUS_OK);
  dds::assign_text(v.message(), "a belt pick is checked by the planner's dense check only");
  rep.verification(v);
  return rep;
}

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
  if (req.belt().enabled()) belt_job(req, job);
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
