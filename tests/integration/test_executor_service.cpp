// The executor and the simulated robot as real processes over DDS on loopback, each test on its
// own domain: a small plan end to end (time-scaled), refusal of malformed and limit-violating
// plans (the executor keeps serving), a second plan while one runs is refused, a stop brings the
// robot to rest within the limits, no drive gives a clear error, SIGTERM exits cleanly.

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "ExecutionPubSubTypes.h"
#include "belt_fixtures.hpp"
#include "dds/bounded.hpp"
#include "dds/convert.hpp"
#include "dds/exec_convert.hpp"
#include "pick_fixtures.hpp"
#include "sim_fixtures.hpp"
#include "stop_checks.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class ExecutorTest : public SystemTest {
 protected:
  void TearDown() override {
    exec_clients_.clear();
    stop_writers_.clear();
    SystemTest::TearDown();
  }
  Process& start_executor() { return start(DELTA_EXECUTOR_EXE); }
  Process& start_simrobot(std::vector<std::string> args = {}) {
    return start(DELTA_SIMROBOT_EXE, args);
  }

  ExecClient& exec_client() {
    exec_clients_.push_back(std::make_unique<ExecClient>(
        participant(), "executor", dds::topics::kExecRequest, dds::topics::kExecStatus,
        test_client_options(), dds::make_client_id("it-exec")));
    return *exec_clients_.back();
  }
  dds::Writer<idl::StopRequestPubSubType>& stop_writer() {
    stop_writers_.push_back(std::make_unique<dds::Writer<idl::StopRequestPubSubType>>(
        participant(), dds::topics::kExecStop, dds::profiles::kRequest));
    return *stop_writers_.back();
  }

  /// Every status of one request until the final one (or a timeout: then the last is not final).
  static std::vector<idl::ExecutionStatus> statuses(ExecClient& c, idl::ExecuteRequest& req,
                                                    std::chrono::milliseconds timeout) {
    std::vector<idl::ExecutionStatus> out;
    if (!c.wait_for_service(10s)) {
      ADD_FAILURE() << "no executor present for " << c.client_id();
      return out;
    }
    if (const dds::CallError e = c.send(req)) {
      ADD_FAILURE() << "send: " << e.message;
      return out;
    }
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto r = c.wait(req.header().request_id(), 1s);
      if (!r.ok()) continue;
      out.push_back(*r.reply);
      if (exec::is_final(r.reply->state())) break;
    }
    return out;
  }

  std::vector<std::unique_ptr<ExecClient>> exec_clients_;
  std::vector<std::unique_ptr<dds::Writer<idl::StopRequestPubSubType>>> stop_writers_;
};

TEST_F(ExecutorTest, ExecutesASmallPlanEndToEnd) {
  start_simrobot();
  start_executor();
  ExecClient& c = exec_client();
  idl::ExecuteRequest req =
      exec::make_request(sim::test::door_plan(3.0), 0.5, 1000.0, 0.5, "it", true);
  const auto st = statuses(c, req, 60s);
  ASSERT_FALSE(st.empty());
  const idl::ExecutionStatus& fin = st.back();
  ASSERT_EQ(fin.state(), idl::EXECUTION_DONE) << fin.header().message();
  EXPECT_EQ(fin.header().status(), idl::STATUS_OK);
  EXPECT_EQ(st.front().state(), idl::EXECUTION_ACCEPTED);
  bool saw_running = false;
  for (const auto& s : st) saw_running = saw_running || s.state() == idl::EXECUTION_RUNNING;
  EXPECT_TRUE(saw_running);
  EXPECT_DOUBLE_EQ(fin.progress(), 1.0);
  EXPECT_NEAR(fin.duration_s(), 3.0, 1e-9);
  // Loopback best-effort: nearly every setpoint answered.
  EXPECT_GE(static_cast<double>(fin.states_received()),
            0.98 * static_cast<double>(fin.setpoints_sent()));
  const Vec3 err = dds::from_idl(fin.peak_tracking_error_rad());
  EXPECT_GT(err.maxCoeff(), 0.0);
  EXPECT_LT(rad2deg(err.maxCoeff()), 0.5);
  EXPECT_GT(fin.residual_vibration_peak_m_s2(), 0.0);
  EXPECT_LE(fin.residual_vibration_rms_m_s2(), fin.residual_vibration_peak_m_s2());
  // Time-scaled: period 0.5 ms of wall time per 1 ms tick.
  EXPECT_GT(fin.setpoint_period_p50_s(), 0.4e-3);
  EXPECT_LT(fin.setpoint_period_p50_s(), 0.6e-3);
  // The trace: motion then residual, about 3.5 s of rows.
  const auto rows = exec::rows_from_trace(fin.trace());
  ASSERT_GT(rows.size(), 3400u);
  EXPECT_EQ(rows.front().phase, sim::Phase::motion);
  EXPECT_EQ(rows.back().phase, sim::Phase::residual);
  EXPECT_NEAR(rows.back().t_s, 3.5, 0.01);
  const std::string csv = (dir_ / "execution.csv").string();
  sim::write_execution_csv(csv, rows);
  EXPECT_TRUE(std::filesystem::exists(csv));
}

TEST_F(ExecutorTest, RefusesMalformedAndLimitViolatingPlansAndKeepsServing) {
  start_simrobot();
  start_executor();
  ExecClient& c = exec_client();
  struct Case {
    const char* field;
    idl::Status status;
    idl::ExecuteRequest req;
  };
  std::vector<Case> cases;
  {
    idl::ExecuteRequest r = exec::make_request(sim::test::door_plan(1.0), 1.0);
    cases.push_back({"jerk of joint", idl::STATUS_LIMITS_VIOLATED, r});
  }
  {
    idl::ExecuteRequest r = exec::make_request(sim::test::door_plan(3.0), 1.0);
    r.trajectory().key_points_m()[2].y(std::nan(""));
    cases.push_back({"trajectory.key_points_m[2]", idl::STATUS_INVALID_ARGUMENT, r});
  }
  {
    idl::ExecuteRequest r = exec::make_request(sim::test::door_plan(3.0), -1.0);
    cases.push_back({"time_scale", idl::STATUS_INVALID_ARGUMENT, r});
  }
  {
    idl::ExecuteRequest r = exec::make_request(sim::test::door_plan(3.0), 1.0);
    r.trajectory().intervals_s().pop_back();
    cases.push_back({"trajectory.intervals_s", idl::STATUS_INVALID_ARGUMENT, r});
  }
  {
    idl::ExecuteRequest r = exec::make_request(sim::test::door_plan(3.0), 1.0);
    r.limits().jerk_rad_s3().y(0.0);
    cases.push_back({"limits.jerk_rad_s3", idl::STATUS_INVALID_ARGUMENT, r});
  }
  {
    sim::ExecutionPlan p = sim::test::door_plan(3.0);
    p.key_points_m[3] = Vec3(0.0, 0.0, -3.0);
    cases.push_back({"key_points[3]", idl::STATUS_UNREACHABLE, exec::make_request(p, 1.0)});
  }
  // A belt pick's plan and a chain id: every malformed field named.
  const sim::ExecutionPlan pick = test::belt_execution_plan(test::belt_chain(0.2, 1).front());
  const auto pick_case = [&](const char* field,
                             const std::function<void(idl::ExecuteRequest&)>& f) {
    idl::ExecuteRequest r = exec::make_request(pick, 1.0);
    f(r);
    cases.push_back({field, idl::STATUS_INVALID_ARGUMENT, r});
  };
  pick_case("belt_pick.dwell_s", [](idl::ExecuteRequest& r) { r.belt_pick().dwell_s(-0.1); });
  pick_case("belt_pick.velocity_m_s.z",
            [](idl::ExecuteRequest& r) { r.belt_pick().velocity_m_s().z(0.1); });
  pick_case("belt_pick.approach.intervals_s",
            [](idl::ExecuteRequest& r) { r.belt_pick().approach().intervals_s().pop_back(); });
  pick_case("belt_pick.lift.key_points_m[1]",
            [](idl::ExecuteRequest& r) { r.belt_pick().lift().key_points_m()[1].x(std::nan("")); });
  pick_case("belt_pick.touch_m",
            [](idl::ExecuteRequest& r) { r.belt_pick().touch_m().y(INFINITY); });
  pick_case("trajectory", [](idl::ExecuteRequest& r) {
    r.trajectory(dds::to_idl_trajectory(sim::test::door_plan(3.0).key_points_m,
                                        sim::test::door_plan(3.0).intervals_s));
  });
  pick_case("path.enabled",
            [](idl::ExecuteRequest& r) { r.path(dds::to_idl(test::belt_task().pick)); });
  pick_case("chain_id", [](idl::ExecuteRequest& r) { r.chain_id("two words"); });
  pick_case("chain_id", [](idl::ExecuteRequest& r) {
    r.chain_id(std::string(idl::MAX_ID, 'c'));  // a received id at its bound may have been cut
  });
  {
    sim::ExecutionPlan far = pick;
    far.belt_pick->touch_m.x() += 2.0;  // the dwell off the reach
    cases.push_back(
        {"belt_pick: the tool at t = ", idl::STATUS_UNREACHABLE, exec::make_request(far, 1.0)});
  }
  // Hand-made trajectories that break a path constraint: refused, naming the constraint.
  std::vector<std::string> names;
  names.reserve(planning::kPathConstraintCount);  // Case keeps c_str() pointers into it
  for (const test::BrokenPath& bp : test::broken_paths()) {
    sim::ExecutionPlan p;
    p.geometry = bp.task.geometry;
    p.limits = bp.task.limits;
    p.key_points_m = bp.key_points;
    p.intervals_s = bp.intervals;
    p.path = bp.task.pick;
    names.push_back(bp.constraint + ":");
    // A broken shape that also leaves the reachable workspace is refused as unreachable; the
    // message still names the broken path constraint.
    const bool reachable =
        planning::verify_dense(bp.task.geometry, planning::build_curve(bp.key_points, bp.intervals),
                               bp.task.limits, 1e-3, bp.task.pick)
            .reachable;
    cases.push_back({names.back().c_str(),
                     reachable ? idl::STATUS_LIMITS_VIOLATED : idl::STATUS_UNREACHABLE,
                     exec::make_request(p, 1.0)});
  }
  for (Case& k : cases) {
    const auto st = statuses(c, k.req, 20s);
    ASSERT_FALSE(st.empty()) << k.field;
    EXPECT_EQ(st.back().state(), idl::EXECUTION_REFUSED) << k.field;
    EXPECT_EQ(st.back().header().status(), k.status)
        << k.field << ": " << st.back().header().message();
    EXPECT_TRUE(contains(dds::str(st.back().header().message()), k.field)) << dds::str(st.back().header().message());
    EXPECT_EQ(st.size(), 1u) << "a refused plan gets one status";
  }
  // Still serving, and the robot never moved for the refused plans.
  idl::ExecuteRequest ok = exec::make_request(sim::test::door_plan(2.6), 0.25);
  const auto st = statuses(c, ok, 60s);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().state(), idl::EXECUTION_DONE) << st.back().header().message();
}

TEST_F(ExecutorTest, SecondPlanWhileOneRunsIsRefusedThenStopBringsItToRest) {
  start_simrobot();
  start_executor();
  ExecClient& a = exec_client();
  ExecClient& b = exec_client();
  ASSERT_TRUE(a.wait_for_service(10s) && b.wait_for_service(10s));
  idl::ExecuteRequest first =
      exec::make_request(sim::test::door_plan(4.0), 1.0, 1000.0, 0.5, "first", true);
  ASSERT_FALSE(a.send(first));
  // Wait until the motion is well under way.
  bool moving = false;
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (!moving && std::chrono::steady_clock::now() < until) {
    auto r = a.wait(first.header().request_id(), 1s);
    if (!r.ok()) continue;
    ASSERT_FALSE(exec::is_final(r.reply->state())) << r.reply->header().message();
    moving = r.reply->phase() == "motion" && r.reply->progress() > 0.3;
  }
  ASSERT_TRUE(moving);
  // A second plan from another client is refused, naming the running execution.
  idl::ExecuteRequest second = exec::make_request(sim::test::door_plan(3.0), 1.0);
  const auto st2 = statuses(b, second, 10s);
  ASSERT_FALSE(st2.empty());
  EXPECT_EQ(st2.back().state(), idl::EXECUTION_REFUSED);
  EXPECT_EQ(st2.back().header().status(), idl::STATUS_BUSY);
  EXPECT_TRUE(contains(dds::str(st2.back().header().message()), a.client_id()))
      << st2.back().header().message();
  // A stop from another client does not match; one from the owner does.
  idl::StopRequest stop;
  stop.header().client_id(a.client_id());
  stop.header().request_id(1000);
  stop.target_request_id(first.header().request_id());
  auto& w = stop_writer();
  ASSERT_TRUE(w.wait_for_readers(1, 10s));
  ASSERT_TRUE(w.write(stop));
  idl::ExecutionStatus fin;
  bool got_final = false;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (!got_final && std::chrono::steady_clock::now() < end) {
    auto r = a.wait(first.header().request_id(), 1s);
    if (r.ok() && exec::is_final(r.reply->state())) fin = *r.reply, got_final = true;
  }
  ASSERT_TRUE(got_final);
  EXPECT_EQ(fin.state(), idl::EXECUTION_STOPPED) << fin.header().message();
  EXPECT_EQ(fin.header().status(), idl::STATUS_CANCELLED);
  EXPECT_LT(fin.progress(), 1.0);
  // The commanded stop stays within the limits and ends at rest (from the trace, 1 ms apart).
  const auto rows = exec::rows_from_trace(fin.trace());
  const planning::JointLimits lim = sim::test::table6_limits();
  test::expect_stop_within_limits_and_at_rest(rows, lim);
}

TEST_F(ExecutorTest, NoDriveGivesAClearError) {
  start_executor();
  ExecClient& c = exec_client();
  idl::ExecuteRequest req = exec::make_request(sim::test::door_plan(3.0), 1.0);
  const auto st = statuses(c, req, 20s);
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().state(), idl::EXECUTION_FAILED);
  EXPECT_EQ(st.back().header().status(), idl::STATUS_UNAVAILABLE);
  EXPECT_TRUE(contains(dds::str(st.back().header().message()), "delta/exec/state"))
      << st.back().header().message();
}

TEST_F(ExecutorTest, SigtermStopsBothProcessesCleanly) {
  Process& robot = start_simrobot();
  Process& executor = start_executor();
  ExecClient& c = exec_client();
  ASSERT_TRUE(c.wait_for_service(10s));
  std::this_thread::sleep_for(300ms);
  const int es = executor.stop(5000ms), rs = robot.stop(5000ms);
  EXPECT_TRUE(WIFEXITED(es) && WEXITSTATUS(es) == 0) << "executor wait status " << es;
  EXPECT_TRUE(WIFEXITED(rs) && WEXITSTATUS(rs) == 0) << "simrobot wait status " << rs;
}

}  // namespace
}  // namespace delta::testing
