
#include <cstddef>

#include "dds/bounds.hpp"

namespace delta::dds {

namespace {

/// Collects the first sequence over its bound.
class Check {
 public:
  template <class Seq>
  Check& seq(const Seq& s, std::size_t bound, const std::string& path) {
    if (problem_.empty() && s.size() > bound)
      problem_ = path + ": " + std::to_string(s.size()) + " elements; allowed: at most " +
                 std::to_string(bound);
    return *this;
  }
  bool ok() const { return problem_.empty(); }
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

void trajectory(Check& c, const idl::Trajectory& t, const std::string& path) {
  c.seq(t.key_points_m(), idl::MAX_KEY_POINTS, path + ".key_points_m")
      .seq(t.intervals_s(), idl::MAX_INTERVALS, path + ".intervals_s");
}

void matrix(Check& c, const idl::Matrix& m, const std::string& path) {
  c.seq(m.data(), idl::MAX_MATRIX_VALUES, path + ".data");
}

void state(Check& c, const idl::PopulationStateValue& s, const std::string& path) {
  matrix(c, s.x(), path + ".x");
  c.seq(s.fitness(), idl::MAX_POPULATION, path + ".fitness")
      .seq(s.history(), idl::MAX_HISTORY, path + ".history");
  for (std::size_t i = 0; c.ok() && i < s.history().size(); ++i)
    matrix(c, s.history()[i], path + ".history[" + std::to_string(i) + "]");
  matrix(c, s.aux(), path + ".aux");
  c.seq(s.aux_fitness(), idl::MAX_POPULATION, path + ".aux_fitness")
      .seq(s.scalars(), idl::MAX_SCALARS, path + ".scalars")
      .seq(s.best_x(), idl::MAX_DECISION, path + ".best_x")
      .seq(s.quasi_newton(), 1, path + ".quasi_newton");
  for (const idl::QuasiNewtonValue& q : s.quasi_newton()) {
    matrix(c, q.inverse_hessian(), path + ".quasi_newton[0].inverse_hessian");
    c.seq(q.x(), idl::MAX_DECISION, path + ".quasi_newton[0].x")
        .seq(q.gradient(), idl::MAX_DECISION, path + ".quasi_newton[0].gradient");
  }
}

}  // namespace

std::string bound_problem(const idl::PlanRequest& r) {
  Check c;
  c.seq(r.task().key_points_m(), idl::MAX_KEY_POINTS, "task.key_points_m");
  return c.problem();
}

std::string bound_problem(const idl::PlanReply& r) {
  Check c;
  trajectory(c, r.trajectory(), "trajectory");
  c.seq(r.decision(), idl::MAX_DECISION, "decision")
      .seq(r.baseline_intervals_s(), idl::MAX_INTERVALS, "baseline_intervals_s")
      .seq(r.log(), idl::MAX_LOG_ROWS, "log")
      .seq(r.faults(), idl::MAX_FAULTS, "faults")
      .seq(r.pareto(), idl::MAX_PARETO, "pareto");
  for (std::size_t i = 0; c.ok() && i < r.pareto().size(); ++i)
    trajectory(c, r.pareto()[i].trajectory(), "pareto[" + std::to_string(i) + "].trajectory");
  trajectory(c, r.belt_pick().approach(), "belt_pick.approach");
  trajectory(c, r.belt_pick().lift(), "belt_pick.lift");
  return c.problem();
}

std::string bound_problem(const idl::KinematicsRequest& r) {
  Check c;
  c.seq(r.inputs(), idl::MAX_KINEMATICS_INPUTS, "inputs");
  trajectory(c, r.trajectory(), "trajectory");
  return c.problem();
}

std::string bound_problem(const idl::KinematicsReply& r) {
  Check c;
  c.seq(r.results(), idl::MAX_KINEMATICS_INPUTS, "results");
  return c.problem();
}

std::string bound_problem(const idl::ExecuteRequest& r) {
  Check c;
  trajectory(c, r.trajectory(), "trajectory");
  c.seq(r.samples(), idl::MAX_SAMPLES, "samples");
  trajectory(c, r.belt_pick().approach(), "belt_pick.approach");
  trajectory(c, r.belt_pick().lift(), "belt_pick.lift");
  return c.problem();
}

std::string bound_problem(const idl::ExecutionStatus& r) {
  Check c;
  c.seq(r.trace(), idl::MAX_SAMPLES, "trace");
  return c.problem();
}

std::string bound_problem(const idl::BeltObject& r) {
  Check c;
  c.seq(r.tags(), idl::MAX_BELT_TAGS, "tags");
  return c.problem();
}

std::string bound_problem(const idl::IslandTask& r) {
  Check c;
  c.seq(r.task().key_points_m(), idl::MAX_KEY_POINTS, "task.key_points_m")
      .seq(r.baseline_intervals_s(), idl::MAX_INTERVALS, "baseline_intervals_s");
  state(c, r.state(), "state");
  c.seq(r.replay(), idl::MAX_REPLAY, "replay").seq(r.immigrant(), 1, "immigrant");
  for (std::size_t i = 0; c.ok() && i < r.replay().size(); ++i) {
    const std::string path = "replay[" + std::to_string(i) + "].immigrant";
    c.seq(r.replay()[i].immigrant(), 1, path);
    for (const idl::PopulationStateValue& m : r.replay()[i].immigrant()) state(c, m, path + "[0]");
  }
  for (const idl::PopulationStateValue& m : r.immigrant()) state(c, m, "immigrant[0]");
  return c.problem();
}

std::string bound_problem(const idl::IslandResult& r) {
  Check c;
  state(c, r.state(), "state");
  c.seq(r.summary().best_x(), idl::MAX_DECISION, "summary.best_x");
  state(c, r.summary().migrant(), "summary.migrant");
  c.seq(r.log(), idl::MAX_LOG_ROWS, "log");
  return c.problem();
}

}  // namespace delta::dds
