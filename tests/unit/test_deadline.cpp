// --time-limit in every phase (planning/deadline.hpp): the dense checks stop at a phase's limit
// with an error naming the phase; a plan whose baseline outlasts the limit says so.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "planning/config.hpp"
#include "planning/deadline.hpp"
#include "planning/pareto.hpp"
#include "planning/pick.hpp"
#include "planning/planner.hpp"
#include "planning/problem.hpp"
#include "planning/trajectory.hpp"

namespace delta::planning {
namespace {

using namespace std::chrono_literals;

TaskConfig paper() {
  return load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
}

TEST(PhaseDeadline, DenseCheckStopsAtTheLimitAndNamesThePhase) {
  const TaskConfig cfg = paper();
  const Baseline b = compute_baseline(cfg);
  const QuinticNurbs curve = build_curve(cfg.key_points, b.intervals_s);
  const TaskConfig pick = named_task("standard-cycle");
  const Baseline pb = compute_baseline(pick);
  EXPECT_NO_THROW(verify_dense(cfg.geometry, curve, cfg.limits, 1e-5));  // no scope: no limit
  {
    const PhaseDeadline unlimited(0, "the dense verification");  // 0: none
    EXPECT_NO_THROW(verify_dense(cfg.geometry, curve, cfg.limits, 1e-5));
  }
  const PhaseDeadline d(1e-3, "the dense verification");
  std::this_thread::sleep_for(5ms);
  try {
    verify_dense(cfg.geometry, curve, cfg.limits, 1e-5);
    FAIL() << "no TimeLimitExceeded";
  } catch (const TimeLimitExceeded& e) {
    EXPECT_EQ(e.phase(), "the dense verification");
    EXPECT_NE(std::string(e.what()).find("time_limit_s = 0.001 s reached during the dense "
                                         "verification"),
              std::string::npos)
        << e.what();
  }
  // The path-constraint variant polls it too.
  EXPECT_THROW(verify_dense(pick.geometry, build_curve(pick.key_points, pb.intervals_s),
                            pick.limits, 1e-5, pick.pick),
               TimeLimitExceeded);
}

TEST(PhaseDeadline, InnerScopeEndsAndTheOuterOneApplies) {
  const PhaseDeadline outer(3600, "outer");
  {
    const PhaseDeadline inner(1e-3, "inner");
    std::this_thread::sleep_for(5ms);
    EXPECT_THROW(PhaseDeadline::check(), TimeLimitExceeded);
  }
  EXPECT_NO_THROW(PhaseDeadline::check());
}

TEST(PhaseDeadline, PlanWhoseBaselineOutlastsTheTimeLimitNamesTheBaseline) {
  TaskConfig cfg = paper();
  cfg.sampling.dense_step_s = 3e-6;  // a baseline of ~2 million dense samples (tens of ms)
  cfg.optimizer.population = 10;
  cfg.optimizer.iterations = 5;
  PlanOptions o;
  o.time_limit_s = 1e-3;
  try {
    plan(cfg, o);
    FAIL() << "no TimeLimitExceeded";
  } catch (const TimeLimitExceeded& e) {
    EXPECT_EQ(e.phase(), "the baseline") << e.what();
  }
  // Without the limit the same task plans.
  o.time_limit_s = 0;
  EXPECT_TRUE(plan(cfg, o).feasible);
}

TEST(PhaseDeadline, ParetoFrontStopsAtTheTimeLimitInItsDenseChecks) {
  // 100 points at a fine dense step: each point's dense check takes tens of ms, the front's
  // checks seconds; its searches share the limit (the later ones are left out once it is used).
  TaskConfig cfg = paper();
  cfg.sampling.dense_step_s = 3e-6;
  cfg.optimizer.algorithm = "iboa";
  cfg.optimizer.population = 4;
  cfg.optimizer.iterations = 1;
  PlanOptions o;
  o.time_limit_s = 0.5;
  try {
    pareto_front(cfg, 100, o);
    FAIL() << "no TimeLimitExceeded";
  } catch (const TimeLimitExceeded& e) {
    EXPECT_EQ(e.phase(), "the Pareto front's dense checks") << e.what();
    EXPECT_NE(std::string(e.what()).find("time_limit_s = 0.5 s reached during the Pareto front's "
                                         "dense checks"),
              std::string::npos)
        << e.what();
  }
}

TEST(PhaseDeadline, ParetoFrontLeavesOutTheSearchesPastTheTimeLimit) {
  TaskConfig cfg = paper();
  cfg.optimizer.algorithm = "iboa";
  cfg.optimizer.population = 20;
  cfg.optimizer.iterations = 10000;  // the first search runs to the limit (its best so far)
  PlanOptions o;
  o.time_limit_s = 0.3;
  const ParetoResult f = pareto_front(cfg, 5, o);
  EXPECT_GE(f.plans, 1);
  EXPECT_LT(f.plans, 5) << "every search ran";
  EXPECT_NE(f.plan.message.find(" searches left out"), std::string::npos) << f.plan.message;
  // The front is made of the shapes found: the fastest one, slowed to each duration at least.
  EXPECT_EQ(f.points.size(), 5u);
  EXPECT_GE(f.chosen, 0);
}

}  // namespace
}  // namespace delta::planning
