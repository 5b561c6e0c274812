// delta-kinematics: IK, FK and dense trajectory verification over DDS.

#include <chrono>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "dds/service_cli.hpp"
#include "dds/shutdown.hpp"
#include "kinematics_service.hpp"

namespace {

/// Removes the hidden test-only flag --inject-delay-ms N (every request held N ms before it is
/// computed: tests kill the service mid-call) from argv; exits 2 on a bad value.
std::chrono::milliseconds take_hidden_flags(int& argc, char** argv) {
  long delay_ms = 0;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) != "--inject-delay-ms") {
      argv[out++] = argv[i];
      continue;
    }
    char* end = nullptr;
    const long v = i + 1 < argc ? std::strtol(argv[i + 1], &end, 10) : -1;
    if (i + 1 >= argc || *argv[i + 1] == '\0' || *end != '\0' || v < 1 || v > 600000) {
      std::cerr << "delta-kinematics: --inject-delay-ms = '" << (i + 1 < argc ? argv[i + 1] : "")
                << "': expected an integer in [1, 600000]\n";
      std::exit(2);
    }
    delay_ms = v;
    ++i;
  }
  argc = out;
  argv[argc] = nullptr;
  return std::chrono::milliseconds(delay_ms);
}

}  // namespace

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(
      delta::dds::kServiceExitDeadline,
      "kinematics");  // first: every later thread inherits the signal mask
  const std::chrono::milliseconds inject_delay = take_hidden_flags(argc, argv);
  const auto cli = delta::dds::parse_service_cli(
      argc, argv, "delta-kinematics",
      "Kinematics service: IK, FK and dense trajectory verification (delta/kinematics/*).", 2);
  try {
    delta::dds::Participant participant({cli.domain, "delta-kinematics", ""});
    delta::kinematics_service::KinematicsService service(participant, cli.threads, inject_delay);
    delta::dds::log_line("kinematics", "ready on DDS domain " + std::to_string(cli.domain) +
                                           " with " + std::to_string(cli.threads) + " threads" +
                                           (inject_delay.count() > 0
                                                ? ", holding every request " +
                                                      std::to_string(inject_delay.count()) + " ms"
                                                : std::string()));
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    delta::dds::log_line("kinematics", "stopping (signal " + std::to_string(shutdown.signal_number()) +
                                           "), served " + std::to_string(service.served()) +
                                               ", repeats " + std::to_string(service.repeats()));
  } catch (const std::exception& e) {
    delta::dds::log_line("kinematics", std::string("fatal: ") + e.what());
    return 1;
  }
  return 0;
}
