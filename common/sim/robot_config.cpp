#include "sim/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "math/kinematics.hpp"
#include "planning/admission.hpp"
#include "planning/json.hpp"
#include "planning/strict_yaml.hpp"

#ifndef DELTA_ROBOT_CONFIG_DEFAULT
#define DELTA_ROBOT_CONFIG_DEFAULT "deploy/config/robot.yaml"
#endif

namespace delta::sim {
namespace {

using planning::ConfigError;
using planning::format_double;

void check_keys(const YAML::Node& n, const std::string& where,
                const std::vector<std::string>& keys) {
  std::string all;
  for (const auto& k : keys) all += (all.empty() ? "" : ", ") + k;
  if (!n.IsDefined() || !n.IsMap())
    throw ConfigError(where, "not a mapping", "a mapping with keys " + all);
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (std::find(keys.begin(), keys.end(), k) == keys.end())
      throw ConfigError(where.empty() ? k : where + "." + k, "an unknown key", "one of " + all);
  }
  for (const auto& k : keys)
    if (!n[k])
      throw ConfigError(where.empty() ? k : where + "." + k, "nothing (missing)", "a value");
}

double number(const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar() || planning::is_quoted_scalar(n))
    throw ConfigError(field, n.IsScalar() ? "'" + n.Scalar() + "'" : "not a number", "a number");
  try {
    std::size_t used = 0;
    const double v = std::stod(n.Scalar(), &used);
    if (used == n.Scalar().size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw ConfigError(field, "'" + n.Scalar() + "'", "a finite number");
}

Vec3 per_joint_deg(const YAML::Node& n, const std::string& field, int order) {
  Vec3 v;
  if (n.IsScalar()) {
    v.setConstant(number(n, field));
    planning::admission::check_limit_deg(v[0], order, field);
  } else if (n.IsSequence() && n.size() == 3) {
    for (int i = 0; i < 3; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      v[i] = number(n[static_cast<std::size_t>(i)], f);
      planning::admission::check_limit_deg(v[i], order, f);
    }
  } else {
    throw ConfigError(field, "not a number or a list of 3", "a number or [j1, j2, j3]");
  }
  return v * (kPi / 180.0);
}

}  // namespace

std::string default_robot_config_path() {
  const char* env = std::getenv("DELTA_ROBOT_CONFIG");
  return env && *env ? std::string(env) : std::string(DELTA_ROBOT_CONFIG_DEFAULT);
}

RobotConfig load_robot_config(const std::string& path) {
  const YAML::Node root = planning::load_strict_yaml(path);
  RobotConfig rc;
  rc.source = path;
  try {
    check_keys(root, "", {"geometry", "limits", "joint_range_deg", "drive"});
    const YAML::Node g = root["geometry"];
    check_keys(g, "geometry", {"r", "r_t", "L1", "L2"});
    double len[4];
    const char* names[4] = {"r", "r_t", "L1", "L2"};
    for (int i = 0; i < 4; ++i) {
      len[i] = number(g[names[i]], std::string("geometry.") + names[i]);
      planning::admission::check_length(len[i], std::string("geometry.") + names[i]);
    }
    try {
      rc.geometry = DeltaGeometry(len[0], len[1], len[2], len[3]);
    } catch (const std::invalid_argument& e) {
      throw ConfigError("geometry", "r, r_t, L1, L2",
                        std::string("a valid Delta geometry (") + e.what() + ")");
    }
    const YAML::Node l = root["limits"];
    check_keys(l, "limits", {"velocity_deg_s", "acceleration_deg_s2", "jerk_deg_s3"});
    rc.limits.velocity_rad_s = per_joint_deg(l["velocity_deg_s"], "limits.velocity_deg_s", 1);
    rc.limits.acceleration_rad_s2 =
        per_joint_deg(l["acceleration_deg_s2"], "limits.acceleration_deg_s2", 2);
    rc.limits.jerk_rad_s3 = per_joint_deg(l["jerk_deg_s3"], "limits.jerk_deg_s3", 3);
    const YAML::Node r = root["joint_range_deg"];
    if (!r.IsSequence() || r.size() != 2)
      throw ConfigError("joint_range_deg", "not a list of 2", "[min, max] [deg]");
    const double lo = number(r[0], "joint_range_deg[0]"), hi = number(r[1], "joint_range_deg[1]");
    if (!(lo >= -180 && hi <= 180 && lo < hi))
      throw ConfigError("joint_range_deg", "[" + format_double(lo) + ", " + format_double(hi) + "]",
                        "-180 <= min < max <= 180 [deg]");
    rc.q_min_rad = lo * kPi / 180.0;
    rc.q_max_rad = hi * kPi / 180.0;
    const YAML::Node d = root["drive"];
    check_keys(d, "drive", {"executor", "jump_deg", "rate_tolerance"});
    if (!d["executor"].IsScalar() || d["executor"].Scalar().empty())
      throw ConfigError("drive.executor", "empty", "the executor's participant name");
    rc.executor = d["executor"].Scalar();
    const double jump = number(d["jump_deg"], "drive.jump_deg");
    if (!(jump > 0 && jump <= 10))
      throw ConfigError("drive.jump_deg", format_double(jump), "a number in (0, 10] [deg]");
    rc.jump_rad = jump * kPi / 180.0;
    rc.rate_tolerance = number(d["rate_tolerance"], "drive.rate_tolerance");
    if (!(rc.rate_tolerance >= 0 && rc.rate_tolerance <= 0.5))
      throw ConfigError("drive.rate_tolerance", format_double(rc.rate_tolerance),
                        "a number in [0, 0.5]");
  } catch (const ConfigError& e) {
    throw ConfigError(e.field(), e.value() + " in robot config '" + path + "'", e.allowed());
  }
  return rc;
}

planning::JointLimits effective_limits(const planning::JointLimits& a, const RobotConfig& robot) {
  planning::JointLimits l;
  l.velocity_rad_s = a.velocity_rad_s.cwiseMin(robot.limits.velocity_rad_s);
  l.acceleration_rad_s2 = a.acceleration_rad_s2.cwiseMin(robot.limits.acceleration_rad_s2);
  l.jerk_rad_s3 = a.jerk_rad_s3.cwiseMin(robot.limits.jerk_rad_s3);
  return l;
}

std::string geometry_mismatch(const DeltaGeometry& q, const RobotConfig& robot) {
  const DeltaGeometry& g = robot.geometry;
  const double req[4] = {q.base_radius(), q.platform_radius(), q.upper_arm(), q.lower_arm()};
  const double own[4] = {g.base_radius(), g.platform_radius(), g.upper_arm(), g.lower_arm()};
  const char* names[4] = {"base_radius_m", "platform_radius_m", "upper_arm_m", "lower_arm_m"};
  for (int i = 0; i < 4; ++i)
    if (!(std::abs(req[i] - own[i]) <= 1e-9))
      return std::string("geometry.") + names[i] + " = " + format_double(req[i]) +
             " m differs from the robot's " + format_double(own[i]) + " m (robot config '" +
             robot.source + "'): a plan for another robot is refused";
  return {};
}

std::string joint_range_violation(const CheckedPlan& plan, const RobotConfig& robot) {
  const double T = plan.motion.duration();
  const int n = static_cast<int>(std::ceil(T / 1e-3));
  JointJet jj;
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(T, k * 1e-3);
    if (joint_jet(robot.geometry, plan.motion.evaluate(t), jj) >= 0) continue;  // checked elsewhere
    for (int j = 0; j < 3; ++j)
      if (jj.q[j] < robot.q_min_rad || jj.q[j] > robot.q_max_rad) {
        std::ostringstream os;
        os << "joint " << j + 1 << " reaches " << format_double(jj.q[j] * 180.0 / kPi)
           << " deg at t = " << format_double(t) << " s, outside the robot's range ["
           << format_double(robot.q_min_rad * 180.0 / kPi) << ", "
           << format_double(robot.q_max_rad * 180.0 / kPi) << "] deg";
        return os.str();
      }
  }
  return {};
}

CheckedPlan admit_plan(ExecutionPlan plan, const RobotConfig& robot) {
  if (std::string why = geometry_mismatch(plan.geometry, robot); !why.empty()) {
    CheckedPlan out;
    out.plan = plan;
    out.status = PlanCheckStatus::invalid;
    out.field = "geometry";
    out.message = std::move(why);
    return out;
  }
  plan.limits = effective_limits(plan.limits, robot);
  CheckedPlan out = check_plan(plan);
  if (!out.ok()) {
    out.message = "(against min(request, robot) limits) " + out.message;
    return out;
  }
  if (std::string why = joint_range_violation(out, robot); !why.empty()) {
    out.status = PlanCheckStatus::limits_violated;
    out.field = "joint_range";
    out.message = std::move(why);
  }
  return out;
}

}  // namespace delta::sim
