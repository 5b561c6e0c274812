// Benchmark of one whole plan of the paper's task (deploy/config/paper.yaml, weighted w = 0.5)
// at the paper's budget (population 50 x 50 iterations) in one thread: planning::plan, i.e. the
// baseline, the optimizer run and the dense verification of the answer. One benchmark per
// algorithm (the paper's IBOA, the variant IBOA+), and the same task with the defaults
// (deploy/config/pick.yaml). Counters: evaluations per plan, evaluations per second of the whole
// plan. BM_PlanPick: a named pick task with and without its path constraints (the constraints'
// cost; docs/design.md §3 "Pick requests").
//
//   cmake --build build --target delta_bench_plan
//   build/tests/bench/delta_bench_plan --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true  (one command line)

#include <benchmark/benchmark.h>

#include <string>

#include "planning/pick.hpp"
#include "planning/planner.hpp"

namespace {

using namespace delta::planning;

void BM_Plan(benchmark::State& state, const std::string& algorithm,
             const std::string& config = "paper.yaml") {
  TaskConfig cfg = load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/" + config);
  cfg.optimizer.algorithm = algorithm;
  PlanResult r;
  for (auto _ : state) {
    r = plan(cfg);  // K = 1 island: one thread
    benchmark::DoNotOptimize(r.objective_value);
  }
  if (r.status != PlanStatus::ok || !r.feasible) state.SkipWithError(("plan failed: " + r.message).c_str());
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["evals_per_s"] = benchmark::Counter(
      static_cast<double>(r.evaluations) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

/// min-time on the paper's task with intervals.min_factor 0.05
/// (docs/results/min-time-task/task.yaml) at the default budget (deploy/config/pick.yaml's
/// iterations) and the minimax refinement (docs/algorithms.md "Minimax refinement"). Counter duration_s: the dense-verified
/// answer's.
void BM_PlanMinTime(benchmark::State& state) {
  TaskConfig cfg =
      load_config(std::string(DELTA_SOURCE_DIR) + "/docs/results/min-time-task/task.yaml");
  cfg.optimizer.iterations =
      load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/pick.yaml").optimizer.iterations;
  PlanResult r;
  for (auto _ : state) {
    r = plan(cfg);
    benchmark::DoNotOptimize(r.objective_value);
  }
  if (r.status != PlanStatus::ok || !r.feasible) state.SkipWithError(("plan failed: " + r.message).c_str());
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["duration_s"] = r.metrics.duration_s;
}

/// A named pick task (planning/pick.hpp) searched with its path constraints (arg 1) or without
/// them (arg 0): the same key points, boxes and baseline (centripetal intervals), one
/// TrajectoryProblem with cfg.pick and one without, so the only difference is the path checks on
/// the search grid and on the dense verification of the answer. IBOA, population 50 x 50
/// iterations, seed 1, one thread: what planning::plan does between the baseline and the answer.
void BM_PlanPick(benchmark::State& state, const std::string& task) {
  const TaskConfig with = named_task(task);
  const Baseline base = compute_baseline(with);
  TaskConfig cfg = with;
  if (state.range(0) == 0) cfg.pick.enabled = false;  // key_points and point_box_m stay
  const TrajectoryProblem problem(cfg, base);
  delta::optim::AlgorithmOptions a;
  a.population = cfg.optimizer.population;
  const auto opt = delta::optim::make_optimizer("iboa", a);
  delta::optim::Budget budget;
  budget.iterations = cfg.optimizer.iterations;
  delta::optim::OptimResult r;
  TrajectoryMetrics dense;
  for (auto _ : state) {
    r = opt->minimize(problem, budget, cfg.optimizer.seed, {});
    dense = problem.dense_metrics(r.best_x);
    benchmark::DoNotOptimize(dense.duration_s);
  }
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["duration_s"] = dense.duration_s;
  state.counters["feasible"] = meets_all(dense) ? 1.0 : 0.0;
  state.counters["evals_per_s"] = benchmark::Counter(
      static_cast<double>(r.evaluations) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Plan, iboa, std::string("iboa"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanPick, standard_cycle, std::string("standard-cycle"))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanPick, paper_pick, std::string("paper-pick"))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, iboa_plus, std::string("iboa+"))->Unit(benchmark::kMillisecond);
// The defaults (deploy/config/pick.yaml: shape-scale, iboa+, the default budget).
BENCHMARK_CAPTURE(BM_Plan, pick_iboa_plus, std::string("iboa+"), std::string("pick.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, pick_cmaes, std::string("cmaes"), std::string("pick.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanMinTime)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
