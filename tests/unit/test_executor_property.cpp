// Property test of the executor's logic on the simulated robot: seeded random plans and edited
// plans (request limits raised up to 1e4 x, intervals shrunk, geometry or key points changed) go
// through the executor's own admission (sim::admit_plan against deploy/config/robot.yaml); every
// admitted one is streamed tick by tick into sim::SimRobot, with a stop at a random tick in some.
// No setpoint and no measured joint rate ever exceeds the robot's limits.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "math/kinematics.hpp"
#include "sim/execution.hpp"
#include "sim/robot_config.hpp"
#include "sim/robot_model.hpp"
#include "sim_fixtures.hpp"

namespace delta::sim {
namespace {

TEST(ExecutorProperty, NoSetpointAndNoMeasuredRateExceedsTheRobotsLimits) {
  const RobotConfig robot =
      load_robot_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/robot.yaml");
  const planning::JointLimits& L = robot.limits;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int admitted = 0, refused = 0, stopped = 0;
  double worst_cmd = 0, worst_measured = 0;  // largest |rate| / limit seen
  for (int run = 0; run < 60; ++run) {
    ExecutionPlan p = test::door_plan(0.8 + 3.0 * u(rng));
    for (std::size_t i = 1; i + 1 < p.key_points_m.size(); ++i)
      p.key_points_m[i] += Vec3(0.0, 0.04 * (u(rng) - 0.5), 0.04 * (u(rng) - 0.5));
    const int edit = static_cast<int>(rng() % 4);
    if (edit == 1) {  // the edited-limits plan: its own limits far above the robot's, faster
      const double f = std::pow(10.0, 4.0 * u(rng));
      p.limits.velocity_rad_s *= f, p.limits.acceleration_rad_s2 *= f * f,
          p.limits.jerk_rad_s3 *= f * f * f;
      for (double& h : p.intervals_s) h /= 1.0 + 9.0 * u(rng);
    } else if (edit == 2) {  // intervals squeezed below what the limits allow
      for (double& h : p.intervals_s) h *= 0.2 + 0.8 * u(rng);
    } else if (edit == 3 && rng() % 2) {  // another robot's geometry
      p.geometry = DeltaGeometry(0.2, 0.05, 0.5 + 0.2 * u(rng), 1.0 + 0.2 * u(rng));
    }
    const CheckedPlan plan = admit_plan(p, robot);
    if (!plan.ok()) {
      ++refused;
      continue;
    }
    ++admitted;
    ExecutionOptions opt;
    opt.max_settle_s = 0.2;
    opt.residual_window_s = 0.1;
    const JointJet start = [&] {
      JointJet j;
      joint_jet(plan.plan.geometry, plan.curve.evaluate(0.0), j);
      return j;
    }();
    // The robot starts somewhere else half the time: the approach move is checked too.
    const Vec3 q0 = run % 2 ? start.q : Vec3(start.q + Vec3::Constant(0.2 * (u(rng) - 0.5)));
    SimRobot sim(robot.geometry, SimParams{}, q0);
    Execution ex(plan, opt, q0);
    const long stop_at = rng() % 3 == 0 ? static_cast<long>(rng() % 3000) : -1;
    for (long k = 0;; ++k) {
      if (k == stop_at) ex.request_stop(), ++stopped;
      const Setpoint sp = ex.next();
      if (sp.phase == Phase::done) break;
      for (int j = 0; j < 3; ++j) {
        worst_cmd = std::max({worst_cmd, std::abs(sp.joints.qd[j]) / L.velocity_rad_s[j],
                              std::abs(sp.joints.qdd[j]) / L.acceleration_rad_s2[j]});
        ASSERT_LE(std::abs(sp.joints.qd[j]), L.velocity_rad_s[j] * (1 + 1e-9))
            << "run " << run << " tick " << k;
        ASSERT_LE(std::abs(sp.joints.qdd[j]), L.acceleration_rad_s2[j] * (1 + 1e-9))
            << "run " << run << " tick " << k;
        ASSERT_LE(std::abs(sp.joints.qddd[j]), L.jerk_rad_s3[j] * (1 + 1e-6))
            << "run " << run << " tick " << k;
        ASSERT_GE(sp.joints.q[j], robot.q_min_rad) << "run " << run;
        ASSERT_LE(sp.joints.q[j], robot.q_max_rad) << "run " << run;
      }
      sim.advance({sp.joints.q, sp.joints.qd, sp.joints.qdd}, opt.period_s);
      const Vec3 qd = sim.state().qd;
      for (int j = 0; j < 3; ++j) {
        worst_measured = std::max(worst_measured, std::abs(qd[j]) / L.velocity_rad_s[j]);
        // The servo's overshoot while tracking stays within the drives' rate tolerance.
        ASSERT_LE(std::abs(qd[j]), L.velocity_rad_s[j] * (1 + robot.rate_tolerance))
            << "run " << run << " tick " << k << " phase " << to_string(sp.phase);
      }
      ex.on_state({sp.seq, sim.state().q, sim.state().vib_acc});
    }
  }
  EXPECT_GT(admitted, 5);
  EXPECT_GT(refused, 5);
  std::cout << "executor property: " << admitted << " plans executed (" << stopped << " stopped), "
            << refused << " refused; peak command " << worst_cmd << " and peak measured velocity "
            << worst_measured << " of the robot's limits\n";
}

}  // namespace
}  // namespace delta::sim

namespace delta::sim {
namespace {

/// Distance from p to the polyline of the path sampled every 0.1 ms [m].
double distance_to_path(const std::vector<Vec3>& path, const Vec3& p) {
  double best = 1e9;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 a = path[i - 1], d = path[i] - a;
    const double t =
        d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * d - p).norm());
  }
  return best;
}

TEST(PathStop, TheToolStaysOnThePlannedPathWhileBraking) {
  const CheckedPlan plan = check_plan(test::door_plan(2.5));
  ASSERT_TRUE(plan.ok()) << plan.message;
  std::vector<Vec3> path;
  for (double t = 0; t <= plan.curve.duration(); t += 1e-4)
    path.push_back(plan.curve.evaluate(t).p);
  const planning::JointLimits& L = plan.plan.limits;
  for (double stop_at_s : {0.4, 1.0, 1.7, 2.3}) {
    ExecutionOptions opt;
    opt.residual_window_s = 0.05;
    JointJet j0;
    joint_jet(plan.plan.geometry, plan.curve.evaluate(0.0), j0);
    Execution ex(plan, opt, j0.q);
    double worst = 0;
    int stopping = 0;
    for (;;) {
      const Setpoint sp = ex.next();
      if (sp.phase == Phase::done) break;
      if (sp.phase == Phase::motion && sp.motion_t_s >= stop_at_s) ex.request_stop();
      if (sp.phase != Phase::stopping) continue;
      ++stopping;
      const FkResult fk = forward_kinematics(plan.plan.geometry, sp.joints.q);
      ASSERT_TRUE(fk.ok());
      worst = std::max(worst, distance_to_path(path, fk.point_m));
      for (int j = 0; j < 3; ++j) {
        ASSERT_LE(std::abs(sp.joints.qd[j]), L.velocity_rad_s[j] * (1 + 1e-9));
        ASSERT_LE(std::abs(sp.joints.qdd[j]), L.acceleration_rad_s2[j] * (1 + 1e-9));
        ASSERT_LE(std::abs(sp.joints.qddd[j]), L.jerk_rad_s3[j] * (1 + 1e-6));
      }
    }
    EXPECT_GT(stopping, 10) << stop_at_s;
    EXPECT_TRUE(ex.metrics().stop_on_path);
    EXPECT_GT(ex.metrics().stop_distance_m, 0.0);
    EXPECT_LT(worst, 1e-4) << "stop at " << stop_at_s << " s: the tool left the path by " << worst
                           << " m";
    std::cout << "stop at " << stop_at_s << " s: " << ex.metrics().stop_duration_s << " s, "
              << 1e3 * ex.metrics().stop_distance_m
              << " mm along the path, off the path by at most " << worst * 1e3 << " mm\n";
  }
}

}  // namespace
}  // namespace delta::sim
