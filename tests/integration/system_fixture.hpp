#pragma once
// Fixture of the DDS integration tests: its own DDS domain per test, a scratch folder for logs,
// the service processes it starts (killed in TearDown), and request builders.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "dds/convert.hpp"
#include "dds/request_reply.hpp"
#include "planning/config.hpp"
#include "process.hpp"

namespace delta::testing {

using namespace std::chrono_literals;

using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;
using KinematicsClient = dds::Client<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;

class SystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One domain per test process (ctest runs each test in its own process, maybe in parallel).
    domain_ = 1 + static_cast<int>(getpid() % 200);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("delta-it-" + std::string(info->name()) + "-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    clients_.clear();
    kin_clients_.clear();
    participants_.clear();
    std::vector<std::string> states;
    for (auto& p : procs_) states.push_back(stop_and_describe(*p));
    if (HasFailure()) {
      for (std::size_t i = 0; i < procs_.size(); ++i) {
        std::ifstream in(procs_[i]->log_path());
        std::stringstream ss;
        ss << in.rdbuf();
        std::cerr << "---- " << procs_[i]->log_path() << " (" << states[i] << ")\n" << ss.str();
      }
    } else {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    }
    procs_.clear();
  }

  /// Stops a process (SIGTERM, 3 s, SIGKILL) and says how it ended, for the logs of a failure:
  /// a service that never started serving shows here as "killed" with an empty log.
  static std::string stop_and_describe(Process& p) {
    const bool was_running = p.running();
    const int status = p.stop(3000ms);
    if (!was_running) {
      if (WIFEXITED(status)) return "had exited with code " + std::to_string(WEXITSTATUS(status));
      if (WIFSIGNALED(status)) return "had died of signal " + std::to_string(WTERMSIG(status));
      return "had ended";
    }
    if (WIFEXITED(status)) return "stopped by SIGTERM, exit code " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return "ended by signal " + std::to_string(WTERMSIG(status)) + " at stop";
    return "stopped";
  }

  /// Client options of the tests: a call waits up to 60 s for its service to be discovered (the
  /// library's default is 5 s), so a service that starts slowly on a busy machine is still found;
  /// a test of the no-service error passes its own, shorter timeout to call().
  static dds::ClientOptions test_client_options() {
    dds::ClientOptions o;
    o.discovery_timeout = 60s;
    return o;
  }

  Process& start(const std::string& exe, std::vector<std::string> args = {}) {
    args.insert(args.begin(), {"--domain", std::to_string(domain_)});
    const std::string name = std::filesystem::path(exe).filename().string();
    const std::string log = (dir_ / (name + "-" + std::to_string(procs_.size()) + ".log")).string();
    procs_.push_back(std::make_unique<Process>(exe, args, log));
    return *procs_.back();
  }
  Process& start_planner(std::vector<std::string> args = {}) { return start(DELTA_PLANNER_EXE, args); }
  Process& start_kinematics(std::vector<std::string> args = {}) { return start(DELTA_KINEMATICS_EXE, args); }

  dds::Participant& participant() {
    if (participants_.empty()) add_participant("delta-it-client");
    return *participants_.front();
  }
  dds::Participant& add_participant(const std::string& name) {
    participants_.push_back(std::make_unique<dds::Participant>(dds::ParticipantOptions{domain_, name, ""}));
    return *participants_.back();
  }
  PlanClient& plan_client(dds::Participant* p = nullptr) {
    clients_.push_back(std::make_unique<PlanClient>(p ? *p : participant(), "planner",
                                                    dds::topics::kPlanRequest, dds::topics::kPlanReply,
                                                    test_client_options(), dds::make_client_id("it")));
    return *clients_.back();
  }
  KinematicsClient& kinematics_client() {
    dds::ClientOptions o = test_client_options();
    o.request_profile = dds::profiles::kRequestFast;
    kin_clients_.push_back(std::make_unique<KinematicsClient>(participant(), "kinematics",
                                                              dds::topics::kKinematicsRequest,
                                                              dds::topics::kKinematicsReply, o,
                                                              dds::make_client_id("it-kin")));
    return *kin_clients_.back();
  }

  /// The paper's task, small and fast: population 10, 5 iterations.
  static planning::TaskConfig small_task(std::uint64_t seed = 7) {
    planning::TaskConfig cfg = planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
    cfg.optimizer.population = 10;
    cfg.optimizer.iterations = 5;
    cfg.optimizer.seed = seed;
    return cfg;
  }
  static idl::PlanRequest plan_request(const planning::TaskConfig& cfg, double time_limit_s = 0) {
    idl::PlanRequest req;
    optim::AlgorithmOptions a;
    a.population = cfg.optimizer.population;
    req.task(dds::to_idl(cfg, a));
    req.islands().islands(1);
    req.islands().migration_interval(std::max(1, cfg.optimizer.iterations));
    req.islands().max_workers(0);
    req.time_limit_s(time_limit_s);
    return req;
  }

  int domain_ = 0;
  std::filesystem::path dir_;
  std::vector<std::unique_ptr<Process>> procs_;
  std::vector<std::unique_ptr<dds::Participant>> participants_;
  std::vector<std::unique_ptr<PlanClient>> clients_;
  std::vector<std::unique_ptr<KinematicsClient>> kin_clients_;
};

}  // namespace delta::testing
