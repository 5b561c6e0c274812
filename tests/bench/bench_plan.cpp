// Benchmark of one whole plan of the paper's task (deploy/config/paper.yaml, weighted w = 0.5)
// at the paper's budget (population 50 x 50 iterations) in one thread: planning::plan, i.e. the
// baseline, the optimizer run and the dense verification of the answer. One benchmark per
// algorithm (the paper's IBOA, the variant IBOA+). Counters: evaluations per plan,
// evaluations per second of the whole plan. BM_PlanPick: a named pick task with and without its
// path constraints (the constraints' cost; docs/design.md §3 "Pick requests").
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

void BM_Plan(benchmark::State& state, const std::string& algorithm) {
  TaskConfig cfg = load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  cfg.optimizer.algorithm = algorithm;
  PlanResult r;
  for (auto _ : state) {
    r = plan(cfg);  // K = 1 island: one thread
    benchmark::DoNotOptimize(r.objective_value);
  }
  if (r.status != "ok" || !r.feasible) state.SkipWithError(("plan failed: " + r.message).c_str());
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["evals_per_s"] = benchmark::Counter(
      static_cast<double>(r.evaluations) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

/// A named pick task (planning/pick.hpp) planned with its path constraints (constraints = 1) or
/// without them (0: the same generated key points and boxes as explicit key points, so the only
/// differences are the path checks on the grid and the dense check, and the baseline's interval
/// rule: chord instead of centripetal). Same budget (50 x 50) either way.
void BM_PlanPick(benchmark::State& state, const std::string& task) {
  TaskConfig cfg = named_task(task);
  if (state.range(0) == 0) cfg.pick.enabled = false;  // key_points and point_box_m stay
  PlanResult r;
  for (auto _ : state) {
    r = plan(cfg);
    benchmark::DoNotOptimize(r.objective_value);
  }
  if (r.status != "ok" || !r.feasible) state.SkipWithError(("plan failed: " + r.message).c_str());
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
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

}  // namespace

BENCHMARK_MAIN();
