// IBOA specifics: Eq. 25 coefficients, the circle map (Eq. 19, 26), the memory, the secondary
// search, the ablation switches; and the BFGS local search it uses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "optim/benchmark_functions.hpp"
#include "optim/chaos.hpp"
#include "optim/iboa.hpp"
#include "optim/local_search.hpp"
#include "optim_fixtures.hpp"

using namespace delta::optim;

TEST(Iboa, GrunwaldLetnikovCoefficients) {
  const Eigen::Vector4d w = gl_coefficients(0.5);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.125);
  EXPECT_DOUBLE_EQ(w[2], 0.0625);
  EXPECT_DOUBLE_EQ(w[3], 0.0390625);
  // They are (-1)^{m+1} binom(v, m) = -Gamma(v+1) (-1)^m / (Gamma(m+1) Gamma(v-m+1)).
  for (double v : {0.1, 0.3, 0.7, 0.9}) {
    const Eigen::Vector4d c = gl_coefficients(v);
    for (int m = 1; m <= 4; ++m) {
      double binom = 1.0;
      for (int k = 0; k < m; ++k) binom *= (v - k) / (k + 1);
      EXPECT_NEAR(c[m - 1], (m % 2 == 1 ? 1.0 : -1.0) * binom, 1e-15);
    }
    EXPECT_LT(c.sum(), 1.0);  // hence the literal reading contracts toward the origin
    EXPECT_GT(c.minCoeff(), 0.0);
  }
}

TEST(Chaos, CircleMapStepAndPopulation) {
  const double x = 0.3;
  const double expect = std::fmod(
      x + 0.2 - (0.5 / (2.0 * std::numbers::pi)) * std::sin(2.0 * std::numbers::pi * x), 1.0);
  EXPECT_DOUBLE_EQ(circle_map(x, 0.5, 0.2), expect);
  EXPECT_DOUBLE_EQ(circle_map(0.9, 0.0, 0.2), 0.9 + 0.2 - 1.0);  // wraps mod 1
  Bounds b{Eigen::Vector3d(-2.0, 0.0, 10.0), Eigen::Vector3d(2.0, 1.0, 10.0)};
  Rng r1(4), r2(4);
  const Eigen::MatrixXd P = circle_map_population(b, 40, r1);
  EXPECT_EQ(P, circle_map_population(b, 40, r2));
  for (Eigen::Index j = 0; j < P.cols(); ++j)
    for (Eigen::Index i = 0; i < 3; ++i) {
      EXPECT_GE(P(i, j), b.lower[i]);
      EXPECT_LE(P(i, j), b.upper[i]);
    }
  // Consecutive members follow the map in every dimension (Eq. 26 inverted).
  for (Eigen::Index j = 1; j < P.cols(); ++j) {
    const double z0 = (P(0, j - 1) + 2.0) / 4.0, z1 = (P(0, j) + 2.0) / 4.0;
    EXPECT_NEAR(z1, circle_map(z0, 0.5, 0.2), 1e-12);
  }
}

TEST(Chaos, CubicMapStaysInUnitInterval) {
  double z = 0.3;
  for (int k = 0; k < 10000; ++k) {
    z = cubic_map(z, 2.595);
    ASSERT_GT(z, 0.0);
    ASSERT_LT(z, 1.0);
  }
}

TEST(Iboa, StateCarriesMemoryAndSchedule) {
  const Iboa opt;
  BenchmarkFunction f(1, 4);
  Rng rng(1);
  PopulationState s = opt.initialize(f, rng);
  ASSERT_EQ(s.history.size(), 3u);
  ASSERT_EQ(s.scalars.size(), 1);
  EXPECT_DOUBLE_EQ(s.scalars[0], 0.01);
  const Eigen::MatrixXd x0 = s.x;
  opt.iterate(s, f, rng, 50);
  EXPECT_EQ(s.history[0], x0);  // newest first
  EXPECT_DOUBLE_EQ(s.scalars[0], 0.01 + 0.025 / (0.01 * 50));
  EXPECT_EQ(s.iteration, 1);
  // A state that lost its memory (e.g. built elsewhere) is still accepted.
  s.history.clear();
  s.scalars.resize(0);
  EXPECT_NO_THROW(opt.iterate(s, f, rng, 50));
  EXPECT_EQ(s.history.size(), 3u);
}

TEST(Iboa, SecondarySearchSpendsItsBudget) {
  BenchmarkFunction f(1, 5);
  IboaParams p;
  p.population = 10;
  const auto with = Iboa(p).minimize(f, {10, 0}, 3);
  p.secondary_search = false;
  const auto without = Iboa(p).minimize(f, {10, 0}, 3);
  EXPECT_EQ(without.evaluations, 10 + 10 * 10);
  EXPECT_GT(with.evaluations, without.evaluations);
  EXPECT_LE(with.evaluations, 10 + 10 * (10 + 2 * 5 + 9));
  p.secondary_search = true;
  p.secondary_evaluations = 4;
  EXPECT_LE(Iboa(p).minimize(f, {10, 0}, 3).evaluations, 10 + 10 * (10 + 4));
}

TEST(Iboa, AblationSwitchesChangeTheRun) {
  BenchmarkFunction f(10, 5);
  const auto base = Iboa().minimize(f, {20, 0}, 9);
  IboaParams p;
  p.chaotic_init = false;
  EXPECT_NE(Iboa(p).minimize(f, {20, 0}, 9).best_x, base.best_x);
  p = {};
  p.fractional_memory = false;
  EXPECT_NE(Iboa(p).minimize(f, {20, 0}, 9).best_x, base.best_x);
  p = {};
  p.memory = MemoryMode::literal;
  EXPECT_NE(Iboa(p).minimize(f, {20, 0}, 9).best_x, base.best_x);
  p = {};
  p.fractional_order = 0.7;
  EXPECT_NE(Iboa(p).minimize(f, {20, 0}, 9).best_x, base.best_x);
}

TEST(Iboa, FactoryHonoursOptions) {
  AlgorithmOptions o;
  o.population = 17;
  o.fractional_order = 0.6;
  o.chaotic_init = false;
  o.fractional_memory = false;
  o.secondary_search = false;
  o.paper_memory = true;
  const auto opt = make_optimizer("iboa", o);
  const auto& p = dynamic_cast<const Iboa&>(*opt).params();
  EXPECT_EQ(p.population, 17);
  EXPECT_EQ(p.fractional_order, 0.6);
  EXPECT_FALSE(p.chaotic_init);
  EXPECT_FALSE(p.fractional_memory);
  EXPECT_FALSE(p.secondary_search);
  EXPECT_EQ(p.memory, MemoryMode::literal);
  EXPECT_EQ(dynamic_cast<const Iboa&>(*make_optimizer("iboa", {})).params().fractional_order,
            IboaParams{}.fractional_order);
}

TEST(LocalSearch, BfgsMinimizesAQuadraticWithinBudget) {
  fixtures::ShiftedSphere p(3);
  const Bounds b = p.bounds();
  const Eigen::VectorXd x0 = Eigen::Vector3d(-4.0, 4.0, 0.0);
  const LocalSearchResult r = bfgs_box(p, b, x0, p.evaluate(x0), 200);
  EXPECT_LE(r.evaluations, 200);
  EXPECT_LT(r.best.objective, 1e-8);
  EXPECT_LT((r.x - p.centre()).norm(), 1e-4);
}

TEST(LocalSearch, BfgsOnRosenbrockImprovesAndNeverWorsens) {
  BenchmarkFunction f(5, 2);
  const Bounds b = f.bounds();
  const Eigen::VectorXd x0 = Eigen::Vector2d(-1.2, 1.0);
  const Evaluation f0 = f.evaluate(x0);
  const LocalSearchResult r = bfgs_box(f, b, x0, f0, 600);
  EXPECT_LE(r.evaluations, 600);
  EXPECT_LT(r.best.objective, 1e-3);
  // A budget too small for one gradient returns the start unchanged.
  const LocalSearchResult none = bfgs_box(f, b, x0, f0, 2);
  EXPECT_EQ(none.evaluations, 0);
  EXPECT_EQ(none.x, x0);
}

TEST(LocalSearch, BfgsStopsAtAnActiveBound) {
  BenchmarkFunction f(1, 2);  // sphere on [-100, 100]^2, but restrict the box to [1, 2] x [-1, 1]
  Bounds b{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(2.0, 1.0)};
  const Eigen::VectorXd x0 = Eigen::Vector2d(1.8, 0.7);
  const LocalSearchResult r = bfgs_box(f, b, x0, f.evaluate(x0), 300);
  EXPECT_NEAR(r.x[0], 1.0, 1e-9);
  EXPECT_NEAR(r.x[1], 0.0, 1e-3);
  EXPECT_GE(r.x[0], 1.0);
}

TEST(LocalSearch, BfgsMovesFromInfeasibleToFeasible) {
  fixtures::ConstrainedToy p;
  const Bounds b = p.bounds();
  const Eigen::VectorXd x0 = Eigen::Vector2d(3.0, 3.0);  // violation 4
  const LocalSearchResult r = bfgs_box(p, b, x0, p.evaluate(x0), 300);
  EXPECT_TRUE(better(r.best, p.evaluate(x0)));
  EXPECT_LT(r.best.violation, 4.0);
}

// IBOA+ (the documented variant): elite secondary search with persistent quasi-Newton state.

TEST(IboaPlus, FactoryBuildsTheVariant) {
  AlgorithmOptions o;
  o.population = 12;
  const auto opt = make_optimizer("iboa+", o);
  EXPECT_EQ(opt->name(), "iboa+");
  const auto& p = dynamic_cast<const Iboa&>(*opt).params();
  EXPECT_TRUE(p.secondary_from_best);
  EXPECT_TRUE(p.persistent_quasi_newton);
  EXPECT_EQ(p.population, 12);
  EXPECT_EQ(make_optimizer("iboa", o)->name(), "iboa");  // the paper's version stays as it was
  EXPECT_FALSE(dynamic_cast<const Iboa&>(*make_optimizer("iboa", o)).params().persistent_quasi_newton);
}

TEST(IboaPlus, RejectsInvalidParameters) {
  AlgorithmOptions o;
  o.population = 2;
  try {
    (void)make_optimizer("iboa+", o);
    FAIL() << "population 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "iboa.population: got 2; allowed: an integer in [3, 100000]");
  }
  o = {};
  o.secondary_evaluations = 1;
  EXPECT_THROW((void)make_optimizer("iboa+", o), std::invalid_argument);
  o = {};
  o.fractional_order = 1.5;
  EXPECT_THROW((void)make_optimizer("iboa+", o), std::invalid_argument);
}

TEST(IboaPlus, SameSeedBitIdenticalAndStateCarriesTheQuasiNewtonMemory) {
  const auto opt = make_optimizer("iboa+", AlgorithmOptions{12});
  fixtures::ShiftedSphere f(5);
  const OptimResult a = opt->minimize(f, {15, 0}, 21);
  const OptimResult b = opt->minimize(f, {15, 0}, 21);
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) EXPECT_EQ(a.log[i].best, b.log[i].best);
  // The memory is the state's own part (quasi_newton); scalars hold only c.
  Rng rng(21);
  PopulationState s = opt->initialize(f, rng);
  opt->iterate(s, f, rng, 15);
  ASSERT_TRUE(s.quasi_newton.has_value());
  EXPECT_EQ(s.scalars.size(), 1);
  EXPECT_EQ(s.quasi_newton->H.rows(), 5);
  EXPECT_EQ(s.quasi_newton->H.cols(), 5);
  // A copied state continues bit-identically (the island model moves states between processes).
  PopulationState copy = s;
  Rng rng_copy = rng;
  opt->iterate(s, f, rng, 15);
  opt->iterate(copy, f, rng_copy, 15);
  EXPECT_EQ(s.x, copy.x);
  EXPECT_EQ(s.scalars, copy.scalars);
  EXPECT_EQ(s.quasi_newton->H, copy.quasi_newton->H);
  // A state without the memory is accepted and starts it afresh.
  s.quasi_newton.reset();
  EXPECT_NO_THROW(opt->iterate(s, f, rng, 15));
  EXPECT_TRUE(s.quasi_newton.has_value());
}

TEST(IboaPlus, StaysInTheBoxAndReachesTheOptima) {
  const auto opt = make_optimizer("iboa+", AlgorithmOptions{20});
  fixtures::ShiftedSphere f(6);
  const OptimResult r = opt->minimize(f, {30, 0}, 5);
  EXPECT_LT(r.best.objective, 1e-8);
  const Bounds b = f.bounds();
  EXPECT_TRUE((r.best_x.array() >= b.lower.array()).all());
  EXPECT_TRUE((r.best_x.array() <= b.upper.array()).all());
  // Optimum (1.5, 0.5) on the constraint x + y <= 2, f = 0.5: at an active constraint the
  // quasi-Newton search stalls (merit jumps by 1e150 across it) and the population does the work.
  fixtures::ConstrainedToy toy;
  const OptimResult t = make_optimizer("iboa+", AlgorithmOptions{30})->minimize(toy, {300, 0}, 5);
  EXPECT_TRUE(t.best.feasible());
  EXPECT_NEAR(t.best.objective, 0.5, 0.02);
  EXPECT_LE(t.best_x[0] + t.best_x[1], 2.0);
}

TEST(IboaPlus, BeatsThePaperVersionOnRosenbrockAtTheSameIterations) {
  BenchmarkFunction f(5, 6);
  AlgorithmOptions o;
  o.population = 20;
  const double paper = make_optimizer("iboa", o)->minimize(f, {60, 0}, 2).best.objective;
  const double plus = make_optimizer("iboa+", o)->minimize(f, {60, 0}, 2).best.objective;
  EXPECT_LT(plus, paper);
}

TEST(LocalSearch, MemoryReusesTheGradientAndContinuesTheIteration) {
  BenchmarkFunction p(5, 4);  // Rosenbrock: many quasi-Newton steps from a far start
  const Bounds b = p.bounds();
  const Eigen::VectorXd x0 = b.lower + 0.3 * (b.upper - b.lower);
  QuasiNewtonMemory mem;
  LocalSearchResult r = bfgs_box(p, b, x0, p.evaluate(x0), 20, &mem);
  ASSERT_EQ(mem.x.size(), 4);  // the search ended with the gradient at its point
  EXPECT_EQ(mem.g.size(), 4);
  EXPECT_EQ(mem.H.rows(), 4);
  EXPECT_LE((mem.x - r.x).norm(), 1e-5);  // r.x may be a gradient probe next to it
  // Continuing from the stored point reuses the gradient: 5 evaluations buy a step.
  const Evaluation fmem = p.evaluate(mem.x);
  LocalSearchResult r2 = bfgs_box(p, b, mem.x, fmem, 5, &mem);
  EXPECT_LE(r2.evaluations, 5);
  EXPECT_LT(r2.best.objective, fmem.objective);
  // Without memory the same call needs m + 1 = 5 evaluations for its gradient and one step.
  EXPECT_EQ(bfgs_box(p, b, mem.x, fmem, 4).evaluations, 0);
}
