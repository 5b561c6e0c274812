// DDS benchmarks with the real service processes on loopback (printed figures, never a test):
//   1. kinematics request/reply round trip (IK of one point; dense verification of the baseline),
//      p50 / p99 / max over N calls after a warm-up;
//   2. the same plan over DDS (deltactl's remote path: request, progress, verification, reply)
//      against planning::plan in-process, and the time DDS adds.
//   0. the floor: a raw ping-pong between two processes with the IK request's payload, the pong
//      written from the receive callback, best-effort, keep-last 1, synchronous writes, on the
//      same participant profile (transport) as the rest of the run; the kinematics round trip is
//      printed as a ratio of it (target <= 1.5).
// Usage: bench_dds [--calls N] [--plans N] [--population P] [--iterations I] [--domain D]
//                  [--profile NAME]   (default: delta.participant.shm, one local transport;
//                                      delta.participant for SHM + UDP, delta.participant.udp)
//        bench_dds --pong --domain D  (the ping-pong's other process; started by the benchmark)

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "dds/convert.hpp"
#include "dds/request_reply.hpp"
#include "dds/shutdown.hpp"
#include "planning/config.hpp"
#include "planning/planner.hpp"
#include "planning/problem.hpp"
#include "process.hpp"
#include "kinematics_service.hpp"
#include "convert.hpp"
#include "remote.hpp"

namespace delta::bench {
namespace {

using Clock = std::chrono::steady_clock;
using KinClient = dds::Client<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;
using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

struct Stats {
  double p50 = 0, p99 = 0, max = 0, mean = 0;
  std::size_t n = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))]; };
  s.p50 = q(0.5);
  s.p99 = q(0.99);
  s.max = v.back();
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  s.n = v.size();
  return s;
}

void row(const std::string& name, const Stats& s, const char* unit, double scale = 1.0) {
  std::printf("| %-46s | %6zu | %10.1f | %10.1f | %10.1f | %10.1f | %s |\n", name.c_str(), s.n,
              s.p50 * scale, s.p99 * scale, s.max * scale, s.mean * scale, unit);
}

long arg_long(int argc, char** argv, const std::string& name, long def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atol(argv[i + 1]);
  return def;
}
std::string arg_str(int argc, char** argv, const std::string& name, const std::string& def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return def;
}

constexpr const char* kPingTopic = "delta/bench/ping";
constexpr const char* kPongTopic = "delta/bench/pong";

/// The pong process: answers every ping from the receive callback with a reply of the IK reply's
/// size (one result), until SIGINT/SIGTERM.
int pong(int domain) {
  dds::ShutdownSignal shutdown;
  dds::Participant p({domain, "bench-pong", ""});
  dds::Writer<idl::KinematicsReplyPubSubType> out(p, kPongTopic, dds::profiles::kStream);
  idl::KinematicsReply reply;
  reply.results().resize(1);
  dds::Reader<idl::KinematicsRequestPubSubType> in(
      p, kPingTopic, dds::profiles::kStream, dds::ReaderOptions{},
      [&](dds::Received<idl::KinematicsRequest>&& r) {
        reply.header().request(r.data.header());
        out.write(reply);
      });
  while (!shutdown.wait_for(std::chrono::milliseconds(200))) {
  }
  return 0;
}

/// The ping side: n round trips (after a warm-up) of the IK request `ping`; the caller's thread
/// writes and then sleeps until the receive callback signals the pong, as a client's call does.
/// A ping lost (best effort) is written again after 100 ms (counted).
Stats ping_pong(int domain, const idl::KinematicsRequest& ping, long n, long& lost) {
  dds::Participant p({domain, "bench-ping", ""});
  dds::Writer<idl::KinematicsRequestPubSubType> out(p, kPingTopic, dds::profiles::kStream);
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t got = 0;
  dds::Reader<idl::KinematicsReplyPubSubType> in(
      p, kPongTopic, dds::profiles::kStream, dds::ReaderOptions{},
      [&](dds::Received<idl::KinematicsReply>&& r) {
        {
          std::lock_guard<std::mutex> lock(m);
          got = r.data.header().request().request_id();
        }
        cv.notify_one();
      });
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while ((out.matched() == 0 || in.matched() == 0) && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (out.matched() == 0 || in.matched() == 0) {
    throw std::runtime_error("ping-pong: the pong process was not discovered");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // both sides matched both ways
  idl::KinematicsRequest req = ping;
  req.header().client_id("bench-ping");
  std::vector<double> t;
  lost = 0;
  for (long i = 0; i < n + n / 10 + 10; ++i) {
    const std::uint64_t id = static_cast<std::uint64_t>(i + 1);
    req.header().request_id(id);
    const auto t0 = Clock::now();
    out.write(req);
    std::unique_lock<std::mutex> lock(m);
    while (got != id) {
      if (!cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return got == id; })) {
        ++lost;
        lock.unlock();
        out.write(req);
        lock.lock();
      }
    }
    const double us = us_since(t0);
    if (i >= n / 10 + 10) t.push_back(us);
  }
  return stats(t);
}

}  // namespace

int run(int argc, char** argv) {
  const long calls = arg_long(argc, argv, "--calls", 2000);
  const long plans = arg_long(argc, argv, "--plans", 10);
  const int population = static_cast<int>(arg_long(argc, argv, "--population", 50));
  const int iterations = static_cast<int>(arg_long(argc, argv, "--iterations", 50));
  const int domain = static_cast<int>(arg_long(argc, argv, "--domain", 200 + getpid() % 30));
  const std::string profile = arg_str(argc, argv, "--profile", dds::profiles::kParticipantShm);
  setenv("DELTA_DDS_PROFILE", profile.c_str(), 1);  // every process of the run (env inherited)
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--pong") return pong(domain);

  const std::string dir = (std::filesystem::temp_directory_path() / ("delta-bench-" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  const std::vector<std::string> args{"--domain", std::to_string(domain)};
  testing::Process kin(DELTA_KINEMATICS_EXE, args, dir + "/kinematics.log");
  testing::Process planner(DELTA_PLANNER_EXE, args, dir + "/planner.log");

  planning::TaskConfig cfg = planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  cfg.optimizer.population = population;
  cfg.optimizer.iterations = iterations;

  std::printf("DDS benchmarks: Fast DDS 2.9.1, loopback, domain %d, participant profile %s, %u cores\n\n",
              domain, profile.c_str(), std::thread::hardware_concurrency());
  std::printf("| %-46s | %6s | %10s | %10s | %10s | %10s | unit |\n", "measurement", "n", "p50", "p99", "max", "mean");
  std::printf("|%s|%s|%s|%s|%s|%s|------|\n", std::string(48, '-').c_str(), std::string(8, '-').c_str(),
              std::string(12, '-').c_str(), std::string(12, '-').c_str(), std::string(12, '-').c_str(),
              std::string(12, '-').c_str());
  {
    dds::Participant p({domain, "bench-client", ""});
    dds::ClientOptions o;
    o.request_profile = dds::profiles::kRequestFast;
    KinClient client(p, "kinematics", dds::topics::kKinematicsRequest, dds::topics::kKinematicsReply, o,
                     dds::make_client_id("bench"));
    KinClient hot(p, "kinematics", dds::topics::kKinematicsHotRequest, dds::topics::kKinematicsHotReply,
                  dds::hot_path_options(), dds::make_client_id("bench-hot"));
    if (!client.wait_for_service(std::chrono::seconds(30)) || !hot.wait_for_service(std::chrono::seconds(30))) {
      std::fprintf(stderr, "no kinematics service (see %s)\n", dir.c_str());
      return 1;
    }
    idl::KinematicsRequest ik;
    ik.op(idl::KINEMATICS_IK);
    ik.geometry(dds::to_idl(cfg.geometry));
    ik.inputs().push_back(dds::to_idl(cfg.key_points[2]));
    auto run = [&](KinClient& c, idl::KinematicsRequest base, long n) {
      std::vector<double> t;
      for (long i = 0; i < n + n / 10 + 10; ++i) {
        idl::KinematicsRequest req = base;
        const auto t0 = Clock::now();
        auto r = c.call(req, std::chrono::seconds(30));
        const double us = us_since(t0);
        if (!r.ok() || r.reply->header().status() != idl::STATUS_OK) {
          throw std::runtime_error(std::string("call failed: ") +
                                   (r.ok() ? r.reply->header().message().to_string() : r.error.message));
        }
        if (i >= n / 10 + 10) t.push_back(us);  // after the warm-up
      }
      return stats(t);
    };
    // The floor and the IK round trip, interleaved in rounds so that both see the same machine.
    testing::Process pong_proc("/proc/self/exe",
                               {"--pong", "--domain", std::to_string(domain), "--profile", profile},
                               dir + "/pong.log");
    std::vector<double> ping_p50, ik_p50, ratios;
    Stats floor_s, ik_s, reliable_s;
    long lost = 0, lost_round = 0;
    const int rounds = 5;
    for (int round = 0; round < rounds; ++round) {
      const Stats f = ping_pong(domain, ik, calls / rounds, lost_round);
      lost += lost_round;
      const Stats k = run(hot, ik, calls / rounds);
      const Stats rel = run(client, ik, calls / rounds);
      ping_p50.push_back(f.p50);
      ik_p50.push_back(k.p50);
      ratios.push_back(k.p50 / f.p50);
      if (round == rounds - 1) {
        floor_s = f;
        ik_s = k;
        reliable_s = rel;
      }
    }
    pong_proc.stop();
    std::string per_round;
    for (int i = 0; i < rounds; ++i) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%.0f/%.0f", i ? ", " : "", ik_p50[i], ping_p50[i]);
      per_round += buf;
    }
    std::sort(ping_p50.begin(), ping_p50.end());
    std::sort(ik_p50.begin(), ik_p50.end());
    std::sort(ratios.begin(), ratios.end());
    row("raw ping-pong (IK payload, callback, best effort)", floor_s, "us");
    row("kinematics IK round trip, hot path (1 point)", ik_s, "us");
    row("kinematics IK round trip, reliable topics", reliable_s, "us");
    const double ratio = ratios[rounds / 2];
    const planning::Baseline b = planning::compute_baseline(cfg);
    idl::KinematicsRequest v;
    v.op(idl::KINEMATICS_VERIFY);
    v.geometry(dds::to_idl(cfg.geometry));
    v.limits(dds::to_idl(cfg.limits));
    v.trajectory(dds::to_idl_trajectory(cfg.key_points, b.intervals_s));
    v.dense_step_s(1e-4);
    row("kinematics VERIFY round trip (baseline, 1e-4 s)", run(client, v, std::max(20L, calls / 50)), "us");
    std::printf("\nLatency ratio: kinematics IK p50 (hot path) / raw ping-pong p50 = %.2f, the median of "
                "%d interleaved rounds (IK/ping p50 us per round: %s; medians %.1f / %.1f us; target <= "
                "1.5; %ld pings and %ld requests repeated)\n\n",
                ratio, rounds, per_round.c_str(), ik_p50[rounds / 2], ping_p50[rounds / 2], lost,
                hot.retries());
  }
  {
    planning::PlanOptions opt;
    opt.algorithm.population = population;
    std::vector<double> local, remote, server, added, warm, warm_added;
    // A warm client: one participant, discovered once (what a long-lived client pays per plan).
    dds::Participant wp({domain, "bench-plan-client", ""});
    dds::ClientOptions wo;
    wo.request_profile = dds::profiles::kRequestFast;  // as deltactl's plan client
    PlanClient warm_client(wp, "planner", dds::topics::kPlanRequest, dds::topics::kPlanReply, wo,
                           dds::make_client_id("bench-plan"));
    if (!warm_client.wait_for_service(std::chrono::seconds(30))) {
      std::fprintf(stderr, "no planner service (see %s)\n", dir.c_str());
      return 1;
    }
    deltactl::RemoteOptions ro;
    ro.domain = domain;
    ro.discovery_timeout_s = 30;
    for (long i = 0; i < plans + 1; ++i) {
      cfg.optimizer.seed = static_cast<std::uint64_t>(100 + i);
      auto t0 = Clock::now();
      const planning::PlanResult l = planning::plan(cfg, opt);
      (void)kinematics_service::handle(planner_service::verify_request(cfg, l));  // as over DDS
      const double tl = us_since(t0);
      std::ostringstream sink;
      t0 = Clock::now();
      const deltactl::RemotePlan r = deltactl::remote_plan(cfg, opt, {}, ro, deltactl::ProgressStyle::none, sink);
      const double tr = us_since(t0);
      if (!r.replied || r.status != "ok") {
        std::fprintf(stderr, "remote plan failed: %s%s\n", r.error.c_str(), r.message.c_str());
        return 1;
      }
      if (r.result.decision != l.decision) std::fprintf(stderr, "warning: remote plan differs from local\n");
      idl::PlanRequest req;
      optim::AlgorithmOptions a = opt.algorithm;
      req.task(dds::to_idl(cfg, a));
      req.islands().islands(1);
      req.islands().migration_interval(cfg.optimizer.iterations);
      t0 = Clock::now();
      auto wr = warm_client.call(req, std::chrono::seconds(600));
      const double tw = us_since(t0);
      if (!wr.ok() || wr.reply->header().status() != idl::STATUS_OK) {
        std::fprintf(stderr, "warm plan failed\n");
        return 1;
      }
      if (i == 0) continue;  // warm-up
      local.push_back(tl / 1000);
      remote.push_back(tr / 1000);
      server.push_back(r.result.wall_time_ms);
      added.push_back((tr - tl) / 1000);
      warm.push_back(tw / 1000);
      warm_added.push_back((tw - tl) / 1000);
    }
    // The fixed cost: the baseline only (algorithm none, a few ms of compute), warm client.
    std::vector<double> none_local, none_warm, none_added;
    planning::TaskConfig base_cfg = cfg;
    base_cfg.optimizer.algorithm = "none";
    for (long i = 0; i < 2 * plans + 1; ++i) {
      base_cfg.optimizer.seed = static_cast<std::uint64_t>(500 + i);
      auto t0 = Clock::now();
      const planning::PlanResult l = planning::plan(base_cfg, opt);
      (void)kinematics_service::handle(planner_service::verify_request(base_cfg, l));
      const double tl = us_since(t0);
      idl::PlanRequest req;
      req.task(dds::to_idl(base_cfg, opt.algorithm));
      req.islands().islands(1);
      req.islands().migration_interval(base_cfg.optimizer.iterations);
      t0 = Clock::now();
      auto wr = warm_client.call(req, std::chrono::seconds(600));
      const double tw = us_since(t0);
      if (!wr.ok() || wr.reply->header().status() != idl::STATUS_OK) return 1;
      if (i == 0) continue;
      none_local.push_back(tl / 1000);
      none_warm.push_back(tw / 1000);
      none_added.push_back((tw - tl) / 1000);
    }
    row("baseline only (none) in-process + verification", stats(none_local), "ms");
    row("baseline only (none) over DDS, warm client", stats(none_warm), "ms");
    row("baseline only (none) added: warm - local", stats(none_added), "ms");
    const std::string what = "plan " + std::to_string(population) + "x" + std::to_string(iterations);
    row(what + " in-process + verification", stats(local), "ms");
    row(what + " over DDS (deltactl remote_plan)", stats(remote), "ms");
    row(what + " planner's own time (in the service)", stats(server), "ms");
    row(what + " added: new client (remote - local)", stats(added), "ms");
    row(what + " over DDS, warm client", stats(warm), "ms");
    row(what + " added: warm client (warm - local)", stats(warm_added), "ms");
    // On a loaded machine the compute of one run varies by more than the DDS cost: the medians'
    // and the minima's differences are printed beside the median of the per-plan differences.
    auto low = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); };
    std::printf("\nPlan over DDS adds (warm client, target <= 2 ms): %s %.2f ms, baseline only %.2f ms "
                "(median of the per-plan differences); medians' difference %.2f / %.2f ms; minima's "
                "difference %.2f / %.2f ms\n",
                what.c_str(), stats(warm_added).p50, stats(none_added).p50,
                stats(warm).p50 - stats(local).p50, stats(none_warm).p50 - stats(none_local).p50,
                low(warm) - low(local), low(none_warm) - low(none_local));
  }
  std::printf("\nBoth DDS paths include the planner's call to the kinematics service for the dense\n"
              "verification (see the VERIFY row); the in-process figures include the same\n"
              "verification in-process (kinematics_service::handle of the planner's VERIFY request),\n"
              "so 'added' is what DDS costs. 'new client' is deltactl's path: a participant\n"
              "created and the planner discovered for every plan; 'warm client' keeps one.\n");
  planner.stop();
  kin.stop();
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace delta::bench

// A failure throws, so that the services started by run() are stopped by their destructors (an
// exit() from inside run() left them running).
int main(int argc, char** argv) {
  try {
    return delta::bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dds: %s\n", e.what());
    return 1;
  }
}
