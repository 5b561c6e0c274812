// Belt picks chained on the real executor and simulated robot over DDS (docs/executor.md,
// "Chains", "Tracking error"): three picks back to back (continuous at every joint, no approach,
// settle or residual window between them, the tracking error of every pick window within the
// targets), a plan that does not start where the previous ends is refused naming the amount, and
// a stop in the middle of a chain brings the robot to rest while the queued pick ends STOPPED.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ExecutionPubSubTypes.h"
#include "belt_fixtures.hpp"
#include "dds/bounded.hpp"
#include "dds/exec_convert.hpp"
#include "stop_checks.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class ChainTest : public SystemTest {
 protected:
  void SetUp() override {
    SystemTest::SetUp();
    start(DELTA_SIMROBOT_EXE);
    start(DELTA_EXECUTOR_EXE);
    client_ = std::make_unique<ExecClient>(participant(), "executor", dds::topics::kExecRequest,
                                           dds::topics::kExecStatus, test_client_options(),
                                           dds::make_client_id("it-chain"));
    ASSERT_TRUE(client_->wait_for_service(30s));
  }
  void TearDown() override {
    client_.reset();
    stops_.reset();
    SystemTest::TearDown();
  }

  /// Sends a pick of chain "c1".
  idl::ExecuteRequest send(const planning::BeltPickPlan& pick, double time_scale,
                           const std::string& label) {
    idl::ExecuteRequest r = exec::make_request(test::belt_execution_plan(pick), time_scale, 1000.0,
                                               0.5, label, true, "c1");
    EXPECT_FALSE(client_->send(r));
    return r;
  }
  /// Statuses of a request until `until` holds for one, or the final one, or 120 s.
  idl::ExecutionStatus wait_for(const idl::ExecuteRequest& r,
                                const std::function<bool(const idl::ExecutionStatus&)>& until) {
    idl::ExecutionStatus last;
    const auto end = std::chrono::steady_clock::now() + 120s;
    while (std::chrono::steady_clock::now() < end) {
      auto got = client_->wait(r.header().request_id(), 1s);
      if (!got.ok()) continue;
      last = *got.reply;
      if (until(last) || exec::is_final(last.state())) return last;
    }
    ADD_FAILURE() << "no final status for request " << r.header().request_id();
    return last;
  }
  idl::ExecutionStatus final_of(const idl::ExecuteRequest& r) {
    return wait_for(r, [](const idl::ExecutionStatus&) { return false; });
  }
  /// Sends the picks one after the other, each once the previous one is accepted (queued).
  std::vector<idl::ExecuteRequest> send_chain(const std::vector<planning::BeltPickPlan>& picks,
                                              double time_scale) {
    std::vector<idl::ExecuteRequest> out;
    for (std::size_t i = 0; i < picks.size(); ++i) {
      out.push_back(send(picks[i], time_scale, "pick " + std::to_string(i + 1)));
      const idl::ExecutionStatus st = wait_for(out.back(), [](const idl::ExecutionStatus& s) {
        return s.state() == idl::EXECUTION_ACCEPTED;
      });
      EXPECT_EQ(st.state(), idl::EXECUTION_ACCEPTED) << st.header().message();
    }
    return out;
  }
  void stop_all() {
    stops_ = std::make_unique<dds::Writer<idl::StopRequestPubSubType>>(
        participant(), dds::topics::kExecStop, dds::profiles::kRequest);
    ASSERT_TRUE(stops_->wait_for_readers(1, 10s));
    idl::StopRequest stop;
    stop.header().client_id(client_->client_id());
    stop.header().request_id(1000);
    stop.target_request_id(0);
    ASSERT_TRUE(stops_->write(stop));
  }

  std::unique_ptr<ExecClient> client_;
  std::unique_ptr<dds::Writer<idl::StopRequestPubSubType>> stops_;
};

// q_cmd one tick apart moves within what the limits allow in that tick (2 ticks: the trace pairs
// the state of setpoint k with command k + 1).
void expect_continuous(const sim::ExecutionRow& a, const sim::ExecutionRow& b,
                       const planning::JointLimits& l) {
  for (int j = 0; j < 3; ++j)
    EXPECT_LE(std::abs(b.q_cmd_rad[j] - a.q_cmd_rad[j]), 3e-3 * l.velocity_rad_s[j]) << j;
}

void expect_chain(const std::vector<idl::ExecutionStatus>& fin, double speed, double max_m) {
  const planning::JointLimits l = test::belt_task().limits;
  for (std::size_t i = 0; i < fin.size(); ++i) {
    const bool last = i + 1 == fin.size();
    ASSERT_EQ(fin[i].state(), idl::EXECUTION_DONE) << i << ": " << fin[i].header().message();
    EXPECT_EQ(fin[i].chain_continued(), !last) << fin[i].header().message();
    const auto rows = exec::rows_from_trace(fin[i].trace());
    ASSERT_GT(rows.size(), 1000u);
    EXPECT_EQ(rows.back().phase, last ? sim::Phase::residual : sim::Phase::motion);
    if (i > 0) {
      // No approach, no settle: only the motion's ticks after its first sample.
      const double T = fin[i].duration_s();
      EXPECT_EQ(fin[i].setpoints_sent(),
                static_cast<unsigned long long>(std::ceil(T / 1e-3 - 1e-9)) + (last ? 500u : 0u));
      EXPECT_LT(rows.front().t_s, 0.01) << "the motion from its start (a lost state may miss a row)";
      expect_continuous(exec::rows_from_trace(fin[i - 1].trace()).back(), rows.front(), l);
    }
    EXPECT_GE(fin[i].tracking_samples(), 40u) << "a 50 ms dwell at 1 kHz, best effort";
    EXPECT_LE(fin[i].tracking_error_max_m(), max_m) << "pick " << i + 1;
    std::printf(
        "over DDS, belt %.1f m/s, pick %zu: %llu tracking samples, p50 %.4f mm, max %.4f mm\n",
        speed, i + 1, static_cast<unsigned long long>(fin[i].tracking_samples()),
        1e3 * fin[i].tracking_error_p50_m(), 1e3 * fin[i].tracking_error_max_m());
  }
}

TEST_F(ChainTest, ThreePicksRunBackToBackWithinTheTrackingTarget) {
  const auto picks = test::belt_chain(0.5, 3);
  const auto reqs = send_chain(picks, 0.5);
  std::vector<idl::ExecutionStatus> fin;
  for (const auto& r : reqs) fin.push_back(final_of(r));
  expect_chain(fin, 0.5, 1.5e-3);
}

TEST_F(ChainTest, PicksAtTheSlowBeltTrackWithinOneMillimetre) {
  const auto picks = test::belt_chain(0.2, 2);
  const auto reqs = send_chain(picks, 0.5);
  std::vector<idl::ExecutionStatus> fin;
  for (const auto& r : reqs) fin.push_back(final_of(r));
  expect_chain(fin, 0.2, 1.0e-3);
}

TEST_F(ChainTest, PlanThatDoesNotStartWhereThePreviousEndsIsRefusedNamingTheAmount) {
  const auto picks = test::belt_chain(0.2, 1);
  const idl::ExecuteRequest first = send_chain(picks, 1.0).front();
  const planning::TaskConfig cfg = test::belt_task();
  planning::BeltPickRequest r = test::belt_request(cfg, 0.2, picks[0].duration_s(), 7);
  r.start_m += Vec3(0, 0.0032, 0);
  const idl::ExecuteRequest off = send(planning::plan_belt_pick(cfg, r), 1.0, "off");
  const idl::ExecutionStatus st = final_of(off);
  EXPECT_EQ(st.state(), idl::EXECUTION_REFUSED);
  EXPECT_EQ(st.header().status(), idl::STATUS_INVALID_ARGUMENT);
  const std::string msg = dds::str(st.header().message());
  EXPECT_TRUE(contains(msg, "chain 'c1': plan starts 3.2 mm / ")) << msg;
  EXPECT_TRUE(contains(msg, "rad (joint ")) << msg;
  EXPECT_EQ(final_of(first).state(), idl::EXECUTION_DONE) << "the running one is not affected";
}

TEST_F(ChainTest, StopInTheMiddleOfAChainRestsTheRobotAndEndsTheQueuedStopped) {
  auto picks = test::belt_chain(0.5, 6);
  const planning::BeltPickPlan sixth = picks.back();
  picks.pop_back();
  const auto reqs = send_chain(picks, 2.0);  // slowed: the stop comes in the second pick
  // One running, four queued: a sixth is refused, naming the bound.
  const idl::ExecutionStatus full = final_of(send(sixth, 2.0, "sixth"));
  EXPECT_EQ(full.state(), idl::EXECUTION_REFUSED);
  EXPECT_EQ(full.header().status(), idl::STATUS_BUSY);
  EXPECT_TRUE(contains(dds::str(full.header().message()), "4 executions queued already (at most 4)"))
      << full.header().message();
  const idl::ExecutionStatus first = final_of(reqs[0]);
  EXPECT_EQ(first.state(), idl::EXECUTION_DONE) << first.header().message();
  const idl::ExecutionStatus moving = wait_for(reqs[1], [](const idl::ExecutionStatus& s) {
    return s.phase() == "motion" && s.progress() > 0.2;
  });
  ASSERT_FALSE(exec::is_final(moving.state())) << moving.header().message();
  stop_all();
  const idl::ExecutionStatus second = final_of(reqs[1]);
  EXPECT_EQ(second.state(), idl::EXECUTION_STOPPED) << second.header().message();
  EXPECT_LT(second.progress(), 1.0);
  for (std::size_t i = 2; i < reqs.size(); ++i) {  // every queued one ends, none dropped
    const idl::ExecutionStatus queued = final_of(reqs[i]);
    EXPECT_EQ(queued.state(), idl::EXECUTION_STOPPED) << queued.header().message();
    EXPECT_EQ(queued.header().status(), idl::STATUS_CANCELLED);
    EXPECT_TRUE(contains(dds::str(queued.header().message()), "the robot did not move for it"))
        << queued.header().message();
    EXPECT_EQ(queued.setpoints_sent(), 0u);
  }
  // The stop stays within the limits and ends at rest: the residual window follows it.
  const auto rows = exec::rows_from_trace(second.trace());
  const planning::JointLimits l = test::belt_task().limits;
  test::expect_stop_within_limits_and_at_rest(rows, l);
}

}  // namespace
}  // namespace delta::testing
