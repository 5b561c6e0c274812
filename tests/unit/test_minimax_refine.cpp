// The minimax refinement (planning/minimax_refine): it applies to min-time and min-jerk in
// shape-scale only, never returns a worse or infeasible point, keeps to its budget, is
// deterministic, and on the paper's task reaches the long-run optimum from a random start.
#include <gtest/gtest.h>

#include <stdexcept>

#include "optim/rng.hpp"
#include "planning/minimax_refine.hpp"
#include "planning/pick.hpp"
#include "planning/problem.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

TaskConfig mode_config(ObjectiveMode mode) {
  TaskConfig cfg = test::shape_scale_config(mode);
  // min-jerk: T_max = 0.75 x the baseline's duration (the task suite takes 0.7)
  if (mode == ObjectiveMode::min_jerk)
    cfg.objective.max_duration_s = 0.75 * compute_baseline(cfg).metrics.duration_s;
  return cfg;
}

/// A feasible start: a random shape around the baseline (feasible by construction in min-time;
/// min-jerk: the first random point that meets T_max).
Eigen::VectorXd feasible_start(const TrajectoryProblem& p, std::uint64_t seed) {
  optim::Rng rng(seed);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd x = test::random_candidate(p, rng, 0.3);
    if (p.evaluate(x).feasible()) return x;
  }
  ADD_FAILURE() << "no feasible start";
  return p.baseline_vector();
}

TEST(MinimaxRefine, AppliesToMinTimeAndMinJerkInShapeScaleOnly) {
  for (ObjectiveMode mode :
       {ObjectiveMode::weighted, ObjectiveMode::min_time, ObjectiveMode::min_jerk}) {
    TaskConfig cfg = mode_config(mode);
    const TrajectoryProblem p(cfg, compute_baseline(cfg));
    EXPECT_EQ(minimax_refine_applies(p), mode != ObjectiveMode::weighted);
    if (mode == ObjectiveMode::weighted) {
      try {
        (void)minimax_refine(p, p.baseline_vector(), p.evaluate(p.baseline_vector()), 100);
        ADD_FAILURE() << "expected invalid_argument";
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()),
                  "minimax refinement: got formulation/mode shape-scale/weighted; allowed: "
                  "shape-scale with min-time or min-jerk");
      }
    }
    cfg.formulation = Formulation::paper;
    const TrajectoryProblem q(cfg, compute_baseline(cfg));
    EXPECT_FALSE(minimax_refine_applies(q));
  }
}

TEST(MinimaxRefine, InvalidArgumentsAreNamed) {
  const TaskConfig cfg = mode_config(ObjectiveMode::min_time);
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  const Eigen::VectorXd x = p.baseline_vector();
  EXPECT_THROW((void)minimax_refine(p, Eigen::VectorXd::Zero(3), p.evaluate(x), 10),
               std::invalid_argument);
  try {
    (void)minimax_refine(p, x, p.evaluate(x), -1);
    ADD_FAILURE() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "minimax refinement: max_evaluations: got -1; allowed: >= 0");
  }
}

// Seeded sweep: from random feasible starts, with budgets from 0 up, the answer is feasible,
// never worse than the start, its evaluation is the problem's own, and the budget holds.
TEST(MinimaxRefine, NeverWorseNeverInfeasibleWithinBudget) {
  for (ObjectiveMode mode : {ObjectiveMode::min_time, ObjectiveMode::min_jerk}) {
    const TaskConfig cfg = mode_config(mode);
    const TrajectoryProblem p(cfg, compute_baseline(cfg));
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Eigen::VectorXd x0 = feasible_start(p, seed);
      const optim::Evaluation f0 = p.evaluate(x0);
      for (std::int64_t budget : {0, 5, 40, 300}) {
        const MinimaxRefineResult r = minimax_refine(p, x0, f0, budget);
        EXPECT_LE(r.evaluations, budget);
        EXPECT_TRUE(r.best.feasible());
        EXPECT_LE(r.best.objective, f0.objective);
        const optim::Evaluation again = p.evaluate(r.x);
        EXPECT_EQ(again.objective, r.best.objective);
        EXPECT_EQ(again.violation, r.best.violation);
        EXPECT_EQ(r.improved, r.best.objective < f0.objective);
        TrajectoryMetrics dense;
        (void)p.verified(r.x, dense);
        EXPECT_TRUE(p.score(dense).feasible())
            << "dense verification, mode " << to_string(mode) << ", seed " << seed << ", budget "
            << budget << ": violation " << p.score(dense).violation << ", duration "
            << dense.duration_s << " s, start " << f0.objective << ", refined " << r.best.objective;
      }
    }
  }
}

// A pick request (the standard cycle's door, with its path constraints): the refined plan
// still meets every constraint under the dense verification, and is no slower.
TEST(MinimaxRefine, PickRequestKeepsItsPathConstraints) {
  TaskConfig cfg = named_task("standard-cycle");
  cfg.objective.mode = ObjectiveMode::min_time;
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  ASSERT_TRUE(cfg.pick.enabled);
  const Eigen::VectorXd x0 = p.baseline_vector();
  const optim::Evaluation f0 = p.evaluate(x0);
  ASSERT_TRUE(f0.feasible());
  const MinimaxRefineResult r = minimax_refine(p, x0, f0, default_refine_evaluations(p));
  EXPECT_TRUE(r.improved);
  TrajectoryMetrics dense;
  (void)p.verified(r.x, dense);
  EXPECT_TRUE(meets_all(dense)) << worst_violation(dense, cfg.limits, cfg.pick);
  EXPECT_LE(dense.duration_s, p.baseline().metrics.duration_s);
}

TEST(MinimaxRefine, InfeasibleStartIsReturnedUnchanged) {
  const TaskConfig cfg = mode_config(ObjectiveMode::min_jerk);
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  const Eigen::VectorXd x = p.baseline_vector();
  optim::Evaluation bad = p.evaluate(x);
  bad.violation = 0.5;
  const MinimaxRefineResult r = minimax_refine(p, x, bad, 500);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_EQ(r.runs, 0);
  EXPECT_FALSE(r.improved);
  EXPECT_EQ(r.x, x);
}

TEST(MinimaxRefine, SameStartSameResult) {
  const TaskConfig cfg = mode_config(ObjectiveMode::min_time);
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  const Eigen::VectorXd x0 = feasible_start(p, 11);
  const MinimaxRefineResult a = minimax_refine(p, x0, p.evaluate(x0), 400);
  const MinimaxRefineResult b = minimax_refine(p, x0, p.evaluate(x0), 400);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.best.objective, b.best.objective);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.runs, b.runs);
}

// min-time on the paper's task with min_factor 0.05 (docs/results/min-time-task/task.yaml): from
// random starts the refinement alone reaches the long runs' 0.55959 s within 0.1%.
TEST(MinimaxRefine, ReachesTheLongRunOptimumOfTheMinTimeTask) {
  TaskConfig cfg = mode_config(ObjectiveMode::min_time);
  cfg.interval_min_factor = 0.05;
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  int close = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd x0 = feasible_start(p, seed);
    const MinimaxRefineResult r =
        minimax_refine(p, x0, p.evaluate(x0), 4 * default_refine_evaluations(p));
    TrajectoryMetrics dense;
    (void)p.verified(r.x, dense);
    close += dense.duration_s <= 0.55959 * 1.001;
  }
  EXPECT_GE(close, 2);
}

TEST(MinimaxRefine, RefinesASearchResultAndCountsItsEvaluations) {
  const TaskConfig cfg = mode_config(ObjectiveMode::min_time);
  const TrajectoryProblem p(cfg, compute_baseline(cfg));
  optim::OptimResult res;
  res.best_x = feasible_start(p, 3);
  res.best = p.evaluate(res.best_x);
  res.evaluations = 100;
  res.log.push_back(optim::IterationLog{4, 100, res.best.objective, 0.0, 1.0});
  const double before = res.best.objective;
  const MinimaxRefineResult r = refine_search_result(p, res, 200);
  EXPECT_GT(r.runs, 0);
  EXPECT_EQ(res.evaluations, 100 + r.evaluations);
  EXPECT_LT(res.best.objective, before);
  ASSERT_EQ(res.log.size(), 2u);
  EXPECT_EQ(res.log.back().iteration, 5);
  EXPECT_EQ(res.log.back().evaluations, res.evaluations);
  EXPECT_EQ(res.log.back().best, res.best.objective);
  // With a last population: the best and the members far from it are refined, within one
  // budget, and the answer is the best of them.
  optim::OptimResult many;
  many.best_x = feasible_start(p, 3);
  many.best = p.evaluate(many.best_x);
  many.final_x.resize(many.best_x.size(), 4);
  many.final_x.col(0) = many.best_x;  // the best itself: not a second start
  many.final_x.col(1) = many.best_x + 1e-3 * Eigen::VectorXd::Ones(many.best_x.size());  // near
  many.final_x.col(2) = feasible_start(p, 21);
  many.final_x.col(3) = feasible_start(p, 22);
  for (Eigen::Index i = 0; i < 4; ++i)
    many.final_fitness.push_back(p.evaluate(many.final_x.col(i)));
  const MinimaxRefineResult m = refine_search_result(p, many, 600);
  EXPECT_LE(m.evaluations, 600);
  EXPECT_GE(m.runs, 3);  // at least one run per start: the best and two far members
  EXPECT_TRUE(many.best.feasible());
  for (const optim::Evaluation& e : many.final_fitness) EXPECT_LE(many.best.objective, e.objective);
  optim::OptimResult again = many;
  again.best_x = feasible_start(p, 3);
  again.best = p.evaluate(again.best_x);
  again.evaluations = 0;
  again.log.clear();
  (void)refine_search_result(p, again, 600);
  EXPECT_EQ(again.best_x, many.best_x);  // deterministic
  // weighted: nothing to do
  const TaskConfig w = mode_config(ObjectiveMode::weighted);
  const TrajectoryProblem pw(w, compute_baseline(w));
  optim::OptimResult rw;
  rw.best_x = pw.baseline_vector();
  rw.best = pw.evaluate(rw.best_x);
  EXPECT_EQ(refine_search_result(pw, rw, 200).runs, 0);
  EXPECT_TRUE(rw.log.empty());
}

}  // namespace
}  // namespace delta::planning
