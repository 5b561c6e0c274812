#include "planning/pick.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

#include "math/kinematics.hpp"
#include "planning/json.hpp"

namespace delta::planning {

namespace {

constexpr double kMaxHeight_m = 0.5;     // lift, lower
constexpr double kMaxClearance_m = 1.0;  // above the higher station plane
constexpr double kMinSpan_m = 0.01;      // horizontal pick -> place distance
constexpr double kMaxDwell_s = 60.0;
constexpr double kMaxLateral_m = 0.05;
constexpr double kMaxFloor_m = 0.1;
constexpr double kMaxMargin_m = 0.3;

std::string num(double v) {
  return format_double(v);
}

// ---- YAML (the reading rules of config.cpp: exact numbers, unknown keys are errors) -----------

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing (missing)";
  if (n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsMap()) return "a mapping";
  std::string s = "[";
  for (std::size_t i = 0; i < n.size(); ++i)
    s += (i ? ", " : "") + (n[i].IsScalar() ? n[i].Scalar() : describe(n[i]));
  return s + "]";
}

void check_keys(const YAML::Node& n, const std::string& path,
                const std::vector<std::string>& allowed) {
  std::string all;
  for (const std::string& a : allowed) all += (all.empty() ? "" : ", ") + a;
  if (!n.IsMap()) throw ConfigError(path, describe(n), "a mapping with keys " + all);
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : describe(it->first);
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      throw ConfigError(path + "." + k, describe(it->second),
                        "one of the keys " + all + " under " + path);
    if (!seen.insert(k).second)
      throw ConfigError(path + "." + k, "a second entry", "each key once");
  }
}

double read_num(const YAML::Node& n, const std::string& field, const std::string& allowed) {
  if (!n.IsDefined() || !n.IsScalar()) throw ConfigError(field, describe(n), allowed);
  const std::string& t = n.Scalar();
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  double v = 0;
  const auto res = std::from_chars(b, e, v);
  if (b == e || res.ec != std::errc() || res.ptr != e || !std::isfinite(v))
    throw ConfigError(field, describe(n), allowed);
  return v;
}

Vec3 read_point(const YAML::Node& n, const std::string& field) {
  const std::string allowed = "a point [x, y, z] of 3 finite numbers [m]";
  if (!n.IsDefined() || !n.IsSequence() || n.size() != 3)
    throw ConfigError(field, describe(n), allowed);
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i)
    v[static_cast<Eigen::Index>(i)] =
        read_num(n[i], field + "[" + std::to_string(i) + "]", allowed);
  return v;
}

void require_in(double v, double lo, double hi, bool open_lo, const std::string& field,
                const std::string& unit) {
  const bool ok = std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw ConfigError(field, num(v),
                      std::string("a number in ") + (open_lo ? "(" : "[") + num(lo) + ", " +
                          num(hi) + "] [" + unit + "]");
}

/// The transfer axis: the unit horizontal vector pick -> place and the span.
void transfer_axis(const PickRequest& p, Vec3& d, double& span) {
  d = p.place_m - p.pick_m;
  d.z() = 0;
  span = d.norm();
  if (span > 0) d /= span;
}

void require_reachable(const DeltaGeometry& g, const Vec3& point, const std::string& field,
                       const std::string& value, const std::string& what) {
  const IkResult ik = inverse_kinematics(g, point);
  if (!ik.ok()) throw ConfigError(field, value, what + " (" + ik.message + ")");
}

}  // namespace

void validate_pick(const DeltaGeometry& g, const PickRequest& p) {
  if (!p.enabled) return;
  if (!p.pick_m.allFinite())
    throw ConfigError("pick.pick_m", format_point(p.pick_m), "a point of 3 finite numbers [m]");
  if (!p.place_m.allFinite())
    throw ConfigError("pick.place_m", format_point(p.place_m), "a point of 3 finite numbers [m]");
  require_reachable(g, p.pick_m, "pick.pick_m", format_point(p.pick_m),
                    "a point in the workspace (pick unreachable)");
  require_reachable(g, p.place_m, "pick.place_m", format_point(p.place_m),
                    "a point in the workspace (place unreachable)");
  require_in(p.lift_m, 0, kMaxHeight_m, true, "pick.lift_m", "m");
  require_in(p.lower_m, 0, kMaxHeight_m, true, "pick.lower_m", "m");
  require_in(p.clearance_m, 0, kMaxClearance_m, false, "pick.clearance_m", "m");
  require_in(p.dwell_pick_s, 0, kMaxDwell_s, false, "pick.dwell_pick_s", "s");
  require_in(p.dwell_place_s, 0, kMaxDwell_s, false, "pick.dwell_place_s", "s");
  Vec3 d;
  double span = 0;
  transfer_axis(p, d, span);
  if (!(span >= kMinSpan_m))
    throw ConfigError("pick.place_m", format_point(p.place_m),
                      "a point at least " + num(kMinSpan_m) +
                          " m horizontally from the pick (got " + num(span) + " m)");
  const PathTolerances& t = p.tolerances;
  require_in(t.lateral_m, 0, kMaxLateral_m, true, "path_constraints.lateral_tolerance_m", "m");
  require_in(t.floor_m, 0, kMaxFloor_m, false, "path_constraints.floor_tolerance_m", "m");
  require_in(t.workspace_margin_m, 0, kMaxMargin_m, false, "path_constraints.workspace_margin_m",
             "m");
  if (t.swing_max_rad >= 0 || !std::isfinite(t.swing_max_rad))
    require_in(rad2deg(t.swing_max_rad), 0, 90, true, "path_constraints.swing_max_deg", "deg");
  if (t.bend_min_rad >= 0 || !std::isfinite(t.bend_min_rad))
    require_in(rad2deg(t.bend_min_rad), 0, 180, false, "path_constraints.bend_min_deg", "deg");
  if (t.bend_max_rad >= 0 || !std::isfinite(t.bend_max_rad))
    require_in(rad2deg(t.bend_max_rad), 0, 180, true, "path_constraints.bend_max_deg", "deg");
  const PathTolerances r = resolved_tolerances(g, t);
  if (!(r.bend_min_rad < r.bend_max_rad))
    throw ConfigError("path_constraints.bend_max_deg", num(rad2deg(r.bend_max_rad)),
                      "a number greater than bend_min_deg = " + num(rad2deg(r.bend_min_rad)));
  // The stations themselves must meet the workspace and passive-joint limits, or no path can.
  for (const auto& [field, point] : {std::pair<std::string, Vec3>{"pick.pick_m", p.pick_m},
                                     std::pair<std::string, Vec3>{"pick.place_m", p.place_m}}) {
    const PassiveState s = passive_state(g, point);
    if (s.reach_margin_m < r.workspace_margin_m)
      throw ConfigError(
          field, format_point(point),
          "a point at least path_constraints.workspace_margin_m = " + num(r.workspace_margin_m) +
              " m inside the workspace (it has " + num(s.reach_margin_m) + " m)");
    if (s.swing_rad > r.swing_max_rad || s.bend_min_rad < r.bend_min_rad ||
        s.bend_max_rad > r.bend_max_rad)
      throw ConfigError(
          field, format_point(point),
          "a point within the passive joint limits (swing " + num(rad2deg(s.swing_rad)) +
              " deg, bend " + num(rad2deg(s.bend_min_rad)) + ".." + num(rad2deg(s.bend_max_rad)) +
              " deg; limits: swing <= " + num(rad2deg(r.swing_max_rad)) + ", bend in [" +
              num(rad2deg(r.bend_min_rad)) + ", " + num(rad2deg(r.bend_max_rad)) + "])");
  }
}

PickLayout pick_layout(const DeltaGeometry& g, const PickRequest& p) {
  validate_pick(g, p);
  PickLayout L = door_layout(p);
  const double z_top = L.key_points[3].z();
  const std::vector<std::pair<std::size_t, std::string>> checks = {
      {1, "pick.lift_m"},      {2, "pick.lift_m"},  {3, "pick.clearance_m"},
      {4, "pick.clearance_m"}, {5, "pick.lower_m"}, {6, "pick.lower_m"}};
  for (const auto& [i, field] : checks) {
    const Vec3& k = L.key_points[i];
    const double v = field == "pick.lift_m"    ? p.lift_m
                     : field == "pick.lower_m" ? p.lower_m
                                               : p.clearance_m;
    const std::string where =
        field == "pick.clearance_m"
            ? "the transfer height z = " + num(z_top) + " m is above the workspace at " +
                  format_point(k)
            : "the corridor top " + format_point(k) + " is outside the workspace";
    require_reachable(g, k, field, num(v),
                      "a height that keeps the path reachable (" + where + ")");
  }
  return L;
}

PickLayout door_layout(const PickRequest& p) {
  Vec3 d;
  double span = 0;
  transfer_axis(p, d, span);
  const double e = 0.25 * std::min(p.lift_m, p.lower_m);
  const double z_clear = std::max(p.pick_m.z(), p.place_m.z()) + p.clearance_m;
  const double z_top = std::max({z_clear, p.pick_m.z() + p.lift_m, p.place_m.z() + p.lower_m}) + e;
  const double inset_pick =
      std::min(0.3 * span, std::max(e, z_top - (p.pick_m.z() + p.lift_m + e)));
  const double inset_place =
      std::min(0.3 * span, std::max(e, z_top - (p.place_m.z() + p.lower_m + e)));
  const Vec3 up = Vec3::UnitZ();
  Vec3 top_pick = p.pick_m + inset_pick * d;
  top_pick.z() = z_top;
  Vec3 top_place = p.place_m - inset_place * d;
  top_place.z() = z_top;

  PickLayout L;
  L.key_points = {
      p.pick_m,  p.pick_m + p.lift_m * up,         p.pick_m + (p.lift_m + e) * up, top_pick,
      top_place, p.place_m + (p.lower_m + e) * up, p.place_m + p.lower_m * up,     p.place_m};
  const Vec3 zero = Vec3::Zero();
  const Vec3 ext(0, 0, 0.5 * e);
  const Vec3 axes(std::abs(d.x()) > 1e-12 ? 1.0 : 0.0, std::abs(d.y()) > 1e-12 ? 1.0 : 0.0, 0.0);
  const Vec3 box_pick = 0.5 * inset_pick * axes + Vec3(0, 0, e);
  const Vec3 box_place = 0.5 * inset_place * axes + Vec3(0, 0, e);
  L.boxes_m = {zero, zero, ext, box_pick, box_place, ext, zero, zero};
  return L;
}

void apply_pick(TaskConfig& cfg) {
  if (!cfg.pick.enabled) return;
  const PickLayout L = pick_layout(cfg.geometry, cfg.pick);
  cfg.key_points = L.key_points;
  cfg.point_box_m = L.boxes_m;
}

PickRequest parse_pick(const YAML::Node& n, const YAML::Node& c) {
  PickRequest p;
  p.enabled = true;
  check_keys(
      n, "pick",
      {"pick_m", "place_m", "lift_m", "lower_m", "clearance_m", "dwell_pick_s", "dwell_place_s"});
  const std::string m = "a finite number [m]";
  p.pick_m = read_point(n["pick_m"], "pick.pick_m");
  p.place_m = read_point(n["place_m"], "pick.place_m");
  p.lift_m = read_num(n["lift_m"], "pick.lift_m", m);
  p.lower_m = read_num(n["lower_m"], "pick.lower_m", m);
  p.clearance_m = read_num(n["clearance_m"], "pick.clearance_m", m);
  if (n["dwell_pick_s"])
    p.dwell_pick_s = read_num(n["dwell_pick_s"], "pick.dwell_pick_s", "a finite number [s]");
  if (n["dwell_place_s"])
    p.dwell_place_s = read_num(n["dwell_place_s"], "pick.dwell_place_s", "a finite number [s]");
  if (c.IsDefined() && !c.IsNull()) {
    const std::string f = "path_constraints";
    check_keys(c, f,
               {"lateral_tolerance_m", "floor_tolerance_m", "workspace_margin_m", "swing_max_deg",
                "bend_min_deg", "bend_max_deg"});
    PathTolerances& t = p.tolerances;
    if (c["lateral_tolerance_m"])
      t.lateral_m = read_num(c["lateral_tolerance_m"], f + ".lateral_tolerance_m", m);
    if (c["floor_tolerance_m"])
      t.floor_m = read_num(c["floor_tolerance_m"], f + ".floor_tolerance_m", m);
    if (c["workspace_margin_m"])
      t.workspace_margin_m = read_num(c["workspace_margin_m"], f + ".workspace_margin_m", m);
    const std::string a = "a finite number [deg]";
    if (c["swing_max_deg"])
      t.swing_max_rad = deg2rad(read_num(c["swing_max_deg"], f + ".swing_max_deg", a));
    if (c["bend_min_deg"])
      t.bend_min_rad = deg2rad(read_num(c["bend_min_deg"], f + ".bend_min_deg", a));
    if (c["bend_max_deg"])
      t.bend_max_rad = deg2rad(read_num(c["bend_max_deg"], f + ".bend_max_deg", a));
  }
  return p;
}

std::string pick_to_yaml(const PickRequest& p) {
  std::ostringstream os;
  os << "pick:  # the key points are generated from it\n"
     << "  pick_m: " << format_point(p.pick_m) << "\n"
     << "  place_m: " << format_point(p.place_m) << "\n"
     << "  lift_m: " << num(p.lift_m) << "\n"
     << "  lower_m: " << num(p.lower_m) << "\n"
     << "  clearance_m: " << num(p.clearance_m) << "\n"
     << "  dwell_pick_s: " << num(p.dwell_pick_s) << "\n"
     << "  dwell_place_s: " << num(p.dwell_place_s) << "\n";
  const PathTolerances& t = p.tolerances;
  os << "path_constraints:\n"
     << "  lateral_tolerance_m: " << num(t.lateral_m) << "\n"
     << "  floor_tolerance_m: " << num(t.floor_m) << "\n"
     << "  workspace_margin_m: " << num(t.workspace_margin_m) << "\n";
  if (t.swing_max_rad >= 0)
    os << "  swing_max_deg: " << num(clean_rad2deg(t.swing_max_rad)) << "\n";
  if (t.bend_min_rad >= 0) os << "  bend_min_deg: " << num(clean_rad2deg(t.bend_min_rad)) << "\n";
  if (t.bend_max_rad >= 0) os << "  bend_max_deg: " << num(clean_rad2deg(t.bend_max_rad)) << "\n";
  return os.str();
}

const std::vector<std::string>& named_tasks() {
  static const std::vector<std::string> names = {"standard-cycle", "cycle-90-400-90", "paper-pick"};
  return names;
}

TaskConfig named_task(const std::string& name) {
  TaskConfig cfg;
  cfg.limits.velocity_rad_s.setConstant(deg2rad(600));
  cfg.limits.acceleration_rad_s2.setConstant(deg2rad(2000));
  cfg.limits.jerk_rad_s3.setConstant(deg2rad(15000));
  PickRequest& p = cfg.pick;
  p.enabled = true;
  if (name == "standard-cycle") {
    // 25 mm up, 305 mm across, 25 mm down, centred under the base in the paper's plane.
    p.pick_m = Vec3(0.0, 0.1525, -1.25);
    p.place_m = Vec3(0.0, -0.1525, -1.25);
    p.lift_m = p.lower_m = p.clearance_m = 0.025;
  } else if (name == "cycle-90-400-90") {
    p.pick_m = Vec3(0.0, 0.2, -1.25);
    p.place_m = Vec3(0.0, -0.2, -1.25);
    p.lift_m = p.lower_m = p.clearance_m = 0.09;
  } else if (name == "paper-pick") {
    // Table 5's door: 50 mm up at y = 0.3, over z = -1.15, 50 mm down at y = -0.3.
    p.pick_m = Vec3(-0.02, 0.30, -1.25);
    p.place_m = Vec3(-0.02, -0.30, -1.25);
    p.lift_m = p.lower_m = 0.05;
    p.clearance_m = 0.10;
  } else {
    std::string all;
    for (const std::string& n : named_tasks()) all += (all.empty() ? "" : ", ") + n;
    throw ConfigError("task", "'" + name + "'", "one of " + all);
  }
  apply_pick(cfg);
  validate(cfg);
  return cfg;
}

CycleTime cycle_time(double motion_duration_s, const PickRequest& pick) {
  CycleTime c;
  c.cycle_time_s = 2.0 * motion_duration_s + pick.dwell_pick_s + pick.dwell_place_s;
  c.picks_per_min = c.cycle_time_s > 0 ? 60.0 / c.cycle_time_s : 0.0;
  return c;
}

}  // namespace delta::planning
