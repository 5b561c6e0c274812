// The planner: deterministic for a seed, never answers with a trajectory that fails the dense
// verification, never worse than the baseline, honours cancel and reports progress.

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "planning/planner.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

TaskConfig small_task(const std::string& algorithm, std::uint64_t seed, int population = 16,
                      int iterations = 8) {
  TaskConfig cfg = test::paper_config();
  cfg.optimizer.algorithm = algorithm;
  cfg.optimizer.seed = seed;
  cfg.optimizer.population = population;
  cfg.optimizer.iterations = iterations;
  return cfg;
}

TEST(Planner, BaselineWhenAlgorithmIsNone) {
  const PlanResult r = plan(small_task("none", 1));
  EXPECT_EQ(std::string(to_string(r.status)), "ok");
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_EQ(r.intervals_s, r.baseline.intervals_s);
  EXPECT_DOUBLE_EQ(r.objective_value, 1.0);
  EXPECT_DOUBLE_EQ(r.metrics.duration_s, r.baseline.metrics.duration_s);
  EXPECT_NE(r.message.find("baseline"), std::string::npos);
}

TEST(Planner, SameSeedSameResult) {
  const PlanResult a = plan(small_task("iboa", 42));
  const PlanResult b = plan(small_task("iboa", 42));
  ASSERT_EQ(a.decision.size(), b.decision.size());
  EXPECT_EQ(a.decision, b.decision);  // bit-identical
  EXPECT_EQ(a.objective_value, b.objective_value);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) EXPECT_EQ(a.log[i].best, b.log[i].best);
  EXPECT_EQ(a.message, b.message);
}

TEST(Planner, AnswersNeverViolateTheLimitsAndNeverLoseToTheBaseline) {
  const std::vector<std::string> algorithms = {"iboa", "boa", "woa", "ga", "pso", "hpsoboa"};
  int s = 0;
  for (const std::string& alg : algorithms) {
    for (std::uint64_t seed : {1u, 7u}) {
      TaskConfig cfg = small_task(alg, seed + static_cast<std::uint64_t>(s++));
      if (seed == 7u) {
        // Faster and tighter: a harder task, where the grid check matters.
        cfg.objective.time_weight = 0.9;
        cfg.objective.jerk_weight = 0.1;
        cfg.limits.jerk_rad_s3 *= 0.5;
      }
      const PlanResult r = plan(cfg);
      ASSERT_EQ(std::string(to_string(r.status)), "ok") << alg << ": " << r.message;
      EXPECT_TRUE(r.feasible) << alg;
      // Independent dense re-verification of the answer at a finer step.
      const QuinticNurbs curve = build_curve(r.key_points_m, r.intervals_s);
      const TrajectoryMetrics m = verify_dense(cfg.geometry, curve, cfg.limits, 2e-5);
      EXPECT_TRUE(m.reachable) << alg;
      EXPECT_EQ(m.violation, 0.0) << alg << ": " << worst_violation(m, cfg.limits);
      EXPECT_LE(r.objective_value, 1.0 + 1e-12) << alg << " worse than the baseline";
      EXPECT_GT(r.evaluations, 0) << alg;
      EXPECT_FALSE(r.log.empty()) << alg;
    }
  }
}

TEST(Planner, ImprovesOnThePapersTask) {
  const PlanResult r = plan(small_task("iboa", 1, 20, 15));
  EXPECT_TRUE(r.feasible);
  EXPECT_LT(r.objective_value, 0.95);  // the chord-length baseline is far from optimal
  EXPECT_LT(r.metrics.jerk_rms_sum, r.baseline.metrics.jerk_rms_sum);
}

TEST(Planner, MinJerkRespectsTheCycleTime) {
  TaskConfig cfg = small_task("iboa", 3);
  cfg.objective.mode = ObjectiveMode::min_jerk;
  const Baseline b = compute_baseline(cfg);
  cfg.objective.max_duration_s = 0.9 * b.metrics.duration_s;
  const PlanResult r = plan(cfg);
  if (r.feasible) {
    EXPECT_EQ(std::string(to_string(r.status)), "ok");
    EXPECT_LE(r.metrics.duration_s, cfg.objective.max_duration_s * (1 + 1e-12));
  } else {
    EXPECT_TRUE(std::string(to_string(r.status)) == "limits_violated" || std::string(to_string(r.status)) == "infeasible") << std::string(to_string(r.status));
    EXPECT_NE(r.message.find("max_duration_s"), std::string::npos) << r.message;
  }
  EXPECT_EQ(r.objective, "min-jerk");
}

TEST(Planner, ImpossibleCycleTimeIsReportedNotHidden) {
  TaskConfig cfg = small_task("ga", 3, 8, 3);
  cfg.objective.mode = ObjectiveMode::min_jerk;
  cfg.objective.max_duration_s = 0.05;  // far below anything the limits allow
  const PlanResult r = plan(cfg);
  EXPECT_FALSE(r.feasible);
  // The answer meets every limit; only the cycle-time cap is out of reach.
  EXPECT_EQ(std::string(to_string(r.status)), "infeasible");
  EXPECT_NE(r.message.find("objective.max_duration_s: got 0.05 s; allowed: >= the shortest "
                           "feasible duration found"),
            std::string::npos)
      << r.message;
}

TEST(Planner, ProgressAndCancel) {
  int calls = 0;
  const PlanResult r =
      plan(small_task("iboa", 5, 16, 30), PlanOptions{}, [&](const PlanProgress& p) {
        ++calls;
        EXPECT_EQ(p.iterations, 30);
        EXPECT_GE(p.elapsed_s, 0.0);
        return p.iteration < 3;  // cancel after iteration 3
      });
  EXPECT_TRUE(r.cancelled);
  EXPECT_LE(calls, 5);
  EXPECT_TRUE(r.feasible);  // still an answer: the best feasible so far (at least the baseline)
  EXPECT_NE(r.message.find("cancelled"), std::string::npos) << r.message;
}

TEST(Planner, InvalidInputThrowsNamingTheField) {
  TaskConfig cfg = small_task("iboa", 1);
  cfg.optimizer.algorithm = "annealing";
  EXPECT_THROW(plan(cfg), ConfigError);
  cfg = small_task("iboa", 1);
  PlanOptions o;
  o.time_limit_s = -1;
  EXPECT_THROW(plan(cfg, o), std::invalid_argument);
  o = PlanOptions{};
  o.algorithm.population = 2;  // overrides the config; below the allowed range
  try {
    plan(cfg, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "optimizer.population");
  }
}

}  // namespace
}  // namespace delta::planning

namespace delta::planning {
TEST(PlanStatus, EveryStatusHasOneNameThatParsesBack) {
  std::set<std::string> names;
  for (PlanStatus s : {PlanStatus::ok, PlanStatus::limits_violated, PlanStatus::infeasible,
                       PlanStatus::unreachable, PlanStatus::cancelled}) {
    const std::string name = to_string(s);
    EXPECT_TRUE(names.insert(name).second) << name;
    PlanStatus back = PlanStatus::cancelled == s ? PlanStatus::ok : PlanStatus::cancelled;
    ASSERT_TRUE(parse_plan_status(name, back)) << name;
    EXPECT_EQ(back, s) << name;
  }
  PlanStatus untouched = PlanStatus::infeasible;
  EXPECT_FALSE(parse_plan_status("OK", untouched));
  EXPECT_FALSE(parse_plan_status("", untouched));
  EXPECT_EQ(untouched, PlanStatus::infeasible);
}
}  // namespace delta::planning
