// Benchmark of one whole plan of the paper's task (deploy/config/paper.yaml, weighted w = 0.5)
// at the paper's budget (population 50 x 50 iterations) in one thread: planning::plan, i.e. the
// baseline, the optimizer run and the dense verification of the answer. One benchmark per
// algorithm (the paper's IBOA, the variant IBOA+), and the same task with the defaults
// (deploy/config/pick.yaml). Counters: evaluations per plan,
// evaluations per second of the whole plan.
//
//   cmake --build build --target delta_bench_plan
//   build/tests/bench/delta_bench_plan --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true  (one command line)

#include <benchmark/benchmark.h>

#include <string>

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
  if (r.status != "ok" || !r.feasible) state.SkipWithError(("plan failed: " + r.message).c_str());
  state.counters["evaluations"] = static_cast<double>(r.evaluations);
  state.counters["evals_per_s"] = benchmark::Counter(
      static_cast<double>(r.evaluations) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Plan, iboa, std::string("iboa"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, iboa_plus, std::string("iboa+"))->Unit(benchmark::kMillisecond);
// The defaults (deploy/config/pick.yaml: shape-scale, iboa+, the default budget).
BENCHMARK_CAPTURE(BM_Plan, pick_iboa_plus, std::string("iboa+"), std::string("pick.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, pick_cmaes, std::string("cmaes"), std::string("pick.yaml"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
