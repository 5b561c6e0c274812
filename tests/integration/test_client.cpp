// delta::client (client/client.hpp) against the real planner and kinematics service: many calls
// on one participant, answers equal to the in-process computation, a cancel from another thread
// (the planner stops and is free again), timeouts and missing services named, concurrent calls,
// every invalid argument refused with its name; and the example program's reply and cold start.

#include <sys/wait.h>

#include <atomic>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "client/client.hpp"
#include "math/kinematics.hpp"
#include "planning/planner.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

client::CallOptions patient() {
  client::CallOptions c;
  c.timeout_s = 120;
  c.discovery_timeout_s = 30;
  return c;
}

TEST_F(SystemTest, ClientServesManyCallsOnOneParticipantWithTheLocalAnswers) {
  start_kinematics();
  start_planner();
  client::Client c({domain_, "it-client", "it-client", ""});
  EXPECT_EQ(c.domain(), domain_);
  const planning::TaskConfig cfg = small_task(21);

  const client::KinematicsOutcome ik = c.ik(cfg.geometry, cfg.key_points, patient());
  ASSERT_EQ(ik.call, client::CallStatus::ok) << ik.error;
  ASSERT_EQ(ik.points.size(), cfg.key_points.size());
  std::vector<Vec3> joints;
  for (std::size_t i = 0; i < cfg.key_points.size(); ++i) {
    const IkResult local = inverse_kinematics(cfg.geometry, cfg.key_points[i]);
    ASSERT_TRUE(ik.points[i].ok) << ik.points[i].message;
    EXPECT_EQ(ik.points[i].value, local.joints_rad) << "point " << i;
    joints.push_back(ik.points[i].value);
  }
  const client::KinematicsOutcome fk = c.fk(cfg.geometry, joints, patient());
  ASSERT_EQ(fk.call, client::CallStatus::ok) << fk.error;
  for (std::size_t i = 0; i < joints.size(); ++i)
    EXPECT_LT((fk.points[i].value - cfg.key_points[i]).norm(), 1e-9) << "point " << i;

  planning::PlanOptions opt;
  opt.algorithm.population = cfg.optimizer.population;
  int progress = 0;
  const client::PlanOutcome p =
      c.plan(cfg, opt, 0, patient(), [&](const client::PlanProgress&) { ++progress; });
  ASSERT_EQ(p.call, client::CallStatus::ok) << p.error;
  EXPECT_EQ(p.status, "ok") << p.message;
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_TRUE(p.verified && p.verification_feasible) << p.verification_message;
  const planning::PlanResult local = planning::plan(cfg, opt);
  EXPECT_EQ(p.result.decision, local.decision);
  EXPECT_EQ(p.result.intervals_s, local.intervals_s);

  const client::KinematicsOutcome v =
      c.verify(cfg.geometry, cfg.limits, p.result.key_points_m, p.result.intervals_s, 0, patient());
  ASSERT_EQ(v.call, client::CallStatus::ok) << v.error;
  EXPECT_TRUE(v.feasible) << v.message;
  EXPECT_GT(v.samples, 1000u);

  // Request ids increase per service; a second IK is answered as well.
  const client::KinematicsOutcome again = c.ik(cfg.geometry, {cfg.key_points[0]}, patient());
  ASSERT_EQ(again.call, client::CallStatus::ok) << again.error;
  EXPECT_GT(again.request_id, ik.request_id);
  const client::KinematicsOutcome far = c.ik(cfg.geometry, {Vec3(0, 0, -4)}, patient());
  ASSERT_EQ(far.call, client::CallStatus::ok) << far.error;
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_FALSE(far.points.at(0).ok);
  EXPECT_NE(far.points.at(0).message.find("point"), std::string::npos) << far.points.at(0).message;
}

TEST_F(SystemTest, ClientCancelFromAnotherThreadStopsThePlanAtThePlanner) {
  start_kinematics();
  Process& planner = start_planner({"--threads", "1"});
  client::Client c({domain_, "it-cancel", "it-cancel", ""});
  planning::TaskConfig cfg = small_task(5);
  cfg.optimizer.population = 40;
  cfg.optimizer.iterations = 100000;  // minutes: only the cancel ends it
  planning::PlanOptions opt;
  opt.algorithm.population = cfg.optimizer.population;
  client::CallOptions call = patient();
  std::atomic<int> progress{0};
  std::atomic<bool> cancel_sent{false};
  std::thread canceller([&, token = call.cancel] {
    for (int i = 0; i < 600 && progress.load() == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    token.cancel("stopped by the test");
  });
  const client::PlanOutcome p = c.plan(
      cfg, opt, 0, call, [&](const client::PlanProgress&) { ++progress; },
      [&] { cancel_sent = true; });
  canceller.join();
  EXPECT_GT(progress.load(), 0);
  EXPECT_TRUE(cancel_sent.load());
  EXPECT_EQ(p.call, client::CallStatus::cancelled) << p.error;
  EXPECT_EQ(p.exit_code, 130);
  if (p.replied) {  // the cancelled reply came within the grace: the best plan so far
    EXPECT_EQ(p.status, "cancelled") << p.message;
    EXPECT_FALSE(p.result.key_points_m.empty());
  } else {
    EXPECT_NE(p.error.find("stopped by the test"), std::string::npos) << p.error;
  }
  // The one planner thread is free again: the cancel reached the planner.
  const planning::TaskConfig small = small_task(6);
  planning::PlanOptions sopt;
  sopt.algorithm.population = small.optimizer.population;
  client::CallOptions quick = patient();
  quick.timeout_s = 60;
  const client::PlanOutcome next = c.plan(small, sopt, 0, quick);
  EXPECT_EQ(next.call, client::CallStatus::ok) << next.error;
  EXPECT_EQ(next.status, "ok") << next.message;
  EXPECT_TRUE(planner.running());
}

TEST_F(SystemTest, ClientTimeoutsAndMissingServicesAreNamed) {
  client::Client c({domain_, "it-timeouts", "it-timeouts", ""});
  const planning::TaskConfig cfg = small_task();
  client::CallOptions none;
  none.discovery_timeout_s = 0.5;
  const client::KinematicsOutcome missing = c.ik(cfg.geometry, cfg.key_points, none);
  EXPECT_EQ(missing.call, client::CallStatus::no_service);
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.error.find("no kinematics service found within 0.5 s"), std::string::npos)
      << missing.error;
  EXPECT_NE(missing.error.find("domain " + std::to_string(domain_)), std::string::npos);
  const client::PlanOutcome no_planner = c.plan(cfg, planning::PlanOptions{}, 0, none);
  EXPECT_EQ(no_planner.call, client::CallStatus::no_service);
  EXPECT_NE(no_planner.error.find("no planner service"), std::string::npos) << no_planner.error;

  // A kinematics service that holds every request 60 s: the call ends at its timeout, and a
  // cancel ends a wait at once.
  start_kinematics({"--inject-delay-ms", "60000"});
  client::CallOptions short_wait = patient();
  short_wait.timeout_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const client::KinematicsOutcome late = c.ik(cfg.geometry, cfg.key_points, short_wait);
  EXPECT_EQ(late.call, client::CallStatus::timeout) << late.error;
  EXPECT_EQ(late.exit_code, 3);
  EXPECT_NE(late.error.find("kinematics service did not answer request"), std::string::npos)
      << late.error;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(40));
  client::CallOptions cancelled = patient();
  std::thread canceller([token = cancelled.cancel] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    token.cancel();
  });
  const client::KinematicsOutcome gone = c.ik(cfg.geometry, cfg.key_points, cancelled);
  canceller.join();
  EXPECT_EQ(gone.call, client::CallStatus::cancelled) << gone.error;
  EXPECT_EQ(gone.exit_code, 130);
  EXPECT_NE(gone.error.find("cancelled while waiting for the kinematics service's reply"),
            std::string::npos)
      << gone.error;
  // A token cancelled before the call: the call does not start.
  const client::KinematicsOutcome before = c.ik(cfg.geometry, cfg.key_points, cancelled);
  EXPECT_EQ(before.call, client::CallStatus::cancelled);
  EXPECT_NE(before.error.find("while looking for the kinematics service"), std::string::npos)
      << before.error;
}

TEST_F(SystemTest, ClientCallsFromSeveralThreadsAtOnce) {
  start_kinematics();
  start_planner({"--threads", "2"});
  client::Client c({domain_, "it-threads", "it-threads", ""});
  const planning::TaskConfig cfg = small_task(9);
  std::atomic<int> ok{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      if (t == 0) {
        planning::PlanOptions opt;
        opt.algorithm.population = cfg.optimizer.population;
        if (c.plan(cfg, opt, 0, patient()).exit_code == 0) ++ok;
        return;
      }
      for (int i = 0; i < 10; ++i) {
        const Vec3 p = cfg.key_points[static_cast<std::size_t>(i + t) % cfg.key_points.size()];
        const client::KinematicsOutcome r = c.ik(cfg.geometry, {p}, patient());
        if (r.call == client::CallStatus::ok && r.points.size() == 1 &&
            r.points[0].value == inverse_kinematics(cfg.geometry, p).joints_rad)
          ++ok;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(ok.load(), 1 + 3 * 10);
}

TEST_F(SystemTest, ClientRefusesInvalidArgumentsNamingThem) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] {
              client::Client c({300, "x", "x", ""});
            }),
            "domain: got 300; allowed: -1 ($DELTA_DOMAIN) or an integer in [0, 232]");
  EXPECT_EQ(message([&] {
              client::Client c({domain_, "", "x", ""});
            }),
            "label: got ''; allowed: a non-empty name");
  EXPECT_EQ(message([&] {
              client::Client c({domain_, "a b", "x", ""});
            }),
            "label: got 'a b'; allowed: letters, digits, '-', '_' and '.'");
  client::Client c({domain_, "it-args", "it-args", ""});
  const planning::TaskConfig cfg = small_task();
  client::CallOptions bad;
  bad.timeout_s = -1;
  EXPECT_NE(message([&] { c.ik(cfg.geometry, cfg.key_points, bad); }).find("timeout_s: got -1"),
            std::string::npos);
  bad.timeout_s = 0;  // 0 is "from the motion" for execute only
  EXPECT_NE(message([&] { c.plan(cfg, {}, 0, bad); }).find("timeout_s: got 0"), std::string::npos);
  bad = {};
  bad.discovery_timeout_s = std::nan("");
  EXPECT_NE(message([&] {
              c.ik(cfg.geometry, cfg.key_points, bad);
            }).find("discovery_timeout_s: got nan"),
            std::string::npos);
  bad = {};
  bad.cancel_grace_s = -0.5;
  EXPECT_NE(
      message([&] { c.ik(cfg.geometry, cfg.key_points, bad); }).find("cancel_grace_s: got -0.5"),
      std::string::npos);
}

/// Runs the example program to its end (bounded); returns its output and exit status.
std::pair<std::string, int> run_example(const std::filesystem::path& dir,
                                        std::vector<std::string> args, int domain) {
  args.insert(args.begin(), {"--domain", std::to_string(domain)});
  const std::string log = (dir / "client-example.log").string();
  std::filesystem::remove(log);
  Process p(DELTA_CLIENT_EXAMPLE_EXE, args, log);
  for (int i = 0; i < 1200 && p.running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int status = p.running() ? -1 : p.exit_status();
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {ss.str(), status};
}

TEST_F(SystemTest, ClientExampleGetsRepliesAndReportsItsColdStart) {
  start_kinematics();
  start_planner();
  const std::string config = std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml";
  const auto [out, status] =
      run_example(dir_, {"--config", config, "--population", "10", "--iterations", "5"}, domain_);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status << "\n" << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("cold start: ([0-9.]+) ms from process start")))
      << out;
  const double cold_ms = std::stod(m[1]);
  EXPECT_GT(cold_ms, 0.0);  // a figure, not a bound: benchmarks time, tests do not
  std::cout << "example cold start: " << cold_ms << " ms\n";
  EXPECT_NE(out.find("ik: ok ["), std::string::npos) << out;
  EXPECT_NE(out.find("plan: ok, duration"), std::string::npos) << out;
  EXPECT_NE(out.find("verification passed"), std::string::npos) << out;

  // Bad arguments: exit 2 naming the flag and the value, before any DDS.
  const auto [bad, bad_status] =
      run_example(dir_, {"--config", config, "--population", "3"}, domain_);
  EXPECT_TRUE(WIFEXITED(bad_status) && WEXITSTATUS(bad_status) == 2) << bad;
  EXPECT_NE(bad.find("--population: got 3; allowed: an integer in [4, 10000]"), std::string::npos)
      << bad;
}

}  // namespace
}  // namespace delta::testing
