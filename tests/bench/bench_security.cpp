// DDS-Security cost, side by side (printed figures, never a test): the kinematics IK round trip and
// a plan over DDS (warm client; includes the planner's dense verification by the kinematics
// service) with security off, sign-only and encrypted (docs/security.md, "Cost").
//   bench_security [--calls N] [--plans N] [--rounds R] [--population P] [--iterations I]
// One kinematics + planner pair per mode, each on its own DDS domain, all running at once; the
// modes are measured in turn within each round, so that the machine's drift hits all of them.
// The keystore is made with deploy/security/make-keystore.sh in a temporary folder.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "dds/convert.hpp"
#include "dds/request_reply.hpp"
#include "planning/config.hpp"
#include "process.hpp"

namespace delta::bench {
namespace {

using Clock = std::chrono::steady_clock;
using KinClient = dds::Client<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;
using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

struct Stats {
  double p50 = 0, p99 = 0, mean = 0;
  std::size_t n = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
  };
  s.p50 = q(0.5);
  s.p99 = q(0.99);
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  s.n = v.size();
  return s;
}

long arg_long(int argc, char** argv, const std::string& name, long def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atol(argv[i + 1]);
  return def;
}

struct Mode {
  std::string name;        ///< off, sign, encrypt
  std::string protection;  ///< "" = security off
  int domain = 0;
  std::unique_ptr<testing::Process> kin, planner;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<KinClient> kin_client;
  std::unique_ptr<PlanClient> plan_client;
  std::vector<double> ik_us, plan_ms;
};

/// The environment of this process's next participant (common/dds/security.hpp reads it).
void set_security_env(const std::string& ks, const std::string& protection,
                      const std::string& role) {
  if (protection.empty()) {
    unsetenv("DELTA_SECURITY");
    unsetenv("DELTA_SECURITY_ROLE");
    unsetenv("DELTA_SECURITY_PROTECTION");
    return;
  }
  setenv("DELTA_SECURITY", ks.c_str(), 1);
  setenv("DELTA_SECURITY_ROLE", role.c_str(), 1);
  setenv("DELTA_SECURITY_PROTECTION", protection.c_str(), 1);
}

}  // namespace

int run(int argc, char** argv) {
  const long calls = arg_long(argc, argv, "--calls", 500);
  const long plans = arg_long(argc, argv, "--plans", 3);
  const long rounds = arg_long(argc, argv, "--rounds", 4);
  const int population = static_cast<int>(arg_long(argc, argv, "--population", 50));
  const int iterations = static_cast<int>(arg_long(argc, argv, "--iterations", 50));

  const std::string dir =
      (std::filesystem::temp_directory_path() / ("delta-bench-sec-" + std::to_string(getpid())))
          .string();
  std::filesystem::create_directories(dir);
  const std::string ks = dir + "/keystore";
  const std::string mk = std::string(DELTA_SOURCE_DIR) + "/deploy/security/make-keystore.sh";
  if (std::system(("'" + mk + "' '" + ks + "' > '" + dir + "/keystore.log' 2>&1").c_str()) != 0) {
    std::fprintf(stderr, "make-keystore.sh failed (see %s/keystore.log)\n", dir.c_str());
    return 1;
  }

  planning::TaskConfig cfg =
      planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  cfg.optimizer.population = population;
  cfg.optimizer.iterations = iterations;

  std::vector<Mode> modes(3);
  modes[0].name = "off";
  modes[1].name = "sign-only";
  modes[1].protection = "sign";
  modes[2].name = "encrypted";
  modes[2].protection = "encrypt";
  const int base = 200 + static_cast<int>(getpid() % 10) * 3;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    Mode& m = modes[i];
    m.domain = base + static_cast<int>(i);
    const std::vector<std::string> args{"--domain", std::to_string(m.domain)};
    set_security_env(ks, "", "");  // the children get exactly the extra environment below
    std::vector<std::string> kin_env, plan_env;
    if (!m.protection.empty()) {
      kin_env = {"DELTA_SECURITY=" + ks, "DELTA_SECURITY_ROLE=kinematics",
                 "DELTA_SECURITY_PROTECTION=" + m.protection};
      plan_env = {"DELTA_SECURITY=" + ks, "DELTA_SECURITY_ROLE=planner",
                  "DELTA_SECURITY_PROTECTION=" + m.protection};
    }
    m.kin = std::make_unique<testing::Process>(DELTA_KINEMATICS_EXE, args,
                                               dir + "/kinematics-" + m.name + ".log", kin_env);
    m.planner = std::make_unique<testing::Process>(DELTA_PLANNER_EXE, args,
                                                   dir + "/planner-" + m.name + ".log", plan_env);
    set_security_env(ks, m.protection, "operator");
    m.participant = std::make_unique<dds::Participant>(
        dds::ParticipantOptions{m.domain, "bench-security-" + m.name, ""});
    dds::ClientOptions o;
    o.request_profile = dds::profiles::kRequestFast;
    m.kin_client = std::make_unique<KinClient>(
        *m.participant, "kinematics", dds::topics::kKinematicsRequest,
        dds::topics::kKinematicsReply, o, dds::make_client_id("bench-sec"));
    m.plan_client = std::make_unique<PlanClient>(
        *m.participant, "planner", dds::topics::kPlanRequest, dds::topics::kPlanReply,
        dds::ClientOptions{}, dds::make_client_id("bench-sec-plan"));
  }
  set_security_env(ks, "", "");
  for (Mode& m : modes) {
    if (!m.kin_client->wait_for_service(std::chrono::seconds(60)) ||
        !m.plan_client->wait_for_service(std::chrono::seconds(60))) {
      std::fprintf(stderr, "%s: services not found (see %s)\n", m.name.c_str(), dir.c_str());
      return 1;
    }
  }

  idl::KinematicsRequest ik;
  ik.op(idl::KINEMATICS_IK);
  ik.geometry(dds::to_idl(cfg.geometry));
  ik.inputs().push_back(dds::to_idl(cfg.key_points[2]));
  auto ik_call = [&](Mode& m) {
    idl::KinematicsRequest req = ik;
    const auto t0 = Clock::now();
    auto r = m.kin_client->call(req, std::chrono::seconds(30));
    const double us = us_since(t0);
    if (!r.ok() || r.reply->header().status() != idl::STATUS_OK) {
      std::fprintf(stderr, "%s: IK call failed\n", m.name.c_str());
      std::exit(1);
    }
    return us;
  };
  std::uint64_t seed = 100;
  auto plan_call = [&](Mode& m) {
    cfg.optimizer.seed = seed++;
    idl::PlanRequest req;
    optim::AlgorithmOptions a;
    a.population = population;
    req.task(dds::to_idl(cfg, a));
    req.islands().islands(1);
    req.islands().migration_interval(iterations);
    const auto t0 = Clock::now();
    auto r = m.plan_client->call(req, std::chrono::seconds(600));
    const double ms = us_since(t0) / 1000;
    if (!r.ok() || r.reply->header().status() != idl::STATUS_OK) {
      std::fprintf(stderr, "%s: plan failed\n", m.name.c_str());
      std::exit(1);
    }
    return ms;
  };
  for (Mode& m : modes) {  // warm-up: discovery, key exchange, first allocations
    for (int i = 0; i < 50; ++i) ik_call(m);
    plan_call(m);
  }
  for (long r = 0; r < rounds; ++r) {
    for (Mode& m : modes) {
      for (long i = 0; i < calls; ++i) m.ik_us.push_back(ik_call(m));
      for (long i = 0; i < plans; ++i) m.plan_ms.push_back(plan_call(m));
    }
  }

  std::printf(
      "DDS-Security cost: Fast DDS 2.9.1 (PKI-DH, Access-Permissions, AES-GCM-GMAC), "
      "loopback, %u cores; %ld rounds of %ld IK calls and %ld plans (%dx%d) per mode\n\n",
      std::thread::hardware_concurrency(), rounds, calls, plans, population, iterations);
  std::printf(
      "| mode | IK round trip p50 [us] | p99 [us] | mean [us] | p50 / off | plan p50 [ms] | "
      "mean [ms] | p50 / off |\n|---|---|---|---|---|---|---|---|\n");
  const Stats ik_off = stats(modes[0].ik_us), plan_off = stats(modes[0].plan_ms);
  for (const Mode& m : modes) {
    const Stats a = stats(m.ik_us), b = stats(m.plan_ms);
    std::printf("| %s | %.1f | %.1f | %.1f | %.2fx | %.1f | %.1f | %.2fx |\n", m.name.c_str(),
                a.p50, a.p99, a.mean, a.p50 / ik_off.p50, b.p50, b.mean, b.p50 / plan_off.p50);
  }
  std::printf("\nencrypted / open kinematics round trip p50: %.2fx (target <= 1.5x)\n",
              stats(modes[2].ik_us).p50 / ik_off.p50);

  for (Mode& m : modes) {
    m.plan_client.reset();
    m.kin_client.reset();
    m.participant.reset();
    m.planner->stop();
    m.kin->stop();
  }
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace delta::bench

int main(int argc, char** argv) {
  return delta::bench::run(argc, argv);
}
