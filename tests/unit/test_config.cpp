// Configuration: the paper's file loads with the paper's values; every kind of invalid field is
// an error naming the field, the value and what is allowed; to_yaml round-trips.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <functional>

#include "planning/config.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

YAML::Node paper_node() {
  return YAML::LoadFile(test::paper_yaml_path());
}

TEST(Config, PaperFileHasThePapersTask) {
  const TaskConfig cfg = test::paper_config();
  EXPECT_DOUBLE_EQ(cfg.geometry.base_radius(), 0.2);
  EXPECT_DOUBLE_EQ(cfg.geometry.platform_radius(), 0.05);
  EXPECT_DOUBLE_EQ(cfg.geometry.upper_arm(), 0.5);
  EXPECT_DOUBLE_EQ(cfg.geometry.lower_arm(), 1.0);
  ASSERT_EQ(cfg.key_points.size(), 6u);  // Table 5
  EXPECT_EQ(cfg.key_points[0], Vec3(-0.02, 0.30, -1.25));
  EXPECT_EQ(cfg.key_points[2], Vec3(-0.02, 0.12, -1.15));
  EXPECT_EQ(cfg.key_points[5], Vec3(-0.02, -0.30, -1.25));
  for (int j = 0; j < 3; ++j) {  // Table 6
    EXPECT_DOUBLE_EQ(cfg.limits.velocity_rad_s[j], deg2rad(600));
    EXPECT_DOUBLE_EQ(cfg.limits.acceleration_rad_s2[j], deg2rad(2000));
    EXPECT_DOUBLE_EQ(cfg.limits.jerk_rad_s3[j], deg2rad(15000));
  }
  EXPECT_EQ(cfg.offset_box_m, Vec3(0.0, 0.05, 0.05));
  EXPECT_EQ(cfg.objective.mode, ObjectiveMode::weighted);
  EXPECT_DOUBLE_EQ(cfg.objective.time_weight, 0.5);
  EXPECT_DOUBLE_EQ(cfg.objective.jerk_weight, 0.5);
  EXPECT_EQ(cfg.optimizer.algorithm, "iboa");
  EXPECT_EQ(cfg.optimizer.population, 50);
  EXPECT_EQ(cfg.optimizer.iterations, 50);
}

TEST(Config, PerJointLimitsAsAList) {
  YAML::Node n = paper_node();
  n["limits"]["jerk_deg_s3"] = YAML::Load("[15000, 12000, 10000]");
  const TaskConfig cfg = parse_config(n);
  EXPECT_DOUBLE_EQ(cfg.limits.jerk_rad_s3[0], deg2rad(15000));
  EXPECT_DOUBLE_EQ(cfg.limits.jerk_rad_s3[1], deg2rad(12000));
  EXPECT_DOUBLE_EQ(cfg.limits.jerk_rad_s3[2], deg2rad(10000));
}

TEST(Config, ToYamlRoundTrips) {
  YAML::Node n = paper_node();
  n["limits"]["acceleration_deg_s2"] = YAML::Load("[2000, 1900.5, 1800.25]");
  n["objective"]["mode"] = "min-jerk";
  n["objective"]["max_duration_s"] = 1.75;
  n["optimizer"]["seed"] = "18446744073709551615";
  const TaskConfig a = parse_config(n);
  const TaskConfig b = parse_config(YAML::Load(to_yaml(a)));
  EXPECT_EQ(a.key_points, b.key_points);
  EXPECT_EQ(a.limits.velocity_rad_s, b.limits.velocity_rad_s);
  EXPECT_EQ(a.limits.acceleration_rad_s2, b.limits.acceleration_rad_s2);
  EXPECT_EQ(a.limits.jerk_rad_s3, b.limits.jerk_rad_s3);
  EXPECT_EQ(a.offset_box_m, b.offset_box_m);
  EXPECT_EQ(a.objective.mode, b.objective.mode);
  EXPECT_EQ(a.objective.max_duration_s, b.objective.max_duration_s);
  EXPECT_EQ(a.optimizer.seed, b.optimizer.seed);
  EXPECT_EQ(a.sampling.dense_step_s, b.sampling.dense_step_s);
  EXPECT_EQ(a.geometry.lower_arm(), b.geometry.lower_arm());
  EXPECT_EQ(to_yaml(a), to_yaml(b));
  EXPECT_NE(to_yaml(a).find("acceleration_deg_s2: [2000, 1900.5, 1800.25]"), std::string::npos);
}

struct BadCase {
  const char* name;
  std::function<void(YAML::Node&)> edit;
  const char* field;    ///< expected ConfigError::field()
  const char* snippet;  ///< expected in what()
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

class ConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigErrors, NamesFieldValueAndAllowed) {
  const BadCase& c = GetParam();
  YAML::Node n = paper_node();
  c.edit(n);
  try {
    parse_config(n);
    FAIL() << "no error for " << c.name;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), c.field) << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find(c.snippet), std::string::npos) << what;
    // The shared format: "<field>: got <value>; allowed: <what>".
    EXPECT_EQ(what.rfind(e.field() + ": got " + e.value() + "; allowed: " + e.allowed(), 0), 0u)
        << what;
    EXPECT_FALSE(e.allowed().empty());
  }
}

const BadCase kBadCases[] = {
    {"missing_field", [](YAML::Node& n) { n["geometry"].remove("L1"); }, "geometry.L1",
     "got nothing (missing)"},
    {"nan", [](YAML::Node& n) { n["geometry"]["r"] = ".nan"; }, "geometry.r", "got nan"},
    {"negative", [](YAML::Node& n) { n["geometry"]["L2"] = -1.0; }, "geometry.L2", "got -1"},
    {"wrong_type", [](YAML::Node& n) { n["geometry"]["r"] = "abc"; }, "geometry.r", "got 'abc'"},
    {"map_for_number", [](YAML::Node& n) { n["geometry"]["r"] = YAML::Load("{a: 1}"); },
     "geometry.r", "got a mapping"},
    {"platform_not_smaller", [](YAML::Node& n) { n["geometry"]["r_t"] = 0.3; }, "geometry.r_t",
     "r = 0.2"},
    {"unknown_key", [](YAML::Node& n) { n["geometry"]["L3"] = 1.0; }, "geometry.L3",
     "one of the keys r, r_t, L1, L2"},
    {"unknown_top_key", [](YAML::Node& n) { n["limit"] = 1.0; }, "limit", "one of the keys"},
    {"missing_section", [](YAML::Node& n) { n.remove("sampling"); }, "sampling",
     "got nothing (missing)"},
    {"too_few_key_points",
     [](YAML::Node& n) { n["key_points"] = YAML::Load("[[0, 0, -1.2], [0, 0.1, -1.2]]"); },
     "key_points", "got 2 points"},
    {"key_point_out_of_reach", [](YAML::Node& n) { n["key_points"][3] = YAML::Load("[0, 0, -3]"); },
     "key_points[3]", "arm"},
    {"key_point_arity", [](YAML::Node& n) { n["key_points"][1] = YAML::Load("[0, 0]"); },
     "key_points[1]", "[x, y, z]"},
    {"key_point_nan", [](YAML::Node& n) { n["key_points"][2][1] = ".nan"; }, "key_points[2]",
     "got [-0.02, nan, -1.15]"},
    {"duplicate_key_point",
     [](YAML::Node& n) { n["key_points"][2] = YAML::Load("[-0.02, 0.30, -1.20]"); },
     "key_points[2]", "distinct from key_points[1]"},
    {"limit_zero_scalar", [](YAML::Node& n) { n["limits"]["velocity_deg_s"] = 0; },
     "limits.velocity_deg_s", "got 0"},
    {"limit_negative_in_list",
     [](YAML::Node& n) { n["limits"]["jerk_deg_s3"] = YAML::Load("[15000, 15000, -5]"); },
     "limits.jerk_deg_s3[2]", "got -5"},
    {"limit_list_length",
     [](YAML::Node& n) { n["limits"]["acceleration_deg_s2"] = YAML::Load("[1, 2]"); },
     "limits.acceleration_deg_s2", "a list of 3 numbers"},
    {"offset_negative", [](YAML::Node& n) { n["offset_box_m"][1] = -0.01; }, "offset_box_m[1]",
     "got -0.01"},
    {"offset_too_large", [](YAML::Node& n) { n["offset_box_m"][2] = 2.0; }, "offset_box_m[2]",
     "[0, 0.5]"},
    {"min_factor_zero", [](YAML::Node& n) { n["intervals"]["min_factor"] = 0; },
     "intervals.min_factor", "(0, 1]"},
    {"max_factor_below_one", [](YAML::Node& n) { n["intervals"]["max_factor"] = 0.5; },
     "intervals.max_factor", "[1, 100]"},
    {"factors_inconsistent",
     [](YAML::Node& n) {
       n["intervals"]["min_factor"] = 1.0;
       n["intervals"]["max_factor"] = 1.0;
     },
     "intervals.max_factor", "greater than intervals.min_factor"},
    {"weights_both_zero",
     [](YAML::Node& n) {
       n["objective"]["time_weight"] = 0;
       n["objective"]["jerk_weight"] = 0;
     },
     "objective", "positive sum"},
    {"weight_above_one", [](YAML::Node& n) { n["objective"]["time_weight"] = 1.5; },
     "objective.time_weight", "[0, 1]"},
    {"formulation_typo", [](YAML::Node& n) { n["formulation"] = "shape"; }, "formulation",
     "shape-scale or paper"},
    {"mode_typo", [](YAML::Node& n) { n["objective"]["mode"] = "minjerk"; }, "objective.mode",
     "weighted, min-jerk or min-time"},
    {"min_jerk_without_max_duration", [](YAML::Node& n) { n["objective"]["mode"] = "min-jerk"; },
     "objective.max_duration_s", "required with mode min-jerk"},
    {"max_duration_negative",
     [](YAML::Node& n) {
       n["objective"]["mode"] = "min-jerk";
       n["objective"]["max_duration_s"] = -2;
     },
     "objective.max_duration_s", "got -2"},
    {"unknown_algorithm", [](YAML::Node& n) { n["optimizer"]["algorithm"] = "sa"; },
     "optimizer.algorithm", "none, iboa"},
    {"population_zero", [](YAML::Node& n) { n["optimizer"]["population"] = 0; },
     "optimizer.population", "[4, 10000]"},
    {"population_fraction", [](YAML::Node& n) { n["optimizer"]["population"] = 2.5; },
     "optimizer.population", "got '2.5'"},
    {"iterations_zero", [](YAML::Node& n) { n["optimizer"]["iterations"] = 0; },
     "optimizer.iterations", "got 0"},
    {"seed_negative", [](YAML::Node& n) { n["optimizer"]["seed"] = -1; }, "optimizer.seed",
     "got '-1'"},
    {"grid_too_coarse", [](YAML::Node& n) { n["sampling"]["grid_per_span"] = 1; },
     "sampling.grid_per_span", "[2, 64]"},
    {"dense_step_too_large", [](YAML::Node& n) { n["sampling"]["dense_step_s"] = 0.001; },
     "sampling.dense_step_s", "[1e-06, 0.0001]"},
    {"grid_margin_too_large", [](YAML::Node& n) { n["sampling"]["grid_margin"] = 0.5; },
     "sampling.grid_margin", "[0, 0.01]"},
    {"not_a_mapping", [](YAML::Node& n) { n = YAML::Load("[1, 2, 3]"); }, "config",
     "a mapping with keys geometry"},
};

INSTANTIATE_TEST_SUITE_P(EveryFieldKind, ConfigErrors, ::testing::ValuesIn(kBadCases),
                         [](const auto& tp) { return std::string(tp.param.name); });

TEST(Config, UnreadableFileIsAnErrorNamingThePath) {
  try {
    load_config("/nonexistent/task.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "file");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/task.yaml"), std::string::npos);
  }
}

TEST(Config, ValidateChecksAProgrammaticConfigToo) {
  TaskConfig cfg = test::paper_config();
  cfg.limits.jerk_rad_s3[1] = -1;
  try {
    validate(cfg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "limits.jerk_deg_s3[1]");
  }
  cfg = test::paper_config();
  cfg.sampling.dense_step_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate(cfg), ConfigError);
}

TEST(Config, CleanDegreesShowTheValueAsWritten) {
  EXPECT_EQ(clean_rad2deg(deg2rad(2000)), 2000.0);
  EXPECT_EQ(clean_rad2deg(deg2rad(1900.5)), 1900.5);
  EXPECT_EQ(clean_rad2deg(deg2rad(600)), 600.0);
}

}  // namespace
}  // namespace delta::planning
