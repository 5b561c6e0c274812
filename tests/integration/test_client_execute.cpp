// delta::client's execute and stop against the real executor and simulated robot: an execution
// to its end with its status updates, Client::stop() from another thread and a cancel token (both
// bring the robot to rest: STOPPED), and stop() with nothing running.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <utility>

#include "belt_fixtures.hpp"
#include "client/client.hpp"
#include "sim_fixtures.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

class ClientExecuteTest : public SystemTest {
 protected:
  void start_cell() {
    start(DELTA_SIMROBOT_EXE);
    start(DELTA_EXECUTOR_EXE);
  }
  static client::CallOptions patient() {
    client::CallOptions c;
    c.timeout_s = 0;  // from the motion's length
    c.discovery_timeout_s = 30;
    return c;
  }
};

TEST_F(ClientExecuteTest, ExecutesToTheEndWithUpdates) {
  start_cell();
  client::Client c({domain_, "it-exec", "it-exec", ""});
  EXPECT_EQ(c.stop(), 0);  // nothing runs: nothing to stop
  client::ExecuteSettings s;
  s.time_scale = 0.5;
  s.trace = true;
  int updates = 0;
  bool saw_running = false;
  const client::ExecuteOutcome r =
      c.execute(sim::test::door_plan(3.0), s, patient(), [&](const client::ExecutionUpdate& u) {
        ++updates;
        saw_running = saw_running || u.state == "running";
      });
  ASSERT_EQ(r.call, client::CallStatus::ok) << r.error;
  EXPECT_EQ(r.state, "done") << r.message;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(r.interrupted);
  EXPECT_GT(updates, 0);
  EXPECT_TRUE(saw_running);
  EXPECT_NEAR(r.duration_s, 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.progress, 1.0);
  EXPECT_GT(r.rows.size(), 3000u);
  EXPECT_EQ(c.stop(), 0);
}

TEST_F(ClientExecuteTest, StopAndCancelBringTheRobotToRest) {
  start_cell();
  client::Client c({domain_, "it-stop", "it-stop", ""});
  for (const bool by_token : {false, true}) {
    client::CallOptions call = patient();
    // The STOPPED status comes after the braking and the residual window (scaled): wait for it.
    call.cancel_grace_s = 10;
    std::atomic<bool> running{false};
    std::atomic<int> stops{-1};
    std::thread stopper([&, token = call.cancel] {
      for (int i = 0; i < 600 && !running.load(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      if (by_token) {
        token.cancel();
      } else {
        stops = c.stop();
      }
    });
    client::ExecuteSettings s;
    s.time_scale = 2.0;  // 16 s of wall time: only the stop ends it early
    bool stop_sent = false;
    const client::ExecuteOutcome r = c.execute(
        sim::test::door_plan(8.0), s, call,
        [&](const client::ExecutionUpdate& u) { running = running || u.state == "running"; },
        [&] { stop_sent = true; });
    stopper.join();
    EXPECT_EQ(r.state, "stopped") << (by_token ? "token: " : "stop(): ") << r.error << r.message;
    EXPECT_LT(r.progress, 1.0);
    if (by_token) {
      EXPECT_TRUE(stop_sent);
      EXPECT_TRUE(r.interrupted);
      EXPECT_EQ(r.call, client::CallStatus::cancelled);
      EXPECT_EQ(r.exit_code, 130);
    } else {
      EXPECT_EQ(stops.load(), 1);
      EXPECT_FALSE(r.interrupted);
      EXPECT_EQ(r.call, client::CallStatus::ok);
      EXPECT_EQ(r.exit_code, 1);
    }
  }
}

// A belt pick through the client: the executor runs the pick plan, and the outcome carries the
// tracking error of its pick window; a second one in the same chain follows it.
TEST_F(ClientExecuteTest, BeltPickReturnsItsTrackingFiguresAndChains) {
  start_cell();
  client::Client c({domain_, "it-pick", "it-pick", ""});
  const auto picks = test::belt_chain(0.5, 2);
  client::ExecuteSettings s;
  s.time_scale = 0.5;
  s.chain_id = "belt-1";
  std::atomic<bool> first_accepted{false};
  client::ExecuteOutcome first;
  std::thread t([&] {
    first = c.execute(test::belt_execution_plan(picks[0]), s, patient(),
                      [&](const client::ExecutionUpdate& u) {
                        first_accepted = first_accepted || u.state == "accepted";
                      });
  });
  for (int i = 0; i < 600 && !first_accepted; ++i) std::this_thread::sleep_for(50ms);
  const client::ExecuteOutcome second = c.execute(test::belt_execution_plan(picks[1]), s, patient());
  t.join();
  for (const client::ExecuteOutcome* r : {&std::as_const(first), &second}) {
    ASSERT_EQ(r->call, client::CallStatus::ok) << r->error;
    EXPECT_EQ(r->state, "done") << r->message;
    EXPECT_GE(r->tracking_samples, 40u);
    EXPECT_GT(r->tracking_error_max_m, 0.0);
    EXPECT_LE(r->tracking_error_max_m, 1.5e-3);
    EXPECT_LE(r->tracking_error_p50_m, r->tracking_error_max_m);
  }
  EXPECT_TRUE(first.chain_continued) << first.message;
  EXPECT_FALSE(second.chain_continued) << second.message;
}

}  // namespace
}  // namespace delta::testing
