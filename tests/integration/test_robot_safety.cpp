// The robot is safe whatever it is sent (executor and simrobot as processes over DDS): the
// executor checks every plan against min(request, robot) limits and the robot's geometry from its
// own robot config; the drive follows only the executor it is bound to and reports anything else
// as a fault; a retried ExecuteRequest never moves the robot twice.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <thread>

#include "dds/bounded.hpp"
#include "dds/exec_convert.hpp"
#include "ExecutionPubSubTypes.h"
#include "sim_fixtures.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class RobotSafetyTest : public SystemTest {
 protected:
  void TearDown() override {
    client_.reset();
    SystemTest::TearDown();
  }
  ExecClient& client() {
    if (!client_)
      client_ = std::make_unique<ExecClient>(participant(), "executor", dds::topics::kExecRequest,
                                             dds::topics::kExecStatus, test_client_options(),
                                             dds::make_client_id("it-safety"));
    return *client_;
  }
  /// Sends (keeping a preset request id) and collects every status up to the final one.
  std::vector<idl::ExecutionStatus> run(idl::ExecuteRequest& req,
                                        std::chrono::milliseconds timeout) {
    std::vector<idl::ExecutionStatus> out;
    ExecClient& c = client();
    if (!c.wait_for_service(10s)) return out;
    if (c.send(req)) return out;
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto r = c.wait(req.header().request_id(), 1s);
      if (!r.ok()) continue;
      out.push_back(*r.reply);
      if (exec::is_final(r.reply->state())) break;
    }
    return out;
  }
  std::unique_ptr<ExecClient> client_;
};

TEST_F(RobotSafetyTest, EditedLimitsAndGeometryAreCheckedAgainstTheRobot) {
  start(DELTA_SIMROBOT_EXE);
  start(DELTA_EXECUTOR_EXE);
  // A plan.yaml edited to 1e5 deg/s, 1e7 deg/s^2, 1e10 deg/s^3 with a 0.15 s motion: it meets its
  // own limits, not the robot's (Table 6).
  sim::ExecutionPlan fast = sim::test::door_plan(0.15);
  fast.limits.velocity_rad_s.setConstant(deg2rad(1e5));
  fast.limits.acceleration_rad_s2.setConstant(deg2rad(1e7));
  fast.limits.jerk_rad_s3.setConstant(deg2rad(1e10));
  idl::ExecuteRequest req = exec::make_request(fast, 1.0);
  auto st = run(req, 30s);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().state(), idl::EXECUTION_REFUSED) << st.back().header().message();
  EXPECT_EQ(st.back().header().status(), idl::STATUS_LIMITS_VIOLATED)
      << st.back().header().message();
  EXPECT_TRUE(contains(dds::str(st.back().header().message()), "min(request, robot)"))
      << st.back().header().message();
  // A plan for a longer-armed robot (L1 = 0.7, L2 = 1.2 m).
  sim::ExecutionPlan other = sim::test::door_plan(3.0);
  other.geometry = DeltaGeometry(0.2, 0.05, 0.7, 1.2);
  idl::ExecuteRequest req2 = exec::make_request(other, 1.0);
  st = run(req2, 30s);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().state(), idl::EXECUTION_REFUSED);
  EXPECT_EQ(st.back().header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(dds::str(st.back().header().message()), "geometry.upper_arm_m = 0.7"))
      << st.back().header().message();
}

TEST_F(RobotSafetyTest, SetpointInjectorNeitherMovesTheRobotNorPassesUnnoticed) {
  start(DELTA_SIMROBOT_EXE);
  start(DELTA_EXECUTOR_EXE);
  dds::Participant& rogue = add_participant("injector");
  dds::Writer<idl::JointSetpointPubSubType> inject(rogue, dds::topics::kExecSetpoint,
                                                   dds::profiles::kStream);
  dds::Reader<idl::JointStatePubSubType> states(participant(), dds::topics::kExecState,
                                                dds::profiles::kStream);
  ASSERT_TRUE(inject.wait_for_readers(1, 10s));
  auto burst = [&](const std::string& id, int n) {
    idl::JointSetpoint sp;
    sp.execution_id(id);
    sp.period_s(1e-3);
    for (int k = 0; k < n; ++k) {
      const double q = deg2rad(k % 2 ? 172.0 : -172.0);
      sp.seq(static_cast<std::uint64_t>(k));
      sp.q_rad(dds::to_idl(Vec3(q, q, q)));
      sp.qd_rad_s(dds::to_idl(Vec3(Vec3::Constant(deg2rad(22000.0)))));
      inject.write(sp);
      std::this_thread::sleep_for(1ms);
    }
  };
  // Idle robot: the injected setpoints are refused, reported, and the robot stays put.
  burst("rogue/1", 200);
  double worst = 0;
  std::string fault;
  const auto end = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < end) {
    auto s = states.take(100ms);
    if (!s) continue;
    worst = std::max(worst, dds::from_idl(s->data.q_rad()).cwiseAbs().maxCoeff());
    if (s->data.fault().size() > 0) fault = s->data.fault().to_string();
    if (!fault.empty() && std::chrono::steady_clock::now() > end - 2s) break;
  }
  EXPECT_LT(rad2deg(worst), 90.0);  // home is 43 deg; the injector asked for +-172 deg
  EXPECT_TRUE(contains(fault, "follows only executor 'executor'")) << fault;
  // During another client's execution: it does not end "done (ok)".
  idl::ExecuteRequest req = exec::make_request(sim::test::door_plan(3.0), 1.0);
  std::thread attacker([&] {
    std::this_thread::sleep_for(1500ms);
    burst("rogue/2", 100);
  });
  const auto st = run(req, 60s);
  attacker.join();
  ASSERT_FALSE(st.empty());
  const idl::ExecutionStatus& fin = st.back();
  EXPECT_EQ(fin.state(), idl::EXECUTION_FAILED) << fin.header().message();
  EXPECT_TRUE(contains(dds::str(fin.header().message()), "drive fault")) << dds::str(fin.header().message());
  EXPECT_TRUE(contains(dds::str(fin.header().message()), "follows only executor")) << dds::str(fin.header().message());
}

TEST_F(RobotSafetyTest, OversizedRequestIsDroppedBeforeItIsAllocated) {
  start(DELTA_SIMROBOT_EXE);
  Process& executor = start(DELTA_EXECUTOR_EXE);
  ExecClient& c = client();
  ASSERT_TRUE(c.wait_for_service(10s));
  std::this_thread::sleep_for(500ms);
  const long idle_kb = status_kb(executor.pid(), "VmRSS");
  ASSERT_GT(idle_kb, 0);
  {
    // 4 million samples (512 MB of payload) in one ExecuteRequest.
    idl::ExecuteRequest huge = exec::make_request(sim::test::door_plan(3.0), 1.0);
    huge.samples().resize(4'000'000);
    ASSERT_FALSE(c.send(huge));
    std::this_thread::sleep_for(3s);
  }
  // The executor keeps serving, and never held the sample.
  idl::ExecuteRequest ok = exec::make_request(sim::test::door_plan(3.0), 0.3);
  const auto st = run(ok, 60s);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().state(), idl::EXECUTION_DONE) << st.back().header().message();
  const long peak_kb = status_kb(executor.pid(), "VmHWM");
  std::cout << "executor RSS idle " << idle_kb << " kB, peak " << peak_kb << " kB\n";
  EXPECT_LT(peak_kb, 2 * idle_kb) << "idle " << idle_kb << " kB";
}

TEST_F(RobotSafetyTest, RetriedRequestNeverMovesTheRobotTwice) {
  start(DELTA_SIMROBOT_EXE);
  start(DELTA_EXECUTOR_EXE);
  idl::ExecuteRequest req = exec::make_request(sim::test::door_plan(3.0), 0.3);
  req.header().request_id(1000000);
  const auto first = run(req, 60s);
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(first.back().state(), idl::EXECUTION_DONE) << first.back().header().message();
  // Many other requests of this client afterwards (refused at once: no key points), more than a
  // reply cache keeps; then the retry of the first.
  for (int i = 0; i < 300; ++i) {
    idl::ExecuteRequest bad;
    bad.header().request_id(static_cast<std::uint64_t>(i + 1));
    ASSERT_FALSE(client().send(bad));
    auto r = client().wait(static_cast<std::uint64_t>(i + 1), 10s);
    ASSERT_TRUE(r.ok()) << i;
  }
  req.header().request_id(1000000);
  const auto again = run(req, 60s);
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(again.size(), 1u) << "a retry produced " << again.size() << " statuses: it moved again";
  EXPECT_EQ(again.back().state(), idl::EXECUTION_DONE);
  EXPECT_TRUE(contains(dds::str(again.back().header().message()), "did not move again"))
      << again.back().header().message();
  EXPECT_EQ(again.back().setpoints_sent(), first.back().setpoints_sent());
}

}  // namespace
}  // namespace delta::testing
