// The shared second core of short jobs (planning/chunks.hpp) and the dense check in parts that
// uses it: every index once, errors carried back, results independent of the threads.

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "planning/chunks.hpp"
#include "planning/trajectory.hpp"
#include "planning_fixtures.hpp"

namespace delta::planning {
namespace {

TEST(Chunks, EveryIndexRunsExactlyOnce) {
  for (int n : {0, 1, 2, 7, 64}) {
    std::vector<std::atomic<int>> runs(static_cast<std::size_t>(n));
    run_chunks(n, [&](int i) { ++runs[static_cast<std::size_t>(i)]; });
    for (int i = 0; i < n; ++i) EXPECT_EQ(runs[static_cast<std::size_t>(i)].load(), 1) << n << ' ' << i;
  }
}

TEST(Chunks, TheHelperRunsPartsTheCallerLeaves) {
  // Whichever thread takes an index first waits (at most 10 s) for the other index to start: the
  // caller, held in one index, cannot take the other, so the helper must.
  std::atomic<int> started{0};
  std::atomic<bool> both{false};
  std::vector<std::thread::id> ran(2);
  run_chunks(2, [&](int i) {
    ran[static_cast<std::size_t>(i)] = std::this_thread::get_id();
    if (++started == 2) {
      both = true;
      return;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!both && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  EXPECT_TRUE(both.load());
  EXPECT_NE(ran[0], ran[1]);
}

TEST(Chunks, AnExceptionReachesTheCallerAndStopsTheJob) {
  // Index 0 throws at once; every other index takes 1 ms, so a job that went on would run them
  // all (1000, a second); a stopped one ends after the few already started (bound: 500).
  std::atomic<int> started{0};
  EXPECT_THROW(run_chunks(1000,
                          [&](int i) {
                            ++started;
                            if (i == 0) throw std::runtime_error("part 0");
                            std::this_thread::sleep_for(std::chrono::milliseconds(1));
                          }),
               std::runtime_error);
  EXPECT_LT(started.load(), 500);
  // The helper is usable again afterwards.
  std::atomic<int> sum{0};
  run_chunks(10, [&](int i) { sum += i; });
  EXPECT_EQ(sum.load(), 45);
}

TEST(Chunks, CallersOnSeveralThreadsEachGetTheirWholeJob) {
  std::vector<std::thread> callers;
  std::atomic<int> wrong{0};
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&, c] {
      for (int rep = 0; rep < 50; ++rep) {
        std::vector<int> out(16, -1);
        run_chunks(16, [&](int i) { out[static_cast<std::size_t>(i)] = c * 100 + i; });
        for (int i = 0; i < 16; ++i)
          if (out[static_cast<std::size_t>(i)] != c * 100 + i) ++wrong;
      }
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(wrong.load(), 0);
}

// The parts give verify_dense's metrics bit for bit, also when some samples are out of reach.
TEST(Chunks, DenseCheckInPartsAgreesWithTheSerialOne) {
  const TaskConfig cfg = test::paper_config();
  const Baseline b = compute_baseline(cfg);
  std::vector<Vec3> far = cfg.key_points;
  far[2] = Vec3(-0.02, 0.12, -1.6);  // below the workspace: unreachable samples mid-curve
  for (const auto& kp : {cfg.key_points, far}) {
    const QuinticNurbs curve = build_curve(kp, b.intervals_s);
    const TrajectoryMetrics d = verify_dense(cfg.geometry, curve, cfg.limits, 1e-4);
    for (int parts : {1, 2, 3, 8, 16}) {
      const TrajectoryMetrics p = verify_dense_parts(cfg.geometry, curve, cfg.limits, 1e-4, parts);
      EXPECT_EQ(p.peak_velocity, d.peak_velocity) << parts;
      EXPECT_EQ(p.peak_acceleration, d.peak_acceleration) << parts;
      EXPECT_EQ(p.peak_jerk, d.peak_jerk) << parts;
      EXPECT_EQ(p.reachable, d.reachable) << parts;
      EXPECT_EQ(p.jerk_rms_sum, d.jerk_rms_sum) << parts;
      EXPECT_EQ(p.violation, d.violation) << parts;
      EXPECT_EQ(p.duration_s, d.duration_s);
    }
  }
}

TEST(Chunks, DenseCheckInPartsRefusesABadPartCount) {
  const TaskConfig cfg = test::paper_config();
  const QuinticNurbs curve = build_curve(cfg.key_points, {0.1, 0.2, 0.3, 0.2, 0.1});
  EXPECT_THROW(verify_dense_parts(cfg.geometry, curve, cfg.limits, 1e-4, 0), std::invalid_argument);
  EXPECT_THROW(verify_dense_parts(cfg.geometry, curve, cfg.limits, 1e-4, kMaxDenseParts + 1),
               std::invalid_argument);
  EXPECT_THROW(verify_dense_parts(cfg.geometry, curve, cfg.limits, 0.0, 2), std::invalid_argument);
}

}  // namespace
}  // namespace delta::planning
