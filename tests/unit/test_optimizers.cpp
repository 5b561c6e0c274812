// Behaviour every algorithm shares: determinism, bounds, budget, log, observer, sphere,
// a constrained toy problem, NaN handling, and the island-model state round trip.
#include <gtest/gtest.h>

#include <stdexcept>

#include "optim/benchmark_functions.hpp"
#include "optim/optimizer.hpp"
#include "optim_fixtures.hpp"

using namespace delta::optim;

namespace {

/// How close an algorithm gets to a minimiser away from the origin. BOA's reference moves
/// (r1 r2 g* - x, e^2 x_j - x_k) take steps proportional to |x| rather than to the distance to
/// g*, so BOA (and to a lesser degree WOA's C g* and HPSOBOA's w x) cannot refine an optimum
/// away from the origin: a property of those algorithms, documented in docs/algorithms.md.
double shifted_tolerance(const std::string& name) {
  if (name == "boa") return 0.5;
  if (name == "woa") return 0.1;
  if (name == "hpsoboa") return 0.01;
  return 1e-3;
}

class EveryAlgorithm : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Optimizer> make(int population = 30) const {
    AlgorithmOptions o;
    o.population = population;
    return make_optimizer(GetParam(), o);
  }
};

/// Records every evaluated point, to check bounds.
class RecordingSphere final : public Problem {
 public:
  std::string name() const override { return "recording"; }
  Bounds bounds() const override {
    return {Eigen::Vector3d(-1.0, 2.0, -10.0), Eigen::Vector3d(1.0, 3.0, -9.5)};
  }
  Evaluation evaluate(const Eigen::VectorXd& x) const override {
    const Bounds b = bounds();
    for (int i = 0; i < 3; ++i)
      if (x[i] < b.lower[i] || x[i] > b.upper[i]) ++outside;
    ++count;
    return {(x - Eigen::Vector3d(5.0, -5.0, 0.0)).squaredNorm(), 0.0};  // optimum outside box
  }
  mutable int outside = 0;
  mutable long count = 0;
};

}  // namespace

TEST_P(EveryAlgorithm, SameSeedGivesBitIdenticalResult) {
  const auto opt = make();
  BenchmarkFunction f(9, 6);  // Rastrigin, 6-D
  const OptimResult a = opt->minimize(f, {40, 0}, 1234);
  const OptimResult b = opt->minimize(f, {40, 0}, 1234);
  ASSERT_EQ(a.best_x.size(), b.best_x.size());
  for (Eigen::Index i = 0; i < a.best_x.size(); ++i) EXPECT_EQ(a.best_x[i], b.best_x[i]);
  EXPECT_EQ(a.best.objective, b.best.objective);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    EXPECT_EQ(a.log[k].best, b.log[k].best);
    EXPECT_EQ(a.log[k].mean, b.log[k].mean);
  }
}

TEST_P(EveryAlgorithm, DifferentSeedsGiveDifferentRuns) {
  const auto opt = make();
  BenchmarkFunction f(9, 6);
  const OptimResult a = opt->minimize(f, {20, 0}, 1);
  const OptimResult b = opt->minimize(f, {20, 0}, 2);
  EXPECT_NE(a.best_x, b.best_x);
}

TEST_P(EveryAlgorithm, ReachesTheOptimumOfAShiftedSphere) {
  const auto opt = make(30);
  fixtures::ShiftedSphere p(4);
  const OptimResult r = opt->minimize(p, {300, 0}, 7);
  const double tol = shifted_tolerance(GetParam());
  EXPECT_LT(r.best.objective, tol) << GetParam();
  EXPECT_LT((r.best_x - p.centre()).lpNorm<Eigen::Infinity>(), 50.0 * tol) << GetParam();
}

// A warm start (minimize_from) keeps what it was given: the best never loses to a member
// handed in, the run is reproducible, and a member outside the box is clamped into it.
TEST_P(EveryAlgorithm, WarmStartNeverLosesToItsMembersAndIsReproducible) {
  const auto opt = make(10);
  fixtures::ShiftedSphere p(4);
  Eigen::MatrixXd members(4, 2);
  members.col(0) = p.centre() + Eigen::VectorXd::Constant(4, 1e-3);
  members.col(1) = Eigen::VectorXd::Constant(4, 9.0);  // outside: clamped to 5
  const OptimResult a = opt->minimize_from(p, {1, 0}, 3, members);
  const OptimResult b = opt->minimize_from(p, {1, 0}, 3, members);
  EXPECT_LE(a.best.objective, p.evaluate(members.col(0)).objective) << GetParam();
  EXPECT_EQ(a.best_x, b.best_x) << GetParam();
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_THROW(opt->minimize_from(p, {1, 0}, 3, Eigen::MatrixXd::Zero(3, 1)),
               std::invalid_argument);
}

TEST_P(EveryAlgorithm, ReachesTheOptimumOfTheSphereF1) {
  const auto opt = make(30);
  BenchmarkFunction f(1, 5);
  const OptimResult r = opt->minimize(f, {300, 0}, 11);
  EXPECT_LT(r.best.objective, 1e-2) << GetParam();
}

TEST_P(EveryAlgorithm, NeverEvaluatesOutsideTheBounds) {
  const auto opt = make(20);
  RecordingSphere p;
  const OptimResult r = opt->minimize(p, {60, 0}, 3);
  EXPECT_EQ(p.outside, 0);
  EXPECT_EQ(p.count, r.evaluations);  // every evaluation is counted
  const Bounds b = p.bounds();
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(r.best_x[i], b.lower[i]);
    EXPECT_LE(r.best_x[i], b.upper[i]);
  }
  // The optimum is the box corner nearest (5, -5, 0).
  const double tol = GetParam() == "boa" ? 0.3 : 1e-3;
  EXPECT_NEAR(r.best_x[0], 1.0, tol);
  EXPECT_NEAR(r.best_x[1], 2.0, tol);
  EXPECT_NEAR(r.best_x[2], -9.5, tol);
}

TEST_P(EveryAlgorithm, FindsTheFeasibleOptimumOfAConstrainedToy) {
  const auto opt = make(30);
  fixtures::ConstrainedToy p;
  const OptimResult r = opt->minimize(p, {300, 0}, 5);
  EXPECT_TRUE(r.best.feasible());
  const double tol = GetParam() == "boa" ? 0.4 : 0.02;  // see shifted_tolerance
  EXPECT_NEAR(r.best.objective, 0.5, tol) << GetParam();
  EXPECT_NEAR(r.best_x[0], 1.5, 5.0 * tol);
  EXPECT_NEAR(r.best_x[1], 0.5, 5.0 * tol);
  EXPECT_LE(r.best_x[0] + r.best_x[1], 2.0);
}

TEST_P(EveryAlgorithm, LogHasOneRowPerIterationWithMonotoneBest) {
  const auto opt = make(10);
  BenchmarkFunction f(10, 4);
  const OptimResult r = opt->minimize(f, {25, 0}, 8);
  ASSERT_EQ(r.log.size(), 26u);
  EXPECT_EQ(r.iterations, 25);
  EXPECT_FALSE(r.cancelled);
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    EXPECT_EQ(r.log[k].iteration, static_cast<int>(k));
    EXPECT_DOUBLE_EQ(r.log[k].feasible_fraction, 1.0);
    if (k > 0) {
      EXPECT_LE(r.log[k].best, r.log[k - 1].best);
      EXPECT_GT(r.log[k].evaluations, r.log[k - 1].evaluations);
    }
  }
  EXPECT_EQ(r.log.back().evaluations, r.evaluations);
  EXPECT_EQ(r.log.back().best, r.best.objective);
}

TEST_P(EveryAlgorithm, EvaluationLimitStopsAfterTheGenerationThatReachesIt) {
  const auto opt = make(10);
  BenchmarkFunction f(1, 3);
  const OptimResult r = opt->minimize(f, {1000, 100}, 8);
  EXPECT_GE(r.evaluations, 100);
  EXPECT_LT(r.iterations, 1000);
  // Stopping one generation earlier would not have reached the limit.
  EXPECT_LT(r.log[r.log.size() - 2].evaluations, 100);
}

TEST_P(EveryAlgorithm, ObserverCanCancel) {
  const auto opt = make(10);
  BenchmarkFunction f(1, 3);
  int calls = 0;
  const OptimResult r =
      opt->minimize(f, {50, 0}, 8, [&](const IterationLog& row, const PopulationState& s) {
        ++calls;
        EXPECT_EQ(row.iteration, s.iteration);
        return row.iteration < 4;
      });
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.iterations, 4);
  EXPECT_EQ(calls, 5);
}

TEST_P(EveryAlgorithm, SteppingByHandEqualsMinimize) {
  // The island model drives initialize/iterate itself, possibly after copying the state.
  const auto opt = make(12);
  BenchmarkFunction f(5, 4);
  const OptimResult ref = opt->minimize(f, {15, 0}, 21);
  Rng rng(21);
  PopulationState s = opt->initialize(f, rng);
  for (int k = 0; k < 15; ++k) {
    PopulationState copy = s;  // a state survives a copy (e.g. serialization)
    opt->iterate(copy, f, rng, 15);
    s = copy;
  }
  EXPECT_EQ(s.best.objective, ref.best.objective);
  EXPECT_EQ(s.evaluations, ref.evaluations);
}

TEST_P(EveryAlgorithm, SurvivesNanObjectives) {
  const auto opt = make(20);
  fixtures::MostlyNan p;
  const OptimResult r = opt->minimize(p, {100, 0}, 4);
  EXPECT_FALSE(std::isnan(r.best.objective));
  EXPECT_LT(r.best.objective, 0.25);
}

TEST_P(EveryAlgorithm, RejectsABadBudget) {
  const auto opt = make(10);
  BenchmarkFunction f(1, 3);
  EXPECT_THROW(opt->minimize(f, {0, 0}, 1), std::invalid_argument);
  EXPECT_THROW(opt->minimize(f, {10, -1}, 1), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Optim, EveryAlgorithm, ::testing::ValuesIn(algorithm_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;  // "iboa+" -> "iboa_plus" (gtest names)
                           if (const auto k = n.find('+'); k != std::string::npos) n.replace(k, 1, "_plus");
                           return n;
                         });

TEST(MakeOptimizer, KnowsEveryNameAndRejectsOthers) {
  for (const auto& n : algorithm_names()) {
    const auto o = make_optimizer(n, {});
    EXPECT_EQ(o->name(), n);
    EXPECT_EQ(o->population(), 50);
  }
  try {
    make_optimizer("sa", {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "algorithm: unknown name 'sa', expected one of iboa, iboa+, boa, hpsoboa, woa, ga, pso, cmaes");
  }
  AlgorithmOptions o;
  o.population = 1;
  EXPECT_THROW(make_optimizer("iboa", o), std::invalid_argument);
}
