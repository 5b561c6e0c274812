#include "planning/fields.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "math/types.hpp"
#include "planning/admission.hpp"
#include "planning/config.hpp"
#include "planning/json.hpp"

namespace delta::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 180.0 / 3.14159265358979323846;  // rad -> deg (as math/rad2deg)
// The admission ranges of the robot's numbers (planning/admission.hpp), in SI units.
constexpr double kMinLen = admission::kMinLengthM, kMaxLen = admission::kMaxLengthM;
constexpr double kMinLim = deg2rad(admission::kMinLimitDeg);

// clang-format off
// key, yaml, cli, idl, integer, lo, hi, lo_open, hi_open, unit, yaml_unit, index, note, yaml_factor
const std::vector<FieldSpec> kFields = {
  {"geometry.r", "geometry.r", "", "task.geometry.base_radius_m",
   FieldKind::real, kMinLen, kMaxLen, false, false, "m", "", FieldIndex::none, "", 1},
  {"geometry.r_t", "geometry.r_t", "", "task.geometry.platform_radius_m",
   FieldKind::real, kMinLen, kMaxLen, false, false, "m", "", FieldIndex::none, "", 1},
  {"geometry.L1", "geometry.L1", "", "task.geometry.upper_arm_m",
   FieldKind::real, kMinLen, kMaxLen, false, false, "m", "", FieldIndex::none, "", 1},
  {"geometry.L2", "geometry.L2", "", "task.geometry.lower_arm_m",
   FieldKind::real, kMinLen, kMaxLen, false, false, "m", "", FieldIndex::none, "", 1},
  {"key_points", "key_points", "", "task.key_points_m",
   FieldKind::count, 3, admission::kMaxKeyPoints, false, false, "", "", FieldIndex::item, "(n+1 key points of a door-type path)", 1},
  {"limits.velocity_deg_s", "limits.velocity_deg_s", "", "task.limits.velocity_rad_s",
   FieldKind::real, kMinLim, deg2rad(admission::kMaxVelocityDegS), false, false, "rad/s", "deg/s", FieldIndex::component, "", kDeg},
  {"limits.acceleration_deg_s2", "limits.acceleration_deg_s2", "",
   "task.limits.acceleration_rad_s2",
   FieldKind::real, kMinLim, deg2rad(admission::kMaxAccelerationDegS2), false, false, "rad/s^2", "deg/s^2", FieldIndex::component, "", kDeg},
  {"limits.jerk_deg_s3", "limits.jerk_deg_s3", "", "task.limits.jerk_rad_s3",
   FieldKind::real, kMinLim, deg2rad(admission::kMaxJerkDegS3), false, false, "rad/s^3", "deg/s^3", FieldIndex::component, "", kDeg},
  {"offset_box_m", "offset_box_m", "", "task.offset_box_m",
   FieldKind::real, 0, 0.5, false, false, "m", "", FieldIndex::component, "", 1},
  {"intervals.min_factor", "intervals.min_factor", "", "task.interval_min_factor",
   FieldKind::real, 0, 1, true, false, "", "", FieldIndex::none, "", 1},
  {"intervals.max_factor", "intervals.max_factor", "", "task.interval_max_factor",
   FieldKind::real, 1, 100, false, false, "", "", FieldIndex::none, "", 1},
  {"objective.time_weight", "objective.time_weight", "--time-weight",
   "task.objective.time_weight",
   FieldKind::real, 0, 1, false, false, "", "", FieldIndex::none, "", 1},
  {"objective.jerk_weight", "objective.jerk_weight", "--jerk-weight",
   "task.objective.jerk_weight",
   FieldKind::real, 0, 1, false, false, "", "", FieldIndex::none, "", 1},
  {"objective.max_duration_s", "objective.max_duration_s", "--max-duration",
   "task.objective.max_duration_s",
   FieldKind::real, 0, kInf, true, false, "s", "", FieldIndex::none, "", 1},
  {"objective.mode", "objective.mode", "--objective", "task.objective.mode",
   FieldKind::text, 0, 0, false, false, "", "", FieldIndex::none,
   "weighted, min-jerk or min-time", 1},
  {"formulation", "formulation", "--formulation", "task.formulation",
   FieldKind::text, 0, 0, false, false, "", "", FieldIndex::none, "shape-scale or paper", 1},
  {"optimizer.algorithm", "optimizer.algorithm", "--algorithm", "task.optimizer.algorithm",
   FieldKind::text, 0, 0, false, false, "", "", FieldIndex::none, "an algorithm name", 1},
  {"optimizer.seed", "optimizer.seed", "--seed", "task.optimizer.seed",
   FieldKind::text, 0, 0, false, false, "", "", FieldIndex::none,
   "an integer in [0, 18446744073709551615]", 1},
  {"optimizer.population", "optimizer.population", "--population", "task.optimizer.population",
   FieldKind::integer, 4, 10000, false, false, "", "", FieldIndex::none, "", 1},
  {"optimizer.iterations", "optimizer.iterations", "--iterations", "task.optimizer.iterations",
   FieldKind::integer, 1, 100000, false, false, "", "", FieldIndex::none, "", 1},
  {"optimizer.fractional_order", "", "", "task.optimizer.fractional_order",
   FieldKind::real, 0, 1, true, true, "", "", FieldIndex::none, "(or < 0 for the default)", 1},
  {"optimizer.secondary_evaluations", "", "", "task.optimizer.secondary_evaluations",
   FieldKind::integer, 2, 100000, false, false, "", "", FieldIndex::none, "(or 0 for 2 d + 9)", 1},
  {"sampling.grid_per_span", "sampling.grid_per_span", "", "task.grid_per_span",
   FieldKind::integer, 2, 64, false, false, "", "", FieldIndex::none, "", 1},
  {"sampling.dense_step_s", "sampling.dense_step_s", "", "task.dense_step_s",
   FieldKind::real, admission::kMinDenseStepS, 1e-4, false, false, "s", "", FieldIndex::none, "", 1},
  {"sampling.grid_margin", "sampling.grid_margin", "", "task.grid_margin",
   FieldKind::real, 0, 0.01, false, false, "", "", FieldIndex::none, "", 1},
  {"islands.islands", "", "--islands", "islands.islands",
   FieldKind::integer, 1, 10000, false, false, "", "", FieldIndex::none, "(at most the population)", 1},
  {"islands.migration_interval", "", "--migration-interval", "islands.migration_interval",
   FieldKind::integer, 1, 100000000, false, false, "generations per epoch", "", FieldIndex::none, "", 1},
  {"islands.max_workers", "", "--max-workers", "islands.max_workers",
   FieldKind::integer, 0, 4096, false, false, "", "", FieldIndex::none, "(0 = the planner's own threads)", 1},
  {"pareto_points", "", "--pareto", "pareto_points",
   FieldKind::integer, 2, 100, false, false, "", "", FieldIndex::none, "(or 0 for one plan)", 1},
  {"time_limit_s", "", "--time-limit", "time_limit_s",
   FieldKind::real, 0, 86400, false, false, "s", "", FieldIndex::none, "(0 = none)", 1},
  {"belt.object.velocity_m_s", "", "", "belt.object_velocity_m_s",
   FieldKind::real, -2, 2, false, false, "m/s", "", FieldIndex::component, "(horizontal: z = 0)", 1},
  {"belt.object.stamp_s", "", "", "belt.object_stamp_s",
   FieldKind::real, -1e10, 1e10, false, false, "s", "", FieldIndex::none, "(the cell's clock)", 1},
  {"belt.start_time_s", "", "", "belt.start_time_s",
   FieldKind::real, -1e10, 1e10, false, false, "s", "", FieldIndex::none, "(the cell's clock)", 1},
  {"belt.dwell_s", "", "", "belt.dwell_s",
   FieldKind::real, 0, 1, false, false, "s", "", FieldIndex::none, "", 1},
};
// clang-format on

/// A bound as written in a range: integers in full, reals as the shortest "%g" text that reads
/// back the same (0.0001, not 1e-04).
std::string bound_text(const FieldSpec& f, double v) {
  if (f.kind != FieldKind::real || (v == std::floor(v) && std::fabs(v) < 1e15))
    return std::to_string(static_cast<std::int64_t>(v));
  char buf[64];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

const std::vector<FieldSpec>& request_fields() {
  return kFields;
}

const FieldSpec& field_spec(const std::string& key) {
  for (const FieldSpec& f : kFields)
    if (key == f.key) return f;
  throw std::logic_error("planning::field_spec: no field " + key);
}

std::string FieldNaming::path(const FieldSpec& f, int index) const {
  std::string p;
  switch (spelling) {
    case Spelling::yaml:
      p = f.yaml[0] ? f.yaml : f.key;
      break;
    case Spelling::cli:
      if (f.cli[0] && flags_given.count(f.cli)) return f.cli;  // a flag has no index
      p = f.yaml[0] ? f.yaml : f.key;
      break;
    case Spelling::idl:
      p = f.idl[0] ? f.idl : f.key;
      break;
  }
  if (index >= 0) {
    if (f.index == FieldIndex::component && spelling == Spelling::idl) {
      static const char* axis[] = {".x", ".y", ".z"};
      p += axis[index % 3];
    } else {
      p += "[" + std::to_string(index) + "]";
    }
  }
  return prefix + p;
}

std::string FieldNaming::unit(const FieldSpec& f) const {
  return spelling != Spelling::idl && f.yaml_unit[0] ? f.yaml_unit : f.unit;
}

std::string FieldNaming::value(const FieldSpec& f, double stored) const {
  if (f.kind == FieldKind::count)
    return std::to_string(static_cast<std::int64_t>(stored)) + " points";
  if (f.kind == FieldKind::integer && std::isfinite(stored) && stored == std::floor(stored))
    return std::to_string(static_cast<std::int64_t>(stored));
  if (spelling != Spelling::idl && f.yaml_factor != 1 && std::isfinite(stored)) {
    const double shown = clean_rad2deg(stored);
    return format_double(shown);
  }
  return format_double(stored);
}

std::string allowed_text(const FieldSpec& f, const FieldNaming& naming) {
  if (f.kind == FieldKind::text) return f.note;
  if (f.kind == FieldKind::count)
    return bound_text(f, f.lo) + " to " + bound_text(f, f.hi) + " points " + f.note;
  std::string s;
  const double lo = f.lo, hi = f.hi;
  const bool in_degrees = naming.spelling != Spelling::idl && f.yaml_factor != 1;
  const auto shown = [&](double stored) { return in_degrees ? clean_rad2deg(stored) : stored; };
  if (std::isinf(hi)) {
    s = std::string(f.kind == FieldKind::integer ? "an integer " : "a finite number ") +
        (f.lo_open ? "> " : ">= ") + bound_text(f, shown(lo));
  } else {
    s = std::string(f.kind == FieldKind::integer ? "an integer in " : "a number in ") +
        (f.lo_open ? "(" : "[") + bound_text(f, shown(lo)) + ", " + bound_text(f, shown(hi)) +
        (f.hi_open ? ")" : "]");
  }
  const std::string unit = naming.unit(f);
  if (!unit.empty()) s += " [" + unit + "]";
  if (f.note[0]) s += std::string(" ") + f.note;
  return s;
}

bool in_range(const FieldSpec& f, double v) {
  if (!std::isfinite(v)) return false;
  if (f.lo_open ? !(v > f.lo) : !(v >= f.lo)) return false;
  if (f.hi_open ? !(v < f.hi) : !(v <= f.hi)) return false;
  return f.kind == FieldKind::real || v == std::floor(v);
}

void check_field(const FieldSpec& f, double stored, const FieldNaming& naming, int index) {
  if (!in_range(f, stored))
    throw ConfigError(naming.path(f, index), naming.value(f, stored), allowed_text(f, naming));
}

void check_field(const FieldSpec& f, std::int64_t stored, const FieldNaming& naming, int index) {
  const bool ok = static_cast<double>(stored) >= f.lo && static_cast<double>(stored) <= f.hi &&
                  (!f.lo_open || static_cast<double>(stored) > f.lo) &&
                  (!f.hi_open || static_cast<double>(stored) < f.hi);
  if (!ok)
    throw ConfigError(naming.path(f, index), naming.value(f, static_cast<double>(stored)),
                      allowed_text(f, naming));
}

void check_algorithm_options(const optim::AlgorithmOptions& a, const FieldNaming& naming) {
  if (!(a.fractional_order < 0))
    check_field(field_spec("optimizer.fractional_order"), a.fractional_order, naming);
  if (a.secondary_evaluations != 0)
    check_field(field_spec("optimizer.secondary_evaluations"),
                static_cast<std::int64_t>(a.secondary_evaluations), naming);
}

ConfigError respelled(const ConfigError& e, const FieldNaming& naming) {
  const std::string& field = e.field();
  const std::size_t bracket = field.find('[');
  const std::string base = field.substr(0, bracket);
  int index = -1;
  std::string rest;
  if (bracket != std::string::npos) {
    const std::size_t close = field.find(']', bracket);
    index = std::stoi(field.substr(bracket + 1, close - bracket - 1));
    rest = field.substr(close + 1);
  }
  for (const FieldSpec& f : kFields) {
    if (base == f.yaml || base == f.key)
      return ConfigError(naming.path(f, index) + rest, e.value(), e.allowed(),
                         e.outside_workspace());
  }
  static const std::pair<const char*, const char*> kGroups[] = {{"objective", "task.objective"},
                                                                {"geometry", "task.geometry"}};
  if (naming.spelling == Spelling::idl)
    for (const auto& [yaml, idl] : kGroups)
      if (field == yaml)
        return ConfigError(naming.prefix + idl, e.value(), e.allowed(), e.outside_workspace());
  return ConfigError(naming.prefix + field, e.value(), e.allowed(), e.outside_workspace());
}

}  // namespace delta::planning
