// delta-executor: streams checked plans as joint setpoints to the drives (docs/executor.md).
//   delta-executor [--domain N] [--realtime] [--quiet] [--security DIR]
// DDS domain from --domain or DELTA_DOMAIN; stops cleanly on SIGINT/SIGTERM (a running
// execution is first brought to rest).

#include <cstring>
#include <iostream>
#include <string>

#include "dds/participant.hpp"
#include "dds/security.hpp"
#include "dds/shutdown.hpp"
#include "executor_service.hpp"

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(
      delta::dds::kServiceExitDeadline,
      "executor");  // first: every later thread inherits the blocked signals
  try {
    delta::dds::ParticipantOptions po;
    po.name = "executor";
    delta::exec::ExecutorConfig cfg;
    delta::dds::set_default_security_role("executor");
    std::string robot_path = delta::sim::default_robot_config_path();
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (delta::dds::parse_security_option(argc, argv, i)) {
      } else if (a == "--domain" && i + 1 < argc) {
        po.domain = delta::dds::parse_domain(argv[++i]);
      } else if (a == "--robot" && i + 1 < argc) {
        robot_path = argv[++i];
      } else if (a == "--realtime") {
        cfg.realtime = true;
      } else if (a == "--quiet") {
        cfg.verbose = false;
      } else if (a == "--help" || a == "-h") {
        std::cout << "usage: delta-executor [--domain N] [--robot FILE] [--realtime] [--quiet]\n"
                     "  --domain N   DDS domain (default DELTA_DOMAIN or 0)\n"
                     "  --robot FILE robot config (default $DELTA_ROBOT_CONFIG or "
                     "deploy/config/robot.yaml)\n"
                     "  --realtime   stream from a SCHED_FIFO thread (needs the permission)\n"
                     "  --quiet      no log line per execution\n"
                  << delta::dds::security_usage();
        return 0;
      } else {
        std::cerr << "executor: unknown argument '" << a << "' (see --help)\n";
        return 2;
      }
    }
    cfg.robot = delta::sim::load_robot_config(robot_path);
    delta::dds::Participant participant(po);
    delta::exec::ExecutorService service(participant, cfg);
    std::cerr << "executor: serving on DDS domain " << participant.domain() << ", robot config "
              << robot_path << "\n";
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    std::cerr << "executor: shutting down (signal " << shutdown.signal_number() << ")\n";
    service.stop();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "executor: " << e.what() << "\n";
    return 1;
  }
}
