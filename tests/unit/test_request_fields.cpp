// The one range table (planning/fields.hpp) seen from every way a request arrives: a value just
// outside each field's range is refused with the same message from the YAML file, deltactl's
// flags and the IDL decoder (over DDS), modulo the spelling of the path (and of the unit of the
// per-joint limits). And a request survives the IDL round trip exactly.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "convert.hpp"  // services/planner: the planner's request decoding (islands, time limit)
#include "IslandPubSubTypes.h"
#include "dds/convert.hpp"
#include "dds/raw_type.hpp"
#include "dds/status.hpp"
#include "optim/benchmark_functions.hpp"
#include "optim/rng.hpp"
#include "planning/admission.hpp"
#include "planning/belt_pick.hpp"
#include "planning/config.hpp"
#include "planning/pick.hpp"
#include "planning/fields.hpp"
#include "planning/json.hpp"
#include "planning_fixtures.hpp"

namespace delta {
namespace {

using planning::ConfigError;
using planning::FieldKind;
using planning::FieldSpec;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Values just outside a field's range: an open bound itself, else the next representable value
/// (the next integer for integers). Fields whose 0 means "not given" use the value below 0.
std::vector<double> just_outside(const FieldSpec& f) {
  const bool whole = f.kind != FieldKind::real;
  const std::string key = f.key;
  std::vector<double> v;
  if (key == "objective.max_duration_s") {
    v.push_back(std::nextafter(0.0, -kInf));  // 0 = not given (min-jerk requires it)
  } else if (key == "optimizer.fractional_order") {
    v.push_back(0.0);  // < 0 = the default, so only the bound itself is outside below
  } else {
    v.push_back(whole ? f.lo - 1 : f.lo_open ? f.lo : std::nextafter(f.lo, -kInf));
  }
  if (std::isfinite(f.hi))
    v.push_back(whole ? f.hi + 1 : f.hi_open ? f.hi : std::nextafter(f.hi, kInf));
  if (f.yaml_factor != 1) {
    // A field in degrees in the file: the next degree value outside each (closed) bound, so
    // that the file can state it exactly (not every radian value has a degree value).
    for (double& x : v) {
      const double bound = x < f.lo ? f.lo : f.hi;
      const double away = x < f.lo ? -kInf : kInf;
      double d = planning::clean_rad2deg(bound);
      do d = std::nextafter(d, away); while (deg2rad(d) == bound);
      x = deg2rad(d);
    }
  }
  return v;
}

std::string text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// "<path>: got <rest>" -> rest, checking the path.
std::string tail_after(const std::string& message, const std::string& path) {
  const std::string head = path + ": got ";
  EXPECT_EQ(message.rfind(head, 0), 0u) << message << " (expected the path " << path << ")";
  return message.rfind(head, 0) == 0 ? message.substr(head.size()) : message;
}

std::string unit_free(std::string s, const FieldSpec& f) {
  for (const char* u : {f.unit, f.yaml_unit}) {
    const std::string unit = std::string("[") + u + "]";
    if (unit == "[]") continue;
    for (std::size_t p = s.find(unit); p != std::string::npos; p = s.find(unit))
      s.replace(p, unit.size(), "[<unit>]");
  }
  return s;
}

/// A list of n distinct reachable key points (a small circle under the base).
YAML::Node key_points(int n) {
  YAML::Node list;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979 * i / n;
    YAML::Node p;
    p.push_back(0.05 * std::cos(a));
    p.push_back(0.05 * std::sin(a));
    p.push_back(-1.2);
    list.push_back(p);
  }
  return list;
}

// ---- the YAML file --------------------------------------------------------------------------

std::string yaml_message(const FieldSpec& f, double v) {
  YAML::Node root = YAML::LoadFile(test::paper_yaml_path());
  const std::string path = f.yaml;
  if (f.kind == FieldKind::count) {
    root["key_points"] = key_points(static_cast<int>(v));
  } else {
    const std::size_t dot = path.find('.');
    YAML::Node node = dot == std::string::npos ? root : root[path.substr(0, dot)];
    const std::string leaf = dot == std::string::npos ? path : path.substr(dot + 1);
    const std::string value = f.kind == FieldKind::integer
                                  ? std::to_string(static_cast<long long>(v))
                                  : text(f.yaml_factor != 1 ? planning::clean_rad2deg(v) : v);
    if (f.index == planning::FieldIndex::component) {
      YAML::Node list = YAML::Load("[" + value + ", 1, 1]");
      if (leaf == "offset_box_m") list = YAML::Load("[" + value + ", 0.05, 0.05]");
      if (leaf.rfind("velocity", 0) == 0) list = YAML::Load("[" + value + ", 600, 600]");
      if (leaf.rfind("acceleration", 0) == 0) list = YAML::Load("[" + value + ", 2000, 2000]");
      if (leaf.rfind("jerk", 0) == 0) list = YAML::Load("[" + value + ", 15000, 15000]");
      node[leaf] = list;
    } else {
      node[leaf] = YAML::Load(value);
    }
  }
  try {
    planning::parse_config(root);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

// ---- deltactl's flags -----------------------------------------------------------------------

std::string json_string_member(const std::string& json, const std::string& name) {
  const std::string key = "\"" + name + "\":\"";
  std::size_t p = json.find(key);
  if (p == std::string::npos) return "";
  std::string out;
  for (p += key.size(); p < json.size() && json[p] != '"'; ++p) {
    if (json[p] == '\\' && p + 1 < json.size()) ++p;
    out += json[p];
  }
  return out;
}

std::string cli_message(const FieldSpec& f, double v) {
  const std::string value =
      f.kind == FieldKind::integer ? std::to_string(static_cast<long long>(v)) : text(v);
  const std::string cmd = std::string(DELTA_DELTACTL) + " plan --config " +
                          test::paper_yaml_path() + " --local --json --quiet --algorithm none " +
                          f.cli + " " + value + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "popen failed";
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  pclose(p);
  const std::string status = json_string_member(out, "status");
  if (status == "ok") return "accepted";
  EXPECT_EQ(status, "invalid_argument") << out;
  return json_string_member(out, "message");
}

// ---- the IDL (over DDS) ---------------------------------------------------------------------

using IdlSetter = std::function<void(idl::PlanRequest&, double)>;

/// A valid belt pick request (the standard cycle's pick for the place and heights, an object
/// upstream of it at 0.2 m/s) written into `r`.
planning::BeltPickRequest valid_belt_pick() {
  const planning::TaskConfig cfg = planning::named_task("standard-cycle");
  planning::BeltPickRequest b;
  b.pick = cfg.pick;
  b.object.id = 3;
  b.object.position_m = cfg.pick.pick_m + Vec3(-0.26, 0, 0);
  b.object.velocity_m_s = Vec3(0.2, 0, 0);
  b.start_m = cfg.pick.place_m;
  return b;
}
idl::PlanRequest& belt_request(idl::PlanRequest& r) {
  const planning::TaskConfig cfg = planning::named_task("standard-cycle");
  optim::AlgorithmOptions a;
  a.population = cfg.optimizer.population;
  r.task(dds::to_idl(cfg, a));
  const planning::BeltPickRequest b = valid_belt_pick();
  r.belt().enabled(true);
  r.belt().object_id(b.object.id);
  r.belt().object_position_m(dds::to_idl(b.object.position_m));
  r.belt().object_velocity_m_s(dds::to_idl(b.object.velocity_m_s));
  r.belt().start_m(dds::to_idl(b.start_m));
  r.belt().dwell_s(b.dwell_s);
  return r;
}

int as_int(double v) {
  return static_cast<int>(v);
}

/// How to set each field in a PlanRequest (every field of the table with a range must be here).
const std::map<std::string, IdlSetter>& idl_setters() {
  static const std::map<std::string, IdlSetter> m = {
      {"geometry.r", [](auto& r, double v) { r.task().geometry().base_radius_m(v); }},
      {"geometry.r_t", [](auto& r, double v) { r.task().geometry().platform_radius_m(v); }},
      {"geometry.L1", [](auto& r, double v) { r.task().geometry().upper_arm_m(v); }},
      {"geometry.L2", [](auto& r, double v) { r.task().geometry().lower_arm_m(v); }},
      {"key_points",
       [](auto& r, double v) {
         r.task().key_points_m().clear();
         const YAML::Node kp = key_points(as_int(v));
         for (std::size_t i = 0; i < kp.size(); ++i)
           r.task().key_points_m().push_back(dds::to_idl(
               Vec3(kp[i][0].as<double>(), kp[i][1].as<double>(), kp[i][2].as<double>())));
       }},
      {"limits.velocity_deg_s", [](auto& r, double v) { r.task().limits().velocity_rad_s().x(v); }},
      {"limits.acceleration_deg_s2",
       [](auto& r, double v) { r.task().limits().acceleration_rad_s2().x(v); }},
      {"limits.jerk_deg_s3", [](auto& r, double v) { r.task().limits().jerk_rad_s3().x(v); }},
      {"offset_box_m", [](auto& r, double v) { r.task().offset_box_m().x(v); }},
      {"intervals.min_factor", [](auto& r, double v) { r.task().interval_min_factor(v); }},
      {"intervals.max_factor", [](auto& r, double v) { r.task().interval_max_factor(v); }},
      {"objective.time_weight", [](auto& r, double v) { r.task().objective().time_weight(v); }},
      {"objective.jerk_weight", [](auto& r, double v) { r.task().objective().jerk_weight(v); }},
      {"objective.max_duration_s",
       [](auto& r, double v) { r.task().objective().max_duration_s(v); }},
      {"optimizer.population",
       [](auto& r, double v) { r.task().optimizer().population(as_int(v)); }},
      {"optimizer.iterations",
       [](auto& r, double v) { r.task().optimizer().iterations(as_int(v)); }},
      {"optimizer.fractional_order",
       [](auto& r, double v) { r.task().optimizer().fractional_order(v); }},
      {"optimizer.secondary_evaluations",
       [](auto& r, double v) { r.task().optimizer().secondary_evaluations(as_int(v)); }},
      {"sampling.grid_per_span", [](auto& r, double v) { r.task().grid_per_span(as_int(v)); }},
      {"sampling.dense_step_s", [](auto& r, double v) { r.task().dense_step_s(v); }},
      {"sampling.grid_margin", [](auto& r, double v) { r.task().grid_margin(v); }},
      {"islands.islands", [](auto& r, double v) { r.islands().islands(as_int(v)); }},
      {"islands.migration_interval",
       [](auto& r, double v) { r.islands().migration_interval(as_int(v)); }},
      {"islands.max_workers", [](auto& r, double v) { r.islands().max_workers(as_int(v)); }},
      {"pareto_points", [](auto& r, double v) { r.pareto_points(as_int(v)); }},
      {"time_limit_s", [](auto& r, double v) { r.time_limit_s(v); }},
      {"belt.object.velocity_m_s",
       [](auto& r, double v) { belt_request(r).belt().object_velocity_m_s().x(v); }},
      {"belt.object.stamp_s", [](auto& r, double v) { belt_request(r).belt().object_stamp_s(v); }},
      {"belt.start_time_s", [](auto& r, double v) { belt_request(r).belt().start_time_s(v); }},
      {"belt.dwell_s", [](auto& r, double v) { belt_request(r).belt().dwell_s(v); }},
  };
  return m;
}

idl::PlanRequest paper_request() {
  idl::PlanRequest r;
  planning::TaskConfig cfg = test::paper_config();
  optim::AlgorithmOptions a;
  a.population = cfg.optimizer.population;
  r.task(dds::to_idl(cfg, a));
  r.islands().islands(1);
  r.islands().migration_interval(5);
  r.islands().max_workers(0);
  r.time_limit_s(0);
  return r;
}

std::string idl_message(const FieldSpec& f, double v) {
  idl::PlanRequest r = paper_request();
  idl_setters().at(f.key)(r, v);
  try {
    planner_service::job_from_request(r);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

/// The C++ API (planning::validate / check_*), for fields neither in the file nor behind a flag.
std::string api_message(const FieldSpec& f, double v) {
  optim::AlgorithmOptions a;
  if (std::string(f.key) == "optimizer.fractional_order") a.fractional_order = v;
  if (std::string(f.key) == "optimizer.secondary_evaluations") a.secondary_evaluations = as_int(v);
  try {
    if (std::string(f.key).rfind("belt.", 0) == 0) {  // planning::validate_belt_pick
      planning::BeltPickRequest b = valid_belt_pick();
      const std::string key = f.key;
      if (key == "belt.object.velocity_m_s") b.object.velocity_m_s.x() = v;
      if (key == "belt.object.stamp_s") b.object.stamp_s = v;
      if (key == "belt.start_time_s") b.start_time_s = v;
      if (key == "belt.dwell_s") b.dwell_s = v;
      planning::validate_belt_pick(DeltaGeometry::paper_default(), b);
      return "accepted";
    }
    planning::check_algorithm_options(a);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(RequestFields, EveryRangedFieldHasAnIdlPathAndASetter) {
  for (const FieldSpec& f : planning::request_fields()) {
    if (f.kind == FieldKind::text) continue;
    EXPECT_TRUE(f.idl[0]) << f.key;
    EXPECT_TRUE(idl_setters().count(f.key)) << "no IDL setter in this test for " << f.key;
  }
}

TEST(RequestFields, JustOutsideEachRangeGivesOneMessageFromEveryRoute) {
  planning::FieldNaming yaml, cli, idl;
  cli.spelling = planning::Spelling::cli;
  idl.spelling = planning::Spelling::idl;
  int compared = 0;
  for (const FieldSpec& f : planning::request_fields()) {
    if (f.kind == FieldKind::text) continue;
    const int index = f.index == planning::FieldIndex::component ? 0 : -1;
    for (double v : just_outside(f)) {
      SCOPED_TRACE(std::string(f.key) + " = " + text(v));
      std::map<std::string, std::string> tails;  // route -> message without the path
      const std::string from_idl = idl_message(f, v);
      tails["idl"] = unit_free(tail_after(from_idl, idl.path(f, index)), f);
      if (f.yaml[0])
        tails["yaml"] = unit_free(tail_after(yaml_message(f, v), yaml.path(f, index)), f);
      if (f.cli[0]) {
        cli.flags_given = {f.cli};
        tails["cli"] = unit_free(tail_after(cli_message(f, v), cli.path(f)), f);
      }
      if (!f.yaml[0] && !f.cli[0])
        tails["api"] = unit_free(tail_after(api_message(f, v), yaml.path(f, index)), f);
      ASSERT_GE(tails.size(), 2u);
      for (const auto& [route, tail] : tails) {
        EXPECT_NE(tail.find("; allowed: "), std::string::npos) << route << ": " << tail;
        if (f.yaml_factor == 1) {
          EXPECT_EQ(tail, tails["idl"]) << route << " vs idl";
        } else {
          // Degrees in the file, radians in the IDL: the same table entry, shown in each unit.
          const planning::FieldNaming& naming = route == "idl" ? idl : yaml;
          EXPECT_EQ(tail, unit_free(naming.value(f, v) + "; allowed: " + allowed_text(f, naming), f))
              << route;
        }
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 40);
}

TEST(RequestFields, AValueInsideEachRangeIsAccepted) {
  // The bounds themselves (closed ones) are inside: the table is not off by one.
  for (const char* key : {"optimizer.population", "sampling.grid_per_span", "offset_box_m",
                          "sampling.dense_step_s"}) {
    const FieldSpec& f = planning::field_spec(key);
    for (double v : {f.lo_open ? std::nextafter(f.lo, kInf) : f.lo, f.hi}) {
      if (std::string(key) == "offset_box_m" && v > 0.1) continue;  // a huge box is still valid
      EXPECT_EQ(idl_message(f, v), "accepted") << key << " = " << text(v);
      EXPECT_EQ(yaml_message(f, v), "accepted") << key << " = " << text(v);
    }
  }
}

// ---- the IDL round trip ---------------------------------------------------------------------

/// A random valid request: every field drawn inside its range.
void random_request(optim::Rng& rng, planning::TaskConfig& c, optim::AlgorithmOptions& a) {
  c = test::paper_config();
  const auto uni = [&](double lo, double hi) { return rng.uniform(lo, hi); };
  const auto pick = [&](int lo, int hi) {
    return lo + static_cast<int>(rng.below(static_cast<std::uint64_t>(hi - lo + 1)));
  };
  for (Vec3& p : c.key_points)
    p += Vec3(uni(-0.005, 0.005), uni(-0.005, 0.005), uni(-0.005, 0.005));
  for (Vec3* l : {&c.limits.velocity_rad_s, &c.limits.acceleration_rad_s2, &c.limits.jerk_rad_s3})
    for (int j = 0; j < 3; ++j) (*l)[j] *= uni(0.5, 2.0);
  for (int j = 0; j < 3; ++j) c.offset_box_m[j] = uni(0, 0.5);
  c.interval_min_factor = uni(0.01, 1.0);
  c.interval_max_factor = uni(1.0, 100.0);
  c.objective.mode =
      pick(0, 1) ? planning::ObjectiveMode::min_jerk : planning::ObjectiveMode::weighted;
  c.objective.time_weight = uni(0.01, 1);
  c.objective.jerk_weight = uni(0, 1);
  c.objective.max_duration_s =
      pick(0, 1) || c.objective.mode == planning::ObjectiveMode::min_jerk ? uni(0.1, 10) : 0.0;
  const auto& names = optim::algorithm_names();
  const int which = pick(0, static_cast<int>(names.size()));
  c.optimizer.algorithm = which == static_cast<int>(names.size()) ? "none" : names[which];
  c.optimizer.population = pick(4, 10000);
  c.sampling.grid_per_span = pick(2, 64);
  // Inside the admission limit on the search's work too (planning/admission.hpp).
  const double grid = static_cast<double>(c.key_points.size() - 1) * c.sampling.grid_per_span;
  const double most = planning::admission::kMaxSearchSamples / (c.optimizer.population * grid) - 1;
  c.optimizer.iterations = pick(1, static_cast<int>(std::min(100000.0, most)));
  c.optimizer.seed = rng.next_u64();
  c.sampling.dense_step_s = uni(1e-6, 1e-4);
  c.sampling.grid_margin = uni(0, 0.01);

  a.population = c.optimizer.population;
  a.fractional_order = pick(0, 1) ? -1.0 : uni(0.01, 0.99);
  a.chaotic_init = pick(0, 1);
  a.fractional_memory = pick(0, 1);
  a.secondary_search = pick(0, 1);
  a.paper_memory = pick(0, 1);
  a.elite_local_search = pick(0, 1);
  a.secondary_evaluations = pick(0, 1) ? 0 : pick(2, 100000);
  a.persistent_quasi_newton = pick(0, 1);
}

TEST(RequestRoundTrip, RandomValidRequestsSurviveTheIdlExactly) {
  optim::Rng rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    planning::TaskConfig cfg;
    optim::AlgorithmOptions opts;
    random_request(rng, cfg, opts);
    ASSERT_NO_THROW(planning::validate(cfg));
    const dds::TaskValue back = dds::task_from_idl(dds::to_idl(cfg, opts));
    EXPECT_EQ(planning::to_yaml(back.config), planning::to_yaml(cfg));
    EXPECT_EQ(back.config.key_points, cfg.key_points);
    EXPECT_EQ(back.config.limits.jerk_rad_s3, cfg.limits.jerk_rad_s3);
    EXPECT_EQ(back.config.objective.max_duration_s, cfg.objective.max_duration_s);
    // Every AlgorithmOptions member, by structured binding: a new member does not compile here
    // until it is added to this test (and so to the IDL).
    const auto& [p0, f0, c0, m0, s0, pm0, e0, se0, q0] = opts;
    const auto& [p1, f1, c1, m1, s1, pm1, e1, se1, q1] = back.algorithm;
    EXPECT_EQ(p0, p1);
    EXPECT_EQ(f0, f1);
    EXPECT_EQ(c0, c1);
    EXPECT_EQ(m0, m1);
    EXPECT_EQ(s0, s1);
    EXPECT_EQ(pm0, pm1);
    EXPECT_EQ(e0, e1);
    EXPECT_EQ(se0, se1);
    EXPECT_EQ(q0, q1);
  }
}

}  // namespace
}  // namespace delta

namespace delta {
namespace {

TEST(PlanStatusOverIdl, EveryPlanStatusMapsToItsOwnIdlStatusAndBack) {
  using planning::PlanStatus;
  std::set<int> seen;
  for (PlanStatus s : {PlanStatus::ok, PlanStatus::limits_violated, PlanStatus::infeasible,
                       PlanStatus::unreachable, PlanStatus::cancelled}) {
    const idl::Status wire = dds::to_idl(s);
    EXPECT_TRUE(seen.insert(static_cast<int>(wire)).second) << to_string(s);
    EXPECT_STREQ(dds::status_name(wire), to_string(s));  // the JSON and the wire spell it alike
    PlanStatus back = PlanStatus::ok;
    ASSERT_TRUE(dds::plan_status_from_idl(wire, back));
    EXPECT_EQ(back, s);
  }
  PlanStatus none = PlanStatus::ok;
  for (idl::Status other : {idl::STATUS_INVALID_ARGUMENT, idl::STATUS_BUSY, idl::STATUS_TIMEOUT,
                            idl::STATUS_UNAVAILABLE, idl::STATUS_INTERNAL_ERROR})
    EXPECT_FALSE(dds::plan_status_from_idl(other, none)) << dds::status_name(other);
}

// ---- typed optimizer state ------------------------------------------------------------------

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

TEST(TypedOptimizerState, IboaPlusQuasiNewtonMemorySurvivesTheWireBitIdentical) {
  optim::BenchmarkFunction problem(5, 6);  // Rosenbrock: the BFGS memory has real content
  optim::AlgorithmOptions a;
  a.population = 12;
  const auto opt = optim::make_optimizer("iboa+", a);
  optim::Rng rng(7);
  optim::PopulationState s = opt->initialize(problem, rng);
  for (int g = 0; g < 4; ++g) opt->iterate(s, problem, rng, 20);
  ASSERT_TRUE(s.quasi_newton.has_value()) << "iboa+ keeps its quasi-Newton memory in the state";
  ASSERT_GT(s.quasi_newton->H.size(), 0);
  ASSERT_EQ(s.scalars.size(), 1) << "scalars hold only c: the memory is its own part";

  // Through the IDL type and its CDR bytes, as between the planner and a worker.
  const dds::Bytes bytes = dds::encode<idl::PopulationStateValuePubSubType>(dds::to_idl(s));
  ASSERT_FALSE(bytes.empty());
  idl::PopulationStateValue wire;
  ASSERT_TRUE(dds::decode<idl::PopulationStateValuePubSubType>(bytes, wire));
  ASSERT_EQ(wire.quasi_newton().size(), 1u);
  EXPECT_EQ(wire.quasi_newton()[0].version(), optim::QuasiNewtonMemory::kVersion);
  optim::PopulationState back = dds::state_from_idl(wire, 6, "state");
  ASSERT_TRUE(back.quasi_newton.has_value());
  const optim::QuasiNewtonMemory &m0 = *s.quasi_newton, &m1 = *back.quasi_newton;
  EXPECT_TRUE(same_bits(m0.H, m1.H));
  EXPECT_TRUE(same_bits(m0.x, m1.x));
  EXPECT_TRUE(same_bits(m0.g, m1.g));
  EXPECT_EQ(std::memcmp(&m0.fx, &m1.fx, sizeof(double)), 0);
  EXPECT_EQ(m0.h_is_identity, m1.h_is_identity);
  EXPECT_TRUE(same_bits(s.x, back.x));
  EXPECT_TRUE(same_bits(s.scalars, back.scalars));

  // Continued here and continued from the wire copy: the same generations, bit for bit.
  optim::Rng r1(99), r2(99);
  for (int g = 0; g < 3; ++g) {
    opt->iterate(s, problem, r1, 20);
    opt->iterate(back, problem, r2, 20);
  }
  EXPECT_TRUE(same_bits(s.x, back.x));
  EXPECT_TRUE(same_bits(s.quasi_newton->H, back.quasi_newton->H));
  EXPECT_EQ(s.evaluations, back.evaluations);
}

TEST(TypedOptimizerState, AnUnknownLayoutVersionIsRefusedNamingTheField) {
  optim::BenchmarkFunction problem(1, 4);
  optim::AlgorithmOptions a;
  a.population = 8;
  const auto opt = optim::make_optimizer("iboa+", a);
  optim::Rng rng(3);
  optim::PopulationState s = opt->initialize(problem, rng);
  opt->iterate(s, problem, rng, 10);
  ASSERT_TRUE(s.quasi_newton.has_value());
  idl::PopulationStateValue v = dds::to_idl(s);
  v.quasi_newton()[0].version(2);
  try {
    dds::state_from_idl(v, 4, "state");
    FAIL() << "version 2 accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "state.quasi_newton[0].version") << e.what();
  }
  v = dds::to_idl(s);
  v.quasi_newton()[0].gradient().assign(9, 0.0);  // longer than the dimension
  EXPECT_THROW(dds::state_from_idl(v, 4, "state"), ConfigError);
}

TEST(TypedOptimizerState, OtherAlgorithmsCarryNoQuasiNewtonPart) {
  optim::BenchmarkFunction problem(1, 4);
  optim::AlgorithmOptions a;
  a.population = 8;
  for (const char* name : {"iboa", "boa", "pso"}) {
    const auto opt = optim::make_optimizer(name, a);
    optim::Rng rng(3);
    optim::PopulationState s = opt->initialize(problem, rng);
    opt->iterate(s, problem, rng, 10);
    EXPECT_FALSE(s.quasi_newton.has_value()) << name;
    EXPECT_TRUE(dds::to_idl(s).quasi_newton().empty()) << name;
  }
}

}  // namespace
}  // namespace delta
