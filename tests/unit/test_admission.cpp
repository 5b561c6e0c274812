// Admission limits and strict YAML: requests that would make the planner work without bound, or
// whose numbers overflow the unit conversions, are refused at once with a message naming the
// field; a verification step that is tiny or denormal is refused instead of being rounded away.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "planning/admission.hpp"
#include "planning/config.hpp"
#include "planning/planner.hpp"
#include "planning/strict_yaml.hpp"
#include "planning/trajectory.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

std::string paper_text() {
  std::ifstream in(test::paper_yaml_path());
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// paper.yaml with one line replaced (`from` must occur once).
std::string edited(const std::string& from, const std::string& to) {
  std::string t = paper_text();
  const auto at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

/// The field of the ConfigError that loading (and planning the baseline of) `text` throws.
std::string error_field(const std::string& text, std::string* message = nullptr) {
  try {
    const TaskConfig cfg = parse_config(parse_strict_yaml(text, "test.yaml"));
    TaskConfig none = cfg;
    none.optimizer.algorithm = "none";
    plan(none, PlanOptions{});
  } catch (const ConfigError& e) {
    if (message) *message = e.what();
    return e.field();
  }
  return "(no error)";
}

TEST(Admission, TinyVelocityLimitIsRefusedNotPlannedForMinutes) {
  std::string msg;
  EXPECT_EQ(error_field(edited("velocity_deg_s: 600", "velocity_deg_s: 1e-9"), &msg),
            "limits.velocity_deg_s");
  EXPECT_NE(msg.find("1e-09"), std::string::npos) << msg;
  // Inside the range, but the baseline would last for hours: refused at the baseline.
  EXPECT_EQ(error_field(edited("velocity_deg_s: 600", "velocity_deg_s: 0.01"), &msg), "limits");
  EXPECT_NE(msg.find("at most 60 s"), std::string::npos) << msg;
}

TEST(Admission, DenseStepTinyOrDenormalIsRefused) {
  for (const char* step : {"1e-9", "1e-300", "4.9e-324"}) {
    std::string msg;
    EXPECT_EQ(
        error_field(edited("dense_step_s: 0.0001", std::string("dense_step_s: ") + step), &msg),
        "sampling.dense_step_s")
        << step;
    EXPECT_NE(msg.find("1e-06"), std::string::npos) << msg;
  }
}

TEST(Admission, VerifyDenseRefusesASubFloorStep) {
  const TaskConfig cfg = test::paper_config();
  const Baseline b = compute_baseline(cfg);
  const QuinticNurbs curve = build_curve(cfg.key_points, b.intervals_s);
  EXPECT_THROW(verify_dense(cfg.geometry, curve, cfg.limits, 1e-12), std::invalid_argument);
  EXPECT_THROW(verify_dense(cfg.geometry, curve, cfg.limits, 1e-300), std::invalid_argument);
  EXPECT_NO_THROW(verify_dense(cfg.geometry, curve, cfg.limits, 1e-4));
}

TEST(Admission, ShortestSpanKeepsAFloorOfDenseSamples) {
  std::string msg;
  EXPECT_EQ(error_field(edited("min_factor: 0.3", "min_factor: 5e-324"), &msg),
            "intervals.min_factor");
  EXPECT_NE(msg.find("16 dense steps"), std::string::npos) << msg;
}

TEST(Admission, HugeAndDenormalNumbersNameTheirField) {
  EXPECT_EQ(error_field(edited("L1: 0.500", "L1: 1e308")), "geometry.L1");
  EXPECT_EQ(error_field(edited("L1: 0.500", "L1: 9223372036854775808")), "geometry.L1");
  EXPECT_EQ(error_field(edited("L2: 1.000", "L2: 4.9e-324")), "geometry.L2");
  std::string msg;
  EXPECT_EQ(error_field(edited("velocity_deg_s: 600", "velocity_deg_s: 1e308"), &msg),
            "limits.velocity_deg_s");
  EXPECT_EQ(msg.find("inf"), std::string::npos) << msg;
  EXPECT_EQ(error_field(edited("jerk_deg_s3: 15000", "jerk_deg_s3: [15000, 1e300, 15000]")),
            "limits.jerk_deg_s3[1]");
}

TEST(Admission, SearchWorkIsBounded) {
  std::string t = edited("iterations: 50", "iterations: 100000");
  t.replace(t.find("population: 50"), 14, "population: 10000");
  EXPECT_EQ(error_field(t), "optimizer.iterations");
}

TEST(StrictYaml, OneDocumentNoTagsNumbersAsNumbers) {
  EXPECT_EQ(error_field(paper_text() + "---\ngarbage: [1\n"), "file");
  EXPECT_EQ(error_field(paper_text() + "---\nx: 1\n"), "file");
  EXPECT_EQ(error_field(edited("population: 50", "population: !!int 50")), "optimizer.population");
  EXPECT_EQ(error_field(edited("velocity_deg_s: 600", "velocity_deg_s: \"600\"")),
            "limits.velocity_deg_s");
  EXPECT_EQ(error_field(edited("population: 50", "population: '50'")), "optimizer.population");
  EXPECT_EQ(error_field(edited("  r: 0.200", "  r: &a 0.200")), "file");
  EXPECT_EQ(error_field(paper_text()), "(no error)");
}

// yaml-cpp 0.7 never returns from these (found by tests/fuzz/fuzz_plan_file): refused first.
TEST(StrictYaml, ALineStartingWithACommaOutsideFlowIsRefusedNotParsedForever) {
  for (const std::string text : {",", " ,", "# c\n,", "--- ,", "- a\n,b", ",]",
                                 "# c\n  \"\"\"\",\"\" (x)", "a: 'b',c",
                                 "ke{_points\n  - [-0.02, 0.3]\n  ,mits: 1",
                                 "x\n'a # \n, y", "a: \"b\nc\"", "[m], x", " {a: 1}, x"}) {
    try {
      parse_strict_yaml(text, "test.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "file") << text;
    }
  }
  EXPECT_NO_THROW(parse_strict_yaml("a: [1,\n  2]\n", "test.yaml"));
  EXPECT_NO_THROW(parse_strict_yaml("a: [[1, 2], {b: [3]}]\nc{d: e\n", "test.yaml"));
  EXPECT_NO_THROW(parse_strict_yaml("a: b, c  # x, y\nm: \"d, e\"\nn: 'f, g'\n", "test.yaml"));
  EXPECT_EQ(error_field(paper_text() + ",\n"), "file");
}

// Nor from a tag holding a ',' as the document's root (tests/fuzz/fuzz_plan_file).
TEST(StrictYaml, ATagHoldingACommaIsRefusedNotParsedForever) {
  for (const std::string text :
       {"!a,b", " !a,b c", "--- !a,b", "# c\n!,", "!a,", " !a ,w", "- !a b", "x: [!a b]"}) {
    try {
      parse_strict_yaml(text, "test.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "file") << text;
      EXPECT_NE(std::string(e.what()).find("without tags"), std::string::npos) << e.what();
    }
  }
  // A tag without a comma is refused after parsing, naming its key.
  EXPECT_EQ(error_field(edited("population: 50", "population: !a 50")), "optimizer.population");
}

// A key of control characters (found by tests/fuzz/fuzz_config: a key of NUL bytes gave a message
// that ended at its first byte): every part of a message is printable.
TEST(StrictYaml, ControlCharactersInAKeyArePrintedEscaped) {
  std::string t = paper_text();
  // A double-quoted YAML key with escapes: the key is "\0\0lim\x01its" once parsed.
  t.replace(t.find("limits:"), 7, "\"\\0\\0lim\\x01its\":");
  try {
    parse_config(parse_strict_yaml(t, "test.yaml"));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\0'), std::string::npos);
    EXPECT_NE(what.find("\\x00\\x00lim\\x01its"), std::string::npos) << what;
  }
  EXPECT_EQ(error_message(std::string("a\nb\x7f", 4), "x", "y"), "a\\x0ab\\x7f: got x; allowed: y");
}

TEST(StrictYaml, AFolderIsAFileError) {
  try {
    load_config(std::string(DELTA_SOURCE_DIR) + "/deploy");
    FAIL() << "a folder loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "file");
    EXPECT_NE(std::string(e.what()).find("a folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace delta::planning
