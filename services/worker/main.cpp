// delta-worker: evolves islands of the planner's population over DDS (delta/optim/*).

#include <chrono>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "dds/service_cli.hpp"
#include "dds/shutdown.hpp"
#include "worker_service.hpp"

namespace {

/// Removes the hidden test-only flags (--inject-nan N, --inject-hang N, --inject-malformed N) from
/// argv before the common parser sees them; exits 2 on a bad value.
delta::worker_service::FaultInjection take_hidden_flags(int& argc, char** argv) {
  delta::worker_service::FaultInjection inj;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    long* target = a == "--inject-nan"         ? &inj.nan_from
                   : a == "--inject-hang"      ? &inj.hang_from
                   : a == "--inject-malformed" ? &inj.malformed_from
                                               : nullptr;
    if (!target) {
      argv[out++] = argv[i];
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "delta-worker: " << a << " needs a task number >= 1\n";
      std::exit(2);
    }
    char* end = nullptr;
    const long v = std::strtol(argv[i + 1], &end, 10);
    if (*argv[i + 1] == '\0' || *end != '\0' || v < 1) {
      std::cerr << "delta-worker: " << a << " = '" << argv[i + 1]
                << "': expected an integer >= 1\n";
      std::exit(2);
    }
    *target = v;
    ++i;
  }
  argc = out;
  argv[argc] = nullptr;
  return inj;
}

}  // namespace

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(
      delta::dds::kServiceExitDeadline,
      "worker");  // first: every later thread inherits the signal mask
  const delta::worker_service::FaultInjection inject = take_hidden_flags(argc, argv);
  const auto cli = delta::dds::parse_service_cli(
      argc, argv, "delta-worker",
      "Island worker: evolves the IslandTasks addressed to it (delta/optim/task -> "
      "delta/optim/result) and announces itself with a short liveliness lease "
      "(delta/optim/worker).",
      1,
      {{"--id", "NAME", "worker id (unique on the DDS domain)", ""},
       {"--spin-us", "US",
        "after a task, wait this long for the next one yielding the CPU before sleeping", "2000"}});
  try {
    delta::worker_service::WorkerOptions o;
    o.id = cli.values.at("--id");
    o.threads = cli.threads;
    o.spin = std::chrono::microseconds(static_cast<long>(cli.number("--spin-us", 0, 1000000)));
    o.inject = inject;
    delta::dds::Participant participant({cli.domain, "delta-worker", ""});
    delta::worker_service::WorkerService service(participant, o);
    std::string note;
    if (inject.nan_from) note += ", injecting NaN from task " + std::to_string(inject.nan_from);
    if (inject.hang_from) note += ", hanging from task " + std::to_string(inject.hang_from);
    if (inject.malformed_from)
      note += ", malformed results from task " + std::to_string(inject.malformed_from);
    delta::dds::log_line("worker", service.id() + " ready on DDS domain " +
                                       std::to_string(cli.domain) + " with " +
                                       std::to_string(cli.threads) + " threads" + note);
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    delta::dds::log_line("worker", service.id() + " stopping (signal " +
                                       std::to_string(shutdown.signal_number()) + "), " +
                                       std::to_string(service.tasks_done()) + " tasks done, " +
                                       std::to_string(service.tasks_rejected()) + " rejected");
    service.stop();
  } catch (const std::exception& e) {
    delta::dds::log_line("worker", std::string("fatal: ") + e.what());
    return 1;
  }
  return 0;
}
