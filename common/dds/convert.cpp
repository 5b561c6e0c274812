#include "dds/convert.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "dds/bounded.hpp"
#include "planning/fields.hpp"
#include "planning/pick.hpp"

namespace delta::dds {

idl::Status to_idl(planning::PlanStatus s) {
  switch (s) {
    case planning::PlanStatus::ok:
      return idl::STATUS_OK;
    case planning::PlanStatus::limits_violated:
      return idl::STATUS_LIMITS_VIOLATED;
    case planning::PlanStatus::infeasible:
      return idl::STATUS_INFEASIBLE;
    case planning::PlanStatus::unreachable:
      return idl::STATUS_UNREACHABLE;
    case planning::PlanStatus::cancelled:
      return idl::STATUS_CANCELLED;
  }
  return idl::STATUS_INTERNAL_ERROR;  // not reached
}

bool plan_status_from_idl(idl::Status s, planning::PlanStatus& out) {
  for (planning::PlanStatus p :
       {planning::PlanStatus::ok, planning::PlanStatus::limits_violated,
        planning::PlanStatus::infeasible, planning::PlanStatus::unreachable,
        planning::PlanStatus::cancelled})
    if (to_idl(p) == s) {
      out = p;
      return true;
    }
  return false;
}

using planning::ConfigError;

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

double require_finite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw ConfigError(field, number_text(v), "a finite number");
  return v;
}
double require_positive(double v, const std::string& field, const std::string& unit) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw ConfigError(field, number_text(v), "a finite number > 0 " + unit);
  }
  return v;
}
std::string idx(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

}  // namespace

idl::Vector3 to_idl(const Vec3& v) {
  idl::Vector3 r;
  r.x(v.x());
  r.y(v.y());
  r.z(v.z());
  return r;
}
Vec3 from_idl(const idl::Vector3& v) { return Vec3(v.x(), v.y(), v.z()); }
Vec3 finite_from_idl(const idl::Vector3& v, const std::string& field) {
  require_finite(v.x(), field + ".x");
  require_finite(v.y(), field + ".y");
  require_finite(v.z(), field + ".z");
  return from_idl(v);
}

idl::Geometry to_idl(const DeltaGeometry& g) {
  idl::Geometry r;
  r.base_radius_m(g.base_radius());
  r.platform_radius_m(g.platform_radius());
  r.upper_arm_m(g.upper_arm());
  r.lower_arm_m(g.lower_arm());
  return r;
}

DeltaGeometry geometry_from_idl(const idl::Geometry& g, const std::string& field) {
  require_positive(g.base_radius_m(), field + ".base_radius_m", "[m]");
  require_positive(g.platform_radius_m(), field + ".platform_radius_m", "[m]");
  require_positive(g.upper_arm_m(), field + ".upper_arm_m", "[m]");
  require_positive(g.lower_arm_m(), field + ".lower_arm_m", "[m]");
  if (!(g.platform_radius_m() < g.base_radius_m())) {
    throw ConfigError(field + ".platform_radius_m", number_text(g.platform_radius_m()),
                      "less than base_radius_m = " + number_text(g.base_radius_m()));
  }
  return DeltaGeometry(g.base_radius_m(), g.platform_radius_m(), g.upper_arm_m(), g.lower_arm_m());
}

idl::JointLimits to_idl(const planning::JointLimits& l) {
  idl::JointLimits r;
  r.velocity_rad_s(to_idl(l.velocity_rad_s));
  r.acceleration_rad_s2(to_idl(l.acceleration_rad_s2));
  r.jerk_rad_s3(to_idl(l.jerk_rad_s3));
  return r;
}

planning::JointLimits limits_from_idl(const idl::JointLimits& l, const std::string& field) {
  auto positive3 = [&](const idl::Vector3& v, const std::string& f, const std::string& unit) {
    require_positive(v.x(), f + ".x", unit);
    require_positive(v.y(), f + ".y", unit);
    require_positive(v.z(), f + ".z", unit);
    return from_idl(v);
  };
  planning::JointLimits r;
  r.velocity_rad_s = positive3(l.velocity_rad_s(), field + ".velocity_rad_s", "[rad/s]");
  r.acceleration_rad_s2 = positive3(l.acceleration_rad_s2(), field + ".acceleration_rad_s2", "[rad/s^2]");
  r.jerk_rad_s3 = positive3(l.jerk_rad_s3(), field + ".jerk_rad_s3", "[rad/s^3]");
  return r;
}

idl::TrajectoryMetrics to_idl(const planning::TrajectoryMetrics& m) {
  idl::TrajectoryMetrics r;
  r.reachable(m.reachable);
  r.duration_s(m.duration_s);
  r.jerk_rms_sum(m.jerk_rms_sum);
  r.peak_velocity(to_idl(m.peak_velocity));
  r.peak_acceleration(to_idl(m.peak_acceleration));
  r.peak_jerk(to_idl(m.peak_jerk));
  r.violation(m.violation);
  return r;
}

planning::TrajectoryMetrics from_idl(const idl::TrajectoryMetrics& m) {
  planning::TrajectoryMetrics r;
  r.reachable = m.reachable();
  r.duration_s = m.duration_s();
  r.jerk_rms_sum = m.jerk_rms_sum();
  r.peak_velocity = from_idl(m.peak_velocity());
  r.peak_acceleration = from_idl(m.peak_acceleration());
  r.peak_jerk = from_idl(m.peak_jerk());
  r.violation = m.violation();
  return r;
}

idl::Trajectory to_idl_trajectory(const std::vector<Vec3>& key_points_m,
                                  const std::vector<double>& intervals_s) {
  idl::Trajectory t;
  for (const Vec3& p : key_points_m) t.key_points_m().push_back(to_idl(p));
  t.intervals_s(intervals_s);
  return t;
}

TrajectoryValue trajectory_from_idl(const idl::Trajectory& t, const std::string& field) {
  const std::size_t n = t.key_points_m().size();
  if (n < 3 || n > kMaxKeyPoints) {
    throw ConfigError(field + ".key_points_m", std::to_string(n) + " points",
                      "3 to " + std::to_string(kMaxKeyPoints) + " key points");
  }
  if (t.intervals_s().size() != n - 1) {
    throw ConfigError(field + ".intervals_s", std::to_string(t.intervals_s().size()) + " intervals",
                      std::to_string(n - 1) + " intervals (one per span between " +
                          std::to_string(n) + " key points)");
  }
  TrajectoryValue r;
  for (std::size_t i = 0; i < n; ++i) {
    r.key_points_m.push_back(finite_from_idl(t.key_points_m()[i], idx(field + ".key_points_m", i)));
  }
  for (std::size_t i = 0; i < n - 1; ++i) {
    r.intervals_s.push_back(require_positive(t.intervals_s()[i], idx(field + ".intervals_s", i), "[s]"));
  }
  return r;
}

idl::BeltPickPlan to_idl(const planning::BeltPickPlan& p) {
  idl::BeltPickPlan r;
  r.enabled(true);
  r.approach(to_idl_trajectory(p.approach.key_points, p.approach.intervals_s));
  r.lift(to_idl_trajectory(p.lift.key_points, p.lift.intervals_s));
  r.velocity_m_s(to_idl(p.approach.velocity_m_s));
  r.start_time_s(p.start_time_s);
  r.dwell_s(p.dwell_s);
  r.touch_m(to_idl(p.touch_m));
  r.depart_m(to_idl(p.depart_m));
  r.object_id(p.object_id);
  return r;
}

planning::BeltPickPlan belt_pick_from_idl(const idl::BeltPickPlan& p, const std::string& field) {
  if (!p.enabled()) {
    throw ConfigError(field + ".enabled", "false", "true (a belt pick's plan)");
  }
  planning::BeltPickPlan r;
  const Vec3 v = finite_from_idl(p.velocity_m_s(), field + ".velocity_m_s");
  if (v.z() != 0.0) {
    throw ConfigError(field + ".velocity_m_s.z", number_text(v.z()), "0 (the belt is horizontal)");
  }
  const auto segment = [&](const idl::Trajectory& t, const char* name, planning::BeltRamp ramp) {
    TrajectoryValue value = trajectory_from_idl(t, field + "." + name);
    planning::BeltSegment s;
    s.key_points = std::move(value.key_points_m);
    s.intervals_s = std::move(value.intervals_s);
    s.velocity_m_s = v;
    s.ramp = ramp;
    return s;
  };
  r.approach = segment(p.approach(), "approach", planning::BeltRamp::up);
  r.lift = segment(p.lift(), "lift", planning::BeltRamp::down);
  if (!std::isfinite(p.start_time_s())) {
    throw ConfigError(field + ".start_time_s", number_text(p.start_time_s()), "a finite time [s]");
  }
  if (!std::isfinite(p.dwell_s()) || p.dwell_s() < 0) {
    throw ConfigError(field + ".dwell_s", number_text(p.dwell_s()), "a finite duration >= 0 [s]");
  }
  r.start_time_s = p.start_time_s();
  r.dwell_s = p.dwell_s();
  r.touch_m = finite_from_idl(p.touch_m(), field + ".touch_m");
  r.depart_m = finite_from_idl(p.depart_m(), field + ".depart_m");
  r.object_id = p.object_id();
  return r;
}

idl::PickRequest to_idl(const planning::PickRequest& p) {
  idl::PickRequest r;
  r.enabled(p.enabled);
  r.pick_m(to_idl(p.pick_m));
  r.place_m(to_idl(p.place_m));
  r.lift_m(p.lift_m);
  r.lower_m(p.lower_m);
  r.clearance_m(p.clearance_m);
  r.dwell_pick_s(p.dwell_pick_s);
  r.dwell_place_s(p.dwell_place_s);
  r.lateral_tolerance_m(p.tolerances.lateral_m);
  r.floor_tolerance_m(p.tolerances.floor_m);
  r.workspace_margin_m(p.tolerances.workspace_margin_m);
  r.swing_max_rad(p.tolerances.swing_max_rad);
  r.bend_min_rad(p.tolerances.bend_min_rad);
  r.bend_max_rad(p.tolerances.bend_max_rad);
  return r;
}

planning::PickRequest pick_from_idl(const idl::PickRequest& r, const DeltaGeometry& g,
                                    const std::string& field) {
  planning::PickRequest p;
  p.enabled = r.enabled();
  if (!p.enabled) return p;
  p.pick_m = from_idl(r.pick_m());
  p.place_m = from_idl(r.place_m());
  p.lift_m = r.lift_m();
  p.lower_m = r.lower_m();
  p.clearance_m = r.clearance_m();
  p.dwell_pick_s = r.dwell_pick_s();
  p.dwell_place_s = r.dwell_place_s();
  p.tolerances.lateral_m = r.lateral_tolerance_m();
  p.tolerances.floor_m = r.floor_tolerance_m();
  p.tolerances.workspace_margin_m = r.workspace_margin_m();
  // The IDL carries radians; a negative value selects the geometry's default.
  p.tolerances.swing_max_rad = r.swing_max_rad();
  p.tolerances.bend_min_rad = r.bend_min_rad();
  p.tolerances.bend_max_rad = r.bend_max_rad();
  try {
    planning::validate_pick(g, p);
  } catch (const ConfigError& e) {
    // "pick.lift_m" -> field + ".lift_m"; "path_constraints.swing_max_deg" -> ".swing_max_rad".
    std::string name = e.field().substr(e.field().find('.') + 1);
    const std::size_t deg = name.rfind("_deg");
    if (deg != std::string::npos && deg + 4 == name.size()) name = name.substr(0, deg) + "_rad";
    throw ConfigError(field + "." + name, e.value(), e.allowed());
  }
  return p;
}

idl::PlanTask to_idl(const planning::TaskConfig& cfg, const optim::AlgorithmOptions& algorithm) {
  idl::PlanTask t;
  t.geometry(to_idl(cfg.geometry));
  t.pick(to_idl(cfg.pick));
  // A pick request's key points are generated by the planner from the pick.
  if (!cfg.pick.enabled)
    for (const Vec3& p : cfg.key_points) t.key_points_m().push_back(to_idl(p));
  t.limits(to_idl(cfg.limits));
  t.offset_box_m(to_idl(cfg.offset_box_m));
  t.interval_min_factor(cfg.interval_min_factor);
  t.interval_max_factor(cfg.interval_max_factor);
  dds::assign_id(t.objective().mode(), planning::to_string(cfg.objective.mode), "objective.mode");
  t.objective().time_weight(cfg.objective.time_weight);
  t.objective().jerk_weight(cfg.objective.jerk_weight);
  t.objective().max_duration_s(cfg.objective.max_duration_s);
  dds::assign_id(t.optimizer().algorithm(), cfg.optimizer.algorithm, "algorithm");
  t.optimizer().population(algorithm.population > 0 ? algorithm.population : cfg.optimizer.population);
  t.optimizer().iterations(cfg.optimizer.iterations);
  t.optimizer().seed(cfg.optimizer.seed);
  t.optimizer().fractional_order(algorithm.fractional_order);
  t.optimizer().chaotic_init(algorithm.chaotic_init);
  t.optimizer().fractional_memory(algorithm.fractional_memory);
  t.optimizer().secondary_search(algorithm.secondary_search);
  t.optimizer().paper_memory(algorithm.paper_memory);
  t.optimizer().elite_local_search(algorithm.elite_local_search);
  t.optimizer().secondary_evaluations(algorithm.secondary_evaluations);
  t.optimizer().persistent_quasi_newton(algorithm.persistent_quasi_newton);
  t.grid_per_span(cfg.sampling.grid_per_span);
  t.dense_step_s(cfg.sampling.dense_step_s);
  t.grid_margin(cfg.sampling.grid_margin);
  dds::assign_id(t.formulation(), planning::to_string(cfg.formulation), "formulation");
  return t;
}

TaskValue task_from_idl(const idl::PlanTask& t, const std::string& field) {
  // Decoding only (shapes, names): every range is planning::validate's, through the one table,
  // with the fields named by their IDL paths.
  planning::FieldNaming naming;
  naming.spelling = planning::Spelling::idl;
  naming.prefix = field.empty() || field == "task" ? "" : field + ".";
  TaskValue v;
  planning::TaskConfig& c = v.config;
  try {
    const idl::Geometry& g = t.geometry();
    c.geometry = planning::checked_geometry(g.base_radius_m(), g.platform_radius_m(),
                                            g.upper_arm_m(), g.lower_arm_m(), naming);
    const planning::FieldSpec& kp = planning::field_spec("key_points");
    const std::size_t n = t.key_points_m().size();
    // A pick request (its own checks, planning/pick.cpp) generates the key points and boxes.
    c.pick = pick_from_idl(t.pick(), c.geometry, naming.prefix + "task.pick");
    c.key_points.clear();
    if (c.pick.enabled) {
      if (n != 0)
        throw ConfigError(naming.path(kp), std::to_string(n) + " points",
                          "empty when task.pick.enabled (the planner generates them from the pick)");
    } else {
      if (n > static_cast<std::size_t>(kp.hi))  // before copying an oversized sequence
        planning::check_field(kp, static_cast<std::int64_t>(n), naming);
      for (std::size_t i = 0; i < n; ++i)  // finiteness per component (the IDL names it)
        c.key_points.push_back(
            finite_from_idl(t.key_points_m()[i], naming.path(kp, static_cast<int>(i))));
    }
    c.limits.velocity_rad_s = from_idl(t.limits().velocity_rad_s());
    c.limits.acceleration_rad_s2 = from_idl(t.limits().acceleration_rad_s2());
    c.limits.jerk_rad_s3 = from_idl(t.limits().jerk_rad_s3());
    c.offset_box_m = from_idl(t.offset_box_m());
    c.interval_min_factor = t.interval_min_factor();
    c.interval_max_factor = t.interval_max_factor();

    const planning::FieldSpec& fspec = planning::field_spec("formulation");
    if (!planning::parse_formulation(dds::str(t.formulation()), c.formulation))
      throw ConfigError(naming.path(fspec), "'" + dds::str(t.formulation()) + "'", fspec.note);

    const idl::ObjectiveSettings& o = t.objective();
    const planning::FieldSpec& mspec = planning::field_spec("objective.mode");
    if (!planning::parse_objective_mode(dds::str(o.mode()), c.objective.mode))
      throw ConfigError(naming.path(mspec), "'" + dds::str(o.mode()) + "'", mspec.note);
    c.objective.time_weight = o.time_weight();
    c.objective.jerk_weight = o.jerk_weight();
    c.objective.max_duration_s = o.max_duration_s();

    const idl::OptimizerSettings& s = t.optimizer();
    // "" = the planner's default algorithm (planning::OptimizerConfig, the best measured).
    if (!dds::str(s.algorithm()).empty()) c.optimizer.algorithm = dds::str(s.algorithm());
    c.optimizer.population = s.population();
    c.optimizer.iterations = s.iterations();
    c.optimizer.seed = s.seed();
    c.sampling.grid_per_span = t.grid_per_span();
    c.sampling.dense_step_s = t.dense_step_s();
    c.sampling.grid_margin = t.grid_margin();
    planning::apply_pick(c);
    planning::validate(c, naming);

    v.algorithm = algorithm_options_from_idl(s);
    v.algorithm.population = c.optimizer.population;
    planning::check_algorithm_options(v.algorithm, naming);
  } catch (const std::invalid_argument& e) {
    if (dynamic_cast<const ConfigError*>(&e)) throw;
    throw ConfigError(field, "a task that cannot be built", e.what());
  }
  return v;
}

optim::AlgorithmOptions algorithm_options_from_idl(const idl::OptimizerSettings& s) {
  optim::AlgorithmOptions a;
  a.population = s.population();
  a.fractional_order = s.fractional_order();
  a.chaotic_init = s.chaotic_init();
  a.fractional_memory = s.fractional_memory();
  a.secondary_search = s.secondary_search();
  a.paper_memory = s.paper_memory();
  a.elite_local_search = s.elite_local_search();
  a.secondary_evaluations = s.secondary_evaluations();
  a.persistent_quasi_newton = s.persistent_quasi_newton();
  return a;
}

idl::IterationRecord to_idl(const optim::IterationLog& l) {
  idl::IterationRecord r;
  r.iteration(l.iteration);
  r.evaluations(l.evaluations);
  r.best(l.best);
  r.mean(l.mean);
  r.feasible_fraction(l.feasible_fraction);
  return r;
}

optim::IterationLog from_idl(const idl::IterationRecord& r) {
  optim::IterationLog l;
  l.iteration = r.iteration();
  l.evaluations = r.evaluations();
  l.best = r.best();
  l.mean = r.mean();
  l.feasible_fraction = r.feasible_fraction();
  return l;
}

idl::Matrix to_idl(const Eigen::MatrixXd& m) {
  idl::Matrix r;
  r.rows(static_cast<std::uint32_t>(m.rows()));
  r.cols(static_cast<std::uint32_t>(m.cols()));
  r.data().assign(m.data(), m.data() + m.size());  // column-major
  return r;
}

Eigen::MatrixXd matrix_from_idl(const idl::Matrix& m, const std::string& field, long rows, long cols) {
  const std::size_t expected = static_cast<std::size_t>(m.rows()) * m.cols();
  if (m.data().size() != expected) {
    throw ConfigError(field + ".data", std::to_string(m.data().size()) + " values",
                      std::to_string(expected) + " (rows * cols)");
  }
  if (rows >= 0 && static_cast<long>(m.rows()) != rows) {
    throw ConfigError(field + ".rows", std::to_string(m.rows()), std::to_string(rows));
  }
  if (cols >= 0 && static_cast<long>(m.cols()) != cols) {
    throw ConfigError(field + ".cols", std::to_string(m.cols()), std::to_string(cols));
  }
  Eigen::MatrixXd r(static_cast<Eigen::Index>(m.rows()), static_cast<Eigen::Index>(m.cols()));
  std::copy(m.data().begin(), m.data().end(), r.data());
  return r;
}

idl::EvaluationValue to_idl(const optim::Evaluation& e) {
  idl::EvaluationValue r;
  r.objective(e.objective);
  r.violation(e.violation);
  return r;
}
optim::Evaluation from_idl(const idl::EvaluationValue& e) { return {e.objective(), e.violation()}; }

idl::PopulationStateValue to_idl(const optim::PopulationState& s) {
  idl::PopulationStateValue r;
  r.x(to_idl(s.x));
  for (const auto& e : s.fitness) r.fitness().push_back(to_idl(e));
  for (const auto& h : s.history) r.history().push_back(to_idl(h));
  r.aux(to_idl(s.aux));
  for (const auto& e : s.aux_fitness) r.aux_fitness().push_back(to_idl(e));
  r.scalars().assign(s.scalars.data(), s.scalars.data() + s.scalars.size());
  r.best_x().assign(s.best_x.data(), s.best_x.data() + s.best_x.size());
  r.best(to_idl(s.best));
  r.iteration(s.iteration);
  r.evaluations(s.evaluations);
  if (s.quasi_newton) {
    const optim::QuasiNewtonMemory& m = *s.quasi_newton;
    idl::QuasiNewtonValue q;
    q.version(static_cast<std::uint16_t>(optim::QuasiNewtonMemory::kVersion));
    q.inverse_hessian(to_idl(m.H));
    q.h_is_identity(m.h_is_identity);
    q.x().assign(m.x.data(), m.x.data() + m.x.size());
    q.fx(m.fx);
    q.gradient().assign(m.g.data(), m.g.data() + m.g.size());
    r.quasi_newton().push_back(std::move(q));
  }
  return r;
}

namespace {

/// The IBOA+ quasi-Newton part of a population state (version 1; shapes within the dimension).
optim::QuasiNewtonMemory quasi_newton_from_idl(const idl::QuasiNewtonValue& q, int dimension,
                                               const std::string& field) {
  if (q.version() != optim::QuasiNewtonMemory::kVersion)
    throw ConfigError(field + ".version", std::to_string(q.version()),
                      std::to_string(optim::QuasiNewtonMemory::kVersion) +
                          " (the only layout this build reads)");
  optim::QuasiNewtonMemory m;
  const idl::Matrix& h = q.inverse_hessian();
  if (h.rows() != h.cols() || h.rows() > static_cast<std::uint32_t>(dimension))
    throw ConfigError(field + ".inverse_hessian",
                      std::to_string(h.rows()) + " x " + std::to_string(h.cols()),
                      "a square matrix of at most the dimension (" + std::to_string(dimension) +
                          ")");
  m.H = matrix_from_idl(h, field + ".inverse_hessian");
  m.h_is_identity = q.h_is_identity();
  const auto vector_of = [&](const std::vector<double>& v, const char* name) {
    if (v.size() > static_cast<std::size_t>(dimension))
      throw ConfigError(field + "." + name, std::to_string(v.size()) + " values",
                        "at most the dimension (" + std::to_string(dimension) + ")");
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  m.x = vector_of(q.x(), "x");
  m.fx = q.fx();
  m.g = vector_of(q.gradient(), "gradient");
  return m;
}

}  // namespace

optim::PopulationState state_from_idl(const idl::PopulationStateValue& v, int dimension,
                                      const std::string& field) {
  optim::PopulationState s;
  s.x = matrix_from_idl(v.x(), field + ".x", dimension);
  const long n = static_cast<long>(s.x.cols());
  if (n < 1) throw ConfigError(field + ".x.cols", "0", "at least 1 member");
  if (static_cast<long>(v.fitness().size()) != n) {
    throw ConfigError(field + ".fitness", std::to_string(v.fitness().size()) + " values",
                      std::to_string(n) + " (one per member)");
  }
  for (const auto& e : v.fitness()) s.fitness.push_back(from_idl(e));
  for (std::size_t i = 0; i < v.history().size(); ++i) {
    s.history.push_back(matrix_from_idl(v.history()[i], idx(field + ".history", i), dimension, n));
  }
  if (v.aux().rows() * v.aux().cols() > 0) {
    s.aux = matrix_from_idl(v.aux(), field + ".aux");
  }
  for (const auto& e : v.aux_fitness()) s.aux_fitness.push_back(from_idl(e));
  s.scalars = Eigen::Map<const Eigen::VectorXd>(v.scalars().data(),
                                                static_cast<Eigen::Index>(v.scalars().size()));
  if (!v.best_x().empty() && static_cast<int>(v.best_x().size()) != dimension) {
    throw ConfigError(field + ".best_x", std::to_string(v.best_x().size()) + " values",
                      std::to_string(dimension) + " (the dimension)");
  }
  s.best_x = Eigen::Map<const Eigen::VectorXd>(v.best_x().data(),
                                               static_cast<Eigen::Index>(v.best_x().size()));
  s.best = from_idl(v.best());
  if (v.iteration() < 0) throw ConfigError(field + ".iteration", std::to_string(v.iteration()), ">= 0");
  if (v.evaluations() < 0) {
    throw ConfigError(field + ".evaluations", std::to_string(v.evaluations()), ">= 0");
  }
  s.iteration = v.iteration();
  s.evaluations = v.evaluations();
  if (!v.quasi_newton().empty())
    s.quasi_newton = quasi_newton_from_idl(v.quasi_newton()[0], dimension, field + ".quasi_newton[0]");
  return s;
}

}  // namespace delta::dds
