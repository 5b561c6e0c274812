// delta-planner: the planning service over DDS.

#include <chrono>
#include <exception>
#include <string>

#include "dds/service_cli.hpp"
#include "dds/shutdown.hpp"
#include "planner_service.hpp"

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(
      delta::dds::kServiceExitDeadline,
      "planner");  // first: every later thread inherits the signal mask
  const auto cli = delta::dds::parse_service_cli(
      argc, argv, "delta-planner",
      "Planning service: PlanRequest -> PlanReply with progress, cancel, verification "
      "(delta/plan/*).",
      2,
      {{"--light-threads", "N",
        "threads of the light lane (cheap plans, beside the --threads heavy ones)", "1"},
       {"--verify-timeout", "S", "seconds to wait for the kinematics service's verification", "10"},
       {"--progress-rate", "HZ", "progress messages per second at most", "20"},
       {"--worker-wait", "S", "islands: a plan's first epoch waits this long for its workers", "2"},
       {"--task-timeout", "S", "islands: the shortest deadline of an island task", "3"},
       {"--first-task-timeout", "S", "islands: a task's deadline before any has come back", "60"},
       {"--deadline-factor", "F", "islands: deadline = F x the plan's slowest time per generation",
        "5"},
       {"--spin-us", "US",
        "islands: wait this long for an epoch's last island yielding the CPU before sleeping",
        "2000"}});
  try {
    delta::planner_service::PlannerOptions o;
    o.threads = cli.threads;
    o.light_threads = static_cast<int>(cli.integer("--light-threads", 1, 64));
    o.verify_timeout = std::chrono::milliseconds(
        static_cast<long>(1000 * cli.number("--verify-timeout", 0.1, 3600)));
    o.progress_rate_hz = cli.number("--progress-rate", 0.1, 1000);
    auto ms = [&](const char* name) {
      return std::chrono::milliseconds(static_cast<long>(1000 * cli.number(name, 0.0, 86400)));
    };
    o.islands.worker_wait = ms("--worker-wait");
    o.islands.min_task_timeout = ms("--task-timeout");
    o.islands.first_task_timeout = ms("--first-task-timeout");
    o.islands.deadline_factor = cli.number("--deadline-factor", 1.0, 1000);
    o.islands.spin =
        std::chrono::microseconds(static_cast<long>(cli.number("--spin-us", 0, 1000000)));
    delta::dds::Participant participant({cli.domain, "delta-planner", ""});
    delta::planner_service::PlannerService service(participant, o);
    delta::dds::log_line("planner", "ready on DDS domain " + std::to_string(cli.domain) + " with " +
                                        std::to_string(cli.threads) + " threads (+ " +
                                        std::to_string(o.light_threads) + " light)");
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    delta::dds::log_line("planner", "stopping (signal " + std::to_string(shutdown.signal_number()) +
                                        "), served " + std::to_string(service.served()));
  } catch (const std::exception& e) {
    delta::dds::log_line("planner", std::string("fatal: ") + e.what());
    return 1;
  }
  return 0;
}
