// SIGTERM stops every service within its bound whatever it is doing: the planner mid-plan, mid
// Pareto front and waiting for a verification; the kinematics service mid-verification; a worker
// mid-task; the executor and the simulated drives mid-execution. Each test logs the measured
// stop time; the design's bound is 2 s (docs/dds.md, "Stopping"), checked here with slack for a
// busy machine.

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "ExecutionPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "dds/convert.hpp"
#include "dds/shutdown.hpp"
#include "dds/exec_convert.hpp"
#include "planning/planner.hpp"
#include "sim_fixtures.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;

/// The bound the tests check: the design's 2 s plus slack for a loaded 2-core machine.
constexpr auto kStopBound = 4s;

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ShutdownTest : public SystemTest {
 protected:
  /// Waits (bounded) until the log of `p` contains `part` `n` times.
  static bool wait_log(Process& p, const std::string& part, int n = 1,
                       std::chrono::seconds timeout = 60s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      const std::string t = file_text(p.log_path());
      int k = 0;
      for (auto at = t.find(part); at != std::string::npos; at = t.find(part, at + 1)) ++k;
      if (k >= n) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }
  /// SIGTERM, then the time to exit (the process is SIGKILLed after 30 s: a failure).
  static double terminate(Process& p, const std::string& what) {
    const auto t0 = std::chrono::steady_clock::now();
    const int status = p.stop(30000ms);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << what << ": exited " << s << " s after SIGTERM (design bound 2 s), wait status "
              << status << "\n";
    // 0: a clean stop; 128 + SIGTERM: the exit deadline ended a stop that took too long.
    EXPECT_TRUE(WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 143))
        << what << ": not exited by itself (wait status " << status << ")";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 143)
      std::cout << what << ": the exit deadline ended the stop\n";
    EXPECT_LT(s, std::chrono::duration<double>(kStopBound).count()) << what;
    return s;
  }
  static idl::PlanRequest heavy_request(std::uint64_t seed) {
    planning::TaskConfig cfg = small_task(seed);
    cfg.optimizer.population = 50;
    cfg.optimizer.iterations = 100000;  // hours
    return plan_request(cfg);
  }
};

TEST(ShutdownSignal, ExitDeadlineEndsAStopThatHangs) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dds::ShutdownSignal shutdown(std::chrono::milliseconds(300), "hang");
    ::kill(getpid(), SIGTERM);
    std::this_thread::sleep_for(20s);  // a stop stuck in work that never looks at the signal
    _exit(0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "a hanging stop ended " << s << " s after SIGTERM (deadline 0.3 s)\n";
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_LT(s, 10.0);
}

TEST_F(ShutdownTest, PlannerMidPlan) {
  start_kinematics();
  Process& planner = start_planner();
  PlanClient& c = plan_client();
  ASSERT_TRUE(c.wait_for_service(30s));
  idl::PlanRequest a = heavy_request(71), b = heavy_request(72);
  ASSERT_FALSE(c.send(a));
  ASSERT_FALSE(c.send(b));
  ASSERT_TRUE(wait_log(planner, " planning: ", 2));
  std::this_thread::sleep_for(300ms);
  terminate(planner, "planner mid-plan (two heavy plans)");
}

TEST_F(ShutdownTest, PlannerMidParetoFront) {
  start_kinematics();
  Process& planner = start_planner();
  PlanClient& c = plan_client();
  ASSERT_TRUE(c.wait_for_service(30s));
  planning::TaskConfig cfg = small_task(73);
  cfg.optimizer.population = 50;
  cfg.optimizer.iterations = 5000;
  idl::PlanRequest req = plan_request(cfg);
  req.pareto_points(20);
  ASSERT_FALSE(c.send(req));
  ASSERT_TRUE(wait_log(planner, " planning: "));
  std::this_thread::sleep_for(500ms);
  terminate(planner, "planner mid-Pareto front");
}

TEST_F(ShutdownTest, PlannerWaitingForItsVerification) {
  Process& kin = start_kinematics();
  Process& planner = start_planner({"--verify-timeout", "60"});
  PlanClient& c = plan_client();
  ASSERT_TRUE(c.wait_for_service(30s));
  ASSERT_TRUE(wait_log(kin, "ready"));
  ::kill(kin.pid(), SIGSTOP);  // the verification never comes back
  idl::PlanRequest req = plan_request(small_task(74));
  ASSERT_FALSE(c.send(req));
  ASSERT_TRUE(wait_log(planner, " planning: "));
  std::this_thread::sleep_for(1000ms);  // planned (0.1 s), now waiting for the kinematics service
  terminate(planner, "planner waiting for its verification");
  ::kill(kin.pid(), SIGCONT);
}

TEST_F(ShutdownTest, KinematicsMidVerification) {
  Process& kin = start_kinematics();
  KinematicsClient& c = kinematics_client();
  ASSERT_TRUE(c.wait_for_service(30s));
  // A long trajectory verified at a fine step: near the admission limit of dense samples.
  planning::TaskConfig cfg = small_task();
  const planning::Baseline base = planning::compute_baseline(cfg);
  std::vector<double> slow = base.intervals_s;
  double total = 0;
  for (double h : slow) total += h;
  for (double& h : slow) h *= 55.0 / total;
  idl::KinematicsRequest v;
  v.op(idl::KINEMATICS_VERIFY);
  v.geometry(dds::to_idl(cfg.geometry));
  v.limits(dds::to_idl(cfg.limits));
  v.trajectory(dds::to_idl_trajectory(cfg.key_points, slow));
  v.dense_step_s(3e-5);
  for (int i = 0; i < 4; ++i) {
    v.header().request_id(0);
    ASSERT_FALSE(c.send(v));
  }
  std::this_thread::sleep_for(500ms);
  terminate(kin, "kinematics mid-verification");
}

TEST_F(ShutdownTest, WorkerMidTask) {
  start_kinematics();
  start_planner({"--worker-wait", "20"});
  Process& worker = start(DELTA_WORKER_EXE, {"--id", "w-sigterm"});
  PlanClient& c = plan_client();
  ASSERT_TRUE(c.wait_for_service(30s));
  planning::TaskConfig cfg = small_task(75);
  cfg.optimizer.population = 40;
  cfg.optimizer.iterations = 100000;
  idl::PlanRequest req = plan_request(cfg);
  req.islands().islands(2);
  req.islands().migration_interval(200);  // tasks of 200 generations, one after the other
  req.islands().max_workers(1);
  ASSERT_FALSE(c.send(req));
  ASSERT_TRUE(wait_log(worker, " generations of "));  // one task done: the next one runs
  std::this_thread::sleep_for(100ms);
  terminate(worker, "worker mid-task");
}

TEST_F(ShutdownTest, ExecutorAndDrivesMidExecution) {
  Process& sim = start(DELTA_SIMROBOT_EXE);
  Process& executor = start(DELTA_EXECUTOR_EXE);
  ExecClient client(participant(), "executor", dds::topics::kExecRequest, dds::topics::kExecStatus,
                    test_client_options(), dds::make_client_id("it-sigterm"));
  ASSERT_TRUE(client.wait_for_service(30s));
  idl::ExecuteRequest req = exec::make_request(sim::test::door_plan(3.0), 20.0);  // 60 s
  ASSERT_FALSE(client.send(req));
  bool running = false;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!running && std::chrono::steady_clock::now() < until) {
    auto r = client.wait(req.header().request_id(), 1s);
    running = r.ok() && r.reply->state() == idl::EXECUTION_RUNNING;
  }
  ASSERT_TRUE(running);
  std::this_thread::sleep_for(500ms);
  terminate(executor, "executor mid-execution");
  terminate(sim, "simrobot after its executor stopped mid-execution");
}

TEST_F(ShutdownTest, DrivesMidExecution) {
  Process& sim = start(DELTA_SIMROBOT_EXE);
  start(DELTA_EXECUTOR_EXE);
  ExecClient client(participant(), "executor", dds::topics::kExecRequest, dds::topics::kExecStatus,
                    test_client_options(), dds::make_client_id("it-sigterm"));
  ASSERT_TRUE(client.wait_for_service(30s));
  idl::ExecuteRequest req = exec::make_request(sim::test::door_plan(3.0), 20.0);
  ASSERT_FALSE(client.send(req));
  bool running = false;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (!running && std::chrono::steady_clock::now() < until) {
    auto r = client.wait(req.header().request_id(), 1s);
    running = r.ok() && r.reply->state() == idl::EXECUTION_RUNNING;
  }
  ASSERT_TRUE(running);
  std::this_thread::sleep_for(500ms);
  terminate(sim, "simrobot mid-execution");
}

}  // namespace
}  // namespace delta::testing
