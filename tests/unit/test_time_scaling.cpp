// Shape and scale (docs/design.md §3 "Shape and scale"): the scaling laws hold numerically, the
// closed-form scale is the objective's optimum, shape-scale candidates meet every limit by
// construction, and an unreachable objective.max_duration_s is a clear error.

#include <gtest/gtest.h>

#include <cmath>

#include "optim/rng.hpp"
#include "planning/pareto.hpp"
#include "planning/planner.hpp"
#include "planning/problem.hpp"
#include "planning/time_scaling.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

TEST(ScalingLaws, RescaledPlanMatchesTheFormulasUnderTheDenseCheck) {
  const TaskConfig cfg = test::paper_config();
  const Baseline b = compute_baseline(cfg);
  // An off-baseline shape: a plan's offsets and intervals.
  TaskConfig small = cfg;
  small.optimizer.population = 10;
  small.optimizer.iterations = 5;
  const PlanResult r = plan(small);
  ASSERT_TRUE(r.feasible);
  const std::vector<Vec3> kp = r.key_points_m;
  const std::vector<double> h = r.intervals_s;
  ASSERT_NE(h, b.intervals_s);
  const TrajectoryMetrics m0 = verify_dense(cfg.geometry, build_curve(kp, h), cfg.limits, 2e-5);
  ASSERT_TRUE(m0.reachable);
  for (double s : {0.55, 0.8, 1.7}) {
    std::vector<double> hs = h;
    for (double& v : hs) v *= s;
    const TrajectoryMetrics ms = verify_dense(cfg.geometry, build_curve(kp, hs), cfg.limits, 2e-5);
    const TrajectoryMetrics f = rescaled(m0, s, cfg.limits);
    EXPECT_NEAR(ms.duration_s, m0.duration_s * s, 1e-12);
    // Sampling at a fixed step sees slightly different instants: 1e-5 relative covers it.
    for (int j = 0; j < 3; ++j) {
      EXPECT_LT(rel(ms.peak_velocity[j], m0.peak_velocity[j] / s), 1e-5) << s;
      EXPECT_LT(rel(ms.peak_acceleration[j], m0.peak_acceleration[j] / (s * s)), 1e-5) << s;
      EXPECT_LT(rel(ms.peak_jerk[j], m0.peak_jerk[j] / (s * s * s)), 1e-4) << s;
      EXPECT_LT(rel(ms.peak_jerk[j], f.peak_jerk[j]), 1e-4) << s;
    }
    EXPECT_LT(rel(ms.jerk_rms_sum, m0.jerk_rms_sum / (s * s * s)), 1e-5) << s;
    EXPECT_LT(rel(ms.jerk_rms_sum, f.jerk_rms_sum), 1e-5) << s;
    EXPECT_NEAR(ms.violation, f.violation, 1e-3) << s;
  }
  // s_min makes the motion just feasible: at s_min it passes, 0.5% faster it does not.
  const double s_min = min_feasible_scale(m0, cfg.limits);
  EXPECT_NEAR(rescaled(m0, s_min * (1 + 1e-12), cfg.limits).violation, 0.0, 1e-12);
  EXPECT_GT(rescaled(m0, s_min / 1.005, cfg.limits).violation, 0.0);
}

TEST(ScalingLaws, ClosedFormScaleIsTheOptimumOfEachMode) {
  TrajectoryMetrics m;
  m.duration_s = 1.2;
  m.jerk_rms_sum = 40.0;
  const double k1_0 = 2.0, k2_0 = 100.0, s_min = 0.4, s_max = 2.0;
  ObjectiveConfig o;
  o.mode = ObjectiveMode::weighted;
  o.time_weight = 0.5;
  o.jerk_weight = 0.5;
  const auto f = [&](double s) {
    return o.time_weight * m.duration_s * s / k1_0 +
           o.jerk_weight * m.jerk_rms_sum / (s * s * s) / k2_0;
  };
  const ScaleChoice c = optimal_scale(o, m, s_min, s_max, k1_0, k2_0);
  EXPECT_EQ(c.violation, 0.0);
  ASSERT_GT(c.scale, s_min);
  ASSERT_LT(c.scale, s_max);
  for (double d : {0.99, 0.999, 1.001, 1.01}) EXPECT_LT(f(c.scale), f(c.scale * d)) << d;
  // f'(s*) = 0: A = 3B / s^4.
  EXPECT_NEAR(o.time_weight * m.duration_s / k1_0,
              3 * o.jerk_weight * m.jerk_rms_sum / k2_0 / std::pow(c.scale, 4), 1e-12);
  // Clamped at the shortest feasible scale when time dominates.
  o.time_weight = 1.0;
  o.jerk_weight = 1e-6;
  EXPECT_EQ(optimal_scale(o, m, s_min, s_max, k1_0, k2_0).scale, s_min);
  o.time_weight = 0.0;
  o.jerk_weight = 1.0;
  EXPECT_EQ(optimal_scale(o, m, s_min, s_max, k1_0, k2_0).scale, s_max);
  // min-time: s_min.
  o.mode = ObjectiveMode::min_time;
  EXPECT_EQ(optimal_scale(o, m, s_min, s_max, k1_0, k2_0).scale, s_min);
  // min-jerk: the whole T_max; an unreachable T_max is a violation at s_min.
  o.mode = ObjectiveMode::min_jerk;
  o.max_duration_s = 1.8;
  EXPECT_DOUBLE_EQ(optimal_scale(o, m, s_min, s_max, k1_0, k2_0).scale, 1.8 / 1.2);
  o.max_duration_s = 0.3;
  const ScaleChoice bad = optimal_scale(o, m, s_min, s_max, k1_0, k2_0);
  EXPECT_EQ(bad.scale, s_min);
  EXPECT_NEAR(bad.violation, s_min * 1.2 / 0.3 - 1.0, 1e-12);
}

TEST(ShapeScale, DecisionVectorIsShapeOnlyAndEveryCandidateMeetsTheLimits) {
  for (ObjectiveMode mode : {ObjectiveMode::weighted, ObjectiveMode::min_time}) {
    const TaskConfig cfg = test::shape_scale_config(mode);
    const TrajectoryProblem p(cfg, compute_baseline(cfg));
    const int n = static_cast<int>(cfg.key_points.size()) - 1;
    EXPECT_EQ(p.bounds().dimension(), n - 1 + p.offset_count());
    optim::Rng rng(7);
    int reachable = 0;
    for (int k = 0; k < 40; ++k) {
      const Eigen::VectorXd x = test::random_candidate(p, rng, 0.5);
      const TrajectoryMetrics m = p.grid_metrics(x);
      if (!m.reachable) continue;
      ++reachable;
      EXPECT_EQ(m.violation, 0.0);
      EXPECT_TRUE(p.evaluate(x).feasible());
      double binding = 0;
      for (int j = 0; j < 3; ++j)
        binding = std::max({binding, m.peak_velocity[j] / p.grid_limits().velocity_rad_s[j],
                            m.peak_acceleration[j] / p.grid_limits().acceleration_rad_s2[j],
                            m.peak_jerk[j] / p.grid_limits().jerk_rad_s3[j]});
      if (mode == ObjectiveMode::min_time) {
        EXPECT_NEAR(binding, 1.0, 1e-8);
      }
      EXPECT_LE(binding, 1.0);
      // The answered candidate passes the dense check.
      TrajectoryMetrics dense;
      p.verified(x, dense);
      EXPECT_EQ(dense.violation, 0.0) << k;
    }
    EXPECT_GT(reachable, 10);
  }
}

TEST(ShapeScale, EncodeDecodeRoundTripKeepsTheShape) {
  const TaskConfig cfg = test::shape_scale_config(ObjectiveMode::weighted);
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  optim::Rng rng(3);
  const Eigen::VectorXd x = test::random_candidate(p, rng, 0.5);
  const Candidate c = p.decode(x);
  EXPECT_LT((p.encode(c) - x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ShapeScale, EveryModePlansFeasibleAndMinTimeIsFasterThanWeighted) {
  PlanResult by_mode[3];
  int k = 0;
  for (ObjectiveMode mode :
       {ObjectiveMode::weighted, ObjectiveMode::min_time, ObjectiveMode::min_jerk}) {
    TaskConfig cfg = test::shape_scale_config(mode);
    cfg.optimizer.algorithm = "iboa+";
    cfg.optimizer.population = 20;
    cfg.optimizer.iterations = 10;
    cfg.objective.max_duration_s = 2.0;
    const PlanResult r = plan(cfg);
    EXPECT_EQ(std::string(to_string(r.status)), "ok") << r.message;
    EXPECT_TRUE(r.feasible);
    EXPECT_EQ(r.metrics.violation, 0.0);
    if (mode == ObjectiveMode::min_jerk) {
      EXPECT_LE(r.metrics.duration_s, 2.0);
    }
    by_mode[k++] = r;
  }
  EXPECT_LT(by_mode[1].metrics.duration_s, by_mode[0].metrics.duration_s);
  EXPECT_LT(by_mode[2].metrics.jerk_rms_sum, by_mode[0].metrics.jerk_rms_sum);
  // Same seed, same plan.
  TaskConfig cfg = test::shape_scale_config(ObjectiveMode::min_time);
  cfg.optimizer.algorithm = "iboa+";
  cfg.objective.max_duration_s = 2.0;
  cfg.optimizer.population = 20;
  cfg.optimizer.iterations = 10;
  const PlanResult again = plan(cfg);
  EXPECT_EQ(again.intervals_s, by_mode[1].intervals_s);
}

TEST(ShapeScale, UnreachableMaxDurationSaysTheShortestFeasibleDurationFound) {
  TaskConfig cfg = test::shape_scale_config(ObjectiveMode::min_jerk);
  cfg.optimizer.population = 20;
  cfg.optimizer.iterations = 10;
  cfg.objective.max_duration_s = 0.2;  // below the rest-to-rest bound of the largest joint move
  const PlanResult r = plan(cfg);
  EXPECT_EQ(std::string(to_string(r.status)), "infeasible");
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.message.find("objective.max_duration_s: got 0.2 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("shortest feasible duration found, "), std::string::npos) << r.message;
  // The duration it names is the answer's, which meets every limit.
  EXPECT_EQ(worst_violation(r.metrics, cfg.limits), "");
  EXPECT_GT(r.metrics.duration_s, 0.2);
}

TEST(Pareto, PointsAreDenseVerifiedNonDominatedAndTheChosenOneIsTheBestWeighted) {
  TaskConfig cfg = test::shape_scale_config(ObjectiveMode::weighted);
  cfg.optimizer.algorithm = "iboa+";
  cfg.optimizer.population = 10;
  cfg.optimizer.iterations = 5;
  const ParetoResult f = pareto_front(cfg, 5);
  ASSERT_EQ(f.points.size(), 5u);
  ASSERT_GE(f.chosen, 0);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const ParetoPoint& p = f.points[i];
    // Re-verified here, independently of pareto_front.
    const TrajectoryMetrics m =
        verify_dense(cfg.geometry, build_curve(p.key_points_m, p.intervals_s), cfg.limits, 1e-4);
    EXPECT_EQ(m.violation, 0.0) << i;
    EXPECT_NEAR(m.duration_s, p.duration_s, 1e-12);
    if (i > 0) {
      EXPECT_GT(p.duration_s, f.points[i - 1].duration_s) << i;
      EXPECT_LT(p.jerk_rms_sum, f.points[i - 1].jerk_rms_sum) << i;
    }
    EXPECT_GE(p.objective_value, f.points[static_cast<std::size_t>(f.chosen)].objective_value);
  }
  EXPECT_EQ(f.plan.intervals_s, f.points[static_cast<std::size_t>(f.chosen)].intervals_s);
  EXPECT_THROW(pareto_front(cfg, 1), ConfigError);
}

TEST(ShapeScale, PaperYamlKeepsThePaperFormulation) {
  EXPECT_EQ(test::paper_config().formulation, Formulation::paper);
  EXPECT_EQ(test::paper_config().optimizer.algorithm, "iboa");
}

}  // namespace
}  // namespace delta::planning
