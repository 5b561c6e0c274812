#include "report/inputs.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "planning/planner.hpp"
#include "report/csv.hpp"

namespace delta::report {
namespace fs = std::filesystem;
namespace {

// ---- CSV helpers ----

Series3 numbers3(const CsvTable& t, const std::string& prefix, const std::string& suffix,
                 bool allow_nan = false) {
  Series3 out;
  for (int j = 0; j < 3; ++j)
    out[j] = t.numbers(prefix + std::to_string(j + 1) + suffix, allow_nan);
  return out;
}

void check_time(const CsvTable& t, const Series& time, const std::string& column) {
  for (std::size_t r = 1; r < time.size(); ++r)
    if (time[r] < time[r - 1])
      throw DataError(t.path(), t.line_of(r), column,
                      "time goes backwards (" + std::to_string(time[r]) + " after " +
                          std::to_string(time[r - 1]) + ")");
}

// ---- YAML / JSON helpers (yaml-cpp reads JSON as the YAML subset it is) ----

std::size_t line_of(const YAML::Node& n) {
  const auto m = n.Mark();
  return m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 0;
}

YAML::Node load_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DataError(path, 0, "", "cannot open the file (missing or unreadable)");
  try {
    YAML::Node n = YAML::Load(in);
    if (!n.IsMap()) throw DataError(path, line_of(n), "", "expected a mapping at the top level");
    return n;
  } catch (const YAML::ParserException& e) {
    throw DataError(path, static_cast<std::size_t>(e.mark.line) + 1, "", "not valid: " + e.msg);
  }
}

/// The first of `keys` present in map n (or an undefined node).
YAML::Node child(const YAML::Node& n, std::initializer_list<const char*> keys) {
  if (!n || !n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const char* k : keys)
    if (n[k]) return n[k];
  return YAML::Node(YAML::NodeType::Undefined);
}

double as_number(const std::string& path, const std::string& field, const YAML::Node& n) {
  double v = 0;
  if (!n.IsScalar() || !parse_number(n.Scalar(), v))
    throw DataError(
        path, line_of(n), field,
        "expected a finite number, got '" + (n.IsScalar() ? n.Scalar() : "a list/map") + "'",
        "field");
  return v;
}

std::optional<double> opt_number(const std::string& path, const YAML::Node& parent,
                                 const std::string& prefix,
                                 std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (parent && parent.IsMap() && parent[k] && !parent[k].IsNull()) {
      const YAML::Node v = parent[k];
      // The planner writes nan/inf for a figure it could not compute: not available.
      if (v.IsScalar() && (is_nan_text(v.Scalar()) || v.Scalar() == "inf" || v.Scalar() == "-inf"))
        return std::nullopt;
      return as_number(path, prefix + k, v);
    }
  return std::nullopt;
}

std::string opt_text(const YAML::Node& parent, std::initializer_list<const char*> keys) {
  const YAML::Node n = child(parent, keys);
  return n && n.IsScalar() ? n.Scalar() : std::string();
}

std::optional<std::uint64_t> opt_u64(const std::string& path, const YAML::Node& parent,
                                     const std::string& field) {
  const YAML::Node n = child(parent, {field.c_str()});
  if (!n || n.IsNull()) return std::nullopt;
  try {
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    throw DataError(path, line_of(n), field, "expected a non-negative integer", "field");
  }
}

/// A number or a list of 3 numbers, as 3 values.
std::array<double, 3> as_triple(const std::string& path, const std::string& field,
                                const YAML::Node& n) {
  std::array<double, 3> out{};
  if (n.IsScalar()) {
    out.fill(as_number(path, field, n));
    return out;
  }
  if (!n.IsSequence() || n.size() != 3)
    throw DataError(path, line_of(n), field, "expected a number or a list of 3 numbers", "field");
  for (std::size_t i = 0; i < 3; ++i)
    out[i] = as_number(path, field + "[" + std::to_string(i) + "]", n[i]);
  return out;
}

std::vector<std::array<double, 3>> as_points(const std::string& path, const std::string& field,
                                             const YAML::Node& n) {
  if (!n.IsSequence())
    throw DataError(path, line_of(n), field, "expected a list of [x, y, z]", "field");
  std::vector<std::array<double, 3>> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node p = n[i];
    const std::string f = field + "[" + std::to_string(i) + "]";
    if (p.IsMap()) {  // {x: , y: , z: }
      out.push_back({as_number(path, f + ".x", child(p, {"x", "x_m"})),
                     as_number(path, f + ".y", child(p, {"y", "y_m"})),
                     as_number(path, f + ".z", child(p, {"z", "z_m"}))});
    } else {
      if (!p.IsSequence() || p.size() != 3)
        throw DataError(path, line_of(p), f, "expected [x, y, z]", "field");
      out.push_back(as_triple(path, f, p));
    }
  }
  return out;
}

LimitsDeg limits_from(const std::string& path, const YAML::Node& lim) {
  LimitsDeg l;
  const YAML::Node v = child(lim, {"velocity_deg_s"}), a = child(lim, {"acceleration_deg_s2"}),
                   j = child(lim, {"jerk_deg_s3"});
  if (!v) throw DataError(path, line_of(lim), "limits.velocity_deg_s", "missing field", "field");
  if (!a)
    throw DataError(path, line_of(lim), "limits.acceleration_deg_s2", "missing field", "field");
  if (!j) throw DataError(path, line_of(lim), "limits.jerk_deg_s3", "missing field", "field");
  l.velocity = as_triple(path, "limits.velocity_deg_s", v);
  l.acceleration = as_triple(path, "limits.acceleration_deg_s2", a);
  l.jerk = as_triple(path, "limits.jerk_deg_s3", j);
  return l;
}

PlanFigures plan_figures(const std::string& path, const YAML::Node& n, const std::string& prefix) {
  PlanFigures f;
  f.duration_s = opt_number(path, n, prefix, {"duration_s"});
  f.jerk_rms_sum_deg_s3 = opt_number(path, n, prefix, {"jerk_rms_sum_deg_s3"});
  // A peak may be one number or one per joint; the report uses the largest.
  auto peak = [&](const char* key) -> std::optional<double> {
    const YAML::Node v = child(n, {key});
    if (!v || v.IsNull()) return std::nullopt;
    if (v.IsSequence()) {
      const auto t = as_triple(path, prefix + key, v);
      return std::max({t[0], t[1], t[2]});
    }
    return as_number(path, prefix + key, v);
  };
  f.max_velocity_deg_s = peak("max_velocity_deg_s");
  f.max_acceleration_deg_s2 = peak("max_acceleration_deg_s2");
  f.max_jerk_deg_s3 = peak("max_jerk_deg_s3");
  return f;
}

std::string joined(const std::string& dir, const char* name) {
  return (fs::path(dir) / name).string();
}

}  // namespace

const std::vector<std::string>& trajectory_columns() {
  static const std::vector<std::string> c = {
      "t_s",         "x_m",          "y_m",          "z_m",         "q1_rad",      "q2_rad",
      "q3_rad",      "dq1_rad_s",    "dq2_rad_s",    "dq3_rad_s",   "ddq1_rad_s2", "ddq2_rad_s2",
      "ddq3_rad_s2", "dddq1_rad_s3", "dddq2_rad_s3", "dddq3_rad_s3"};
  return c;
}

TrajectoryData load_trajectory(const std::string& path) {
  const CsvTable t = CsvTable::read(path, trajectory_columns());
  TrajectoryData d;
  d.path = path;
  d.t_s = t.numbers("t_s");
  check_time(t, d.t_s, "t_s");
  d.p_m = {t.numbers("x_m"), t.numbers("y_m"), t.numbers("z_m")};
  // Unreachable samples of an infeasible plan have nan joints: kept, drawn as gaps.
  d.q_rad = numbers3(t, "q", "_rad", true);
  d.dq_rad_s = numbers3(t, "dq", "_rad_s", true);
  d.ddq_rad_s2 = numbers3(t, "ddq", "_rad_s2", true);
  d.dddq_rad_s3 = numbers3(t, "dddq", "_rad_s3", true);
  if (t.rows() < 2)
    throw DataError(path, 0, "", "needs at least 2 samples, has " + std::to_string(t.rows()));
  return d;
}

const std::vector<std::string>& convergence_columns() {
  static const std::vector<std::string> c = {"iteration", "evaluations", "best", "mean",
                                             "feasible_fraction"};
  return c;
}

ConvergenceData load_convergence(const std::string& path) {
  const CsvTable t = CsvTable::read(path, convergence_columns());
  ConvergenceData d;
  d.path = path;
  d.iteration = t.numbers("iteration");
  check_time(t, d.iteration, "iteration");
  d.evaluations = t.numbers("evaluations");
  d.best = t.numbers("best");
  d.mean = t.numbers("mean");
  d.feasible_fraction = t.numbers("feasible_fraction");
  return d;
}

const std::vector<std::string>& execution_columns() {
  static const std::vector<std::string> c = {
      "t_s",      "q1_cmd_rad", "q2_cmd_rad", "q3_cmd_rad", "q1_rad",     "q2_rad",     "q3_rad",
      "err1_rad", "err2_rad",   "err3_rad",   "vib_x_m_s2", "vib_y_m_s2", "vib_z_m_s2", "phase"};
  return c;
}

ExecutionData load_execution(const std::string& path) {
  const CsvTable t = CsvTable::read(path, execution_columns());
  ExecutionData d;
  d.path = path;
  d.t_s = t.numbers("t_s");
  check_time(t, d.t_s, "t_s");
  d.q_cmd_rad = numbers3(t, "q", "_cmd_rad");
  d.q_rad = numbers3(t, "q", "_rad");
  d.err_rad = numbers3(t, "err", "_rad");
  d.vib_m_s2 = {t.numbers("vib_x_m_s2"), t.numbers("vib_y_m_s2"), t.numbers("vib_z_m_s2")};
  d.phase = t.text("phase");
  for (std::size_t r = 0; r < d.phase.size(); ++r)
    if (d.phase[r].empty()) throw DataError(path, t.line_of(r), "phase", "empty phase");
  // The executor (common/sim) writes motion, stopping and residual rows: the residual window is
  // the "residual" rows; another writer's phases: from the first row whose phase changes.
  const auto residual = std::find(d.phase.begin(), d.phase.end(), "residual");
  d.settle_begin = static_cast<std::size_t>(residual - d.phase.begin());
  if (residual == d.phase.end())
    for (std::size_t r = 1; r < d.phase.size(); ++r)
      if (d.phase[r] != d.phase[0]) {
        d.settle_begin = r;
        break;
      }
  if (t.rows() < 2)
    throw DataError(path, 0, "", "needs at least 2 samples, has " + std::to_string(t.rows()));
  return d;
}

TaskInfo load_task(const std::string& path) {
  const YAML::Node root = load_yaml(path);
  TaskInfo task;
  task.path = path;
  // The task may sit at the top level or under "task"/"request".
  YAML::Node cfg = child(root, {"task", "request"});
  if (!cfg) cfg = root;
  if (const YAML::Node pick = child(cfg, {"pick"}); pick) {
    try {
      task.pick_task = planning::parse_config(cfg);  // generates the key points
    } catch (const planning::ConfigError& e) {
      throw DataError(path, line_of(pick), e.field(), e.what(), "field");
    }
    for (const Vec3& k : task.pick_task->key_points) task.key_points_m.push_back({k.x(), k.y(), k.z()});
  } else {
    const YAML::Node kp = child(cfg, {"key_points_m", "key_points"});
    if (!kp) throw DataError(path, 0, "key_points", "missing field", "field");
    task.key_points_m = as_points(path, "key_points", kp);
  }
  if (const YAML::Node lim = child(cfg, {"limits"}); lim) task.limits = limits_from(path, lim);
  YAML::Node box = child(cfg, {"offset_box_m"});
  if (!box) box = child(child(cfg, {"search"}), {"offset_box_m"});
  if (box) task.offset_box_m = as_triple(path, "offset_box_m", box);
  const YAML::Node opt = child(cfg, {"optimizer"});
  task.algorithm = opt_text(opt, {"algorithm"});
  if (auto p = opt_number(path, opt, "optimizer.", {"population"}))
    task.population = static_cast<int>(*p);
  if (auto it = opt_number(path, opt, "optimizer.", {"iterations"}))
    task.iterations = static_cast<int>(*it);
  task.seed = opt_u64(path, opt, "seed");
  const YAML::Node obj = child(cfg, {"objective"});
  if (obj && obj.IsScalar()) {
    task.objective = obj.Scalar();
  } else if (obj) {
    task.objective = opt_text(obj, {"mode"});
    task.time_weight = opt_number(path, obj, "objective.", {"time_weight"});
    task.jerk_weight = opt_number(path, obj, "objective.", {"jerk_weight"});
    task.max_duration_s = opt_number(path, obj, "objective.", {"max_duration_s"});
  }
  return task;
}

PlanInfo load_plan_info(const std::string& path) {
  const YAML::Node root = load_yaml(path);
  PlanInfo p;
  p.path = path;
  p.status = opt_text(root, {"status"});
  if (p.status.empty()) throw DataError(path, 0, "status", "missing field", "field");
  if (planning::PlanStatus known; !planning::parse_plan_status(p.status, known))
    throw DataError(path, 0, "status", "'" + p.status + "'",
                    "one of ok, limits_violated, infeasible, unreachable, cancelled");
  p.message = opt_text(root, {"message"});
  p.algorithm = opt_text(root, {"algorithm"});
  p.seed = opt_u64(path, root, "seed");
  p.objective = opt_text(root, {"objective"});
  if (const YAML::Node f = child(root, {"feasible"}); f) {
    try {
      p.feasible = f.as<bool>();
    } catch (const YAML::Exception&) {
      throw DataError(path, line_of(f), "feasible", "expected true or false", "field");
    }
  }
  p.objective_value = opt_number(path, root, "", {"objective_value"});
  if (auto e = opt_number(path, root, "", {"evaluations"}))
    p.evaluations = static_cast<std::int64_t>(*e);
  p.wall_time_ms = opt_number(path, root, "", {"wall_time_ms"});
  p.optimized = plan_figures(path, root, "");
  if (const YAML::Node b = child(root, {"baseline"}); b && b.IsMap())
    p.baseline = plan_figures(path, b, "baseline.");
  if (const YAML::Node h = child(root, {"time_intervals_s"}); h) {
    if (!h.IsSequence())
      throw DataError(path, line_of(h), "time_intervals_s", "expected a list", "field");
    for (std::size_t i = 0; i < h.size(); ++i)
      p.time_intervals_s.push_back(
          as_number(path, "time_intervals_s[" + std::to_string(i) + "]", h[i]));
  }
  if (const YAML::Node k = child(root, {"key_points_m"}); k)
    p.key_points_m = as_points(path, "key_points_m", k);
  if (const YAML::Node lim = child(root, {"limits"}); lim) p.limits = limits_from(path, lim);
  p.cycle_time_s = opt_number(path, root, "", {"cycle_time_s"});
  p.picks_per_min = opt_number(path, root, "", {"picks_per_min"});
  return p;
}

const std::vector<std::string>& study_runs_columns() {
  static const std::vector<std::string> c = {"problem", "contender", "run", "value", "feasible"};
  return c;
}
const std::vector<std::string>& study_curves_columns() {
  static const std::vector<std::string> c = {"problem",          "contender", "row",
                                             "mean_evaluations", "mean_best", "median_best"};
  return c;
}

const std::vector<std::string>& study_trajectory_columns() {
  static const std::vector<std::string> c = {"contender",
                                             "run",
                                             "feasible_dense",
                                             "kappa1_s",
                                             "kappa2_deg_s3",
                                             "baseline_kappa1_s",
                                             "baseline_kappa2_deg_s3"};
  return c;
}

const StudyCell* StudyData::cell(const std::string& problem, const std::string& contender) const {
  for (const auto& p : problems)
    if (p.name == problem)
      for (const auto& c : p.cells)
        if (c.contender == contender) return &c;
  return nullptr;
}

std::optional<StudyData> load_study(const std::string& dir) {
  const std::string runs = joined(dir, "runs.csv");
  const std::string curves = joined(dir, "curves.csv");
  const bool has_runs = fs::exists(runs), has_curves = fs::exists(curves);
  if (!has_runs && !has_curves) return std::nullopt;
  StudyData s;
  auto cell_of = [&](const std::string& problem, const std::string& contender) -> StudyCell& {
    if (std::find(s.contenders.begin(), s.contenders.end(), contender) == s.contenders.end())
      s.contenders.push_back(contender);
    auto p = std::find_if(s.problems.begin(), s.problems.end(),
                          [&](const StudyProblem& x) { return x.name == problem; });
    if (p == s.problems.end()) {
      s.problems.push_back({problem, {}});
      p = s.problems.end() - 1;
    }
    auto c = std::find_if(p->cells.begin(), p->cells.end(),
                          [&](const StudyCell& x) { return x.contender == contender; });
    if (c == p->cells.end()) {
      p->cells.push_back(StudyCell{});
      p->cells.back().contender = contender;
      c = p->cells.end() - 1;
    }
    return *c;
  };
  auto names = [](const CsvTable& t, const std::string& column) {
    const auto v = t.text(column);
    for (std::size_t r = 0; r < v.size(); ++r)
      if (v[r].empty()) throw DataError(t.path(), t.line_of(r), column, "empty name");
    return v;
  };
  if (has_runs) {
    s.runs_path = runs;
    const CsvTable t = CsvTable::read(runs, study_runs_columns());
    const auto problem = names(t, "problem"), contender = names(t, "contender");
    t.numbers("run");
    const auto value = t.numbers("value", true);  // a run with no finite merit says nan
    const auto feasible = t.numbers("feasible");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (feasible[r] != 0 && feasible[r] != 1)
        throw DataError(runs, t.line_of(r), "feasible", "expected 0 or 1");
      StudyCell& c = cell_of(problem[r], contender[r]);
      if (!std::isnan(value[r])) c.runs_value.push_back(value[r]);
      c.feasible_runs += feasible[r] == 1 ? 1 : 0;
    }
  }
  if (has_curves) {
    s.curves_path = curves;
    const CsvTable t = CsvTable::read(curves, study_curves_columns());
    const auto problem = names(t, "problem"), contender = names(t, "contender");
    const auto row = t.numbers("row");
    const auto evals = t.numbers("mean_evaluations");
    const auto mean = t.numbers("mean_best", true), median = t.numbers("median_best", true);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      StudyCell& c = cell_of(problem[r], contender[r]);
      if (!c.row.empty() && row[r] <= c.row.back())
        throw DataError(curves, t.line_of(r), "row",
                        "rows of " + problem[r] + "/" + contender[r] + " must increase");
      c.row.push_back(row[r]);
      c.mean_evaluations.push_back(evals[r]);
      c.mean_best.push_back(mean[r]);
      c.median_best.push_back(median[r]);
    }
  }
  const std::string traj = joined(dir, "trajectory.csv");
  if (fs::exists(traj)) {
    s.trajectory_path = traj;
    const CsvTable t = CsvTable::read(traj, study_trajectory_columns());
    const auto contender = names(t, "contender");
    const auto run = t.numbers("run"), dense = t.numbers("feasible_dense");
    const auto k1 = t.numbers("kappa1_s"), k2 = t.numbers("kappa2_deg_s3");
    const auto b1 = t.numbers("baseline_kappa1_s"), b2 = t.numbers("baseline_kappa2_deg_s3");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (dense[r] != 0 && dense[r] != 1)
        throw DataError(traj, t.line_of(r), "feasible_dense", "expected 0 or 1");
      if (b1[r] != b1[0] || b2[r] != b2[0])
        throw DataError(traj, t.line_of(r),
                        b1[r] != b1[0] ? "baseline_kappa1_s" : "baseline_kappa2_deg_s3",
                        "differs from line 2: every run of a study shares one baseline");
      s.trajectory_runs.push_back(
          {contender[r], static_cast<int>(run[r]), dense[r] == 1, k1[r], k2[r]});
    }
    if (!s.trajectory_runs.empty()) {
      s.baseline_kappa1_s = b1[0];
      s.baseline_kappa2_deg_s3 = b2[0];
    }
  }
  return s;
}

std::optional<LimitsDeg> limits_of(const ReportInput& in) {
  if (in.task && in.task->limits) return in.task->limits;
  if (in.plan && in.plan->limits) return in.plan->limits;
  return std::nullopt;
}

ReportInput load_input(const std::string& dir) {
  if (!fs::is_directory(dir)) throw DataError(dir, 0, "", "not a directory");
  ReportInput in;
  in.dir = dir;
  auto present = [&](const char* name) { return fs::exists(joined(dir, name)); };
  if (present("plan.yaml")) in.task = load_task(joined(dir, "plan.yaml"));
  if (present("plan.json")) in.plan = load_plan_info(joined(dir, "plan.json"));
  const bool is_plan = in.task || in.plan;
  // In a study directory trajectory.csv is the study's per-run table (read by load_study).
  in.study = load_study(dir);
  if (is_plan || (present("trajectory.csv") && !in.study))
    in.optimized = load_trajectory(joined(dir, "trajectory.csv"));
  if (present("baseline.csv")) in.baseline = load_trajectory(joined(dir, "baseline.csv"));
  if (present("convergence.csv")) {
    // The baseline alone (algorithm none) ran no search: its log has a header and no rows, and
    // the report has no convergence figure. Any other plan's log must have rows.
    const bool baseline_only = in.plan && in.plan->algorithm == "none";
    const std::string path = joined(dir, "convergence.csv");
    if (!baseline_only || CsvTable::read(path, convergence_columns(), true).rows() > 0)
      in.convergence = load_convergence(path);
  }
  if (present("execution.csv")) in.execution = load_execution(joined(dir, "execution.csv"));
  if (present("baseline_execution.csv"))
    in.baseline_execution = load_execution(joined(dir, "baseline_execution.csv"));
  if (!in.optimized && !in.baseline && !in.execution && !in.baseline_execution && !in.study)
    throw DataError(dir, 0, "",
                    "nothing to report: expected a plan (plan.json, plan.yaml, trajectory.csv, "
                    "baseline.csv, convergence.csv), an execution (execution.csv, "
                    "baseline_execution.csv) or a study (runs.csv, curves.csv)");
  return in;
}

}  // namespace delta::report
