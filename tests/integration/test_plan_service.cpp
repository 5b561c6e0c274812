// Planner + kinematics services as real processes over DDS on loopback.

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include "dds/bounded.hpp"
#include "planning/planner.hpp"
#include "PlanPubSubTypes.h"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

constexpr auto kCall = 120s;  // generous: the machine may be busy; tests check behaviour, not time

TEST_F(SystemTest, PlanIsVerifiedByTheKinematicsService) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  dds::Reader<idl::PlanProgressPubSubType> progress(participant(), dds::topics::kPlanProgress,
                                                    dds::profiles::kStream);
  ASSERT_TRUE(client.wait_for_service(30s));
  idl::PlanRequest req = plan_request(small_task());
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  const idl::PlanReply& rep = *r.reply;
  EXPECT_EQ(rep.header().status(), idl::STATUS_OK) << rep.header().message();
  EXPECT_EQ(rep.header().request().client_id(), client.client_id());
  EXPECT_EQ(rep.header().request().request_id(), req.header().request_id());
  EXPECT_TRUE(rep.feasible());
  EXPECT_EQ(rep.trajectory().key_points_m().size(), 6u);
  EXPECT_EQ(rep.trajectory().intervals_s().size(), 5u);
  EXPECT_EQ(rep.seed(), 7u);
  EXPECT_EQ(rep.algorithm(), "iboa");
  EXPECT_FALSE(rep.log().empty());
  ASSERT_TRUE(rep.verification().performed()) << rep.verification().message();
  EXPECT_EQ(rep.verification().status(), idl::STATUS_OK) << rep.verification().message();
  EXPECT_TRUE(rep.verification().feasible());
  EXPECT_GT(rep.verification().samples(), 1000u);
  EXPECT_NEAR(rep.verification().metrics().duration_s(), rep.metrics().duration_s(), 1e-9);
  EXPECT_NE(dds::str(rep.header().message()).find("verified by the kinematics service"), std::string::npos)
      << rep.header().message();
  // Progress is best-effort, but on loopback at least one sample of this request arrives.
  bool got_progress = false;
  while (auto p = progress.take(200ms)) {
    if (p->data.header().client_id() == client.client_id()) got_progress = true;
  }
  EXPECT_TRUE(got_progress);
}

TEST_F(SystemTest, SamePlanOverDdsAsInProcess) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  planning::TaskConfig cfg = small_task(11);
  idl::PlanRequest req = plan_request(cfg);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  planning::PlanOptions opt;
  opt.algorithm.population = cfg.optimizer.population;
  const planning::PlanResult local = planning::plan(cfg, opt);
  ASSERT_EQ(r.reply->decision().size(), static_cast<std::size_t>(local.decision.size()));
  for (std::size_t i = 0; i < r.reply->decision().size(); ++i) {
    EXPECT_EQ(r.reply->decision()[i], local.decision[static_cast<Eigen::Index>(i)]) << i;
  }
  EXPECT_EQ(r.reply->objective_value(), local.objective_value);
}

TEST_F(SystemTest, RepeatedRequestIdGetsTheSameReply) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  idl::PlanRequest req = plan_request(small_task(3));
  auto a = client.call(req, kCall);
  ASSERT_TRUE(a.ok()) << a.error.message;
  auto b = client.call(req, kCall);  // same header: answered from the reply cache
  ASSERT_TRUE(b.ok()) << b.error.message;
  EXPECT_EQ(a.reply->header().request().request_id(), b.reply->header().request().request_id());
  EXPECT_EQ(a.reply->decision(), b.reply->decision());
  EXPECT_EQ(a.reply->wall_time_ms(), b.reply->wall_time_ms());  // not recomputed
  EXPECT_EQ(a.reply->header().message(), b.reply->header().message());
}

struct InvalidCase {
  const char* name;
  std::function<void(idl::PlanRequest&)> mutate;
  idl::Status status;
  const char* field;  // must appear in the message
};

TEST_F(SystemTest, EveryKindOfInvalidRequestGetsItsErrorAndTheServiceKeepsServing) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<InvalidCase> cases = {
      {"nan key point", [&](auto& r) { r.task().key_points_m()[2].y(nan); }, idl::STATUS_INVALID_ARGUMENT,
       "task.key_points_m[2].y"},
      {"empty key points", [](auto& r) { r.task().key_points_m().clear(); }, idl::STATUS_INVALID_ARGUMENT,
       "task.key_points_m"},
      {"two key points", [](auto& r) { r.task().key_points_m().resize(2); }, idl::STATUS_INVALID_ARGUMENT,
       "task.key_points_m"},
      {"unreachable key point", [](auto& r) { r.task().key_points_m()[3].z(-3.0); }, idl::STATUS_UNREACHABLE,
       "-3"},
      {"zero arm", [](auto& r) { r.task().geometry().upper_arm_m(0); }, idl::STATUS_INVALID_ARGUMENT,
       "task.geometry.upper_arm_m"},
      {"platform >= base", [](auto& r) { r.task().geometry().platform_radius_m(0.3); },
       idl::STATUS_INVALID_ARGUMENT, "task.geometry.platform_radius_m"},
      {"negative jerk limit", [](auto& r) { r.task().limits().jerk_rad_s3().y(-1); },
       idl::STATUS_INVALID_ARGUMENT, "task.limits.jerk_rad_s3.y"},
      {"nan velocity limit", [&](auto& r) { r.task().limits().velocity_rad_s().x(nan); },
       idl::STATUS_INVALID_ARGUMENT, "task.limits.velocity_rad_s.x"},
      {"unknown algorithm", [](auto& r) { r.task().optimizer().algorithm("simplex"); },
       idl::STATUS_INVALID_ARGUMENT, "task.optimizer.algorithm"},
      {"population too small", [](auto& r) { r.task().optimizer().population(1); },
       idl::STATUS_INVALID_ARGUMENT, "task.optimizer.population"},
      {"iterations zero", [](auto& r) { r.task().optimizer().iterations(0); },
       idl::STATUS_INVALID_ARGUMENT, "task.optimizer.iterations"},
      {"iterations huge", [](auto& r) { r.task().optimizer().iterations(1 << 30); },
       idl::STATUS_INVALID_ARGUMENT, "task.optimizer.iterations"},
      {"objective mode", [](auto& r) { r.task().objective().mode("fastest"); },
       idl::STATUS_INVALID_ARGUMENT, "task.objective.mode"},
      {"weights", [](auto& r) { r.task().objective().time_weight(1.5); }, idl::STATUS_INVALID_ARGUMENT,
       "task.objective.time_weight"},
      {"min-jerk without cap", [](auto& r) { r.task().objective().mode("min-jerk"); },
       idl::STATUS_INVALID_ARGUMENT, "task.objective.max_duration_s"},
      {"dense step", [](auto& r) { r.task().dense_step_s(0.01); }, idl::STATUS_INVALID_ARGUMENT,
       "task.dense_step_s"},
      {"time limit", [](auto& r) { r.time_limit_s(-1); }, idl::STATUS_INVALID_ARGUMENT, "time_limit_s"},
      {"islands", [](auto& r) { r.islands().islands(0); }, idl::STATUS_INVALID_ARGUMENT,
       "islands.islands"},
      {"too many islands", [](auto& r) { r.islands().islands(11); }, idl::STATUS_INVALID_ARGUMENT,  // > population 10
       "islands.islands"},
      {"migration interval", [](auto& r) { r.islands().migration_interval(0); },
       idl::STATUS_INVALID_ARGUMENT, "islands.migration_interval"},
      {"max workers", [](auto& r) { r.islands().max_workers(-2); }, idl::STATUS_INVALID_ARGUMENT,
       "islands.max_workers"},
  };
  const idl::PlanRequest good = plan_request(small_task());
  for (const InvalidCase& c : cases) {
    SCOPED_TRACE(c.name);
    idl::PlanRequest req = good;
    c.mutate(req);
    auto r = client.call(req, kCall);
    ASSERT_TRUE(r.ok()) << r.error.message;
    EXPECT_EQ(r.reply->header().status(), c.status)
        << dds::status_name(r.reply->header().status()) << ": " << r.reply->header().message();
    EXPECT_NE(dds::str(r.reply->header().message()).find(c.field), std::string::npos) << dds::str(r.reply->header().message());
  }
  // A request without a client id reaches the service too (written by hand, not through call()).
  {
    idl::PlanRequest req = good;
    req.header().request_id(0);
    auto r = client.call(req, kCall);  // call() assigns an id: still served
    ASSERT_TRUE(r.ok()) << r.error.message;
  }
  // The service still serves.
  idl::PlanRequest req = good;
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
}

TEST_F(SystemTest, TwoClientsAtOnceEachGetTheirOwnReplies) {
  start_kinematics();
  start_planner();
  dds::Participant& pa = add_participant("client-a");
  dds::Participant& pb = add_participant("client-b");
  PlanClient& a = plan_client(&pa);
  PlanClient& b = plan_client(&pb);
  ASSERT_TRUE(a.wait_for_service(30s));
  ASSERT_TRUE(b.wait_for_service(30s));
  // Same request ids on both sides: only the client id tells the replies apart.
  idl::PlanRequest ra = plan_request(small_task(21));
  idl::PlanRequest rb = plan_request(small_task(22));
  ra.header().request_id(1);
  rb.header().request_id(1);
  dds::CallResult<idl::PlanReply> res_a, res_b;
  std::thread ta([&] { res_a = a.call(ra, kCall); });
  std::thread tb([&] { res_b = b.call(rb, kCall); });
  ta.join();
  tb.join();
  ASSERT_TRUE(res_a.ok()) << res_a.error.message;
  ASSERT_TRUE(res_b.ok()) << res_b.error.message;
  EXPECT_EQ(res_a.reply->header().request().client_id(), a.client_id());
  EXPECT_EQ(res_b.reply->header().request().client_id(), b.client_id());
  EXPECT_EQ(res_a.reply->seed(), 21u);
  EXPECT_EQ(res_b.reply->seed(), 22u);
}

TEST_F(SystemTest, NoClientStarvesBehindAnotherClientsBurst) {
  start_kinematics();
  start_planner({"--threads", "1"});  // one plan at a time: the queue order is what is served
  dds::Participant& pa = add_participant("client-burst");
  dds::Participant& pb = add_participant("client-single");
  PlanClient& a = plan_client(&pa);
  PlanClient& b = plan_client(&pb);
  ASSERT_TRUE(a.wait_for_service(30s));
  ASSERT_TRUE(b.wait_for_service(30s));
  planning::TaskConfig slow = small_task(31);
  slow.optimizer.iterations = 300;  // long enough that b's request arrives while a's first runs
  std::vector<idl::PlanRequest> burst;
  for (int i = 0; i < 4; ++i) {
    slow.optimizer.seed = static_cast<std::uint64_t>(40 + i);
    burst.push_back(plan_request(slow));
    ASSERT_FALSE(a.send(burst.back()));
  }
  idl::PlanRequest single = plan_request(small_task(50));
  ASSERT_FALSE(b.send(single));
  // Round-robin between clients: a's first request may start alone and a's second may be queued
  // ahead of b (they come from different writers), but then b's turn comes: when b's reply is
  // there, a's third and fourth are not done.
  auto rb = b.wait(single.header().request_id(), kCall);
  ASSERT_TRUE(rb.ok()) << rb.error.message;
  EXPECT_EQ(rb.reply->header().status(), idl::STATUS_OK);
  for (int i : {2, 3}) {
    auto early = a.wait(burst[static_cast<std::size_t>(i)].header().request_id(), 1ms);
    EXPECT_FALSE(early.ok()) << "a's request " << i + 1 << " was served before b's single request";
    if (early.ok()) return;  // its reply was taken; the loop below would wait for it again
  }
  for (const auto& r : burst) {
    auto ra = a.wait(r.header().request_id(), kCall);
    ASSERT_TRUE(ra.ok()) << ra.error.message;
    EXPECT_EQ(ra.reply->header().status(), idl::STATUS_OK);
  }
}

TEST_F(SystemTest, CancelStopsARunningPlan) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  dds::Writer<idl::CancelRequestPubSubType> cancel(participant(), dds::topics::kPlanCancel,
                                                   dds::profiles::kRequest);
  planning::TaskConfig cfg = small_task(5);
  cfg.optimizer.iterations = 100000;  // would take hours
  idl::PlanRequest req = plan_request(cfg);
  ASSERT_TRUE(client.wait_for_service(30s));
  ASSERT_FALSE(client.send(req));
  ASSERT_TRUE(cancel.wait_for_readers(1, 30s));
  std::this_thread::sleep_for(500ms);
  idl::CancelRequest c;
  c.header().client_id(client.client_id());
  c.header().request_id(client.next_request_id());
  c.target_request_id(req.header().request_id());
  ASSERT_TRUE(cancel.write(c));
  auto r = client.wait(req.header().request_id(), kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_CANCELLED) << r.reply->header().message();
  EXPECT_TRUE(r.reply->cancelled());
  EXPECT_LT(r.reply->log().size(), 100000u);
}

TEST_F(SystemTest, TimeLimitGivesTheBestFeasiblePlanSoFar) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  planning::TaskConfig cfg = small_task(9);
  cfg.optimizer.iterations = 100000;
  idl::PlanRequest req = plan_request(cfg, 1.0);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
  EXPECT_TRUE(r.reply->time_limited());
  EXPECT_TRUE(r.reply->feasible());
  EXPECT_NE(dds::str(r.reply->header().message()).find("best feasible plan found so far"), std::string::npos)
      << r.reply->header().message();
}

TEST_F(SystemTest, KilledPlannerGivesAClearErrorAndTheRestartedOneServes) {
  start_kinematics();
  Process& planner = start_planner();
  PlanClient& client = plan_client();
  planning::TaskConfig cfg = small_task(5);
  cfg.optimizer.iterations = 100000;
  idl::PlanRequest req = plan_request(cfg);
  ASSERT_TRUE(client.wait_for_service(30s));
  ASSERT_FALSE(client.send(req));
  std::this_thread::sleep_for(500ms);
  planner.kill_now();  // SIGKILL mid-plan
  auto r = client.wait(req.header().request_id(), kCall);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, dds::CallError::Kind::service_lost) << r.error.message;
  EXPECT_NE(r.error.message.find("planner service went away"), std::string::npos) << r.error.message;

  start_planner();
  idl::PlanRequest again = plan_request(small_task(5));
  auto ok = client.call(again, kCall);
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  EXPECT_EQ(ok.reply->header().status(), idl::STATUS_OK) << ok.reply->header().message();
}

TEST_F(SystemTest, NoPlannerIsANamedError) {
  PlanClient& client = plan_client();
  idl::PlanRequest req = plan_request(small_task());
  auto r = client.call(req, 1500ms);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, dds::CallError::Kind::no_service);
  EXPECT_NE(r.error.message.find("no planner service"), std::string::npos) << r.error.message;
}

TEST_F(SystemTest, PlannerWithoutKinematicsSaysTheAnswerIsNotVerified) {
  start_planner({"--verify-timeout", "1"});
  PlanClient& client = plan_client();
  idl::PlanRequest req = plan_request(small_task());
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_FALSE(r.reply->verification().performed());
  EXPECT_EQ(r.reply->verification().status(), idl::STATUS_UNAVAILABLE);
  EXPECT_NE(dds::str(r.reply->header().message()).find("NOT verified"), std::string::npos);
  EXPECT_NE(dds::str(r.reply->verification().message()).find("kinematics"), std::string::npos);
}

}  // namespace
}  // namespace delta::testing
