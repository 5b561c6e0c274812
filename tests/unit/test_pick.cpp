// Pick requests and path constraints: generated doors, the named tasks planned in every objective
// mode (answer and baseline meet every constraint under an independent fine check), hand-made
// trajectories that break each constraint, the config/CLI fields' errors, the cycle time.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <string>

#include "math/kinematics.hpp"
#include "pick_fixtures.hpp"
#include "planning/pick.hpp"
#include "planning/planner.hpp"
#include "planning/problem.hpp"

namespace delta::planning {
namespace {

/// Independent check at 20 us spacing: the three path properties, computed directly.
struct FineCheck {
  double floor_margin_m = 1e9, clearance_margin_m = 1e9, lateral_depart_m = 0,
         lateral_approach_m = 0;
};
FineCheck fine_check(const PickRequest& p, const std::vector<Vec3>& kp,
                     const std::vector<double>& h) {
  const QuinticNurbs c = build_curve(kp, h);
  const double T = c.duration();
  const int n = static_cast<int>(T / 2e-5);
  std::vector<Vec3> pts;
  for (int k = 0; k <= n; ++k) pts.push_back(c.position(T * k / n));
  const double z_clear = std::max(p.pick_m.z(), p.place_m.z()) + p.clearance_m;
  int depart_end = -1, approach_begin = -1, c0 = -1, c1 = -1;
  for (int k = 0; k <= n; ++k) {
    const double z = pts[static_cast<std::size_t>(k)].z();
    if (depart_end < 0 && z >= p.pick_m.z() + p.lift_m) depart_end = k;
    if (z >= p.place_m.z() + p.lower_m) approach_begin = k;
    if (z >= z_clear) {
      if (c0 < 0) c0 = k;
      c1 = k;
    }
  }
  EXPECT_GE(depart_end, 0);
  EXPECT_GE(approach_begin, 0);
  EXPECT_GE(c0, 0);
  FineCheck f;
  for (int k = 0; k <= n; ++k) {
    const Vec3& x = pts[static_cast<std::size_t>(k)];
    f.floor_margin_m = std::min(f.floor_margin_m, x.z() - std::min(p.pick_m.z(), p.place_m.z()));
    if (k >= c0 && k <= c1) f.clearance_margin_m = std::min(f.clearance_margin_m, x.z() - z_clear);
    if (k <= depart_end)
      f.lateral_depart_m = std::max(f.lateral_depart_m, (x - p.pick_m).head<2>().norm());
    if (k >= approach_begin)
      f.lateral_approach_m = std::max(f.lateral_approach_m, (x - p.place_m).head<2>().norm());
  }
  return f;
}

void expect_runnable(const PickRequest& p, const std::vector<Vec3>& kp,
                     const std::vector<double>& h, const std::string& what) {
  const FineCheck f = fine_check(p, kp, h);
  EXPECT_GE(f.floor_margin_m, -1e-9) << what;
  EXPECT_GE(f.clearance_margin_m, -1e-9) << what;
  EXPECT_LE(f.lateral_depart_m, p.tolerances.lateral_m + 1e-9) << what;
  EXPECT_LE(f.lateral_approach_m, p.tolerances.lateral_m + 1e-9) << what;
}

TEST(Pick, NamedTasksPlanInEveryModeAndMeetThePathConstraints) {
  for (const std::string& name : named_tasks()) {
    for (ObjectiveMode mode :
         {ObjectiveMode::weighted, ObjectiveMode::min_jerk, ObjectiveMode::min_time}) {
      TaskConfig cfg = named_task(name);
      cfg.optimizer.population = 16;
      cfg.optimizer.iterations = 12;
      cfg.objective.mode = mode;
      if (mode == ObjectiveMode::min_jerk)
        cfg.objective.max_duration_s = compute_baseline(cfg).metrics.duration_s;
      const PlanResult r = plan(cfg);
      const std::string what = name + " / " + to_string(mode);
      ASSERT_EQ(std::string(to_string(r.status)), "ok") << what << ": " << r.message;
      EXPECT_TRUE(r.feasible) << what;
      EXPECT_TRUE(r.metrics.path.checked) << what;
      EXPECT_EQ(r.metrics.path.violation, 0.0)
          << what << ": " << worst_path_violation(r.metrics.path, cfg.pick);
      EXPECT_EQ(r.baseline.metrics.path.violation, 0.0) << what;
      expect_runnable(cfg.pick, r.key_points_m, r.intervals_s, what + " answer");
      expect_runnable(cfg.pick, cfg.key_points, r.baseline.intervals_s, what + " baseline");
    }
  }
}

TEST(Pick, PaperPickIsTable5sDoorAndTheChordBaselineThroughTable5Breaks) {
  // Table 5's key points with chord-length intervals (the explicit task's baseline) dive below
  // the pick plane and under the door: exactly what the pick request's door avoids.
  const TaskConfig pick = named_task("paper-pick");
  const std::vector<Vec3> table5 = {{-0.02, 0.30, -1.25},  {-0.02, 0.30, -1.20},
                                    {-0.02, 0.12, -1.15},  {-0.02, -0.12, -1.15},
                                    {-0.02, -0.30, -1.20}, {-0.02, -0.30, -1.25}};
  const QuinticNurbs c = build_curve(table5, chord_intervals(table5));
  const TrajectoryMetrics m = verify_dense(pick.geometry, c, pick.limits, 1e-4, pick.pick);
  EXPECT_TRUE(m.path[PathConstraint::floor].violated);
  EXPECT_LT(m.path[PathConstraint::floor].margin, -0.04);  // about 43 mm below
  EXPECT_TRUE(m.path[PathConstraint::clearance].violated);
  const std::string text = worst_violation(m, pick.limits, pick.pick);
  EXPECT_NE(text.find("floor:"), std::string::npos) << text;
  EXPECT_NE(text.find("clearance:"), std::string::npos) << text;
}

/// The standard cycle's generated door at the baseline's times.
struct HandMade {
  TaskConfig cfg = named_task("standard-cycle");
  std::vector<Vec3> kp = cfg.key_points;
  std::vector<double> h = compute_baseline(cfg).intervals_s;
};

TEST(Pick, HandMadeTrajectoriesBreakingEachConstraintAreNamed) {
  const std::vector<test::BrokenPath> cases = test::broken_paths();
  ASSERT_EQ(cases.size(), static_cast<std::size_t>(kPathConstraintCount));
  for (int i = 0; i < kPathConstraintCount; ++i) {
    const test::BrokenPath& c = cases[static_cast<std::size_t>(i)];
    const auto broken = static_cast<PathConstraint>(i);
    ASSERT_EQ(c.constraint, to_string(broken));
    const std::string& name = c.constraint;
    // The stations themselves stay valid (the request is accepted) ...
    ASSERT_NO_THROW(validate_pick(c.task.geometry, c.task.pick)) << name;
    // ... and the dense check (the planner's, the kinematics service's and the executor's) names
    // it.
    const QuinticNurbs curve = build_curve(c.key_points, c.intervals);
    const TrajectoryMetrics d =
        verify_dense(c.task.geometry, curve, c.task.limits, 1e-4, c.task.pick);
    EXPECT_TRUE(d.path[broken].violated) << name << ": margin " << d.path[broken].margin;
    EXPECT_GT(d.path.violation, 0.0) << name;
    const std::string text = worst_violation(d, c.task.limits, c.task.pick);
    EXPECT_NE(text.find(name + ":"), std::string::npos) << text;
    EXPECT_NE(text.find(" at t = "), std::string::npos) << text;
    // The planner's search grid sees it as a violation too (boxes opened to hold the points).
    TaskConfig loose = c.task;
    loose.point_box_m.assign(c.key_points.size(), Vec3::Constant(0.5));
    loose.point_box_m.front() = loose.point_box_m.back() = Vec3::Zero();
    const TrajectoryProblem lp(loose, compute_baseline(named_task("standard-cycle")));
    Candidate cand;
    cand.intervals_s = c.intervals;
    cand.key_points = c.key_points;
    const Eigen::VectorXd x = lp.encode(cand);
    EXPECT_GT(lp.evaluate(x).violation, 0.0) << name;
    EXPECT_TRUE(lp.grid_metrics(x).path[broken].violated) << name;
    // The planner's dense verification of that candidate names it in its message.
    const std::string planner = worst_violation(lp.dense_metrics(x), c.task.limits, c.task.pick);
    EXPECT_NE(planner.find(name + ":"), std::string::npos) << planner;
  }
}

TEST(Pick, APickWhoseDoorBreaksAConstraintIsRefusedNamingIt) {
  TaskConfig cfg = named_task("standard-cycle");
  // The stations swing 8.772 deg, the generated door up to 8.786 deg: a 8.78 deg limit accepts
  // the stations and refuses the door (the baseline's dense check).
  cfg.pick.tolerances.swing_max_rad = deg2rad(8.78);
  try {
    apply_pick(cfg);
    (void)plan(cfg);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("swing:"), std::string::npos) << e.what();
  }
}

TEST(Pick, ConstraintsAreShapeOnly) {
  // A uniform time scale does not move the path: every margin stays the same.
  HandMade m;
  const QuinticNurbs a = build_curve(m.kp, m.h);
  std::vector<double> h2 = m.h;
  for (double& x : h2) x *= 1.7;
  const QuinticNurbs b = build_curve(m.kp, h2);
  const PathMetrics pa = check_path_grid(m.cfg.geometry, m.cfg.pick, a, 16, 0);
  const PathMetrics pb = check_path_grid(m.cfg.geometry, m.cfg.pick, b, 16, 0);
  for (int c = 0; c < kPathConstraintCount; ++c)
    EXPECT_NEAR(pa.constraints[static_cast<std::size_t>(c)].margin,
                pb.constraints[static_cast<std::size_t>(c)].margin, 1e-12);
}

TEST(Pick, ExplicitKeyPointsHaveNoPathConstraints) {
  TaskConfig cfg = load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  EXPECT_FALSE(cfg.pick.enabled);
  EXPECT_TRUE(cfg.point_box_m.empty());
  const Baseline b = compute_baseline(cfg);
  EXPECT_FALSE(b.metrics.path.checked);
  const std::vector<double> chord = chord_intervals(cfg.key_points);  // proportional to chords
  for (std::size_t i = 0; i < chord.size(); ++i)
    EXPECT_NEAR(b.intervals_s[i] / b.intervals_s[0], chord[i] / chord[0], 1e-12);
}

TEST(Pick, ErrorsNameTheField) {
  const auto field_of = [](PickRequest p) {
    try {
      TaskConfig cfg = named_task("standard-cycle");
      cfg.pick = p;
      apply_pick(cfg);
      validate(cfg);
    } catch (const ConfigError& e) {
      return e.field() + " | " + e.what();
    }
    return std::string("no error");
  };
  const PickRequest ok = named_task("standard-cycle").pick;
  PickRequest p = ok;
  p.pick_m = Vec3(0, 0, -3);
  EXPECT_NE(field_of(p).find("pick.pick_m"), std::string::npos) << field_of(p);
  EXPECT_NE(field_of(p).find("pick unreachable"), std::string::npos) << field_of(p);
  p = ok;
  p.place_m = Vec3(2, 0, -1.2);
  EXPECT_NE(field_of(p).find("place unreachable"), std::string::npos) << field_of(p);
  p = ok;
  p.clearance_m = 0.9;
  EXPECT_NE(field_of(p).find("pick.clearance_m"), std::string::npos) << field_of(p);
  EXPECT_NE(field_of(p).find("above the workspace"), std::string::npos) << field_of(p);
  p = ok;
  p.lift_m = 0;
  EXPECT_EQ(field_of(p).rfind("pick.lift_m", 0), 0u) << field_of(p);
  p = ok;
  p.lower_m = std::nan("");
  EXPECT_EQ(field_of(p).rfind("pick.lower_m", 0), 0u) << field_of(p);
  p = ok;
  p.dwell_pick_s = -1;
  EXPECT_EQ(field_of(p).rfind("pick.dwell_pick_s", 0), 0u) << field_of(p);
  p = ok;
  p.place_m = p.pick_m + Vec3(0, 0, 0.001);
  EXPECT_EQ(field_of(p).rfind("pick.place_m", 0), 0u) << field_of(p);
  p = ok;
  p.tolerances.lateral_m = 0;
  EXPECT_EQ(field_of(p).rfind("path_constraints.lateral_tolerance_m", 0), 0u) << field_of(p);
  p = ok;
  p.tolerances.workspace_margin_m = 0.25;  // the stations have 0.216 m
  EXPECT_EQ(field_of(p).rfind("pick.pick_m", 0), 0u) << field_of(p);
  p = ok;
  p.tolerances.swing_max_rad = deg2rad(1);
  EXPECT_EQ(field_of(p).rfind("pick.pick_m", 0), 0u) << field_of(p);
  EXPECT_THROW(named_task("no-such-task"), ConfigError);
}

TEST(Pick, YamlBlockRoundTripsAndRejectsMixing) {
  const TaskConfig cfg = named_task("cycle-90-400-90");
  const TaskConfig back = parse_config(YAML::Load(to_yaml(cfg)));
  EXPECT_TRUE(back.pick.enabled);
  EXPECT_EQ(back.key_points, cfg.key_points);
  EXPECT_EQ(back.pick.lift_m, cfg.pick.lift_m);
  EXPECT_EQ(back.pick.place_m, cfg.pick.place_m);
  // key_points next to pick: is an error naming key_points.
  YAML::Node n = YAML::Load(to_yaml(cfg));
  n["key_points"] = YAML::Load("[[0, 0, -1.2], [0, 0.1, -1.2], [0, 0.2, -1.2]]");
  try {
    parse_config(n);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "key_points");
  }
  YAML::Node bad = YAML::Load(to_yaml(cfg));
  bad["path_constraints"]["lateral_tolerance_mm"] = 1;
  try {
    parse_config(bad);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "path_constraints.lateral_tolerance_mm");
  }
}

TEST(Pick, CycleTimeIsTwiceTheMotionPlusTheDwells) {
  PickRequest p;
  p.dwell_pick_s = 0.1;
  p.dwell_place_s = 0.2;
  const CycleTime c = cycle_time(0.5, p);
  EXPECT_DOUBLE_EQ(c.cycle_time_s, 1.3);
  EXPECT_DOUBLE_EQ(c.picks_per_min, 60.0 / 1.3);
}

TEST(Pick, DefaultPassiveLimitsComeFromTheGeometry) {
  const DeltaGeometry g = DeltaGeometry::paper_default();
  const PathTolerances t = resolved_tolerances(g, PathTolerances{});
  EXPECT_DOUBLE_EQ(t.swing_max_rad, std::asin(0.5));  // L1 / L2 = 0.5
  EXPECT_DOUBLE_EQ(t.bend_min_rad, deg2rad(10));
  EXPECT_DOUBLE_EQ(t.bend_max_rad, deg2rad(170));
  // The reach margin is 0 on the workspace boundary: walk down the axis until IK fails.
  double z = -1.2;
  while (passive_state(g, Vec3(0, 0, z - 1e-4)).reachable) z -= 1e-4;
  EXPECT_LT(passive_state(g, Vec3(0, 0, z)).reach_margin_m, 2e-4);
  EXPECT_GT(passive_state(g, Vec3(0, 0, -1.2)).reach_margin_m, 0.05);
}

}  // namespace
}  // namespace delta::planning
