// --time-limit in every phase (planning/deadline.hpp): the dense checks stop at a phase's limit
// with an error naming the phase; a plan whose baseline outlasts the limit says so.

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "planning/config.hpp"
#include "planning/deadline.hpp"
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

}  // namespace
}  // namespace delta::planning
