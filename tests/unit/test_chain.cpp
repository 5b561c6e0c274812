// Belt picks in the executor (docs/executor.md, "Chains", "Tracking error"): the executor's path
// of a pick against BeltPickPlan::evaluate, its check, picks chained back to back on the simulated
// robot (continuity at every joint, no rest between), the mismatch refusal and the tracking error
// of the pick window.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "belt_fixtures.hpp"
#include "math/kinematics.hpp"
#include "sim/chain.hpp"
#include "sim/execution.hpp"
#include "sim/robot_config.hpp"

namespace {

using namespace delta;
using namespace delta::sim;

CheckedPlan checked(const planning::BeltPickPlan& pick) {
  CheckedPlan c = check_plan(test::belt_execution_plan(pick));
  EXPECT_TRUE(c.ok()) << c.message;
  return c;
}

TEST(BeltPickExecution, PathIsThePlansEvaluate) {
  const planning::BeltPickPlan pick = test::belt_chain(0.5, 1).front();
  const MotionPath path(pick);
  ASSERT_NEAR(path.duration(), pick.duration_s(), 1e-12);
  ASSERT_TRUE(path.window());
  EXPECT_NEAR(path.window()->begin_s, pick.touch_time_s(), 1e-12);
  EXPECT_NEAR(path.window()->end_s, pick.touch_time_s() + pick.dwell_s, 1e-12);
  for (int k = 0; k <= 200; ++k) {
    const double t = pick.duration_s() * k / 200.0;
    const CartesianJet a = path.evaluate(t), b = pick.evaluate(t);
    EXPECT_LT((a.p - b.p).norm(), 1e-12) << t;
    EXPECT_LT((a.pd - b.pd).norm(), 1e-12) << t;
    EXPECT_LT((a.pdd - b.pdd).norm(), 1e-9) << t;
  }
}

TEST(BeltPickExecution, CheckRefusesWhatItCannotRunNamingTheField) {
  const planning::BeltPickPlan pick = test::belt_chain(0.2, 1).front();
  const CheckedPlan ok = checked(pick);
  EXPECT_GT(ok.metrics.peak_velocity.maxCoeff(), 0);
  ExecutionPlan slow = test::belt_execution_plan(pick);
  slow.limits.velocity_rad_s = 0.5 * ok.metrics.peak_velocity;
  const CheckedPlan lim = check_plan(slow);
  EXPECT_EQ(lim.status, PlanCheckStatus::limits_violated);
  EXPECT_NE(lim.message.find("limits: belt_pick: "), std::string::npos) << lim.message;
  EXPECT_NE(lim.message.find("velocity of joint "), std::string::npos) << lim.message;
  ExecutionPlan both = test::belt_execution_plan(pick);
  both.key_points_m = {Vec3(0, 0, -1.2)};
  const CheckedPlan two = check_plan(both);
  EXPECT_EQ(two.status, PlanCheckStatus::invalid);
  EXPECT_EQ(two.field, "trajectory");
  ExecutionPlan far = test::belt_execution_plan(pick);
  far.belt_pick->touch_m.x() += 2.0;  // the dwell off the reach
  const CheckedPlan out = check_plan(far);
  EXPECT_EQ(out.status, PlanCheckStatus::unreachable);
  EXPECT_NE(out.message.find("belt_pick: the tool at t = "), std::string::npos) << out.message;
}

// Streams the chain as the executor does and returns the setpoints of every execution.
std::vector<std::vector<Setpoint>> stream_chain(const std::vector<CheckedPlan>& plans) {
  ExecutionOptions o;
  SimRobot robot(plans.front().plan.geometry, SimParams{}, plan_start(plans.front()).q);
  std::vector<std::vector<Setpoint>> out;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    o.chained_start = i > 0;
    Execution ex(plans[i], o, robot.state().q);
    if (i + 1 < plans.size()) ex.continue_chain();
    out.emplace_back();
    for (Setpoint sp = ex.next(); sp.phase != Phase::done; sp = ex.next()) {
      robot.advance({sp.joints.q, sp.joints.qd, sp.joints.qdd}, o.period_s);
      ex.on_state({sp.seq, robot.state().q, robot.state().vib_acc});
      out.back().push_back(sp);
    }
    EXPECT_EQ(ex.metrics().residual_skipped, i + 1 < plans.size());
    EXPECT_EQ(ex.metrics().chain_continued, i + 1 < plans.size());
  }
  return out;
}

TEST(BeltPickExecution, ChainRunsBackToBackContinuousAtEveryJoint) {
  const auto picks = test::belt_chain(0.5, 3);
  std::vector<CheckedPlan> plans;
  for (const auto& p : picks) plans.push_back(checked(p));
  const auto streams = stream_chain(plans);
  const planning::JointLimits l = plans.front().plan.limits;
  const double dt = 1e-3;
  for (std::size_t i = 0; i + 1 < streams.size(); ++i) {
    EXPECT_EQ(streams[i].back().phase, Phase::motion) << "no residual window between picks";
    const Setpoint& a = streams[i].back();
    const Setpoint& b = streams[i + 1].front();
    EXPECT_EQ(b.phase, Phase::motion) << "no approach, no settle";
    EXPECT_NEAR(b.motion_t_s, dt, 1e-12) << "the next motion's second sample follows at once";
    for (int j = 0; j < 3; ++j) {  // one tick apart: within what the limits allow in one tick
      EXPECT_LE(std::abs(b.joints.q[j] - a.joints.q[j]), l.velocity_rad_s[j] * dt) << j;
      EXPECT_LE(std::abs(b.joints.qd[j] - a.joints.qd[j]), l.acceleration_rad_s2[j] * dt) << j;
      EXPECT_LE(std::abs(b.joints.qdd[j] - a.joints.qdd[j]), l.jerk_rad_s3[j] * dt) << j;
    }
    EXPECT_EQ(chain_mismatch(plans[i].plan.geometry, plan_end(plans[i]), plan_start(plans[i + 1])),
              "");
  }
  EXPECT_EQ(streams.back().back().phase, Phase::residual) << "the window runs after the last";
}

TEST(BeltPickExecution, MismatchNamesTheAmountAndTheJoint) {
  const auto picks = test::belt_chain(0.2, 1);
  const CheckedPlan a = checked(picks.front());
  const planning::TaskConfig cfg = test::belt_task();
  planning::BeltPickRequest r = test::belt_request(cfg, 0.2, picks.front().duration_s(), 9);
  r.start_m += Vec3(0.003, 0, 0);  // 3 mm off where the previous ends
  const CheckedPlan b = checked(planning::plan_belt_pick(cfg, r));
  const std::string why = chain_mismatch(a.plan.geometry, plan_end(a), plan_start(b));
  std::printf("%s\n", why.c_str());
  EXPECT_NE(why.find("plan starts 3 mm / "), std::string::npos) << why;
  EXPECT_NE(why.find(" rad (joint "), std::string::npos) << why;
  EXPECT_NE(why.find("from where the previous ends"), std::string::npos) << why;
  JointJet moving = plan_start(b);
  moving.q = plan_end(a).q;
  moving.qd[1] = 0.2;
  const std::string v = chain_mismatch(a.plan.geometry, plan_end(a), moving);
  std::printf("%s\n", v.c_str());
  EXPECT_NE(v.find("plan starts where the previous ends; velocity differs by 0.2 rad/s (joint 2)"),
            std::string::npos)
      << v;
  EXPECT_THROW(simulate_chain({a, b}, ExecutionOptions{}, SimParams{}), std::invalid_argument);
}

// Targets of docs/executor.md "Tracking error": 1.0 mm at 0.2 m/s, 1.5 mm at 0.5 m/s.
void expect_tracking(double speed, double max_m) {
  std::vector<CheckedPlan> plans;
  for (const auto& p : test::belt_chain(speed, 2)) plans.push_back(checked(p));
  const auto results = simulate_chain(plans, ExecutionOptions{}, SimParams{});
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ExecutionMetrics& m = results[i].metrics;
    EXPECT_GE(m.tracking_samples, 50) << "a 50 ms dwell at 1 kHz";
    EXPECT_LE(m.tracking_error_max_m, max_m) << "speed " << speed << " pick " << i;
    EXPECT_LE(m.tracking_error_p50_m, m.tracking_error_max_m);
    std::printf("belt %.1f m/s, pick %zu: %lld tracking samples, p50 %.4f mm, max %.4f mm\n", speed,
                i + 1, static_cast<long long>(m.tracking_samples), 1e3 * m.tracking_error_p50_m,
                1e3 * m.tracking_error_max_m);
  }
}

TEST(BeltPickExecution, ToolFollowsTheObjectWithinTheTrackingTargets) {
  expect_tracking(0.2, 1.0e-3);
  expect_tracking(0.5, 1.5e-3);
}

// The measurement sees the drive's lag: without the velocity feed-forward a joint lags by about
// 2 zeta q' / wn (docs/executor.md), which puts the tool far off the object.
TEST(BeltPickExecution, TrackingErrorShowsTheLagWithoutFeedForward) {
  std::vector<CheckedPlan> plans;
  for (const auto& p : test::belt_chain(0.5, 1)) plans.push_back(checked(p));
  SimParams lagging;
  lagging.servo.velocity_feedforward = false;
  const ExecutionMetrics with = simulate_chain(plans, ExecutionOptions{}, SimParams{})[0].metrics;
  const ExecutionMetrics without = simulate_chain(plans, ExecutionOptions{}, lagging)[0].metrics;
  std::printf("belt 0.5 m/s without velocity feed-forward: p50 %.4f mm, max %.4f mm\n",
              1e3 * without.tracking_error_p50_m, 1e3 * without.tracking_error_max_m);
  EXPECT_GT(without.tracking_error_p50_m, 10 * with.tracking_error_max_m);
}

}  // namespace

namespace {

using namespace delta;
using namespace delta::sim;

// The grace of the residual window: a chain that goes on during the window ends it at the next
// tick; a stop undoes continue_chain (the window follows the stop).
TEST(BeltPickExecution, ContinueChainEndsTheResidualWindowAndAStopUndoesIt) {
  const CheckedPlan plan = check_plan(test::belt_execution_plan(test::belt_chain(0.2, 1).front()));
  ASSERT_TRUE(plan.ok()) << plan.message;
  ExecutionOptions o;
  o.chained_start = true;
  Execution ex(plan, o, plan_start(plan).q);
  Setpoint sp = ex.next();
  EXPECT_EQ(sp.phase, Phase::motion);
  EXPECT_NEAR(sp.motion_t_s, o.period_s, 1e-12) << "a chained start skips the first sample";
  while (ex.next().phase != Phase::residual) {
  }
  for (int i = 0; i < 20; ++i) EXPECT_EQ(ex.next().phase, Phase::residual);
  EXPECT_NEAR(ex.residual_time(), 21 * o.period_s, 1e-12);
  ex.continue_chain();
  EXPECT_TRUE(ex.chained_on());
  EXPECT_EQ(ex.next().phase, Phase::done);
  EXPECT_FALSE(ex.metrics().residual_skipped) << "the window had begun";
  EXPECT_TRUE(ex.metrics().chain_continued);
  EXPECT_NEAR(ex.metrics().residual_time_s, 21 * o.period_s, 1e-12);

  Execution stopped(plan, o, plan_start(plan).q);
  for (int i = 0; i < 100; ++i) stopped.next();
  stopped.continue_chain();
  stopped.request_stop();
  EXPECT_FALSE(stopped.chained_on());
  stopped.continue_chain();  // too late: a stopped execution does not chain on
  EXPECT_FALSE(stopped.chained_on());
  Phase last = Phase::motion;
  for (Setpoint s = stopped.next(); s.phase != Phase::done; s = stopped.next()) last = s.phase;
  EXPECT_EQ(last, Phase::residual);
  EXPECT_TRUE(stopped.metrics().stopped);
}

}  // namespace

namespace {

using namespace delta;
using namespace delta::sim;

TEST(BeltPickExecution, TrackingErrorIsTheToolsDistanceFromTheTarget) {
  const DeltaGeometry g = DeltaGeometry::paper_default();
  const Vec3 p(0.01, -0.15, -1.25);
  JointJet jj;
  CartesianJet c;
  c.p = p;
  ASSERT_LT(joint_jet(g, c, jj), 0);
  SimRobot robot(g, SimParams{}, jj.q);
  EXPECT_NEAR(tracking_error_m(robot.state(), p), 0.0, 1e-12);
  EXPECT_NEAR(tracking_error_m(robot.state(), p + Vec3(0.003, -0.004, 0)), 0.005, 1e-12);
  RobotState lost = robot.state();
  lost.kinematics_ok = false;
  EXPECT_TRUE(std::isinf(tracking_error_m(lost, p)));
}

// The executor's admission (the robot's config: geometry, limits, joint range) passes the picks.
TEST(BeltPickExecution, RobotConfigAdmitsThePicks) {
  const RobotConfig robot = load_robot_config(default_robot_config_path());
  for (double speed : {0.2, 0.5})
    for (const planning::BeltPickPlan& p : test::belt_chain(speed, 2)) {
      const CheckedPlan c = admit_plan(test::belt_execution_plan(p), robot);
      EXPECT_TRUE(c.ok()) << c.message;
      EXPECT_NEAR(c.motion.duration(), p.duration_s(), 1e-12);
    }
  RobotConfig narrow = robot;
  narrow.q_max_rad = deg2rad(20);  // the picks reach further down
  const CheckedPlan c =
      admit_plan(test::belt_execution_plan(test::belt_chain(0.2, 1).front()), narrow);
  EXPECT_EQ(c.status, PlanCheckStatus::limits_violated);
  EXPECT_EQ(c.field, "joint_range") << c.message;
}

}  // namespace

// A belt pick's motion waits for its start time (motion_not_before_s): the robot holds at the
// plan's start until then, and the first motion sample comes at that tick.
TEST(BeltPickExecution, MotionHoldsUntilItsStartTime) {
  const CheckedPlan plan = checked(test::belt_chain(0.2, 1).front());
  ExecutionOptions o;
  o.chained_start = true;  // at the start already: only the hold before the motion
  o.motion_not_before_s = 0.0504;
  Execution ex(plan, o, plan_start(plan).q);
  Setpoint sp = ex.next();
  int held = 0;
  while (sp.phase == Phase::settle) {
    EXPECT_LT(sp.t_s, 0.0504);
    EXPECT_EQ((sp.joints.q - plan_start(plan).q).norm(), 0.0) << "held at the plan's start";
    ++held;
    sp = ex.next();
  }
  EXPECT_EQ(sp.phase, Phase::motion);
  // sample 0 (already streamed: the previous plan's last, then the hold) is due at 0.0504 s; the
  // nearest tick is 0.050 s, so sample 1 is streamed at 0.051 s.
  EXPECT_NEAR(sp.t_s - sp.motion_t_s, 0.050, 1e-9);
  EXPECT_EQ(held, 51);
  EXPECT_NEAR(ex.metrics().start_hold_s, 0.051, 1e-9);
  EXPECT_NEAR(ex.metrics().start_late_s, -0.0004, 1e-9) << "within half a tick";
}

// A pick a few ticks late (a chain's motions are not whole numbers of ticks) catches up: it starts
// with the sample due now, so lateness does not add up along a chain.
TEST(BeltPickExecution, StartAFewTicksLateCatchesUp) {
  const CheckedPlan plan = checked(test::belt_chain(0.5, 1).front());
  ExecutionOptions o;
  o.chained_start = true;
  o.motion_not_before_s = -0.003;  // sample 0 was due 3 ms before seq 0; it went 1 ms before
  Execution ex(plan, o, plan_start(plan).q);
  const Setpoint first = ex.next();
  EXPECT_EQ(first.phase, Phase::motion);
  EXPECT_NEAR(first.motion_t_s, 0.003, 1e-12) << "the sample due at seq 0";
  EXPECT_NEAR(ex.metrics().start_caught_up_s, 0.002, 1e-12);
  EXPECT_NEAR(ex.metrics().start_late_s, 0.0, 1e-9);
}

// A hand-over that stalled the loop for milliseconds: up to kMaxCatchUpTicks are caught up, and
// the jump from rest is small (the drive is told the span it covers).
TEST(BeltPickExecution, StartTwentyTicksLateCatchesUpFromRest) {
  const CheckedPlan plan = checked(test::belt_chain(0.5, 1).front());
  ExecutionOptions o;
  o.chained_start = true;
  o.motion_not_before_s = -0.021;  // sample 0 due 21 ms before seq 0: 20 ticks late
  Execution ex(plan, o, plan_start(plan).q);
  const Setpoint first = ex.next();
  EXPECT_EQ(first.phase, Phase::motion);
  EXPECT_NEAR(first.motion_t_s, 0.021, 1e-12);
  EXPECT_NEAR(ex.metrics().start_caught_up_s, 0.020, 1e-12);
  EXPECT_NEAR(ex.metrics().start_late_s, 0.0, 1e-9);
  EXPECT_LT((first.joints.q - plan_start(plan).q).cwiseAbs().maxCoeff(), 1e-4)
      << "rad: from rest, a small step";
}

// Later than the catch-up allows (the first pick's approach ran long): it starts at its
// beginning, late, and is tracked against where the object really is: the targets are shifted by
// the belt's travel meanwhile.
TEST(BeltPickExecution, LateStartShiftsTheTargetsByTheBeltsTravel) {
  const CheckedPlan plan = checked(test::belt_chain(0.5, 1).front());
  ExecutionOptions on_time, late;
  on_time.chained_start = late.chained_start = true;
  late.motion_not_before_s = -0.101;  // 100 ms late: more than kMaxCatchUpTicks
  Execution a(plan, on_time, plan_start(plan).q), b(plan, late, plan_start(plan).q);
  int compared = 0;
  for (Setpoint sa = a.next(), sb = b.next(); sa.phase == Phase::motion; sa = a.next(), sb = b.next()) {
    ASSERT_EQ(sb.phase, Phase::motion) << "a late start does not hold";
    EXPECT_EQ(sb.motion_t_s, sa.motion_t_s) << "no catch-up";
    if (!sa.tracking) continue;
    const Vec3 shift = sb.target_m - sa.target_m;
    EXPECT_NEAR(shift.x(), 0.5 * 0.1, 1e-9) << "the belt's travel in 100 ms";
    EXPECT_NEAR(shift.y(), 0.0, 1e-12);
    ++compared;
  }
  EXPECT_GT(compared, 10);
  EXPECT_NEAR(b.metrics().start_late_s, 0.1, 1e-9);
  EXPECT_EQ(b.metrics().start_caught_up_s, 0.0);
}
