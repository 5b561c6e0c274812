#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "optim/benchmark_functions.hpp"

using namespace delta::optim;

namespace {
double f(int id, std::initializer_list<double> x) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(x.size()));
  int i = 0;
  for (double e : x) v[i++] = e;
  return BenchmarkFunction(id, id <= 13 ? static_cast<int>(x.size()) : 0).value(v);
}
}  // namespace

class EveryBenchmark : public ::testing::TestWithParam<int> {};

TEST_P(EveryBenchmark, KnownMinimiserGivesKnownMinimum) {
  const BenchmarkFunction fn(GetParam());
  const Eigen::VectorXd x = fn.minimiser();
  ASSERT_EQ(x.size(), fn.dimension());
  const double v = fn.value(x);
  if (fn.id() == 7) {  // + noise in [0, 1)
    EXPECT_GE(v, fn.f_min());
    EXPECT_LT(v, fn.f_min() + 1.0);
  } else {
    EXPECT_NEAR(v, fn.f_min(), 1e-9 * std::max(1.0, std::abs(fn.f_min()))) << fn.name();
  }
  const Bounds b = fn.bounds();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i], b.lower[i]);
    EXPECT_LE(x[i], b.upper[i]);
  }
}

TEST_P(EveryBenchmark, MinimiserIsALocalMinimum) {
  const BenchmarkFunction fn(GetParam());
  if (fn.id() == 7) GTEST_SKIP() << "noisy";
  const Eigen::VectorXd x = fn.minimiser();
  const double v = fn.value(x);
  const Bounds b = fn.bounds();
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    for (double h : {-1e-3, 1e-3}) {
      Eigen::VectorXd y = x;
      y[i] = std::clamp(y[i] + h * (b.upper[i] - b.lower[i]) / 100.0, b.lower[i], b.upper[i]);
      EXPECT_GE(fn.value(y), v - 1e-12 * std::max(1.0, std::abs(v))) << fn.name() << " dim " << i;
    }
  }
}

TEST_P(EveryBenchmark, IsAnUnconstrainedProblemWithTheTableDimension) {
  const BenchmarkFunction fn(GetParam());
  const int expect[24] = {0,  30, 30, 30, 30, 30, 30, 30, 30, 30, 30, 30,
                          30, 30, 2,  4,  2,  2,  2,  3,  6,  4,  4,  4};
  EXPECT_EQ(fn.dimension(), expect[GetParam()]);
  EXPECT_EQ(fn.evaluate(fn.minimiser()).violation, 0.0);
  EXPECT_EQ(fn.name(), "F" + std::to_string(GetParam()));
  EXPECT_EQ(make_benchmark(fn.name())->id(), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Optim, EveryBenchmark, ::testing::Range(1, 24),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return "F" + std::to_string(p.param);
                         });

TEST(Benchmark, HandComputedValues) {
  const double pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(f(1, {1, 2}), 5.0);
  EXPECT_DOUBLE_EQ(f(2, {1, -2}), 5.0);
  EXPECT_DOUBLE_EQ(f(3, {1, 2}), 10.0);
  EXPECT_DOUBLE_EQ(f(4, {3, -7}), 7.0);
  EXPECT_DOUBLE_EQ(f(5, {0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(f(5, {1, 1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(f(5, {2, 3}), 100.0 + 1.0);  // 100 (3 - 4)^2 + (2 - 1)^2
  EXPECT_DOUBLE_EQ(f(6, {0, 0}), 0.5);
  const double f7 = f(7, {1, 1});  // 1 + 2 + noise
  EXPECT_GE(f7, 3.0);
  EXPECT_LT(f7, 4.0);
  EXPECT_NEAR(f(8, {1, 1}), -2.0 * std::sin(1.0), 1e-15);
  EXPECT_NEAR(f(9, {1, 1}), 2.0, 1e-12);
  EXPECT_NEAR(f(9, {0.5, 0}), 20.25, 1e-12);
  EXPECT_NEAR(f(10, {0, 0}), 0.0, 1e-14);
  EXPECT_NEAR(f(10, {1, 1}), 20.0 * (1.0 - std::exp(-0.2)), 1e-12);
  EXPECT_NEAR(f(11, {1, 0}), 0.00025 + 1.0 - std::cos(1.0), 1e-15);
  EXPECT_NEAR(f(12, {3, -1}), pi / 2.0, 1e-12);                 // y = (2, 1)
  EXPECT_NEAR(f(12, {11, -1}), 9.0 * pi / 2.0 + 100.0, 1e-10);  // u(11, 10, 100, 4) = 100
  EXPECT_NEAR(f(13, {0, 0}), 0.2, 1e-15);
  EXPECT_NEAR(f(13, {6, 1}), 0.1 * 25.0 + 100.0, 1e-10);  // u(6, 5, 100, 4) = 100
  EXPECT_NEAR(f(14, {0, 0}), 1.0 / (1.0 / 500.0 + 1.0 / 13.0), 1e-4);
  EXPECT_NEAR(f(15, {0, 0, 0, 0}), 0.14841318, 1e-12);
  EXPECT_NEAR(f(16, {0, 0}), 0.0, 0.0);
  EXPECT_NEAR(f(16, {1, 1}), 4.0 - 2.1 + 1.0 / 3.0 + 1.0 - 4.0 + 4.0, 1e-14);
  EXPECT_NEAR(f(17, {0, 0}), 56.0 - 10.0 / (8.0 * pi), 1e-12);
  EXPECT_NEAR(f(17, {pi, 2.275}), 5.0 / (4.0 * pi), 1e-12);
  EXPECT_NEAR(f(17, {-pi, 12.275}), 5.0 / (4.0 * pi), 1e-12);
  EXPECT_NEAR(f(18, {0, 0}), 600.0, 1e-12);
  EXPECT_NEAR(f(18, {0, -1}), 3.0, 1e-12);
  EXPECT_NEAR(f(21, {4, 4, 4, 4}), -(10.0 + 1.0 / 36.2 + 1.0 / 64.2 + 1.0 / 16.4 + 1.0 / 20.4),
              1e-12);
  EXPECT_NEAR(f(22, {4, 4, 4, 4}), f(21, {4, 4, 4, 4}) - 1.0 / (58.0 + 0.6) - 1.0 / (4.0 + 0.3),
              1e-12);
}

TEST(Benchmark, ClassicRanges) {
  const Bounds b14 = BenchmarkFunction(14).bounds();
  EXPECT_EQ(b14.lower[0], -65.536);
  EXPECT_EQ(b14.upper[1], 65.536);
  const Bounds b17 = BenchmarkFunction(17).bounds();
  EXPECT_EQ(b17.lower[0], -5.0);
  EXPECT_EQ(b17.upper[0], 10.0);
  EXPECT_EQ(b17.lower[1], 0.0);
  EXPECT_EQ(b17.upper[1], 15.0);
  EXPECT_EQ(BenchmarkFunction(19).bounds().upper[2], 1.0);
  EXPECT_EQ(BenchmarkFunction(23).bounds().upper[3], 10.0);
  EXPECT_EQ(BenchmarkFunction(8).f_min(), -418.982887272433799807913601398 * 30);
}

TEST(Benchmark, F7NoiseIsReproduciblePerPointAndSeed) {
  const BenchmarkFunction a(7, 5, 1), b(7, 5, 1), c(7, 5, 2);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(5, 0.3);
  EXPECT_EQ(a.value(x), b.value(x));
  EXPECT_EQ(a.value(x), a.value(x));  // order independent: same point, same value
  EXPECT_NE(a.value(x), c.value(x));
  Eigen::VectorXd y = x;
  y[2] = 0.3000000001;
  EXPECT_NE(a.value(x) - a.value(y), 0.0);
  // The noise is uniform-looking in [0, 1).
  double sum = 0.0;
  const BenchmarkFunction z(7, 2, 9);
  for (int k = 0; k < 2000; ++k) {
    const double n = z.value(Eigen::Vector2d(1e-9 * k, 0.0));  // x^4 terms ~ 0
    ASSERT_GE(n, 0.0);
    ASSERT_LT(n, 1.0);
    sum += n;
  }
  EXPECT_NEAR(sum / 2000.0, 0.5, 0.03);
}

TEST(Benchmark, RejectsBadIdsDimensionsAndNames) {
  EXPECT_THROW(BenchmarkFunction(0), std::invalid_argument);
  EXPECT_THROW(BenchmarkFunction(24), std::invalid_argument);
  EXPECT_THROW(BenchmarkFunction(1, 1), std::invalid_argument);
  try {
    BenchmarkFunction(15, 3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "benchmark F15.dimension: got 3; allowed: 4");
  }
  EXPECT_THROW(make_benchmark("F0"), std::invalid_argument);
  EXPECT_THROW(make_benchmark("G3"), std::invalid_argument);
  EXPECT_THROW(make_benchmark("F99999999999"), std::invalid_argument);
  EXPECT_EQ(make_benchmark("f12")->id(), 12);
  EXPECT_EQ(benchmark_names().size(), 23u);
  EXPECT_THROW(BenchmarkFunction(1, 3).value(Eigen::VectorXd::Zero(2)), std::invalid_argument);
}
