// Planner fairness: two heavy plans running on the planner's threads do not starve a cheap one
// (the light lane, services/planner/lanes.hpp), nor does either heavy plan starve the other.

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <tuple>

#include "PlanPubSubTypes.h"
#include "lanes.hpp"
#include "planning/admission.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

/// Occurrences of `part` in a file.
int count_in_file(const std::string& path, const std::string& part) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  int n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST_F(SystemTest, PlannerLanesPutCheapAndInvalidRequestsInTheLightLane) {
  const planning::TaskConfig cheap = small_task();
  EXPECT_EQ(planner_service::lane_of(plan_request(cheap)), planner_service::kLightLane);
  planning::TaskConfig heavy = cheap;
  heavy.optimizer.population = 50;
  heavy.optimizer.iterations = 5000;
  EXPECT_GT(planning::admission::search_samples(heavy), planner_service::kLightSearchSamples);
  EXPECT_EQ(planner_service::lane_of(plan_request(heavy)), planner_service::kHeavyLane);
  // A Pareto front of a cheap task is N plans.
  idl::PlanRequest front = plan_request(
      planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml"));
  front.pareto_points(100);
  EXPECT_EQ(planner_service::lane_of(front), planner_service::kHeavyLane);
  idl::PlanRequest invalid = plan_request(heavy);
  invalid.task().optimizer().population(-1);
  EXPECT_EQ(planner_service::lane_of(invalid), planner_service::kLightLane);
}

TEST_F(SystemTest, OnlyWarmStreamPicksAreServedOnTheReceivingThread) {
  using planner_service::served_inline;
  idl::PlanRequest pick = plan_request(small_task());
  pick.belt().enabled(true);
  pick.belt().stream_id("belt-1");
  pick.task().optimizer().population(8);
  pick.task().optimizer().iterations(4);
  EXPECT_TRUE(served_inline(pick, true));
  EXPECT_FALSE(served_inline(pick, false));  // the stream's first pick: a cold search
  idl::PlanRequest r = pick;
  r.belt().enabled(false);
  EXPECT_FALSE(served_inline(r, true));
  r = pick;
  r.task().optimizer().population(50);
  r.task().optimizer().iterations(50);
  EXPECT_FALSE(served_inline(r, true));
  r.task().optimizer().population(planner_service::kInlinePickEvaluations);
  r.task().optimizer().iterations(1);
  EXPECT_FALSE(served_inline(r, true));
  for (int bad : {-1, 0}) {
    r = pick;
    r.task().optimizer().population(bad);
    EXPECT_FALSE(served_inline(r, true)) << bad;
    r = pick;
    r.task().optimizer().iterations(bad);
    EXPECT_FALSE(served_inline(r, true)) << bad;
  }
  r = pick;
  r.pareto_points(2);
  EXPECT_FALSE(served_inline(r, true));
  r = pick;
  r.islands().islands(2);
  EXPECT_FALSE(served_inline(r, true));
}

TEST_F(SystemTest, CheapPlanIsAnsweredWhileTwoHeavyOnesRun) {
  start_kinematics();
  Process& planner = start_planner();  // 2 heavy threads + 1 light (the defaults)
  dds::Participant& pa = add_participant("client-heavy-a");
  dds::Participant& pb = add_participant("client-heavy-b");
  PlanClient& a = plan_client(&pa);
  PlanClient& b = plan_client(&pb);
  PlanClient& c = plan_client();
  ASSERT_TRUE(a.wait_for_service(30s));
  ASSERT_TRUE(b.wait_for_service(30s));
  ASSERT_TRUE(c.wait_for_service(30s));
  // A cancel must come from the participant its client id is bound to.
  dds::Writer<idl::CancelRequestPubSubType> cancel_a(pa, dds::topics::kPlanCancel,
                                                     dds::profiles::kRequest);
  dds::Writer<idl::CancelRequestPubSubType> cancel_b(pb, dds::topics::kPlanCancel,
                                                     dds::profiles::kRequest);
  ASSERT_TRUE(cancel_a.wait_for_readers(1, 30s));
  ASSERT_TRUE(cancel_b.wait_for_readers(1, 30s));

  planning::TaskConfig heavy = small_task(61);
  heavy.optimizer.population = 50;
  heavy.optimizer.iterations = 100000;  // minutes: both stay busy until cancelled
  idl::PlanRequest ha = plan_request(heavy);
  heavy.optimizer.seed = 62;
  idl::PlanRequest hb = plan_request(heavy);
  ASSERT_FALSE(a.send(ha));
  ASSERT_FALSE(b.send(hb));
  // Both heavy plans are running (the planner logs "planning:" as each starts).
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (count_in_file(planner.log_path(), " planning: ") < 2 &&
         std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(50ms);
  ASSERT_EQ(count_in_file(planner.log_path(), " planning: "), 2);
  std::this_thread::sleep_for(300ms);

  idl::PlanRequest cheap = plan_request(small_task(63));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_FALSE(c.send(cheap));
  auto rc = c.wait(cheap.header().request_id(), 60s);
  const double latency_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "cheap plan (population 10, 5 iterations) answered in " << latency_s
            << " s while two heavy plans run (target: within 1 s)\n";
  ASSERT_TRUE(rc.ok()) << rc.error.message;
  EXPECT_EQ(rc.reply->header().status(), idl::STATUS_OK) << rc.reply->header().message();
  // Neither heavy plan has finished: the cheap one did not wait for a free heavy thread.
  EXPECT_FALSE(a.wait(ha.header().request_id(), 1ms).ok());
  EXPECT_FALSE(b.wait(hb.header().request_id(), 1ms).ok());

  // Cancelled, both heavy plans answer (each was running, not starved by the other).
  for (auto [client, req, w] : {std::tuple{&a, &ha, &cancel_a}, std::tuple{&b, &hb, &cancel_b}}) {
    idl::CancelRequest cr;
    cr.header().client_id(client->client_id());
    cr.header().request_id(client->next_request_id());
    cr.target_request_id(req->header().request_id());
    ASSERT_TRUE(w->write(cr));
  }
  for (auto [client, req] : {std::pair{&a, &ha}, std::pair{&b, &hb}}) {
    auto r = client->wait(req->header().request_id(), 120s);
    ASSERT_TRUE(r.ok()) << r.error.message;
    EXPECT_EQ(r.reply->header().status(), idl::STATUS_CANCELLED) << r.reply->header().message();
    EXPECT_GT(r.reply->log().size(), 0u);
  }
}

}  // namespace
}  // namespace delta::testing
