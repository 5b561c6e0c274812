// Setpoint period jitter of the executor (printed figures, not a test): starts delta-simrobot and
// delta-executor on a private DDS domain, runs a plan several times in real time, and prints the
// wall-clock period between setpoints (p50, p99, max) that the executor measured, per run and over
// all runs. The executor streams with absolute deadlines on a steady clock (docs/executor.md).
//   bench_setpoint_jitter [--runs N] [--duration S] [--realtime] [--domain N]

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "ExecutionPubSubTypes.h"
#include "dds/exec_convert.hpp"
#include "dds/request_reply.hpp"
#include "process.hpp"
#include "sim_fixtures.hpp"

using namespace std::chrono_literals;
using ExecClient = delta::dds::Client<delta::idl::ExecuteRequestPubSubType, delta::idl::ExecutionStatusPubSubType>;

int main(int argc, char** argv) {
  int runs = 5, domain = 200 + static_cast<int>(getpid() % 30);
  double duration = 3.0;
  bool realtime = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--domain" && i + 1 < argc) domain = std::atoi(argv[++i]);
    else if (a == "--realtime") realtime = true;
    else {
      std::cerr << "usage: bench_setpoint_jitter [--runs N] [--duration S>=2.6] [--realtime] [--domain N]\n";
      return 2;
    }
  }
  const auto dir = std::filesystem::temp_directory_path() / ("delta-bench-jitter-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::string> dom{"--domain", std::to_string(domain)};
  std::vector<std::string> exec_args = dom;
  if (realtime) exec_args.push_back("--realtime");
  exec_args.push_back("--quiet");
  delta::testing::Process robot(DELTA_SIMROBOT_EXE, dom, (dir / "simrobot.log").string());
  delta::testing::Process executor(DELTA_EXECUTOR_EXE, exec_args, (dir / "executor.log").string());
  int rc = 0;
  {
    delta::dds::Participant participant({domain, "bench-jitter", ""});
    ExecClient client(participant, "executor", delta::dds::topics::kExecRequest,
                      delta::dds::topics::kExecStatus, {}, delta::dds::make_client_id("bench"));
    if (!client.wait_for_service(10s)) {
      std::cerr << "bench: no executor on domain " << domain << " (see " << dir << ")\n";
      return 1;
    }
    std::printf("setpoint period at 1 kHz (target 1000 us), %s, %d runs of a %.1f s plan\n",
                realtime ? "SCHED_FIFO streaming thread" : "normal priority", runs, duration);
    std::printf("%4s %10s %10s %10s %10s %12s\n", "run", "p50_us", "p99_us", "max_us", "states", "setpoints");
    std::vector<double> p50, p99, mx;
    for (int r = 0; r < runs; ++r) {
      delta::idl::ExecuteRequest req =
          delta::exec::make_request(delta::sim::test::door_plan(duration), 1.0, 1000.0, 0.5, "bench");
      if (client.send(req)) return 1;
      delta::idl::ExecutionStatus fin;
      bool done = false;
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(static_cast<int>(duration) + 60);
      while (!done && std::chrono::steady_clock::now() < end) {
        auto rep = client.wait(req.header().request_id(), 1s);
        if (rep.ok() && delta::exec::is_final(rep.reply->state())) fin = *rep.reply, done = true;
      }
      if (!done || fin.state() != delta::idl::EXECUTION_DONE) {
        std::cerr << "bench: run " << r << " did not finish: " << fin.header().message() << "\n";
        rc = 1;
        break;
      }
      p50.push_back(fin.setpoint_period_p50_s() * 1e6);
      p99.push_back(fin.setpoint_period_p99_s() * 1e6);
      mx.push_back(fin.setpoint_period_max_s() * 1e6);
      std::printf("%4d %10.1f %10.1f %10.1f %10llu %12llu\n", r, p50.back(), p99.back(), mx.back(),
                  static_cast<unsigned long long>(fin.states_received()),
                  static_cast<unsigned long long>(fin.setpoints_sent()));
    }
    if (!p50.empty()) {
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      std::printf("median over runs: p50 %.1f us, p99 %.1f us; worst max %.1f us\n", median(p50), median(p99),
                  *std::max_element(mx.begin(), mx.end()));
    }
  }
  executor.stop();
  robot.stop();
  std::error_code ec;
  if (rc == 0) std::filesystem::remove_all(dir, ec);
  return rc;
}
