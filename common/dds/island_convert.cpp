#include "dds/island_convert.hpp"

#include <cmath>
#include <stdexcept>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"

namespace delta::dds {

using planning::ConfigError;

namespace {

std::string idx(const std::string& field, std::size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

void require_finite_positive(double v, const std::string& field, const std::string& unit) {
  if (!std::isfinite(v) || !(v > 0))
    throw ConfigError(field, number_text(v), "a finite number > 0 " + unit);
}

}  // namespace

idl::IslandTask to_idl_task(const std::string& plan_id, const std::string& worker_id,
                            const idl::PlanTask& plan_task, const planning::Baseline& baseline,
                            const optim::IslandTask& task, bool resident) {
  idl::IslandTask t;
  dds::assign_id(t.worker_id(), worker_id, "worker_id");
  dds::assign_id(t.plan_id(), plan_id, "plan_id");
  t.island(static_cast<std::uint32_t>(task.island));
  t.epoch(static_cast<std::uint32_t>(task.epoch));
  t.generations(task.generations);
  t.total_iterations(task.total_iterations);
  t.resident(resident);
  t.return_state(task.need_state);
  if (task.immigrant) t.immigrant().push_back(to_idl(*task.immigrant));
  if (resident) return t;
  t.task(plan_task);
  t.task().optimizer().seed(task.seed);
  t.baseline_intervals_s(baseline.intervals_s);
  t.baseline_metrics(to_idl(baseline.metrics));
  t.state(to_idl(task.state));
  for (const optim::IslandStep& step : task.replay) {
    idl::IslandStep st;
    st.epoch(static_cast<std::uint32_t>(step.epoch));
    st.generations(step.generations);
    if (step.immigrant) st.immigrant().push_back(to_idl(*step.immigrant));
    t.replay().push_back(std::move(st));
  }
  return t;
}

namespace {

/// Every position of a state finite and inside the search box, else ConfigError naming it.
void require_in_box(const Eigen::MatrixXd& x, const optim::Bounds& b, const std::string& field) {
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const double v = x(i, j);
      if (!std::isfinite(v) || v < b.lower[i] || v > b.upper[i])
        throw ConfigError(field + "[" + std::to_string(i) + "," + std::to_string(j) + "]",
                          number_text(v),
                          "a finite number in [" + number_text(b.lower[i]) + ", " +
                              number_text(b.upper[i]) + "] (the search box)");
    }
}

/// An immigrant: one member of the island's shape, inside the search box.
optim::PopulationState immigrant_from_idl(const idl::PopulationStateValue& v,
                                          const optim::PopulationState& island,
                                          const optim::Bounds& b, const std::string& field) {
  optim::PopulationState m = state_from_idl(v, b.dimension(), field);
  if (m.x.cols() != 1) throw ConfigError(field + ".x.cols", std::to_string(m.x.cols()), "1 (one member)");
  require_in_box(m.x, b, field + ".x");
  if (m.history.size() != island.history.size())
    throw ConfigError(field + ".history", std::to_string(m.history.size()) + " matrices",
                      std::to_string(island.history.size()) + " (the island's)");
  if (island.aux.size() > 0 && (m.aux.cols() != 1 || m.aux.rows() != island.aux.rows()))
    throw ConfigError(field + ".aux", std::to_string(m.aux.rows()) + " x " + std::to_string(m.aux.cols()),
                      std::to_string(island.aux.rows()) + " x 1 (the island's rows, one member)");
  for (Eigen::Index r = 0; r < m.aux.rows(); ++r)
    if (!std::isfinite(m.aux(r, 0)))
      throw ConfigError(field + ".aux[" + std::to_string(r) + ",0]", number_text(m.aux(r, 0)),
                        "a finite number");
  if (m.aux_fitness.size() != (island.aux_fitness.empty() ? 0u : 1u))
    throw ConfigError(field + ".aux_fitness", std::to_string(m.aux_fitness.size()) + " values",
                      island.aux_fitness.empty() ? "none (the island has none)" : "1");
  return m;
}

/// The counters and the immigrant of a task, against the job's budget and the island's state
/// before the task (`state`, after the replay steps when there are any: `replayed` generations).
void read_epoch(const idl::IslandTask& t, IslandJob& job, const optim::PopulationState& state,
                int replayed, const std::string& state_name) {
  const int budget = job.config.optimizer.iterations;
  if (t.total_iterations() != budget)
    throw ConfigError("total_iterations", std::to_string(t.total_iterations()),
                      std::to_string(budget) + " (task.optimizer.iterations)");
  if (t.generations() < 1 || t.generations() > budget)
    throw ConfigError("generations", std::to_string(t.generations()),
                      "an integer in [1, " + std::to_string(budget) + "]");
  const optim::Bounds b = job.problem->bounds();
  optim::IslandTask& task = job.task;
  task.island = static_cast<int>(t.island());
  task.epoch = static_cast<int>(t.epoch());
  task.generations = t.generations();
  task.total_iterations = t.total_iterations();
  task.seed = job.config.optimizer.seed;
  task.need_state = t.return_state();
  task.immigrant.reset();
  if (!t.immigrant().empty())
    task.immigrant = immigrant_from_idl(t.immigrant()[0], state, b, "immigrant[0]");
  if (state.iteration + replayed + task.generations > budget)
    throw ConfigError(state_name + ".iteration", std::to_string(state.iteration),
                      "at most total_iterations - generations = " +
                          std::to_string(budget - task.generations - replayed) +
                          (replayed > 0 ? " (after the replay)" : ""));
}

/// The bounds and the header of any task.
void check_envelope(const idl::IslandTask& t) {
  if (const std::string why = bound_problem(t); !why.empty()) throw std::invalid_argument(why);
  if (dds::str(t.header().client_id()).empty()) throw ConfigError("header.client_id", "''", "a non-empty id");
  if (t.header().request_id() == 0) throw ConfigError("header.request_id", "0", ">= 1");
}

}  // namespace

IslandJob island_job_from_idl(const idl::IslandTask& t) {
  check_envelope(t);
  if (dds::str(t.plan_id()).empty())
    throw ConfigError("plan_id", "''", "the plan's \"<client_id>/<request_id>\"");
  IslandJob job;
  job.plan_id = t.plan_id();
  job.worker_id = t.worker_id();
  TaskValue tv = task_from_idl(t.task(), "task");
  job.config = std::move(tv.config);
  job.algorithm = tv.algorithm;
  if (job.config.optimizer.algorithm == "none")
    throw ConfigError("task.optimizer.algorithm", "'none'",
                      "an optimizer (islands evolve populations)");

  const std::size_t spans = job.config.key_points.size() - 1;
  if (t.baseline_intervals_s().size() != spans)
    throw ConfigError("baseline_intervals_s",
                      std::to_string(t.baseline_intervals_s().size()) + " intervals",
                      std::to_string(spans) + " (one per span)");
  for (std::size_t i = 0; i < spans; ++i)
    require_finite_positive(t.baseline_intervals_s()[i], idx("baseline_intervals_s", i), "[s]");
  job.baseline.intervals_s = t.baseline_intervals_s();
  job.baseline.metrics = from_idl(t.baseline_metrics());
  require_finite_positive(job.baseline.metrics.duration_s, "baseline_metrics.duration_s", "[s]");
  require_finite_positive(job.baseline.metrics.jerk_rms_sum, "baseline_metrics.jerk_rms_sum",
                          "[rad/s^3]");

  if (t.resident()) throw ConfigError("resident", "true", "false here (a resident task continues a kept state)");
  job.problem = std::make_shared<const planning::TrajectoryProblem>(job.config, job.baseline);
  const optim::Bounds b = job.problem->bounds();
  const int dim = b.dimension();
  job.task.state = state_from_idl(t.state(), dim, "state");
  const optim::PopulationState& s = job.task.state;
  if (s.x.cols() > job.config.optimizer.population)
    throw ConfigError("state.x.cols", std::to_string(s.x.cols()),
                      "at most the population, " + std::to_string(job.config.optimizer.population));
  require_in_box(s.x, b, "state.x");
  if (s.best_x.size() > 0 && !s.best_x.allFinite())
    throw ConfigError("state.best_x", "non-finite values", "finite numbers");
  if (s.aux.size() > 0 && s.aux.cols() != s.x.cols())
    throw ConfigError("state.aux.cols", std::to_string(s.aux.cols()),
                      std::to_string(s.x.cols()) + " (one per member) or an empty matrix");
  if (!s.aux_fitness.empty() && static_cast<Eigen::Index>(s.aux_fitness.size()) != s.x.cols())
    throw ConfigError("state.aux_fitness", std::to_string(s.aux_fitness.size()) + " values",
                      std::to_string(s.x.cols()) + " (one per member) or none");
  int replayed = 0;
  long previous = -1;
  for (std::size_t i = 0; i < t.replay().size(); ++i) {
    const idl::IslandStep& st = t.replay()[i];
    const std::string f = idx("replay", i);
    if (static_cast<long>(st.epoch()) <= previous || st.epoch() >= t.epoch())
      throw ConfigError(f + ".epoch", std::to_string(st.epoch()),
                        "after the step before (" + std::to_string(previous) +
                            ") and before the task's epoch " + std::to_string(t.epoch()));
    if (st.generations() < 1 || st.generations() > job.config.optimizer.iterations)
      throw ConfigError(f + ".generations", std::to_string(st.generations()),
                        "an integer in [1, " + std::to_string(job.config.optimizer.iterations) + "]");
    optim::IslandStep step{static_cast<int>(st.epoch()), st.generations(), std::nullopt};
    if (!st.immigrant().empty()) step.immigrant = immigrant_from_idl(st.immigrant()[0], s, b, f + ".immigrant[0]");
    replayed += step.generations;
    previous = static_cast<long>(st.epoch());
    job.task.replay.push_back(std::move(step));
  }
  read_epoch(t, job, s, replayed, "state");
  return job;
}

IslandJob resident_job_from_idl(const idl::IslandTask& t, const IslandJob& kept,
                                optim::PopulationState state) {
  check_envelope(t);
  if (!t.replay().empty())
    throw ConfigError("replay", std::to_string(t.replay().size()) + " steps",
                      "none (a resident task continues the kept state)");
  IslandJob job;
  job.plan_id = kept.plan_id;
  job.worker_id = t.worker_id();
  job.config = kept.config;
  job.algorithm = kept.algorithm;
  job.baseline = kept.baseline;
  job.problem = kept.problem;
  job.task.state = std::move(state);
  read_epoch(t, job, job.task.state, 0, "the kept state");
  return job;
}

idl::IslandResult to_idl_result(const std::string& worker_id, const std::string& plan_id,
                                const optim::IslandTask& task, const optim::IslandOutcome& outcome,
                                double compute_time_s) {
  idl::IslandResult r;
  dds::assign_id(r.worker_id(), worker_id, "worker_id");
  dds::assign_id(r.plan_id(), plan_id, "plan_id");
  r.island(static_cast<std::uint32_t>(task.island));
  r.epoch(static_cast<std::uint32_t>(task.epoch));
  r.has_state(outcome.has_state);
  if (outcome.has_state) {
    r.state(to_idl(outcome.state));
  } else {
    const optim::IslandSummary& m = outcome.summary;
    idl::IslandSummaryValue& v = r.summary();
    v.dimension(static_cast<std::uint32_t>(m.dimension));
    v.members(static_cast<std::uint32_t>(m.members));
    v.best_x().assign(m.best_x.data(), m.best_x.data() + m.best_x.size());
    v.best(to_idl(m.best));
    v.iteration(m.iteration);
    v.evaluations(m.evaluations);
    v.migrant(to_idl(m.migrant));
  }
  for (const optim::IterationLog& l : outcome.log) r.log().push_back(to_idl(l));
  r.compute_time_s(compute_time_s);
  return r;
}

optim::IslandOutcome outcome_from_idl(const idl::IslandResult& r, const optim::IslandTask& task) {
  if (const std::string why = bound_problem(r); !why.empty()) throw std::invalid_argument(why);
  if (static_cast<int>(r.island()) != task.island)
    throw ConfigError("island", std::to_string(r.island()),
                      std::to_string(task.island) + " (the task's)");
  if (static_cast<int>(r.epoch()) != task.epoch)
    throw ConfigError("epoch", std::to_string(r.epoch()),
                      std::to_string(task.epoch) + " (the task's)");
  const int dim = task.start.dimension > 0 ? task.start.dimension : static_cast<int>(task.state.x.rows());
  optim::IslandOutcome o;
  o.has_state = r.has_state();
  if (o.has_state) {
    o.state = state_from_idl(r.state(), dim, "state");
    o.summary = optim::summarize(o.state);
  } else {
    const idl::IslandSummaryValue& v = r.summary();
    optim::IslandSummary& m = o.summary;
    m.dimension = static_cast<int>(v.dimension());
    m.members = static_cast<int>(v.members());
    m.best_x = Eigen::Map<const Eigen::VectorXd>(v.best_x().data(),
                                                 static_cast<Eigen::Index>(v.best_x().size()));
    m.best = from_idl(v.best());
    m.iteration = v.iteration();
    m.evaluations = v.evaluations();
    m.migrant = state_from_idl(v.migrant(), dim, "summary.migrant");
  }
  for (const idl::IterationRecord& l : r.log()) o.log.push_back(from_idl(l));
  return o;
}

idl::IslandFault to_idl(const optim::IslandFault& f) {
  idl::IslandFault r;
  dds::assign_id(r.worker_id(), f.worker, "worker_id");
  r.island(f.island);
  r.epoch(f.epoch);
  dds::assign_id(r.kind(), optim::to_string(f.kind), "kind");
  dds::assign_text(r.detail(), f.detail);
  dds::assign_text(r.action(), f.action);
  return r;
}

optim::IslandFault from_idl(const idl::IslandFault& f) {
  optim::IslandFaultKind kind = optim::IslandFaultKind::error;
  if (!optim::parse_fault_kind(dds::str(f.kind()), kind))
    throw ConfigError("faults.kind", "'" + dds::str(f.kind()) + "'",
                      "liveliness_lost, deadline, malformed, nan or error");
  return {dds::str(f.worker_id()), f.island(), f.epoch(), kind, dds::str(f.detail()), dds::str(f.action())};
}

}  // namespace delta::dds
