// delta-kinematics: IK, FK and dense trajectory verification over DDS.

#include <chrono>
#include <exception>
#include <string>

#include "dds/service_cli.hpp"
#include "dds/shutdown.hpp"
#include "kinematics_service.hpp"

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(
      delta::dds::kServiceExitDeadline,
      "kinematics");  // first: every later thread inherits the signal mask
  const auto cli = delta::dds::parse_service_cli(
      argc, argv, "delta-kinematics",
      "Kinematics service: IK, FK and dense trajectory verification (delta/kinematics/*).", 2);
  try {
    delta::dds::Participant participant({cli.domain, "delta-kinematics", ""});
    delta::kinematics_service::KinematicsService service(participant, cli.threads);
    delta::dds::log_line("kinematics", "ready on DDS domain " + std::to_string(cli.domain) +
                                           " with " + std::to_string(cli.threads) + " threads");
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
