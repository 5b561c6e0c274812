// Belt picks over DDS (PlanRequest.belt, client::Client::plan_pick) with the real planner: the
// tool meets the object at the touch with the belt's velocity (the plan rebuilt from the reply),
// the reply equals the in-process plan, warm-started streams give the same plans for the same
// requests, progress is published, a time limit and a cancel stop the search with a feasible plan,
// and every malformed belt field is refused with its name.

#include <cmath>
#include <limits>
#include <thread>

#include "client/client.hpp"
#include "client/convert.hpp"
#include "planning/belt_pick.hpp"
#include "planning/belt_pick_history.hpp"
#include "planning/pick.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

client::CallOptions patient() {
  client::CallOptions c;
  c.timeout_s = 60;
  c.discovery_timeout_s = 30;
  return c;
}

planning::TaskConfig pick_task() {
  planning::TaskConfig cfg = planning::named_task("standard-cycle");
  cfg.optimizer.population = 8;
  cfg.optimizer.iterations = 4;
  cfg.optimizer.seed = 11;
  return cfg;
}

// The id-th object of a belt at `speed` along +x, seen upstream of the pick area, spread across
// the belt; the tool at rest on the place.
planning::BeltPickRequest belt_object(const planning::TaskConfig& cfg, double speed, int id) {
  planning::BeltPickRequest r;
  r.pick = cfg.pick;
  r.object.id = static_cast<std::uint64_t>(id);
  r.object.position_m = cfg.pick.pick_m + Vec3(-1.3 * speed, 0.015 * (id % 5) - 0.03, 0);
  r.object.stamp_s = 100.0 + id;
  r.object.velocity_m_s = Vec3(speed, 0, 0);
  r.start_m = cfg.pick.place_m;
  r.start_time_s = r.object.stamp_s;
  return r;
}

TEST_F(SystemTest, BeltPickOverDdsMeetsTheObjectAtTheTouch) {
  start_planner();
  client::Client c({domain_, "it-belt", "it-belt", ""});
  const planning::TaskConfig cfg = pick_task();
  for (double speed : {0.2, 0.5}) {
    const planning::BeltPickRequest r = belt_object(cfg, speed, 1);
    const client::PickOutcome out = c.plan_pick(cfg, r, "", patient());
    ASSERT_EQ(out.call, client::CallStatus::ok) << out.error;
    ASSERT_EQ(out.status, "ok") << out.message;
    const planning::BeltPickPlan& p = out.plan;
    EXPECT_TRUE(p.feasible);
    EXPECT_FALSE(p.warm_started);
    EXPECT_EQ(p.object_id, r.object.id);
    // The plan rebuilt from the reply: on the object at the touch, at the belt's velocity.
    const double t1 = p.touch_time_s();
    const CartesianJet touch = p.evaluate(t1);
    EXPECT_LT((touch.p - r.object.at(r.start_time_s + t1)).norm(), 1e-6) << speed;
    EXPECT_LT((touch.pd - r.object.velocity_m_s).norm(), 1e-6) << speed;
    // Within the corridor's tolerance of the object's vertical through the dwell.
    for (double f : {0.0, 0.5, 1.0}) {
      Vec3 d = p.evaluate(t1 + f * p.dwell_s).p - r.object.at(r.start_time_s + t1 + f * p.dwell_s);
      EXPECT_LT(d.norm(), r.pick.tolerances.lateral_m) << speed;
    }
    // The same plan as in-process.
    const planning::BeltPickPlan local = planning::plan_belt_pick(cfg, r);
    EXPECT_EQ(p.approach.intervals_s, local.approach.intervals_s);
    EXPECT_EQ(p.lift.intervals_s, local.lift.intervals_s);
    EXPECT_EQ(p.objective_value, local.objective_value);
    EXPECT_GT(out.latency_ms, 0);
    EXPECT_GT(out.planner_ms, 0);
  }
}

TEST_F(SystemTest, WarmStartedStreamsGiveTheSamePlansAsTheirReplay) {
  start_planner();
  client::Client c({domain_, "it-stream", "it-stream", ""});
  const planning::TaskConfig cfg = pick_task();
  planning::BeltPickHistory replay;
  for (int id = 1; id <= 4; ++id) {
    const planning::BeltPickRequest r = belt_object(cfg, 0.5, id);
    const client::PickOutcome a = c.plan_pick(cfg, r, "line-a", patient());
    const client::PickOutcome b = c.plan_pick(cfg, r, "line-b", patient());
    ASSERT_EQ(a.status, "ok") << a.message << a.error;
    ASSERT_EQ(b.status, "ok") << b.message << b.error;
    planning::BeltPickOptions o;
    o.warm = replay.nearest("line", r);
    const planning::BeltPickPlan local = planning::plan_belt_pick(cfg, r, o);
    replay.record("line", r, local);
    EXPECT_EQ(a.plan.warm_started, id > 1) << id;
    EXPECT_EQ(a.warm_shapes, static_cast<int>(o.warm.size())) << id;
    for (const client::PickOutcome* x : {&a, &b}) {
      EXPECT_EQ(x->plan.approach.intervals_s, local.approach.intervals_s) << id;
      EXPECT_EQ(x->plan.lift.intervals_s, local.lift.intervals_s) << id;
    }
  }
}

TEST_F(SystemTest, TimeLimitStopsABeltPickSearchWithAFeasiblePlan) {
  start_planner();
  PlanClient& client = plan_client();
  planning::TaskConfig cfg = pick_task();
  cfg.optimizer.population = 200;
  cfg.optimizer.iterations = 1000;  // seconds of search without the limit
  idl::PlanRequest req = client::pick_request(cfg, belt_object(cfg, 0.2, 1), "limited");
  req.time_limit_s(0.05);
  auto rep = client.call(req, 60s);
  ASSERT_TRUE(rep.ok()) << rep.error.message;
  EXPECT_EQ(rep.reply->header().status(), idl::STATUS_OK) << rep.reply->header().message();
  EXPECT_TRUE(rep.reply->time_limited());
  EXPECT_TRUE(rep.reply->feasible());
  EXPECT_NE(dds::str(rep.reply->header().message()).find("best feasible plan found so far"),
            std::string::npos);
  EXPECT_TRUE(rep.reply->belt_pick().enabled());
  EXPECT_LT(rep.reply->wall_time_ms(), 5000);
}

TEST_F(SystemTest, CancelStopsABeltPickSearch) {
  start_planner();
  client::Client c({domain_, "it-belt-cancel", "it-belt-cancel", ""});
  planning::TaskConfig cfg = pick_task();
  cfg.optimizer.population = 200;
  cfg.optimizer.iterations = 100000;  // minutes of search
  client::CallOptions call = patient();
  call.cancel_grace_s = 5;
  ASSERT_EQ(c.connect(client::Service::planner, call), client::CallStatus::ok);
  std::thread canceller([token = call.cancel] {
    std::this_thread::sleep_for(300ms);
    token.cancel();
  });
  int progress = 0;
  const client::PickOutcome out =
      c.plan_pick(cfg, belt_object(cfg, 0.2, 1), "cancelled", call,
                  [&](const client::PlanProgress& p) { progress += p.iterations == 200000; });
  canceller.join();
  EXPECT_GT(progress, 0);  // both searches' generations, published as a plan's
  EXPECT_EQ(out.call, client::CallStatus::cancelled) << out.error;
  ASSERT_TRUE(out.replied) << out.error;
  EXPECT_EQ(out.status, "cancelled") << out.message;
  EXPECT_EQ(out.exit_code, 130);
  EXPECT_TRUE(out.plan.feasible);  // the best plan so far, dense-checked
}

TEST_F(SystemTest, MalformedBeltFieldsAreRefusedByName) {
  start_planner();
  PlanClient& client = plan_client();
  const planning::TaskConfig cfg = pick_task();
  idl::PlanRequest good = client::pick_request(cfg, belt_object(cfg, 0.2, 1), "s");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  using Edit = std::function<void(idl::PlanRequest&)>;
  const std::vector<std::tuple<Edit, idl::Status, std::string>> cases = {
      {[&](auto& r) { r.belt().object_position_m().x(nan); }, idl::STATUS_INVALID_ARGUMENT,
       "belt.object_position_m.x: got nan"},
      {[&](auto& r) { r.belt().object_velocity_m_s().z(0.1); }, idl::STATUS_INVALID_ARGUMENT,
       "belt.object_velocity_m_s: got"},
      {[&](auto& r) { r.belt().object_velocity_m_s().y(-inf); }, idl::STATUS_INVALID_ARGUMENT,
       "belt.object_velocity_m_s.y: got -inf"},
      {[&](auto& r) { r.belt().object_velocity_m_s().x(3); }, idl::STATUS_INVALID_ARGUMENT,
       "belt.object_velocity_m_s.x: got 3"},
      {[&](auto& r) { r.belt().object_stamp_s(inf); }, idl::STATUS_INVALID_ARGUMENT,
       "belt.object_stamp_s: got inf"},
      {[&](auto& r) { r.belt().start_time_s(nan); }, idl::STATUS_INVALID_ARGUMENT,
       "belt.start_time_s: got nan"},
      {[&](auto& r) { r.belt().dwell_s(2); }, idl::STATUS_INVALID_ARGUMENT, "belt.dwell_s: got 2"},
      {[&](auto& r) { r.belt().start_m(dds::to_idl(Vec3(0, 0, 0))); }, idl::STATUS_UNREACHABLE,
       "belt.start_m: got"},
      {[&](auto& r) {
         r.task().pick().enabled(false);
         r.task().key_points_m().push_back({});
       },
       idl::STATUS_INVALID_ARGUMENT, ""},
      {[&](auto& r) { r.pareto_points(5); }, idl::STATUS_INVALID_ARGUMENT, "pareto_points: got 5"},
      {[&](auto& r) { r.islands().islands(2); }, idl::STATUS_INVALID_ARGUMENT,
       "islands.islands: got 2"},
      // An object far downstream, out of reach before the robot gets there: no plan, no crash.
      {[&](auto& r) { r.belt().object_position_m().x(0.9); }, idl::STATUS_INFEASIBLE,
       "belt pick approach"},
  };
  for (const auto& [edit, status, text] : cases) {
    idl::PlanRequest r = good;
    edit(r);
    auto rep = client.call(r, 60s);
    ASSERT_TRUE(rep.ok()) << rep.error.message;
    const std::string message = dds::str(rep.reply->header().message());
    EXPECT_EQ(rep.reply->header().status(), status) << message;
    EXPECT_NE(message.find(text), std::string::npos) << message;
    EXPECT_FALSE(rep.reply->belt_pick().enabled()) << message;
  }
  auto ok = client.call(good, 60s);  // and it still plans
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  EXPECT_EQ(ok.reply->header().status(), idl::STATUS_OK) << dds::str(ok.reply->header().message());
  EXPECT_TRUE(ok.reply->belt_pick().enabled());
}

}  // namespace
}  // namespace delta::testing
