#include "planning/plan_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "planning/json.hpp"
#include "planning/pick.hpp"
#include "planning/safe_files.hpp"
#include "planning/strict_yaml.hpp"

namespace delta::planning {

namespace {

Vec3 to_deg(const Vec3& v) {
  return v * (180.0 / kPi);
}
Vec3 limit_deg(const Vec3& rad) {
  return Vec3(clean_rad2deg(rad[0]), clean_rad2deg(rad[1]), clean_rad2deg(rad[2]));
}

std::string yaml_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_double(v[i]);
  return s + "]";
}

std::string yaml_list(const Eigen::VectorXd& v) {
  return yaml_list(std::vector<double>(v.data(), v.data() + v.size()));
}

std::string yaml_string(const std::string& s) {
  return json_quote(s);
}  // JSON strings are YAML

void metrics_json(JsonWriter& w, const TrajectoryMetrics& m) {
  w.member("duration_s", m.duration_s)
      .member("jerk_rms_sum_deg_s3", rad2deg(m.jerk_rms_sum))
      .member("max_velocity_deg_s", rad2deg(m.peak_velocity.maxCoeff()))
      .member("max_acceleration_deg_s2", rad2deg(m.peak_acceleration.maxCoeff()))
      .member("max_jerk_deg_s3", rad2deg(m.peak_jerk.maxCoeff()))
      .member("peak_velocity_deg_s", to_deg(m.peak_velocity))
      .member("peak_acceleration_deg_s2", to_deg(m.peak_acceleration))
      .member("peak_jerk_deg_s3", to_deg(m.peak_jerk))
      .member("violation", m.violation)
      .member("reachable", m.reachable);
}

/// The path constraints' outcomes: one object per constraint (margins in m, angles in deg).
void path_json(JsonWriter& w, const PathMetrics& m) {
  w.key("path_constraints").begin_array();
  for (int c = 0; c < kPathConstraintCount; ++c) {
    const auto pc = static_cast<PathConstraint>(c);
    const PathConstraintOutcome& o = m.constraints[static_cast<std::size_t>(c)];
    const bool angle = pc == PathConstraint::swing || pc == PathConstraint::bend;
    w.begin_object()
        .member("constraint", to_string(pc))
        .member(angle ? "margin_deg" : "margin_m", angle ? rad2deg(o.margin) : o.margin)
        .member("t_s", o.t_s)
        .member("point_m", o.point_m)
        .member("violated", o.violated)
        .end_object();
  }
  w.end_array();
  w.member("path_violation", m.violation);
}

/// Cycle figures and the pick block of a pick request (absent for explicit key points).
void pick_json(JsonWriter& w, const PlanResult& r, const TaskConfig& cfg) {
  if (!cfg.pick.enabled) return;
  const PickRequest& p = cfg.pick;
  const CycleTime c = cycle_time(r.metrics.duration_s, p);
  const CycleTime b = cycle_time(r.baseline.metrics.duration_s, p);
  w.member("cycle_time_s", c.cycle_time_s).member("picks_per_min", c.picks_per_min);
  path_json(w, r.metrics.path);
  w.key("pick")
      .begin_object()
      .member("pick_m", p.pick_m)
      .member("place_m", p.place_m)
      .member("lift_m", p.lift_m)
      .member("lower_m", p.lower_m)
      .member("clearance_m", p.clearance_m)
      .member("dwell_pick_s", p.dwell_pick_s)
      .member("dwell_place_s", p.dwell_place_s)
      .end_object();
  w.key("baseline_cycle")
      .begin_object()
      .member("cycle_time_s", b.cycle_time_s)
      .member("picks_per_min", b.picks_per_min);
  path_json(w, r.baseline.metrics.path);
  w.end_object();
}

double parse_double(const std::string& text, bool& ok) {
  std::string t = text;
  t.erase(0, t.find_first_not_of(" \t\r"));
  t.erase(t.find_last_not_of(" \t\r") + 1);
  ok = true;
  if (t == "nan" || t == "NaN" || t == "-nan") return std::numeric_limits<double>::quiet_NaN();
  double v = 0;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  auto res = std::from_chars(b, e, v);
  ok = !t.empty() && res.ec == std::errc() && res.ptr == e;
  return v;
}

std::vector<double> read_number_list(const YAML::Node& n, const std::string& field,
                                     std::size_t expected) {
  const std::string allowed = "a list of " + std::to_string(expected) + " finite numbers";
  if (!n.IsDefined() || !n.IsSequence() || n.size() != expected)
    throw ConfigError(field,
                      !n.IsDefined()   ? std::string("nothing (missing)")
                      : n.IsSequence() ? std::to_string(n.size()) + " entries"
                                       : std::string("not a list"),
                      allowed);
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i) {
    bool ok = n[i].IsScalar();
    const double x = ok ? parse_double(n[i].Scalar(), ok) : 0.0;
    if (!ok || !std::isfinite(x))
      throw ConfigError(field + "[" + std::to_string(i) + "]",
                        n[i].IsScalar() ? "'" + n[i].Scalar() + "'" : "not a number",
                        "a finite number");
    v.push_back(x);
  }
  return v;
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(st)) throw IoError("cannot read '" + path + "': a folder");
  if (!ec && !std::filesystem::is_regular_file(st))
    throw IoError("cannot read '" + path + "': not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path + "'");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError("cannot write '" + path + "'");
  out << text;
  out.flush();
  if (!out) throw IoError("error writing '" + path + "'");
}

std::string plan_json(const PlanResult& r, const TaskConfig& cfg) {
  JsonWriter w;
  w.begin_object()
      .member("status", to_string(r.status))
      .member("message", r.message)
      .member("algorithm", r.algorithm)
      .member("seed", r.seed)
      .member("objective", r.objective)
      .member("feasible", r.feasible)
      .member("objective_value", r.objective_value);
  metrics_json(w, r.metrics);
  w.member("evaluations", r.evaluations)
      .member("iterations", static_cast<std::int64_t>(r.log.empty() ? 0 : r.log.back().iteration))
      .member("population", cfg.optimizer.population)
      .member("wall_time_ms", r.wall_time_ms)
      .member("cancelled", r.cancelled)
      .member("islands", r.islands)
      .member("workers_used", r.workers_used);
  w.key("faults").begin_array();  // island faults detected and handled (docs/design.md §4)
  for (const optim::IslandFault& f : r.faults)
    w.begin_object()
        .member("worker_id", f.worker)
        .member("island", f.island)
        .member("epoch", f.epoch)
        .member("kind", optim::to_string(f.kind))
        .member("detail", f.detail)
        .member("action", f.action)
        .end_object();
  w.end_array();
  w.member("time_intervals_s", r.intervals_s);
  w.key("key_points_m").begin_array();
  for (const Vec3& p : r.key_points_m) w.value(p);
  w.end_array();
  w.member("decision",
           std::vector<double>(r.decision.data(), r.decision.data() + r.decision.size()));
  w.key("limits")
      .begin_object()
      .member("velocity_deg_s", limit_deg(cfg.limits.velocity_rad_s))
      .member("acceleration_deg_s2", limit_deg(cfg.limits.acceleration_rad_s2))
      .member("jerk_deg_s3", limit_deg(cfg.limits.jerk_rad_s3))
      .end_object();
  w.key("baseline").begin_object();
  metrics_json(w, r.baseline.metrics);
  w.member("time_intervals_s", r.baseline.intervals_s).end_object();
  const double d0 = r.baseline.metrics.duration_s, j0 = r.baseline.metrics.jerk_rms_sum;
  w.key("improvement")
      .begin_object()
      .member("duration_pct", d0 > 0 ? 100.0 * (1.0 - r.metrics.duration_s / d0) : 0.0)
      .member("jerk_rms_sum_pct", j0 > 0 ? 100.0 * (1.0 - r.metrics.jerk_rms_sum / j0) : 0.0)
      .end_object();
  pick_json(w, r, cfg);
  w.end_object();
  return w.str();
}

std::string plan_yaml(const PlanResult& r, const TaskConfig& cfg) {
  std::ostringstream os;
  os << "# A plan written by deltactl plan --out: the request (task), the answer (plan) and its\n"
        "# figures (result, baseline). `deltactl verify --trajectory` re-checks it.\n";
  os << "task:\n";
  std::istringstream task(to_yaml(cfg));
  for (std::string line; std::getline(task, line);) os << "  " << line << "\n";
  os << "plan:\n"
     << "  algorithm: " << yaml_string(r.algorithm) << "\n"
     << "  seed: " << r.seed << "\n"
     << "  objective: " << yaml_string(r.objective) << "\n"
     << "  decision: " << yaml_list(r.decision) << "\n"
     << "  time_intervals_s: " << yaml_list(r.intervals_s) << "\n"
     << "  key_points_m:\n";
  for (const Vec3& p : r.key_points_m) os << "    - " << format_point(p) << "\n";
  const TrajectoryMetrics& m = r.metrics;
  os << "result:\n"
     << "  status: " << yaml_string(to_string(r.status)) << "\n"
     << "  message: " << yaml_string(r.message) << "\n"
     << "  feasible: " << (r.feasible ? "true" : "false") << "\n"
     << "  objective_value: " << format_double(r.objective_value) << "\n"
     << "  duration_s: " << format_double(m.duration_s) << "\n"
     << "  jerk_rms_sum_deg_s3: " << format_double(rad2deg(m.jerk_rms_sum)) << "\n"
     << "  max_velocity_deg_s: " << format_double(rad2deg(m.peak_velocity.maxCoeff())) << "\n"
     << "  max_acceleration_deg_s2: " << format_double(rad2deg(m.peak_acceleration.maxCoeff()))
     << "\n"
     << "  max_jerk_deg_s3: " << format_double(rad2deg(m.peak_jerk.maxCoeff())) << "\n"
     << "  evaluations: " << r.evaluations << "\n"
     << "  wall_time_ms: " << format_double(r.wall_time_ms) << "\n";
  if (cfg.pick.enabled) {
    const CycleTime c = cycle_time(m.duration_s, cfg.pick);
    os << "  cycle_time_s: " << format_double(c.cycle_time_s) << "\n"
       << "  picks_per_min: " << format_double(c.picks_per_min) << "\n";
  }
  os << "baseline:\n"
     << "  time_intervals_s: " << yaml_list(r.baseline.intervals_s) << "\n"
     << "  duration_s: " << format_double(r.baseline.metrics.duration_s) << "\n"
     << "  jerk_rms_sum_deg_s3: " << format_double(rad2deg(r.baseline.metrics.jerk_rms_sum))
     << "\n";
  return os.str();
}

std::string trajectory_csv(const std::vector<TrajectorySample>& samples) {
  std::string out = kTrajectoryCsvHeader;
  out += '\n';
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const TrajectorySample& s : samples) {
    out += format_double(s.t_s);
    for (int k = 0; k < 3; ++k) (out += ',') += format_double(s.cart.p[k]);
    const Vec3* cols[4] = {&s.joints.q, &s.joints.qd, &s.joints.qdd, &s.joints.qddd};
    for (const Vec3* c : cols)
      for (int k = 0; k < 3; ++k) (out += ',') += format_double(s.reachable ? (*c)[k] : nan);
    out += '\n';
  }
  return out;
}

std::string convergence_csv(const std::vector<optim::IterationLog>& log) {
  std::string out = kConvergenceCsvHeader;
  out += '\n';
  for (const optim::IterationLog& l : log)
    out += std::to_string(l.iteration) + ',' + std::to_string(l.evaluations) + ',' +
           format_double(l.best) + ',' + format_double(l.mean) + ',' +
           format_double(l.feasible_fraction) + '\n';
  return out;
}

std::vector<std::string> plan_dir_entries() {
  return {"plan.yaml", "plan.json", "trajectory.csv", "baseline.csv", "convergence.csv", "report"};
}

void stage_plan_files(OutputFolder& out, const PlanResult& r, const TaskConfig& cfg) {
  const QuinticNurbs answer = build_curve(r.key_points_m, r.intervals_s);
  const QuinticNurbs base = build_curve(cfg.key_points, r.baseline.intervals_s);
  out.write("plan.yaml", plan_yaml(r, cfg));
  out.write("plan.json", plan_json(r, cfg) + "\n");
  out.write("trajectory.csv", trajectory_csv(sample(cfg.geometry, answer, kCsvStep_s)));
  out.write("baseline.csv", trajectory_csv(sample(cfg.geometry, base, kCsvStep_s)));
  out.write("convergence.csv", convergence_csv(r.log));
}

void write_plan_dir(const std::string& dir, const PlanResult& r, const TaskConfig& cfg) {
  OutputFolder out(dir, FolderKind::plan);
  stage_plan_files(out, r, cfg);
  out.commit();
}

PlanFile load_plan_file(const std::string& path) {
  const YAML::Node root = parse_strict_yaml(read_text_file(path), "'" + path + "'");
  if (!root.IsDefined() || !root.IsMap() || !root["task"] || !root["plan"] || !root["plan"].IsMap())
    throw ConfigError("file", "'" + path + "'", "a plan.yaml with task: and plan: sections");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (k != "task" && k != "plan" && k != "result" && k != "baseline")
      throw ConfigError(k, "a section", "one of the keys task, plan, result, baseline");
  }
  PlanFile pf;
  try {
    pf.task = parse_config(root["task"]);
  } catch (const ConfigError& e) {
    throw ConfigError("task." + e.field(), e.value(), e.allowed());
  }
  const YAML::Node plan = root["plan"];
  const std::size_t n = pf.task.key_points.size() - 1;
  pf.intervals_s = read_number_list(plan["time_intervals_s"], "plan.time_intervals_s", n);
  for (std::size_t i = 0; i < n; ++i)
    if (!(pf.intervals_s[i] > 0))
      throw ConfigError("plan.time_intervals_s[" + std::to_string(i) + "]",
                        format_double(pf.intervals_s[i]), "a finite number > 0 [s]");
  const YAML::Node kp = plan["key_points_m"];
  if (!kp.IsDefined() || !kp.IsSequence() || kp.size() != n + 1)
    throw ConfigError("plan.key_points_m",
                      kp.IsDefined() && kp.IsSequence() ? std::to_string(kp.size()) + " points"
                                                        : std::string("not a list"),
                      "a list of " + std::to_string(n + 1) + " points [x, y, z] [m]");
  for (std::size_t i = 0; i < kp.size(); ++i) {
    const std::vector<double> v =
        read_number_list(kp[i], "plan.key_points_m[" + std::to_string(i) + "]", 3);
    pf.key_points_m.emplace_back(v[0], v[1], v[2]);
  }
  return pf;
}

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path) {
  std::istringstream in(read_text_file(path));
  std::string line;
  if (!std::getline(in, line))
    throw std::invalid_argument(path + ": got an empty file; allowed: a CSV with the header " +
                                std::string(kTrajectoryCsvHeader));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kTrajectoryCsvHeader)
    throw std::invalid_argument(path + ":1: got header '" + line +
                                "'; allowed: " + kTrajectoryCsvHeader);
  std::vector<TrajectorySample> out;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    double v[16];
    int col = 0;
    std::size_t pos = 0;
    while (true) {
      const std::size_t comma = line.find(',', pos);
      const std::string cell =
          line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      bool ok = false;
      const double x = parse_double(cell, ok);
      if (!ok || col >= 16)
        throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": got '" + line +
                                    "'; allowed: 16 comma-separated numbers");
      v[col++] = x;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (col != 16)
      throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": got " +
                                  std::to_string(col) + " columns; allowed: 16");
    TrajectorySample s;
    s.t_s = v[0];
    s.cart.p = Vec3(v[1], v[2], v[3]);
    s.joints.q = Vec3(v[4], v[5], v[6]);
    s.joints.qd = Vec3(v[7], v[8], v[9]);
    s.joints.qdd = Vec3(v[10], v[11], v[12]);
    s.joints.qddd = Vec3(v[13], v[14], v[15]);
    bool finite = std::isfinite(s.t_s) && s.cart.p.allFinite();
    if (!finite)
      throw std::invalid_argument(path + ":" + std::to_string(lineno) +
                                  ": got a non-finite time or point; allowed: finite numbers");
    s.reachable = s.joints.q.allFinite() && s.joints.qd.allFinite() && s.joints.qdd.allFinite() &&
                  s.joints.qddd.allFinite();
    if (!out.empty() && !(s.t_s > out.back().t_s))
      throw std::invalid_argument(
          path + ":" + std::to_string(lineno) + ": got t_s = " + format_double(s.t_s) +
          "; allowed: strictly increasing times (previous " + format_double(out.back().t_s) + ")");
    out.push_back(s);
  }
  if (out.size() < 2)
    throw std::invalid_argument(path + ": got " + std::to_string(out.size()) +
                                " samples; allowed: at least 2");
  return out;
}

SampleCheck check_trajectory_samples(const std::vector<TrajectorySample>& samples,
                                     const DeltaGeometry& g, const JointLimits& limits) {
  SampleCheck c;
  c.rows = static_cast<int>(samples.size());
  c.metrics = check_samples(samples, limits);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) c.max_step_s = std::max(c.max_step_s, samples[i].t_s - samples[i - 1].t_s);
    if (!samples[i].reachable) continue;
    Vec3 q;
    if (inverse_kinematics_fast(g, samples[i].cart.p, q) >= 0) {
      if (c.metrics.reachable) c.metrics.violation += 1.0;  // as for an unreachable sample
      c.metrics.reachable = false;
      continue;
    }
    c.max_ik_error_rad =
        std::max(c.max_ik_error_rad, (q - samples[i].joints.q).cwiseAbs().maxCoeff());
  }
  return c;
}

}  // namespace delta::planning
