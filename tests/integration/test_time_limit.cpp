// The planner honours a request's time_limit_s in every phase: a baseline that outlasts it ends in
// STATUS_TIMEOUT naming the baseline; the kinematics service's verification is waited for at most
// that long and the reply says which phase ran out of time.

#include <chrono>
#include <csignal>
#include <iostream>

#include "dds/bounded.hpp"
#include "PlanPubSubTypes.h"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST_F(SystemTest, TimeLimitStopsTheBaselineWithATimeoutNamingIt) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  planning::TaskConfig cfg = small_task(81);
  cfg.sampling.dense_step_s = 3e-6;  // a baseline of ~2 million dense samples (tens of ms)
  idl::PlanRequest req = plan_request(cfg, 1e-3);
  auto r = client.call(req, 120s);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_TIMEOUT) << r.reply->header().message();
  EXPECT_TRUE(contains(dds::str(r.reply->header().message()), "reached during the baseline"))
      << r.reply->header().message();
}

TEST_F(SystemTest, TimeLimitBoundsTheWaitForTheVerification) {
  Process& kin = start_kinematics();
  start_planner({"--verify-timeout", "600"});
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(30s));
  // A first plan, verified: the planner has found the kinematics service.
  idl::PlanRequest first = plan_request(small_task(83));
  auto f = client.call(first, 120s);
  ASSERT_TRUE(f.ok()) << f.error.message;
  ASSERT_TRUE(f.reply->verification().performed()) << f.reply->verification().message();
  ::kill(kin.pid(), SIGSTOP);                                // the verification never comes back
  idl::PlanRequest req = plan_request(small_task(82), 0.5);  // below the 1.5 s presence lease
  const auto t0 = std::chrono::steady_clock::now();
  auto r = client.call(req, 120s);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ::kill(kin.pid(), SIGCONT);
  std::cout << "plan with time_limit_s 0.5 and a frozen kinematics service answered in " << s
            << " s\n";
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_FALSE(r.reply->verification().performed());
  EXPECT_EQ(r.reply->verification().status(), idl::STATUS_TIMEOUT);
  EXPECT_TRUE(contains(dds::str(r.reply->verification().message()),
                       "time_limit_s = 0.5 s reached during the verification by the kinematics"))
      << r.reply->verification().message();
  EXPECT_LT(s, 60.0);  // not the 600 s --verify-timeout
}

}  // namespace
}  // namespace delta::testing
