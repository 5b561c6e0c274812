// Benchmark of the planning problem's hot path on the paper's task (deploy/config/paper.yaml):
// one objective evaluation on the search grid (fit + evaluate_grid + score) and one dense
// verification (1e-4 s), at the baseline and at an IBOA answer. Counters: the relative
// difference of the grid's peak jerk from the dense one (max over joints), and the number of
// dense samples.
//
//   cmake --build build --target delta_bench_evaluate
//   build/tests/bench/delta_bench_evaluate --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true  (one command line)

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "planning/planner.hpp"

namespace {

using namespace delta;
using namespace delta::planning;

struct Fixture {
  TaskConfig cfg;
  Baseline baseline;
  TrajectoryProblem problem;
  Eigen::VectorXd answer;  // an IBOA answer (seed 1)

  static TaskConfig load() {
    return load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  }
  Fixture() : cfg(load()), baseline(compute_baseline(cfg)), problem(cfg, baseline) {
    answer = plan(cfg).decision;
  }
  const Eigen::VectorXd& x(int which) const {
    static const Eigen::VectorXd base = problem.baseline_vector();
    return which == 0 ? base : answer;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

double jerk_agreement(const Fixture& f, const Eigen::VectorXd& x) {
  // Against the raw limits (the grid check's margin does not change the peaks).
  const TrajectoryMetrics g = f.problem.grid_metrics(x);
  const TrajectoryMetrics d = f.problem.dense_metrics(x);
  double worst = 0;
  for (int j = 0; j < 3; ++j)
    worst = std::max(worst, std::abs(g.peak_jerk[j] / d.peak_jerk[j] - 1.0));
  return worst;
}

void BM_EvaluateGrid(benchmark::State& state) {
  const Fixture& f = fixture();
  const Eigen::VectorXd& x = f.x(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(f.problem.evaluate(x));
  state.counters["peak_jerk_rel_diff"] = jerk_agreement(f, x);
  state.SetLabel(state.range(0) == 0 ? "baseline" : "iboa answer");
}

void BM_VerifyDense(benchmark::State& state) {
  const Fixture& f = fixture();
  const Eigen::VectorXd& x = f.x(static_cast<int>(state.range(0)));
  const Candidate c = f.problem.decode(x);
  const QuinticNurbs curve = build_curve(c.key_points, c.intervals_s);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        verify_dense(f.cfg.geometry, curve, f.cfg.limits, f.cfg.sampling.dense_step_s));
  state.counters["samples"] = dense_sample_count(curve.duration(), f.cfg.sampling.dense_step_s);
  state.SetLabel(state.range(0) == 0 ? "baseline" : "iboa answer");
}

// The same check in parts shared with the helper thread (planning/chunks.hpp), as a belt
// segment's: range(1) parts. Wall time is the figure (UseRealTime); CPU time counts the caller's
// thread only.
void BM_VerifyDenseParts(benchmark::State& state) {
  const Fixture& f = fixture();
  const Eigen::VectorXd& x = f.x(static_cast<int>(state.range(0)));
  const Candidate c = f.problem.decode(x);
  const QuinticNurbs curve = build_curve(c.key_points, c.intervals_s);
  const int parts = static_cast<int>(state.range(1));
  for (auto _ : state)
    benchmark::DoNotOptimize(verify_dense_parts(f.cfg.geometry, curve, f.cfg.limits,
                                                f.cfg.sampling.dense_step_s, parts));
  state.counters["samples"] = dense_sample_count(curve.duration(), f.cfg.sampling.dense_step_s);
  state.SetLabel(state.range(0) == 0 ? "baseline" : "iboa answer");
}

BENCHMARK(BM_EvaluateGrid)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VerifyDense)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VerifyDenseParts)
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({1, 8})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
