#include "planning/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "math/kinematics.hpp"
#include "optim/optimizer.hpp"
#include "planning/admission.hpp"
#include "planning/fields.hpp"
#include "planning/json.hpp"
#include "planning/pick.hpp"
#include "planning/strict_yaml.hpp"

namespace delta::planning {

namespace {

// The ranges are the table's (planning/fields.hpp); this is a rule between fields.
constexpr double kMinChord_m = 1e-6;  // consecutive key points closer than this are duplicates

// ---- YAML reading -------------------------------------------------------------------------------

/// Text of a node for messages: the scalar as written, sequences in flow style.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing (missing)";  // also a missing key's (invalid) node
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
      return "nothing (missing)";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      if (is_quoted_scalar(n)) return "the quoted text \"" + n.Scalar() + "\"";
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: {
      std::string s = "[";
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (i) s += ", ";
        const YAML::Node item = n[i];
        s += item.IsScalar() ? item.Scalar() : describe(item);
      }
      return s + "]";
    }
    case YAML::NodeType::Map:
      return "a mapping";
  }
  return "?";
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

/// Requires `n` to be a mapping whose keys are all in `allowed` (typos are errors) and unique.
void check_map(const YAML::Node& n, const std::string& path,
               const std::vector<std::string>& allowed) {
  const std::string where = path.empty() ? "config" : path;
  if (!n.IsDefined() || !n.IsMap())
    throw ConfigError(where, describe(n), "a mapping with keys " + joined(allowed));
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : describe(it->first);
    const std::string field = path.empty() ? k : path + "." + k;
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      throw ConfigError(
          field, describe(it->second),
          "one of the keys " + joined(allowed) + (path.empty() ? "" : " under " + path));
    if (!seen.insert(k).second) throw ConfigError(field, "a second entry", "each key once");
  }
}

/// Parses a finite-or-not number exactly as written (YAML .nan/.inf spellings included); the
/// range checks (finite, sign) are validate()'s, so a NaN is read here and rejected there.
double read_number(const YAML::Node& n, const std::string& field, const std::string& allowed) {
  if (!n.IsDefined() || !n.IsScalar() || is_quoted_scalar(n))
    throw ConfigError(field, describe(n), allowed);
  std::string t = n.Scalar();
  std::string lower = t;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (lower == ".inf" || lower == "+.inf" || lower == "inf" || lower == "+inf")
    return std::numeric_limits<double>::infinity();
  if (lower == "-.inf" || lower == "-inf") return -std::numeric_limits<double>::infinity();
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  double v = 0;
  auto res = std::from_chars(b, e, v);
  if (b == e || res.ec != std::errc() || res.ptr != e)
    throw ConfigError(field, describe(n), allowed);
  return v;
}

std::int64_t read_integer(const YAML::Node& n, const std::string& field,
                          const std::string& allowed) {
  if (!n.IsDefined() || !n.IsScalar() || is_quoted_scalar(n))
    throw ConfigError(field, describe(n), allowed);
  const std::string& t = n.Scalar();
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  std::int64_t v = 0;
  auto res = std::from_chars(b, e, v);
  if (b == e || res.ec != std::errc() || res.ptr != e)
    throw ConfigError(field, describe(n), allowed);
  return v;
}

std::uint64_t read_unsigned(const YAML::Node& n, const std::string& field,
                            const std::string& allowed) {
  if (!n.IsDefined() || !n.IsScalar() || is_quoted_scalar(n))
    throw ConfigError(field, describe(n), allowed);
  const std::string& t = n.Scalar();
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  std::uint64_t v = 0;
  auto res = std::from_chars(b, e, v);
  if (b == e || *b == '-' || res.ec != std::errc() || res.ptr != e)
    throw ConfigError(field, describe(n), allowed);
  return v;
}

std::string read_string(const YAML::Node& n, const std::string& field, const std::string& allowed) {
  if (!n.IsDefined() || !n.IsScalar()) throw ConfigError(field, describe(n), allowed);
  return n.Scalar();
}

Vec3 read_vec3(const YAML::Node& n, const std::string& field, const std::string& allowed) {
  if (!n.IsDefined() || !n.IsSequence() || n.size() != 3)
    throw ConfigError(field, describe(n), allowed);
  Vec3 v;
  for (int i = 0; i < 3; ++i)
    v[i] =
        read_number(n[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]", allowed);
  return v;
}

/// A per-joint limit: one number for all joints, or a list of three. Converted deg -> rad and
/// range-checked through the table (a single number is named without an index).
Vec3 read_per_joint_deg(const YAML::Node& n, const std::string& key) {
  const FieldSpec& spec = field_spec(key);
  const std::string allowed =
      "a number > 0 or a list of 3 numbers > 0 [" + std::string(spec.yaml_unit) + "]";
  Vec3 v;
  const bool scalar = n.IsDefined() && n.IsScalar();
  if (scalar) {
    v.setConstant(read_number(n, key, allowed));
  } else if (n.IsDefined() && n.IsSequence() && n.size() == 3) {
    for (int i = 0; i < 3; ++i)
      v[i] =
          read_number(n[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]", allowed);
  } else {
    throw ConfigError(key, describe(n), allowed);
  }
  for (int i = 0; i < 3; ++i) {
    const double rad = std::isfinite(v[i]) ? deg2rad(v[i]) : v[i];
    if (std::isfinite(v[i]) && !std::isfinite(rad))  // 1e308 deg: named as written, in degrees
      throw ConfigError(FieldNaming{}.path(spec, scalar ? -1 : i), format_double(v[i]), allowed_text(spec));
    check_field(spec, rad, FieldNaming{}, scalar ? -1 : i);
    v[i] = rad;
  }
  return v;
}

std::string num(double v) {
  return format_double(v);
}

const std::vector<std::string> kTopKeys = {"geometry",    "key_points", "limits",    "offset_box_m",
                                           "intervals",   "formulation", "objective", "optimizer",
                                           "sampling",    "pick",        "path_constraints"};

/// A path that groups fields (an error about several of them), in the naming's spelling.
std::string group_path(const FieldNaming& nm, const std::string& yaml_group) {
  return nm.prefix + (nm.spelling == Spelling::idl ? "task." + yaml_group : yaml_group);
}

/// Reads an integer field and checks it against the table before it is narrowed to int.
int read_table_integer(const YAML::Node& map, const std::string& key, const std::string& yaml_key) {
  const FieldSpec& spec = field_spec(key);
  const std::int64_t v = read_integer(map[yaml_key], key, allowed_text(spec));
  check_field(spec, v);
  return static_cast<int>(v);
}

void validate_key_points(const TaskConfig& cfg, const FieldNaming& nm) {
  const FieldSpec& spec = field_spec("key_points");
  const int n_kp = static_cast<int>(cfg.key_points.size());
  check_field(spec, static_cast<std::int64_t>(n_kp), nm);
  for (int i = 0; i < n_kp; ++i) {
    const Vec3& p = cfg.key_points[static_cast<std::size_t>(i)];
    const std::string field = nm.path(spec, i);
    if (!p.allFinite())
      throw ConfigError(field, format_point(p), "a point of 3 finite numbers [m]");
    const IkResult ik = inverse_kinematics(cfg.geometry, p);
    if (!ik.ok())
      throw ConfigError(field, format_point(p), "a point in the workspace (" + ik.message + ")",
                        /*outside_workspace=*/true);
    if (i > 0 && (p - cfg.key_points[static_cast<std::size_t>(i - 1)]).norm() < kMinChord_m)
      throw ConfigError(field, format_point(p),
                        "a point distinct from " + nm.path(spec, i - 1) + " (at least " +
                            num(kMinChord_m) + " m apart)");
  }
}

void validate_objective(const ObjectiveConfig& o, const FieldNaming& nm) {
  check_field(field_spec("objective.time_weight"), o.time_weight, nm);
  check_field(field_spec("objective.jerk_weight"), o.jerk_weight, nm);
  if (o.mode == ObjectiveMode::weighted && !(o.time_weight + o.jerk_weight > 0))
    throw ConfigError(group_path(nm, "objective"), "time_weight = 0 and jerk_weight = 0",
                      "weights in [0, 1] with a positive sum");
  const FieldSpec& tmax = field_spec("objective.max_duration_s");
  if (o.max_duration_s != 0) check_field(tmax, o.max_duration_s, nm);  // 0 = not given
  if (o.mode == ObjectiveMode::min_jerk && !(o.max_duration_s > 0))
    throw ConfigError(nm.path(tmax), "nothing (missing)",
                      allowed_text(tmax, nm) + " (required with mode min-jerk)");
}

void validate_optimizer(const OptimizerConfig& op, const FieldNaming& nm) {
  const auto& names = optim::algorithm_names();
  if (op.algorithm != "none" &&
      std::find(names.begin(), names.end(), op.algorithm) == names.end()) {
    std::vector<std::string> all = {"none"};
    all.insert(all.end(), names.begin(), names.end());
    throw ConfigError(nm.path(field_spec("optimizer.algorithm")), "'" + op.algorithm + "'",
                      "one of " + joined(all));
  }
  check_field(field_spec("optimizer.population"), static_cast<std::int64_t>(op.population), nm);
  check_field(field_spec("optimizer.iterations"), static_cast<std::int64_t>(op.iterations), nm);
}

}  // namespace

ConfigError::ConfigError(std::string field, std::string value, std::string allowed,
                         bool outside_workspace)
    : std::invalid_argument(error_message(field, value, allowed)),
      field_(std::move(field)),
      value_(std::move(value)),
      allowed_(std::move(allowed)),
      outside_workspace_(outside_workspace) {}

DeltaGeometry checked_geometry(double r, double r_t, double l1, double l2) {
  return checked_geometry(r, r_t, l1, l2, FieldNaming{});
}

DeltaGeometry checked_geometry(double r, double r_t, double l1, double l2,
                               const FieldNaming& naming) {
  check_field(field_spec("geometry.r"), r, naming);
  check_field(field_spec("geometry.r_t"), r_t, naming);
  check_field(field_spec("geometry.L1"), l1, naming);
  check_field(field_spec("geometry.L2"), l2, naming);
  if (!(r_t < r))
    throw ConfigError(naming.path(field_spec("geometry.r_t")), num(r_t),
                      "a number in (0, r = " + num(r) + ") [m]");
  try {
    return DeltaGeometry(r, r_t, l1, l2);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(
        group_path(naming, "geometry"),
        "r = " + num(r) + ", r_t = " + num(r_t) + ", L1 = " + num(l1) + ", L2 = " + num(l2),
        std::string("a valid Delta geometry (") + e.what() + ")");
  }
}

const char* to_string(ObjectiveMode m) {
  switch (m) {
    case ObjectiveMode::weighted:
      return "weighted";
    case ObjectiveMode::min_jerk:
      return "min-jerk";
    case ObjectiveMode::min_time:
      return "min-time";
  }
  return "?";
}

const char* to_string(Formulation f) {
  return f == Formulation::paper ? "paper" : "shape-scale";
}

bool parse_formulation(const std::string& text, Formulation& out) {
  if (text == "shape-scale") {
    out = Formulation::shape_scale;
    return true;
  }
  if (text == "paper") {
    out = Formulation::paper;
    return true;
  }
  return false;
}

bool parse_objective_mode(const std::string& text, ObjectiveMode& out) {
  if (text == "weighted") {
    out = ObjectiveMode::weighted;
    return true;
  }
  if (text == "min-jerk") {
    out = ObjectiveMode::min_jerk;
    return true;
  }
  if (text == "min-time") {
    out = ObjectiveMode::min_time;
    return true;
  }
  return false;
}

JointLimits scaled(const JointLimits& l, double factor) {
  return {l.velocity_rad_s * factor, l.acceleration_rad_s2 * factor, l.jerk_rad_s3 * factor};
}

double clean_rad2deg(double rad) {
  const double deg = rad2deg(rad);
  if (!std::isfinite(deg)) return deg;
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, deg);
    const double d = std::strtod(buf, nullptr);
    if (deg2rad(d) == rad) return d;
  }
  return deg;
}

std::string format_point(const Vec3& p) {
  return "[" + format_double(p.x()) + ", " + format_double(p.y()) + ", " + format_double(p.z()) +
         "]";
}

TaskConfig load_config(const std::string& path) {
  return parse_config(load_strict_yaml(path));
}

TaskConfig parse_config(const YAML::Node& root) {
  check_map(root, "", kTopKeys);
  TaskConfig cfg;

  // geometry [m]
  {
    const YAML::Node g = root["geometry"];
    check_map(g, "geometry", {"r", "r_t", "L1", "L2"});
    const std::string a = "a finite number > 0 [m]";
    const double r = read_number(g["r"], "geometry.r", a);
    const double rt = read_number(g["r_t"], "geometry.r_t", a);
    const double l1 = read_number(g["L1"], "geometry.L1", a);
    const double l2 = read_number(g["L2"], "geometry.L2", a);
    cfg.geometry = checked_geometry(r, rt, l1, l2);
  }

  // key points [m], or a pick request that generates them (planning/pick.hpp)
  if (root["pick"]) {
    for (const char* k : {"key_points", "offset_box_m"})
      if (root[k]) throw ConfigError(k, describe(root[k]), "absent when pick: is given");
    cfg.pick = parse_pick(root["pick"], root["path_constraints"]);
  } else if (root["path_constraints"]) {
    throw ConfigError("path_constraints", describe(root["path_constraints"]),
                      "absent without pick: (explicit key points have no path constraints)");
  } else {
    const YAML::Node kp = root["key_points"];
    const FieldSpec& spec = field_spec("key_points");
    const std::string a = "a list of " + std::to_string(static_cast<int>(spec.lo)) + " to " +
                          std::to_string(static_cast<int>(spec.hi)) + " points [x, y, z] [m]";
    if (!kp.IsDefined() || !kp.IsSequence()) throw ConfigError("key_points", describe(kp), a);
    for (std::size_t i = 0; i < kp.size(); ++i)
      cfg.key_points.push_back(read_vec3(kp[i], "key_points[" + std::to_string(i) + "]",
                                         "a point [x, y, z] of 3 finite numbers [m]"));
  }

  // limits [deg/s, deg/s^2, deg/s^3] per joint
  {
    const YAML::Node l = root["limits"];
    check_map(l, "limits", {"velocity_deg_s", "acceleration_deg_s2", "jerk_deg_s3"});
    cfg.limits.velocity_rad_s = read_per_joint_deg(l["velocity_deg_s"], "limits.velocity_deg_s");
    cfg.limits.acceleration_rad_s2 =
        read_per_joint_deg(l["acceleration_deg_s2"], "limits.acceleration_deg_s2");
    cfg.limits.jerk_rad_s3 = read_per_joint_deg(l["jerk_deg_s3"], "limits.jerk_deg_s3");
  }

  if (!cfg.pick.enabled)
    cfg.offset_box_m = read_vec3(root["offset_box_m"], "offset_box_m",
                                 "a list of 3 half-widths in [0, " +
                                     num(field_spec("offset_box_m").hi) + "] [m]");

  {
    const YAML::Node iv = root["intervals"];
    check_map(iv, "intervals", {"min_factor", "max_factor"});
    cfg.interval_min_factor = read_number(iv["min_factor"], "intervals.min_factor",
                                          allowed_text(field_spec("intervals.min_factor")));
    cfg.interval_max_factor = read_number(iv["max_factor"], "intervals.max_factor",
                                          allowed_text(field_spec("intervals.max_factor")));
  }

  // formulation: optional, shape-scale when absent (docs/design.md §3 "Shape and scale").
  if (root["formulation"]) {
    const std::string f = read_string(root["formulation"], "formulation", "shape-scale or paper");
    if (!parse_formulation(f, cfg.formulation))
      throw ConfigError("formulation", "'" + f + "'", "shape-scale or paper");
  }

  {
    const YAML::Node o = root["objective"];
    check_map(o, "objective", {"mode", "time_weight", "jerk_weight", "max_duration_s"});
    const std::string mode =
        read_string(o["mode"], "objective.mode", "weighted, min-jerk or min-time");
    if (!parse_objective_mode(mode, cfg.objective.mode))
      throw ConfigError("objective.mode", "'" + mode + "'", "weighted, min-jerk or min-time");
    cfg.objective.time_weight =
        read_number(o["time_weight"], "objective.time_weight", "a number in [0, 1]");
    cfg.objective.jerk_weight =
        read_number(o["jerk_weight"], "objective.jerk_weight", "a number in [0, 1]");
    // max_duration_s is required in min-jerk mode only (validate() says so); 0 = not given, so a
    // written 0 is checked here.
    if (o["max_duration_s"]) {
      const FieldSpec& spec = field_spec("objective.max_duration_s");
      const double t = read_number(o["max_duration_s"], spec.yaml, allowed_text(spec));
      check_field(spec, t);
      cfg.objective.max_duration_s = t;
    }
  }

  {
    const YAML::Node o = root["optimizer"];
    check_map(o, "optimizer", {"algorithm", "population", "iterations", "seed"});
    if (o["algorithm"])  // optional: the default is the best measured (OptimizerConfig)
      cfg.optimizer.algorithm =
          read_string(o["algorithm"], "optimizer.algorithm", "an algorithm name");
    cfg.optimizer.population = read_table_integer(o, "optimizer.population", "population");
    cfg.optimizer.iterations = read_table_integer(o, "optimizer.iterations", "iterations");
    cfg.optimizer.seed =
        read_unsigned(o["seed"], "optimizer.seed", "an integer in [0, 18446744073709551615]");
  }

  {
    const YAML::Node s = root["sampling"];
    check_map(s, "sampling", {"grid_per_span", "dense_step_s", "grid_margin"});
    cfg.sampling.grid_per_span = read_table_integer(s, "sampling.grid_per_span", "grid_per_span");
    cfg.sampling.dense_step_s = read_number(s["dense_step_s"], "sampling.dense_step_s",
                                            allowed_text(field_spec("sampling.dense_step_s")));
    cfg.sampling.grid_margin = read_number(s["grid_margin"], "sampling.grid_margin",
                                           allowed_text(field_spec("sampling.grid_margin")));
  }

  apply_pick(cfg);
  validate(cfg);
  return cfg;
}

void validate(const TaskConfig& cfg) {
  validate(cfg, FieldNaming{});
}

void validate(const TaskConfig& cfg, const FieldNaming& nm) {
  const DeltaGeometry& g = cfg.geometry;
  check_field(field_spec("geometry.r"), g.base_radius(), nm);
  check_field(field_spec("geometry.r_t"), g.platform_radius(), nm);
  check_field(field_spec("geometry.L1"), g.upper_arm(), nm);
  check_field(field_spec("geometry.L2"), g.lower_arm(), nm);

  validate_pick(g, cfg.pick);
  validate_key_points(cfg, nm);

  // Per-point boxes (generated from a pick request, never read from a file or the IDL).
  const std::size_t n_kp = cfg.key_points.size();
  const double max_box = field_spec("offset_box_m").hi;
  if (!cfg.point_box_m.empty() && cfg.point_box_m.size() != n_kp)
    throw ConfigError(nm.prefix + "point_box_m", std::to_string(cfg.point_box_m.size()) + " boxes",
                      "none or one per key point (" + std::to_string(n_kp) + ")");
  for (const Vec3& b : cfg.point_box_m)
    if (!(b.allFinite() && b.minCoeff() >= 0 && b.maxCoeff() <= max_box))
      throw ConfigError(nm.prefix + "point_box_m", format_point(b),
                        "half-widths in [0, " + num(max_box) + "] [m]");

  for (int i = 0; i < 3; ++i) {
    check_field(field_spec("limits.velocity_deg_s"), cfg.limits.velocity_rad_s[i], nm, i);
    check_field(field_spec("limits.acceleration_deg_s2"), cfg.limits.acceleration_rad_s2[i], nm, i);
    check_field(field_spec("limits.jerk_deg_s3"), cfg.limits.jerk_rad_s3[i], nm, i);
  }
  for (int i = 0; i < 3; ++i) check_field(field_spec("offset_box_m"), cfg.offset_box_m[i], nm, i);

  const FieldSpec& fmax = field_spec("intervals.max_factor");
  check_field(field_spec("intervals.min_factor"), cfg.interval_min_factor, nm);
  check_field(fmax, cfg.interval_max_factor, nm);
  if (!(cfg.interval_min_factor < cfg.interval_max_factor))
    throw ConfigError(nm.path(fmax), num(cfg.interval_max_factor),
                      "a number greater than " + nm.path(field_spec("intervals.min_factor")) +
                          " = " + num(cfg.interval_min_factor));

  validate_objective(cfg.objective, nm);
  validate_optimizer(cfg.optimizer, nm);

  const SamplingConfig& s = cfg.sampling;
  check_field(field_spec("sampling.grid_per_span"), static_cast<std::int64_t>(s.grid_per_span), nm);
  check_field(field_spec("sampling.dense_step_s"), s.dense_step_s, nm);
  check_field(field_spec("sampling.grid_margin"), s.grid_margin, nm);
  try {
    admission::check_task(cfg);
  } catch (const ConfigError& e) {
    throw respelled(e, nm);
  }
}
std::string to_yaml(const TaskConfig& cfg) {
  auto d = [](double v) { return format_double(v); };
  auto per_joint = [&](const Vec3& rad) {
    const Vec3 deg(clean_rad2deg(rad[0]), clean_rad2deg(rad[1]), clean_rad2deg(rad[2]));
    if (deg[0] == deg[1] && deg[1] == deg[2]) return d(deg[0]);
    return format_point(deg);
  };
  std::ostringstream os;
  const DeltaGeometry& g = cfg.geometry;
  os << "geometry:  # [m]\n"
     << "  r: " << d(g.base_radius()) << "\n"
     << "  r_t: " << d(g.platform_radius()) << "\n"
     << "  L1: " << d(g.upper_arm()) << "\n"
     << "  L2: " << d(g.lower_arm()) << "\n";
  if (cfg.pick.enabled) {
    os << pick_to_yaml(cfg.pick);
  } else {
    os << "key_points:  # [x, y, z] [m]\n";
    for (const Vec3& p : cfg.key_points) os << "  - " << format_point(p) << "\n";
  }
  os << "limits:  # per joint: one number for all, or [j1, j2, j3]\n"
     << "  velocity_deg_s: " << per_joint(cfg.limits.velocity_rad_s) << "\n"
     << "  acceleration_deg_s2: " << per_joint(cfg.limits.acceleration_rad_s2) << "\n"
     << "  jerk_deg_s3: " << per_joint(cfg.limits.jerk_rad_s3) << "\n";
  if (!cfg.pick.enabled) os << "offset_box_m: " << format_point(cfg.offset_box_m) << "\n";
  os << "intervals:  # bounds of h_i as factors of the baseline's h_i\n"
     << "  min_factor: " << d(cfg.interval_min_factor) << "\n"
     << "  max_factor: " << d(cfg.interval_max_factor) << "\n";
  os << "formulation: " << to_string(cfg.formulation) << "\n";
  os << "objective:\n"
     << "  mode: " << to_string(cfg.objective.mode) << "\n"
     << "  time_weight: " << d(cfg.objective.time_weight) << "\n"
     << "  jerk_weight: " << d(cfg.objective.jerk_weight) << "\n";
  if (cfg.objective.max_duration_s > 0)
    os << "  max_duration_s: " << d(cfg.objective.max_duration_s) << "\n";
  os << "optimizer:\n"
     << "  algorithm: " << cfg.optimizer.algorithm << "\n"
     << "  population: " << cfg.optimizer.population << "\n"
     << "  iterations: " << cfg.optimizer.iterations << "\n"
     << "  seed: " << cfg.optimizer.seed << "\n";
  os << "sampling:\n"
     << "  grid_per_span: " << cfg.sampling.grid_per_span << "\n"
     << "  dense_step_s: " << d(cfg.sampling.dense_step_s) << "\n"
     << "  grid_margin: " << d(cfg.sampling.grid_margin) << "\n";
  return os.str();
}

}  // namespace delta::planning
