// Picking from a moving belt (docs/design.md §3 "Picking from a moving belt"): the added
// polynomial of a curve, the belt blend, the intercept, rest at both ends, the limits, the
// nearly vertical descent onto the object, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "math/nurbs.hpp"
#include "planning/belt_pick.hpp"
#include "planning/belt_pick_history.hpp"
#include "planning/pick.hpp"
#include "planning/problem.hpp"

namespace {

using namespace delta;
using namespace delta::planning;

TaskConfig belt_task() {
  TaskConfig cfg = named_task("standard-cycle");
  cfg.optimizer.population = 16;
  cfg.optimizer.iterations = 15;
  cfg.optimizer.seed = 7;
  return cfg;
}

// An object upstream of the standard cycle's pick, moving along +x at `speed`, so far upstream
// that it reaches the pick point in about the approach's duration (1.3 s at Table 6's limits); the
// tool at rest on the place point at t = 0, and the object put down there.
BeltPickRequest belt_request(const TaskConfig& cfg, double speed) {
  BeltPickRequest r;
  r.pick = cfg.pick;
  r.object.id = 1;
  r.object.position_m = cfg.pick.pick_m + Vec3(-1.3 * speed, 0, 0);
  r.object.stamp_s = 0;
  r.object.velocity_m_s = Vec3(speed, 0, 0);
  r.start_m = cfg.pick.place_m;
  r.start_time_s = 0;
  r.dwell_s = 0.05;
  return r;
}

TEST(QuinticNurbs, AddedPolynomialIsExact) {
  const std::vector<Vec3> k = {Vec3(0, 0, -1), Vec3(0.1, 0.05, -0.95), Vec3(0.2, -0.05, -1.0),
                               Vec3(0.25, 0, -1.05)};
  const std::vector<double> t = {0, 0.2, 0.45, 0.6};
  const QuinticNurbs plain(k, t);
  QuinticNurbs sum = plain;
  const std::array<Vec3, 6> a = {Vec3(0.01, 0, 0),   Vec3(0.2, -0.1, 0), Vec3(0, 0.3, 0),
                                 Vec3(1.5, 0, -0.2), Vec3(-2, 0.5, 0),   Vec3(0.6, 0, 0.1)};
  sum.add_polynomial(a);
  for (double tt : {0.0, 0.07, 0.2, 0.33, 0.45, 0.58, 0.6}) {
    Vec3 p = Vec3::Zero(), d1 = Vec3::Zero(), d2 = Vec3::Zero(), d3 = Vec3::Zero();
    for (int j = 0; j < 6; ++j) {
      p += a[j] * std::pow(tt, j);
      if (j >= 1) d1 += j * a[j] * std::pow(tt, j - 1);
      if (j >= 2) d2 += j * (j - 1) * a[j] * std::pow(tt, j - 2);
      if (j >= 3) d3 += j * (j - 1) * (j - 2) * a[j] * std::pow(tt, j - 3);
    }
    const CartesianJet c = plain.evaluate(tt), s = sum.evaluate(tt);
    EXPECT_LT((s.p - c.p - p).norm(), 1e-12) << "t = " << tt;
    EXPECT_LT((s.pd - c.pd - d1).norm(), 1e-10) << "t = " << tt;
    EXPECT_LT((s.pdd - c.pdd - d2).norm(), 1e-9) << "t = " << tt;
    EXPECT_LT((s.pddd - c.pddd - d3).norm(), 1e-8) << "t = " << tt;
    EXPECT_LT((sum.position(tt) - s.p).norm(), 1e-15);
  }
  QuinticNurbs weighted(k, t, {1, 1, 2, 1, 1, 1, 1, 1});
  EXPECT_THROW(weighted.add_polynomial(a), std::invalid_argument);
  EXPECT_THROW(QuinticNurbs().add_polynomial(a), std::invalid_argument);
}

TEST(BeltPick, BlendReachesTheBeltVelocityWithContinuousAccelerationAndJerk) {
  const double T = 0.4;
  for (BeltRamp ramp : {BeltRamp::up, BeltRamp::down}) {
    const std::array<double, 6> b = belt_blend_polynomial(ramp, T);
    auto B = [&](double t, int d) {
      double s = 0;
      for (int k = d; k < 6; ++k) {
        double f = 1;
        for (int i = 0; i < d; ++i) f *= k - i;
        s += f * b[k] * std::pow(t, k - d);
      }
      return s;
    };
    EXPECT_NEAR(B(0, 0), 0, 1e-15);
    EXPECT_NEAR(B(T, 0), kBeltBlendTravel * T, 1e-12);
    for (double s : {0.0, 0.1, 0.5, 0.9, 1.0})
      EXPECT_NEAR(B(s * T, 1), belt_blend_rate(ramp, s), 1e-12);
    const double moving = ramp == BeltRamp::up ? T : 0.0;  // the end at the belt's velocity
    const double rest = ramp == BeltRamp::up ? 0.0 : T;
    EXPECT_NEAR(B(moving, 1), 1, 1e-12);
    EXPECT_NEAR(B(moving, 2), 0, 1e-9);  // acceleration continuous with the dwell
    EXPECT_NEAR(B(moving, 3), 0, 1e-8);  // jerk too
    EXPECT_NEAR(B(rest, 1), 0, 1e-12);
    EXPECT_NEAR(B(rest, 2), 0, 1e-9);
  }
}

void expect_intercept(double speed) {
  const TaskConfig cfg = belt_task();
  const BeltPickRequest r = belt_request(cfg, speed);
  const BeltPickPlan p = plan_belt_pick(cfg, r);
  ASSERT_TRUE(p.feasible);
  const double t1 = p.touch_time_s();
  const Vec3 v = r.object.velocity_m_s;
  // At the touch the tool is on the object, at the belt's velocity, without acceleration.
  const CartesianJet touch = segment_curve(p.approach).evaluate(t1);
  EXPECT_LT((touch.p - r.object.at(r.start_time_s + t1)).norm(), 1e-9) << "speed " << speed;
  EXPECT_LT((touch.p - p.touch_m).norm(), 1e-9);
  EXPECT_LT((touch.pd - v).norm(), 1e-9);
  EXPECT_LT(touch.pdd.norm(), 1e-6);
  // During the dwell it follows the object exactly; the lift leaves from the object, moving.
  for (double f : {0.0, 0.3, 1.0}) {
    const double t = t1 + f * p.dwell_s;
    EXPECT_LT((p.evaluate(t).p - r.object.at(r.start_time_s + t)).norm(), 1e-9);
  }
  const CartesianJet depart = segment_curve(p.lift).evaluate(0);
  EXPECT_LT((depart.p - r.object.at(r.start_time_s + t1 + p.dwell_s)).norm(), 1e-9);
  EXPECT_LT((depart.pd - v).norm(), 1e-9);
  EXPECT_LT(depart.pdd.norm(), 1e-6);
  // The descent onto the object and the lift off it are vertical over the moving object: in the
  // corridor above it (the approach's last span, from lift_m above the touch, and the lift's
  // first) the tool stays within the lateral tolerance (1 mm) of the object's vertical (the
  // search allows itself 90 % of it; docs/design.md prints the figures).
  const double down = t1 - p.approach.intervals_s.back();
  const double up = t1 + p.dwell_s + p.lift.intervals_s.front();
  double worst = 0, near = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = down + (up - down) * k / 400.0;
    const Vec3 x = p.evaluate(t).p;
    Vec3 d = x - r.object.at(r.start_time_s + t);
    d.z() = 0;
    worst = std::max(worst, d.norm());
    if (x.z() <= p.touch_m.z() + 0.005) near = std::max(near, d.norm());
  }
  EXPECT_LE(worst, r.pick.tolerances.lateral_m) << "speed " << speed;
  EXPECT_LE(near, worst);
  std::printf(
      "belt %.1f m/s: approach %.4f s, dwell %.3f s, lift %.4f s, touch at [%.4f, %.4f, "
      "%.4f], horizontal distance to the object's vertical in its corridor %.3f mm, in "
      "the last 5 mm %.3f mm, %lld evaluations\n",
      speed, t1, p.dwell_s, p.lift.duration_s(), p.touch_m.x(), p.touch_m.y(), p.touch_m.z(),
      1e3 * worst, 1e3 * near, static_cast<long long>(p.evaluations));
}

TEST(BeltPick, ToolMeetsTheObjectAtTheTouchWithTheBeltsVelocity) {
  expect_intercept(0.2);
  expect_intercept(0.5);
}

TEST(BeltPick, StartsAtRestAndPlacesAtRest) {
  const TaskConfig cfg = belt_task();
  const BeltPickRequest r = belt_request(cfg, 0.3);
  const BeltPickPlan p = plan_belt_pick(cfg, r);
  const CartesianJet s = p.evaluate(0);
  EXPECT_LT((s.p - r.start_m).norm(), 1e-9);
  EXPECT_LT(s.pd.norm(), 1e-9);
  EXPECT_LT(s.pdd.norm(), 1e-6);
  const CartesianJet e = p.evaluate(p.duration_s());
  EXPECT_LT((e.p - r.pick.place_m).norm(), 1e-9);
  EXPECT_LT(e.pd.norm(), 1e-9);
  EXPECT_LT(e.pdd.norm(), 1e-6);
}

TEST(BeltPick, EverySegmentMeetsTheJointLimitsUnderTheDenseCheck) {
  const TaskConfig cfg = belt_task();
  for (double speed : {0.2, 0.5}) {
    const BeltPickPlan p = plan_belt_pick(cfg, belt_request(cfg, speed));
    EXPECT_TRUE(p.feasible);
    for (const BeltSegment* s : {&p.approach, &p.lift}) {
      const TrajectoryMetrics m =
          verify_dense(cfg.geometry, segment_curve(*s), cfg.limits, cfg.sampling.dense_step_s);
      EXPECT_TRUE(m.reachable);
      EXPECT_LE(m.violation, 0) << "speed " << speed;
      for (int j = 0; j < 3; ++j) {
        EXPECT_LE(m.peak_velocity[j], cfg.limits.velocity_rad_s[j]);
        EXPECT_LE(m.peak_acceleration[j], cfg.limits.acceleration_rad_s2[j]);
        EXPECT_LE(m.peak_jerk[j], cfg.limits.jerk_rad_s3[j]);
      }
    }
    EXPECT_LE(p.dwell_metrics.violation, 0);
  }
}

TEST(BeltPick, SearchDoesNotLoseToTheBaselineAndIsReproducible) {
  TaskConfig cfg = belt_task();
  const BeltPickRequest r = belt_request(cfg, 0.3);
  const BeltPickPlan a = plan_belt_pick(cfg, r), b = plan_belt_pick(cfg, r);
  EXPECT_EQ(a.approach.intervals_s, b.approach.intervals_s);
  EXPECT_EQ(a.lift.intervals_s, b.lift.intervals_s);
  cfg.optimizer.algorithm = "none";
  const BeltPickPlan base = plan_belt_pick(cfg, r);
  EXPECT_FALSE(base.optimized);
  const auto f = [&](const BeltPickPlan& p) {
    return cfg.objective.time_weight * p.approach.duration_s() +
           cfg.objective.jerk_weight * p.approach_metrics.jerk_rms_sum /
               base.approach_metrics.jerk_rms_sum * base.approach.duration_s();
  };
  EXPECT_LE(f(a), f(base) * (1 + 1e-12));
}

TEST(BeltPick, InvalidRequestsNameTheField) {
  const TaskConfig cfg = belt_task();
  const auto field_of = [&](BeltPickRequest r) {
    try {
      plan_belt_pick(cfg, r);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("(no error)");
  };
  BeltPickRequest r = belt_request(cfg, 0.2);
  r.object.velocity_m_s.z() = 0.1;
  EXPECT_EQ(field_of(r), "belt.object.velocity_m_s");
  r = belt_request(cfg, 0.2);
  r.object.velocity_m_s.x() = std::nan("");
  EXPECT_EQ(field_of(r), "belt.object.velocity_m_s");
  r = belt_request(cfg, 0.2);
  r.dwell_s = -0.1;
  EXPECT_EQ(field_of(r), "belt.dwell_s");
  r = belt_request(cfg, 0.2);
  r.start_m = Vec3(0, 0, 0);
  EXPECT_EQ(field_of(r), "belt.start_m");
}

// An object far upstream on a fast belt: the optimized approach (slower, smoother) touches so far
// along the belt that no lift exists; the pick is planned again from the fastest approach.
TEST(BeltPick, ApproachThatLeavesNoLiftFallsBackToTheFastest) {
  TaskConfig cfg = named_task("standard-cycle");
  cfg.optimizer.population = 50;
  cfg.optimizer.iterations = 50;
  cfg.optimizer.seed = 1;
  BeltPickRequest r;
  r.pick = cfg.pick;
  r.object.id = 1;
  r.object.position_m = Vec3(-0.28, cfg.pick.pick_m.y(), cfg.pick.pick_m.z());
  r.object.velocity_m_s = Vec3(0.5, 0, 0);
  r.start_m = cfg.pick.place_m;
  r.dwell_s = 0.05;
  TaskConfig fastest = cfg;
  fastest.optimizer.algorithm = "none";
  const BeltPickPlan base = plan_belt_pick(fastest, r);
  const BeltPickPlan p = plan_belt_pick(cfg, r);
  EXPECT_TRUE(p.feasible);
  EXPECT_EQ(p.approach.intervals_s, base.approach.intervals_s) << "the baseline's approach";
  EXPECT_GT(p.evaluations, 0) << "the approach's search ran first";
  // Further upstream the search's own approach keeps its lift.
  r.object.position_m.x() = -0.40;
  const BeltPickPlan q = plan_belt_pick(cfg, r);
  EXPECT_TRUE(q.feasible);
  EXPECT_NE(q.approach.intervals_s, plan_belt_pick(fastest, r).approach.intervals_s);
}

TEST(BeltPick, ObjectThatLeavesTheWorkspaceFirstIsABaselineError) {
  const TaskConfig cfg = belt_task();
  BeltPickRequest r = belt_request(cfg, 1.5);
  r.object.position_m = cfg.pick.pick_m + Vec3(0.5, 0, 0);  // already far downstream
  try {
    plan_belt_pick(cfg, r);
    FAIL() << "no error";
  } catch (const BaselineError& e) {
    EXPECT_NE(std::string(e.what()).find("approach"), std::string::npos) << e.what();
  }
}

// A stream of objects spread across the belt, each warm-started from the stream's history.
std::vector<BeltPickPlan> warm_stream(const TaskConfig& cfg, BeltPickHistory& h, double speed) {
  std::vector<BeltPickPlan> out;
  for (int i = 0; i < 4; ++i) {
    BeltPickRequest r = belt_request(cfg, speed);
    r.object.id = static_cast<std::uint64_t>(i + 1);
    r.object.position_m.y() += 0.02 * (i % 3) - 0.02;
    BeltPickOptions o;
    o.warm = h.nearest("line-1", r);
    out.push_back(plan_belt_pick(cfg, r, o));
    h.record("line-1", r, out.back());
  }
  return out;
}

TEST(BeltPick, WarmStartIsDeterministicAndFeasible) {
  TaskConfig cfg = belt_task();
  cfg.optimizer.population = 8;
  cfg.optimizer.iterations = 4;
  BeltPickHistory h1, h2;
  const std::vector<BeltPickPlan> a = warm_stream(cfg, h1, 0.5), b = warm_stream(cfg, h2, 0.5);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_FALSE(a[0].warm_started);  // the stream's first pick has no history
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].feasible) << i;
    EXPECT_EQ(a[i].approach.intervals_s, b[i].approach.intervals_s) << i;
    EXPECT_EQ(a[i].lift.intervals_s, b[i].lift.intervals_s) << i;
    EXPECT_EQ(a[i].objective_value, b[i].objective_value) << i;
    if (i > 0) {
      EXPECT_TRUE(a[i].warm_started) << i;
    }
  }
}

TEST(BeltPickHistory, KeepsTheLastAnswersOfTheMostRecentStreams) {
  const TaskConfig cfg = belt_task();
  BeltPickHistory h(2, 2);
  BeltPickPlan p;
  p.feasible = true;
  BeltPickRequest r = belt_request(cfg, 0.2);
  for (int i = 0; i < 3; ++i) {
    p.shape.approach.intervals_s = {static_cast<double>(i)};
    r.object.position_m.y() = 0.1 * i;
    h.record("a", r, p);
  }
  EXPECT_EQ(h.size("a"), 2u);  // the oldest went
  r.object.position_m.y() = 0.21;
  const std::vector<BeltPickShape> near = h.nearest("a", r);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0].approach.intervals_s[0], 2.0);  // y = 0.2 is the nearest
  h.record("b", r, p);
  h.record("c", r, p);  // "a" is the least recently used: it goes
  EXPECT_EQ(h.streams(), 2u);
  EXPECT_EQ(h.size("a"), 0u);
  EXPECT_TRUE(h.nearest("a", r).empty());
  p.feasible = false;  // an infeasible answer is not kept
  h.record("b", r, p);
  EXPECT_EQ(h.size("b"), 1u);
}

}  // namespace
