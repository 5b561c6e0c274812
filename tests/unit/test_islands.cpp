// The island model (optim/islands.hpp): sizes, split, ring migration, determinism over threads
// and runners, budget, observer, stop, outcome checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

#include "optim/benchmark_functions.hpp"
#include "optim/islands.hpp"
#include "optim/population.hpp"
#include "optim_fixtures.hpp"

using namespace delta::optim;

namespace {

std::unique_ptr<Optimizer> make(const std::string& name, int population) {
  AlgorithmOptions o;
  o.population = population;
  return make_optimizer(name, o);
}

bool same_bits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    ASSERT_TRUE(same_bits(a.data()[i], b.data()[i])) << what << " entry " << i;
}

void expect_same_eval(const Evaluation& a, const Evaluation& b, const std::string& what) {
  EXPECT_TRUE(same_bits(a.objective, b.objective)) << what;
  EXPECT_TRUE(same_bits(a.violation, b.violation)) << what;
}

void expect_same_state(const PopulationState& a, const PopulationState& b,
                       const std::string& what) {
  expect_same_matrix(a.x, b.x, what + ".x");
  ASSERT_EQ(a.fitness.size(), b.fitness.size()) << what;
  for (std::size_t j = 0; j < a.fitness.size(); ++j)
    expect_same_eval(a.fitness[j], b.fitness[j], what);
  ASSERT_EQ(a.history.size(), b.history.size()) << what;
  for (std::size_t k = 0; k < a.history.size(); ++k)
    expect_same_matrix(a.history[k], b.history[k], what + ".history");
  expect_same_matrix(a.aux, b.aux, what + ".aux");
  expect_same_matrix(a.scalars, b.scalars, what + ".scalars");
  expect_same_matrix(a.best_x, b.best_x, what + ".best_x");
  expect_same_eval(a.best, b.best, what + ".best");
  EXPECT_EQ(a.iteration, b.iteration) << what;
  EXPECT_EQ(a.evaluations, b.evaluations) << what;
}

void expect_same_run(const IslandRunResult& a, const IslandRunResult& b) {
  expect_same_matrix(a.result.best_x, b.result.best_x, "best_x");
  expect_same_eval(a.result.best, b.result.best, "best");
  EXPECT_EQ(a.result.evaluations, b.result.evaluations);
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  ASSERT_EQ(a.result.log.size(), b.result.log.size());
  for (std::size_t i = 0; i < a.result.log.size(); ++i) {
    EXPECT_EQ(a.result.log[i].iteration, b.result.log[i].iteration);
    EXPECT_EQ(a.result.log[i].evaluations, b.result.log[i].evaluations);
    EXPECT_TRUE(same_bits(a.result.log[i].best, b.result.log[i].best)) << "row " << i;
    EXPECT_TRUE(same_bits(a.result.log[i].mean, b.result.log[i].mean)) << "row " << i;
  }
  ASSERT_EQ(a.final.size(), b.final.size());
  for (std::size_t k = 0; k < a.final.size(); ++k)
    expect_same_state(a.final[k], b.final[k], "island " + std::to_string(k));
}

IslandRunResult run(const Optimizer& opt, const Problem& p, int K, int E, int iters,
                    std::uint64_t seed, int threads, IslandRunner* runner = nullptr) {
  IslandOptions o;
  o.settings = {K, E};
  o.threads = threads;
  o.runner = runner;
  return minimize_islands(opt, p, {iters, 0}, seed, o);
}

/// A runner that runs the tasks in reverse order, one by one, after a copy round trip of every
/// state (as a remote runner would): the result must not change.
class ReverseRunner final : public IslandRunner {
 public:
  std::vector<IslandOutcome> run(const Optimizer& optimizer, const Problem& problem,
                                 const std::vector<IslandTask>& tasks,
                                 const StopFn& stop) override {
    std::vector<IslandOutcome> out(tasks.size());
    for (std::size_t i = tasks.size(); i-- > 0;) {
      IslandTask copy = tasks[i];
      out[i] = evolve_island(optimizer, problem, copy, stop);
    }
    ++calls;
    return out;
  }
  int calls = 0;
};

/// A runner whose "worker" gives up half-way through some tasks; the task is then re-run from the
/// epoch's start state (the reassignment of the real coordinator).
class FlakyRunner final : public IslandRunner {
 public:
  std::vector<IslandOutcome> run(const Optimizer& optimizer, const Problem& problem,
                                 const std::vector<IslandTask>& tasks,
                                 const StopFn& stop) override {
    std::vector<IslandOutcome> out(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      if ((tasks[i].island + tasks[i].epoch) % 3 == 0 && tasks[i].generations > 1) {
        int n = 0;  // the lost attempt: evolves part of the epoch, then "dies"
        (void)evolve_island(optimizer, problem, tasks[i], [&] { return ++n > 1; });
        faults_.push_back({"flaky", tasks[i].island, tasks[i].epoch,
                           IslandFaultKind::liveliness_lost, "test", "rerun"});
      }
      out[i] = evolve_island(optimizer, problem, tasks[i], stop);
    }
    return out;
  }
  std::vector<IslandFault> faults() const override { return faults_; }

 private:
  std::vector<IslandFault> faults_;
};

/// A runner whose "workers" keep the islands (keeps_states): a task is run from the state kept
/// after the epoch before (only its immigrant is used, as a resident task over DDS), answered with
/// a summary unless it needs the state. Every `forget`-th task finds its kept state lost (a
/// restarted worker) and runs from the coordinator's copy and its replay steps. The result must
/// not change.
class KeepingRunner final : public IslandRunner {
 public:
  explicit KeepingRunner(int forget = 0) : forget_(forget) {}
  std::vector<IslandOutcome> run(const Optimizer& optimizer, const Problem& problem,
                                 const std::vector<IslandTask>& tasks,
                                 const StopFn& stop) override {
    std::vector<IslandOutcome> out(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const IslandTask& t = tasks[i];
      if (t.epoch == abandon_epoch) {  // the run stopped: nothing came back (as over DDS)
        out[i].has_state = false;
        out[i].summary = start_of(t);
        continue;
      }
      auto kept = kept_.find(t.island);
      const bool lost = forget_ > 0 && ++count_ % forget_ == 0;
      if (kept != kept_.end() && kept->second.second == t.epoch && !lost) {
        IslandTask resident = t;
        resident.state = kept->second.first;
        resident.replay.clear();
        out[i] = evolve_island(optimizer, problem, resident, stop);
        ++resident_tasks;
      } else {
        out[i] = evolve_island(optimizer, problem, t, stop);
        if (!t.replay.empty()) ++replays;
      }
      kept_[t.island] = {out[i].state, t.epoch + 1};
      if (t.need_state) {
        ++whole_answers;
      } else {
        out[i].has_state = false;
        out[i].state = {};
      }
    }
    return out;
  }
  bool keeps_states() const override { return true; }
  int resident_tasks = 0, replays = 0, whole_answers = 0;
  int abandon_epoch = -1;  ///< this epoch's islands come back abandoned

 private:
  int forget_, count_ = 0;
  std::map<int, std::pair<PopulationState, int>> kept_;
};

/// In-process, with every island of epoch `stop_epoch` stopped before its first generation.
class StopAtEpochRunner final : public IslandRunner {
 public:
  explicit StopAtEpochRunner(int stop_epoch) : stop_epoch_(stop_epoch) {}
  std::vector<IslandOutcome> run(const Optimizer& optimizer, const Problem& problem,
                                 const std::vector<IslandTask>& tasks,
                                 const StopFn& stop) override {
    std::vector<IslandOutcome> out(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i)
      out[i] = tasks[i].epoch == stop_epoch_
                   ? evolve_island(optimizer, problem, tasks[i], [] { return true; })
                   : evolve_island(optimizer, problem, tasks[i], stop);
    return out;
  }

 private:
  int stop_epoch_;
};

}  // namespace

TEST(IslandSizes, SplitAsEvenlyAsPossible) {
  EXPECT_EQ(island_sizes(10, 3), (std::vector<int>{4, 3, 3}));
  EXPECT_EQ(island_sizes(10, 1), (std::vector<int>{10}));
  EXPECT_EQ(island_sizes(7, 7), (std::vector<int>(7, 1)));
  EXPECT_EQ(island_sizes(200, 8), (std::vector<int>(8, 25)));
  EXPECT_EQ(island_sizes(11, 4), (std::vector<int>{3, 3, 3, 2}));
  EXPECT_THROW(island_sizes(5, 6), std::invalid_argument);
  EXPECT_THROW(island_sizes(5, 0), std::invalid_argument);
}

TEST(IslandSettings, EveryInvalidValueNamesTheField) {
  auto message = [](IslandSettings s, int pop) {
    try {
      check_island_settings(s, pop);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({1, 1}, 10), "");
  EXPECT_EQ(message({10, 3}, 10), "");
  EXPECT_NE(message({0, 5}, 10).find("islands.islands (K): got 0; allowed: an integer in [1, 10]"), std::string::npos);
  EXPECT_NE(message({11, 5}, 10).find("got 11"), std::string::npos);
  EXPECT_NE(message({2, 0}, 10).find("migration_interval (E)"), std::string::npos);
}

TEST(SplitPopulation, ColumnsInOrderBestPerIslandEvaluationsShared) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("pso", 10);  // PSO: aux (velocity + personal best) and aux_fitness
  Rng rng(5);
  const PopulationState whole = opt->initialize(p, rng);
  const auto islands = split_population(whole, {4, 3, 3});
  ASSERT_EQ(islands.size(), 3u);
  int start = 0;
  std::int64_t evals = 0;
  for (const PopulationState& s : islands) {
    const int n = static_cast<int>(s.x.cols());
    EXPECT_EQ(s.x, whole.x.middleCols(start, n));
    EXPECT_EQ(s.aux, whole.aux.middleCols(start, n));
    ASSERT_EQ(s.aux_fitness.size(), static_cast<std::size_t>(n));
    const int b = best_index(s.fitness);
    EXPECT_EQ(s.best_x, s.x.col(b));
    EXPECT_EQ(s.best.objective, s.fitness[static_cast<std::size_t>(b)].objective);
    EXPECT_EQ(s.scalars, whole.scalars);
    evals += s.evaluations;
    start += n;
  }
  EXPECT_EQ(evals, whole.evaluations);
  EXPECT_THROW(split_population(whole, {4, 4}), std::invalid_argument);
}

namespace {

/// An island of n one-dimensional members with x = fitness = the given values, a two-deep
/// history (x + 100, x + 200) and an aux row (x + 1000), to follow members through migration.
PopulationState island_of(const std::vector<double>& values) {
  PopulationState s;
  const auto n = static_cast<Eigen::Index>(values.size());
  s.x.resize(1, n);
  s.aux.resize(1, n);
  s.history.assign(2, Eigen::MatrixXd(1, n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const double v = values[static_cast<std::size_t>(j)];
    s.x(0, j) = v;
    s.history[0](0, j) = v + 100;
    s.history[1](0, j) = v + 200;
    s.aux(0, j) = v + 1000;
    s.fitness.push_back({v, 0.0});
    s.aux_fitness.push_back({v, 0.0});
  }
  track_best(s, s.x, s.fitness);
  return s;
}

}  // namespace

TEST(MigrateRing, BestOfEachIslandReplacesWorstOfTheNext) {
  std::vector<PopulationState> isl = {island_of({5, 1, 9}), island_of({0.5, 7, 3}),
                                      island_of({4, 8, 2, 6})};
  migrate_ring(isl);
  // Island 0's best (1) replaces island 1's worst (7, index 1).
  EXPECT_EQ(isl[1].x(0, 1), 1.0);
  EXPECT_EQ(isl[1].fitness[1].objective, 1.0);
  EXPECT_EQ(isl[1].history[0](0, 1), 101.0);
  EXPECT_EQ(isl[1].history[1](0, 1), 201.0);
  EXPECT_EQ(isl[1].aux(0, 1), 1001.0);
  EXPECT_EQ(isl[1].aux_fitness[1].objective, 1.0);
  // Island 1 sends its best as it was before receiving (0.5) to island 2's worst (8, index 1).
  EXPECT_EQ(isl[2].x(0, 1), 0.5);
  EXPECT_EQ(isl[2].best.objective, 0.5);  // the receiver's best improves
  EXPECT_EQ(isl[2].best_x[0], 0.5);
  // Island 2's best (2) wraps around to island 0's worst (9, index 2).
  EXPECT_EQ(isl[0].x(0, 2), 2.0);
  EXPECT_EQ(isl[0].best.objective, 1.0);  // not better than island 0's own best
  // Everything else is untouched.
  EXPECT_EQ(isl[0].x(0, 0), 5.0);
  EXPECT_EQ(isl[0].x(0, 1), 1.0);
  EXPECT_EQ(isl[1].x(0, 0), 0.5);
  EXPECT_EQ(isl[1].x(0, 2), 3.0);
  EXPECT_EQ(isl[2].x(0, 0), 4.0);
  EXPECT_EQ(isl[2].x(0, 2), 2.0);
  EXPECT_EQ(isl[2].x(0, 3), 6.0);
}

TEST(MigrateRing, OneMemberIslandsRotateAndOneIslandIsANoOp) {
  std::vector<PopulationState> isl = {island_of({1}), island_of({2}), island_of({3})};
  migrate_ring(isl);
  EXPECT_EQ(isl[0].x(0, 0), 3.0);
  EXPECT_EQ(isl[1].x(0, 0), 1.0);
  EXPECT_EQ(isl[2].x(0, 0), 2.0);
  std::vector<PopulationState> one = {island_of({4, 2, 8})};
  migrate_ring(one);
  EXPECT_EQ(one[0].x, island_of({4, 2, 8}).x);
}

TEST(MigrateRing, TiesTakeTheLowestIndex) {
  std::vector<PopulationState> isl = {island_of({3, 1, 1}), island_of({9, 4, 9})};
  isl[0].x(0, 2) = 1.5;  // same fitness as member 1, other position: tells which one moved
  migrate_ring(isl);
  EXPECT_EQ(isl[1].x(0, 0), 1.0);  // best of island 0 is member 1; worst of island 1 is member 0
  EXPECT_EQ(isl[1].x(0, 2), 9.0);
}

TEST(EvolveIsland, IsIterateWithTheDerivedStream) {
  BenchmarkFunction f(9, 5);
  const auto opt = make("iboa", 12);
  Rng r0(3);
  IslandTask t;
  t.island = 2;
  t.epoch = 4;
  t.generations = 3;
  t.total_iterations = 20;
  t.seed = 99;
  t.state = opt->initialize(f, r0);
  const IslandOutcome out = evolve_island(*opt, f, t);
  PopulationState ref = t.state;
  Rng rng = Rng::derived(99, 2, 4);
  for (int g = 0; g < 3; ++g) opt->iterate(ref, f, rng, 20);
  expect_same_state(out.state, ref, "evolved");
  ASSERT_EQ(out.log.size(), 3u);
  EXPECT_EQ(out.log.back().iteration, 3);
  EXPECT_TRUE(check_outcome(t, out).ok()) << check_outcome(t, out).detail;
  EXPECT_EQ(spot_check(f, out, 5), "");
}

class IslandsEveryAlgorithm : public ::testing::TestWithParam<std::string> {};

TEST_P(IslandsEveryAlgorithm, SameResultOnOneTwoAndFourThreads) {
  BenchmarkFunction f(10, 6);  // Ackley
  const auto opt = make(GetParam(), 23);
  const IslandRunResult a = run(*opt, f, 4, 3, 17, 2024, 1);
  const IslandRunResult b = run(*opt, f, 4, 3, 17, 2024, 2);
  const IslandRunResult c = run(*opt, f, 4, 3, 17, 2024, 4);
  expect_same_run(a, b);
  expect_same_run(a, c);
  EXPECT_EQ(a.epochs, 6);  // ceil(17 / 3)
  EXPECT_EQ(a.result.iterations, 17);
  EXPECT_EQ(a.result.log.size(), 18u);  // start + one merged row per generation
  EXPECT_FALSE(a.result.cancelled);
  // Every final island passes the spot check a remote result must pass.
  for (const PopulationState& s : a.final) {
    IslandOutcome o;
    o.state = s;
    EXPECT_EQ(spot_check(f, o, 3), "") << GetParam();
  }
}

TEST_P(IslandsEveryAlgorithm, AnyRunnerGivesTheSameResult) {
  fixtures::ConstrainedToy p;
  const auto opt = make(GetParam(), 12);
  const IslandRunResult a = run(*opt, p, 3, 2, 9, 7, 2);
  ReverseRunner rev;
  const IslandRunResult b = run(*opt, p, 3, 2, 9, 7, 1, &rev);
  FlakyRunner flaky;
  const IslandRunResult c = run(*opt, p, 3, 2, 9, 7, 1, &flaky);
  expect_same_run(a, b);
  expect_same_run(a, c);
  EXPECT_EQ(rev.calls, 5);
  EXPECT_FALSE(c.faults.empty());
  EXPECT_TRUE(a.faults.empty());
  EXPECT_EQ(a.workers_used, 0);
}

TEST_P(IslandsEveryAlgorithm, IslandsKeptByTheRunnerGiveTheSameResult) {
  fixtures::ConstrainedToy p;
  const auto opt = make(GetParam(), 12);
  const IslandRunResult a = run(*opt, p, 3, 2, 13, 7, 2);  // 7 epochs
  IslandOptions o;
  o.settings = {3, 2};
  o.checkpoint_epochs = 3;
  KeepingRunner keeping;
  o.runner = &keeping;
  expect_same_run(a, minimize_islands(*opt, p, {13, 0}, 7, o));
  EXPECT_GT(keeping.resident_tasks, 0);
  EXPECT_EQ(keeping.replays, 0);
  // The whole states come back every 3 epochs (3 islands x epochs 2 and 5) and at the end.
  EXPECT_EQ(keeping.whole_answers, 3 * 3);
  // Kept states lost now and then: those tasks replay the epochs since the last whole state.
  KeepingRunner forgetful(4);
  o.runner = &forgetful;
  expect_same_run(a, minimize_islands(*opt, p, {13, 0}, 7, o));
  EXPECT_GT(forgetful.replays, 0);
  // Without final states the last epoch needs no whole state; the result is the same.
  KeepingRunner lean;
  o.runner = &lean;
  o.final_states = false;
  o.checkpoint_epochs = kMaxCheckpointEpochs;
  const IslandRunResult c = minimize_islands(*opt, p, {13, 0}, 7, o);
  EXPECT_TRUE(c.final.empty());
  EXPECT_EQ(lean.whole_answers, 0);
  expect_same_eval(c.result.best, a.result.best, "best");
  expect_same_matrix(c.result.best_x, a.result.best_x, "best_x");
  EXPECT_EQ(c.result.evaluations, a.result.evaluations);
}

TEST(Islands, IslandsAbandonedInACheckpointEpochLeaveTheRunAsStoppedInProcess) {
  fixtures::ConstrainedToy p;
  const auto opt = make("pso", 12);
  IslandOptions o;
  o.settings = {3, 2};
  StopAtEpochRunner in_process(3);
  o.runner = &in_process;
  const IslandRunResult a = minimize_islands(*opt, p, {13, 0}, 7, o);
  // Epoch 3 asks for the whole states (checkpoint every 2 epochs) and nothing comes back.
  KeepingRunner keeping;
  keeping.abandon_epoch = 3;
  o.runner = &keeping;
  o.checkpoint_epochs = 2;
  const IslandRunResult b = minimize_islands(*opt, p, {13, 0}, 7, o);
  EXPECT_TRUE(b.result.cancelled);
  EXPECT_EQ(b.epochs, 4);
  expect_same_run(a, b);  // final states included: the pending immigrants are received
}

TEST(Islands, AStopLeavesTheKeptIslandsReplayedIntoTheFinalStates) {
  fixtures::ConstrainedToy p;
  const auto opt = make("iboa", 12);
  IslandOptions o;
  o.settings = {3, 2};
  const auto stop_after_two = [](const EpochReport& r) { return r.epoch < 2; };
  const IslandRunResult a = minimize_islands(*opt, p, {13, 0}, 7, o, stop_after_two);
  KeepingRunner keeping;
  o.runner = &keeping;
  const IslandRunResult b = minimize_islands(*opt, p, {13, 0}, 7, o, stop_after_two);
  EXPECT_EQ(keeping.whole_answers, 0);  // the coordinator replayed the two epochs itself
  expect_same_run(a, b);
  EXPECT_TRUE(b.result.cancelled);
  EXPECT_EQ(b.epochs, 2);
}

TEST_P(IslandsEveryAlgorithm, EveryOutcomePassesTheChecks) {
  fixtures::ShiftedSphere p(4);
  const auto opt = make(GetParam(), 9);
  Rng r0(11);
  const PopulationState whole = opt->initialize(p, r0);
  for (const PopulationState& s : split_population(whole, island_sizes(9, 2))) {
    IslandTask t;
    t.island = 1;
    t.generations = 4;
    t.total_iterations = 10;
    t.seed = 5;
    t.state = s;
    const IslandOutcome o = evolve_island(*opt, p, t);
    EXPECT_TRUE(check_outcome(t, o).ok()) << GetParam() << ": " << check_outcome(t, o).detail;
    EXPECT_EQ(spot_check(p, o, 2), "") << GetParam();
  }
}

INSTANTIATE_TEST_SUITE_P(All, IslandsEveryAlgorithm,
                         ::testing::Values("iboa", "boa", "hpsoboa", "woa", "ga", "pso"));

TEST(Islands, DependsOnKButNotOnThreads) {
  fixtures::ShiftedSphere p(5);
  const auto opt = make("iboa", 20);
  const IslandRunResult k2 = run(*opt, p, 2, 5, 20, 1, 1);
  const IslandRunResult k4 = run(*opt, p, 4, 5, 20, 1, 1);
  EXPECT_FALSE(k2.result.best_x == k4.result.best_x);
  EXPECT_EQ(k2.islands, 2);
  EXPECT_EQ(k4.final.size(), 4u);
}

TEST(Islands, OneIslandStartsLikeMinimizeButIsNotBitIdentical) {
  // Documented (islands.hpp): K = 1 draws the start population from Rng(seed) as minimize does,
  // then uses one derived stream per epoch, so only row 0 coincides.
  fixtures::ShiftedSphere p(4);
  const auto opt = make("iboa", 15);
  const OptimResult plain = opt->minimize(p, {10, 0}, 77);
  const IslandRunResult one = run(*opt, p, 1, 10, 10, 77, 1);
  ASSERT_EQ(one.result.log.size(), plain.log.size());
  EXPECT_EQ(one.result.log[0].best, plain.log[0].best);
  EXPECT_EQ(one.result.log[0].mean, plain.log[0].mean);
  EXPECT_EQ(one.result.log[0].evaluations, plain.log[0].evaluations);
  EXPECT_NE(one.result.best_x, plain.best_x);
  // (No evaluation-count equality: IBOA's secondary search may stop early, so its evaluations
  // per generation depend on the stream.)
}

TEST(Islands, ConvergesOnTheSphere) {
  fixtures::ShiftedSphere p(4);
  const auto opt = make("iboa", 40);
  const IslandRunResult r = run(*opt, p, 4, 5, 60, 3, 2);
  EXPECT_LT(r.result.best.objective, 1e-6);
  EXPECT_LE((r.result.best_x - p.centre()).norm(), 1e-3);
  // The log's best never increases and ends at the result's best.
  for (std::size_t i = 1; i < r.result.log.size(); ++i)
    EXPECT_LE(r.result.log[i].best, r.result.log[i - 1].best);
  EXPECT_EQ(r.result.log.back().best, r.result.best.objective);
  EXPECT_EQ(r.result.log.back().evaluations, r.result.evaluations);
}

TEST(Islands, ObserverSeesEveryEpochAndCanCancel) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("woa", 12);
  std::vector<int> seen;
  IslandOptions o;
  o.settings = {3, 4};
  const IslandRunResult all = minimize_islands(*opt, p, {10, 0}, 1, o, [&](const EpochReport& r) {
    seen.push_back(r.epoch);
    EXPECT_EQ(r.epochs, 3);
    EXPECT_EQ(r.islands->size(), 3u);  // the summaries
    EXPECT_EQ(r.best.objective, (*r.best_x - p.centre()).squaredNorm());
    return true;
  });
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(all.epochs, 3);
  EXPECT_EQ(all.result.iterations, 10);  // 4 + 4 + 2
  const IslandRunResult cut =
      minimize_islands(*opt, p, {10, 0}, 1, o, [](const EpochReport& r) { return r.epoch < 1; });
  EXPECT_TRUE(cut.result.cancelled);
  EXPECT_EQ(cut.epochs, 1);
  EXPECT_EQ(cut.result.iterations, 4);
  // The first epoch is the same as in the full run.
  for (int i = 0; i <= 4; ++i)
    EXPECT_EQ(cut.result.log[static_cast<std::size_t>(i)].best,
              all.result.log[static_cast<std::size_t>(i)].best);
}

TEST(Islands, StopInsideAnEpochEndsTheRun) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("iboa", 12);
  int polls = 0;
  IslandOptions o;
  o.settings = {2, 5};
  o.threads = 1;
  o.stop = [&] { return ++polls > 8; };
  const IslandRunResult r = minimize_islands(*opt, p, {50, 0}, 1, o);
  EXPECT_TRUE(r.result.cancelled);
  EXPECT_LT(r.result.iterations, 50);
  EXPECT_GT(r.result.best_x.size(), 0);
}

TEST(Islands, EvaluationLimitStopsAfterTheEpoch) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("ga", 10);  // GA: n - 1 evaluations per island generation (1 elite)
  IslandOptions o;
  o.settings = {2, 3};
  const IslandRunResult r = minimize_islands(*opt, p, {100, 45}, 1, o);
  // 10 start + 3 x (4 + 4) per epoch: 34 after epoch 1 (< 45), 58 after epoch 2 (>= 45).
  EXPECT_EQ(r.result.evaluations, 58);
  EXPECT_EQ(r.epochs, 2);
  EXPECT_FALSE(r.result.cancelled);
}

TEST(Islands, InvalidSettingsAndBudgetAreRejected) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("iboa", 10);
  IslandOptions o;
  o.settings = {11, 2};
  EXPECT_THROW(minimize_islands(*opt, p, {10, 0}, 1, o), std::invalid_argument);
  o.settings = {2, 0};
  EXPECT_THROW(minimize_islands(*opt, p, {10, 0}, 1, o), std::invalid_argument);
  o.settings = {2, 2};
  EXPECT_THROW(minimize_islands(*opt, p, {0, 0}, 1, o), std::invalid_argument);
  EXPECT_THROW(ThreadIslandRunner(-1), std::invalid_argument);
}

TEST(Islands, EveryMemberAnIsland) {
  fixtures::ShiftedSphere p(2);
  const auto opt = make("iboa", 6);
  const IslandRunResult a = run(*opt, p, 6, 2, 8, 4, 1);
  const IslandRunResult b = run(*opt, p, 6, 2, 8, 4, 3);
  expect_same_run(a, b);
  EXPECT_EQ(a.final.size(), 6u);
}

namespace {

/// Two generations of an 8-member IBOA island on a 3-d sphere: the task the outcome checks judge.
IslandTask check_task(const Optimizer& opt, const Problem& p) {
  Rng r0(1);
  IslandTask t;
  t.generations = 2;
  t.total_iterations = 10;
  t.state = opt.initialize(p, r0);
  return t;
}

}  // namespace

TEST(CheckOutcome, FindsNanWrongShapesAndTampering) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("iboa", 8);
  const IslandTask t = check_task(*opt, p);
  const IslandOutcome good = evolve_island(*opt, p, t);
  ASSERT_TRUE(check_outcome(t, good).ok()) << check_outcome(t, good).detail;

  IslandOutcome o = good;
  o.state.x(1, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::nan);
  EXPECT_EQ(check_outcome(t, o).detail.rfind("x[1,4] = nan", 0), 0u) << check_outcome(t, o).detail;
  o = good;
  o.state.history[2](0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::nan);
  EXPECT_EQ(check_outcome(t, o).detail.rfind("history[2][0,0]", 0), 0u);
  o = good;
  o.state.x.conservativeResize(3, 7);
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::malformed);
  EXPECT_NE(check_outcome(t, o).detail.find("x is 3 x 7, expected 3 x 8"), std::string::npos);
  o = good;
  o.state.iteration += 1;
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::malformed);
  EXPECT_NE(check_outcome(t, o).detail.find("iteration"), std::string::npos);
  o = good;
  o.log.pop_back();
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::malformed);
  EXPECT_NE(check_outcome(t, o).detail.find("log has 1 rows"), std::string::npos);
  o = good;
  o.state.fitness[2].violation = -1;
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::malformed);
  EXPECT_NE(check_outcome(t, o).detail.find("fitness[2].violation"), std::string::npos);
  o = good;
  o.state.best.objective = t.state.best.objective * 2 + 1;  // worse than before the epoch
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::malformed);
  EXPECT_NE(check_outcome(t, o).detail.find("best got worse"), std::string::npos);
  // Partial outcomes are accepted only when asked for.
  o = good;
  o.state = t.state;
  o.log.clear();
  EXPECT_FALSE(check_outcome(t, o).ok());
  EXPECT_TRUE(check_outcome(t, o, true).ok());
  // Tampered evaluations: the spot check re-evaluates best and one member.
  o = good;
  o.state.best.objective = std::nextafter(o.state.best.objective, -1.0);
  EXPECT_NE(spot_check(p, o, 0).find("best claims"), std::string::npos);
  o = good;
  o.state.fitness[3].objective += 1e-9;
  EXPECT_EQ(spot_check(p, o, 0), "");
  EXPECT_NE(spot_check(p, o, 3).find("member 3 claims"), std::string::npos);
  EXPECT_NE(spot_check(p, o, 11).find("member 3 claims"), std::string::npos);  // 11 % 8
}

TEST(CheckOutcome, ASummaryIsCheckedLikeAState) {
  fixtures::ShiftedSphere p(3);
  const auto opt = make("iboa", 8);
  const IslandTask t = check_task(*opt, p);
  IslandOutcome good = evolve_island(*opt, p, t);
  good.has_state = false;
  good.state = {};
  ASSERT_TRUE(check_outcome(t, good).ok()) << check_outcome(t, good).detail;
  EXPECT_EQ(spot_check(p, good, 0), "");

  IslandOutcome o = good;
  o.summary.migrant.x(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::nan);
  EXPECT_EQ(check_outcome(t, o).detail, "summary.migrant.x[2,0] = nan");
  o = good;
  o.summary.best_x(0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::nan);
  o = good;
  o.summary.migrant.history.pop_back();
  EXPECT_EQ(check_outcome(t, o).kind, IslandFaultKind::malformed);
  EXPECT_NE(check_outcome(t, o).detail.find("history matrices"), std::string::npos);
  o = good;
  o.summary.members = 7;
  EXPECT_NE(check_outcome(t, o).detail.find("summary is of 3 x 7, expected 3 x 8"), std::string::npos);
  o = good;
  o.summary.iteration += 1;
  EXPECT_NE(check_outcome(t, o).detail.find("iteration"), std::string::npos);
  o = good;
  o.summary.best.objective = t.state.best.objective * 2 + 1;
  EXPECT_NE(check_outcome(t, o).detail.find("best got worse"), std::string::npos);
  // The spot check re-evaluates the best and the migrant.
  o = good;
  o.summary.migrant.fitness[0].objective += 1e-9;
  EXPECT_NE(spot_check(p, o, 0).find("migrant claims"), std::string::npos);
  // A migrant's aux must have the island's rows (PSO: velocity and personal best, 2d).
  {
    const auto pso = make("pso", 8);
    const IslandTask tp = check_task(*pso, p);
    IslandOutcome s = evolve_island(*pso, p, tp);
    s.has_state = false;
    s.state = {};
    ASSERT_TRUE(check_outcome(tp, s).ok()) << check_outcome(tp, s).detail;
    s.summary.migrant.aux.conservativeResize(3, 1);
    EXPECT_EQ(check_outcome(tp, s).kind, IslandFaultKind::malformed);
    EXPECT_NE(check_outcome(tp, s).detail.find("3 aux rows"), std::string::npos)
        << check_outcome(tp, s).detail;
  }
  // A task with replay steps must say where it starts.
  IslandTask r = t;
  r.replay = {{0, 2, std::nullopt}};
  r.epoch = 1;
  EXPECT_THROW(check_outcome(r, good), std::logic_error);
}
