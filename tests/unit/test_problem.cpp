#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "optim/population.hpp"
#include "optim/problem.hpp"
#include "optim/rng.hpp"
#include "optim_fixtures.hpp"

using namespace delta::optim;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST(FeasibilityRule, FeasibleBeatsInfeasible) {
  EXPECT_TRUE(better({100.0, 0.0}, {-100.0, 1e-9}));
  EXPECT_FALSE(better({-100.0, 1e-9}, {100.0, 0.0}));
}

TEST(FeasibilityRule, TwoFeasibleCompareByObjective) {
  EXPECT_TRUE(better({1.0, 0.0}, {2.0, 0.0}));
  EXPECT_FALSE(better({2.0, 0.0}, {1.0, 0.0}));
  EXPECT_FALSE(better({1.0, 0.0}, {1.0, 0.0}));  // strict
}

TEST(FeasibilityRule, TwoInfeasibleCompareByViolationNotObjective) {
  EXPECT_TRUE(better({50.0, 0.1}, {-50.0, 0.2}));
  EXPECT_FALSE(better({-50.0, 0.2}, {50.0, 0.1}));
}

TEST(FeasibilityRule, NanLosesToAnything) {
  const Evaluation nan_obj{kNaN, 0.0};
  const Evaluation nan_viol{0.0, kNaN};
  const Evaluation bad{1e300, 1e300};
  EXPECT_TRUE(better(bad, nan_obj));
  EXPECT_TRUE(better(bad, nan_viol));
  EXPECT_FALSE(better(nan_obj, bad));
  EXPECT_FALSE(better(nan_viol, bad));
  EXPECT_FALSE(better(nan_obj, nan_viol));
  EXPECT_FALSE(better(nan_viol, nan_obj));
  // An infeasible candidate whose objective is NaN still ranks by its violation.
  EXPECT_TRUE(better({kNaN, 0.5}, {1.0, 0.7}));
}

TEST(Merit, FeasibleIsObjectiveInfeasibleIsBehindNanIsWorst) {
  EXPECT_EQ(merit({-3.5, 0.0}), -3.5);
  EXPECT_GT(merit({0.0, 1e-6}), merit({1e100, 0.0}));
  EXPECT_LT(merit({0.0, 1e-3}), merit({0.0, 2e-3}));
  EXPECT_EQ(merit({kNaN, 0.0}), kInf);
  EXPECT_EQ(merit({0.0, kNaN}), kInf);
}

TEST(Merit, OrdersLikeBetterOnRandomPairs) {
  Rng rng(17);
  for (int k = 0; k < 20000; ++k) {
    auto draw = [&] {
      Evaluation e;
      e.objective = rng.uniform(-1e3, 1e3);
      e.violation = rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.0, 10.0);
      if (rng.uniform() < 0.05) e.objective = kNaN;
      return e;
    };
    const Evaluation a = draw(), b = draw();
    if (better(a, b)) {
      ASSERT_LT(merit(a), merit(b)) << a.objective << " " << a.violation;
    }
    if (merit(a) < merit(b)) {
      ASSERT_TRUE(better(a, b));
    }
  }
}

TEST(Problem, DefaultBatchMatchesEvaluate) {
  fixtures::ConstrainedToy p;
  Rng rng(3);
  const Eigen::MatrixXd X = uniform_population(p.bounds(), 17, rng);
  std::vector<Evaluation> out;
  p.evaluate_batch(X, out);
  ASSERT_EQ(out.size(), 17u);
  for (int j = 0; j < 17; ++j) {
    const Evaluation e = p.evaluate(X.col(j));
    EXPECT_EQ(out[static_cast<std::size_t>(j)].objective, e.objective);
    EXPECT_EQ(out[static_cast<std::size_t>(j)].violation, e.violation);
  }
}

TEST(CheckParam, MessageNamesAlgorithmParameterRangeAndValue) {
  try {
    check_param("boa", "switch_probability", 1.5, 0.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "boa.switch_probability: got 1.5; allowed: a number in [0, 1]");
  }
  try {
    check_param("iboa", "fractional_order", 1.0, 0.0, 1.0, true, true);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "iboa.fractional_order: got 1; allowed: a number in (0, 1)");
  }
  EXPECT_THROW(check_param("x", "y", kNaN, 0.0, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(check_param("x", "y", 0.0, 0.0, 1.0));
  try {
    check_param("ga", "elite", 7LL, 0LL, 4LL);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ga.elite: got 7; allowed: an integer in [0, 4]");
  }
}

namespace {
class BadBounds final : public Problem {
 public:
  explicit BadBounds(Bounds b) : b_(std::move(b)) {}
  std::string name() const override { return "bad"; }
  Bounds bounds() const override { return b_; }
  Evaluation evaluate(const Eigen::VectorXd&) const override { return {0.0, 0.0}; }

 private:
  Bounds b_;
};
}  // namespace

TEST(CheckedBounds, RejectsEmptyMismatchedInvertedAndNonFinite) {
  EXPECT_THROW(checked_bounds(BadBounds({Eigen::VectorXd(), Eigen::VectorXd()})),
               std::invalid_argument);
  EXPECT_THROW(checked_bounds(BadBounds({Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(3)})),
               std::invalid_argument);
  try {
    checked_bounds(BadBounds({Eigen::Vector2d(0.0, 2.0), Eigen::Vector2d(1.0, 1.0)}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "problem 'bad'.bounds[1]: got [2, 1]; allowed: finite numbers with lower <= upper");
  }
  EXPECT_THROW(checked_bounds(BadBounds({Eigen::Vector2d(0.0, -kInf), Eigen::Vector2d(1.0, 1.0)})),
               std::invalid_argument);
  EXPECT_NO_THROW(
      checked_bounds(BadBounds({Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.0, 1.0)})));
}

TEST(Population, RankStimulusIsPositiveAndGrowsWithQuality) {
  std::vector<Evaluation> f = {{3.0, 0.0}, {1.0, 0.0}, {0.0, 2.0}, {2.0, 0.0}};
  const Eigen::VectorXd I = rank_stimulus(f);
  EXPECT_DOUBLE_EQ(I[1], 1.0);  // best
  EXPECT_DOUBLE_EQ(I[3], 0.75);
  EXPECT_DOUBLE_EQ(I[0], 0.5);
  EXPECT_DOUBLE_EQ(I[2], 0.25);  // infeasible: worst
}

TEST(Population, GreedyReplaceAndElitism) {
  fixtures::ShiftedSphere p(2);
  PopulationState s;
  s.x = Eigen::MatrixXd::Zero(2, 3);
  s.fitness = {{1.0, 0.0}, {2.0, 0.0}, {3.0, 0.0}};
  Eigen::MatrixXd T = Eigen::MatrixXd::Ones(2, 3);
  std::vector<Evaluation> ft = {{0.5, 0.0}, {2.0, 0.0}, {kNaN, 0.0}};
  EXPECT_EQ(greedy_replace(s, T, ft), 2);  // better and equal are taken, NaN is not
  EXPECT_EQ(s.fitness[0].objective, 0.5);
  EXPECT_EQ(s.fitness[2].objective, 3.0);
  s.best = {0.1, 0.0};
  s.best_x = Eigen::Vector2d(7.0, 8.0);
  keep_elite(s);
  EXPECT_EQ(s.fitness[2].objective, 0.1);
  EXPECT_EQ(s.x(0, 2), 7.0);
}

TEST(Population, ClampKeepsEveryColumnInsideAndMapsNanToCentre) {
  Bounds b{Eigen::Vector2d(-1.0, 0.0), Eigen::Vector2d(1.0, 4.0)};
  Eigen::MatrixXd X(2, 3);
  X << -5, 0.5, kNaN, 9, -1, 2;
  clamp_to_bounds(X, b);
  EXPECT_EQ(X(0, 0), -1.0);
  EXPECT_EQ(X(1, 0), 4.0);
  EXPECT_EQ(X(0, 1), 0.5);
  EXPECT_EQ(X(1, 1), 0.0);
  EXPECT_EQ(X(0, 2), 0.0);
  EXPECT_EQ(X(1, 2), 2.0);
}
