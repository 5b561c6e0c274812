#pragma once
// Checks of a stopped execution's trace shared by the executor's integration tests: the stop's
// commanded joints stay within the velocity limits, and the execution ends at rest, held, with the
// robot on its command.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "math/types.hpp"
#include "planning/config.hpp"
#include "sim/execution.hpp"

namespace delta::test {

inline void expect_stop_within_limits_and_at_rest(const std::vector<sim::ExecutionRow>& rows,
                                                   const planning::JointLimits& limits) {
  std::size_t stop_rows = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].phase != sim::Phase::stopping) continue;
    ++stop_rows;
    const double dt = rows[i].t_s - rows[i - 1].t_s;
    if (dt <= 0) continue;
    const Vec3 v = (rows[i].q_cmd_rad - rows[i - 1].q_cmd_rad) / dt;
    for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(v[j]), limits.velocity_rad_s[j] * 1.001);
  }
  EXPECT_GT(stop_rows, 10u);
  ASSERT_GT(rows.size(), 2u);
  EXPECT_EQ(rows.back().phase, sim::Phase::residual);
  EXPECT_LT((rows.back().q_cmd_rad - rows[rows.size() - 2].q_cmd_rad).norm(), 1e-12);  // held
  EXPECT_LT(rows.back().err_rad.cwiseAbs().maxCoeff() * 180.0 / kPi, 0.01);  // the robot is there
}

}  // namespace delta::test
