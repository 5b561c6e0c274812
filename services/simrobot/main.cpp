// delta-simrobot: the simulated Delta robot (servo per joint + platform vibration mode) on DDS.
//   delta-simrobot [--domain N] [--home X,Y,Z] [--servo-hz F] [--servo-zeta Z] [--mode-hz F]
//            [--mode-zeta Z] [--no-velocity-ff] [--accel-ff] [--substep S] [--security DIR]
// Stops cleanly on SIGINT/SIGTERM.

#include <iostream>
#include <sstream>
#include <string>

#include "dds/participant.hpp"
#include "dds/security.hpp"
#include "dds/service_cli.hpp"
#include "dds/shutdown.hpp"
#include "math/kinematics.hpp"
#include "simrobot_node.hpp"

namespace {

double number(const std::string& flag, const std::string& text) {
  return delta::dds::flag_number(flag, text);
}

delta::Vec3 point(const std::string& flag, const std::string& text) {
  const auto p = delta::dds::flag_point(flag, text);
  return delta::Vec3(p[0], p[1], p[2]);
}

}  // namespace

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(delta::dds::kServiceExitDeadline, "simrobot");
  try {
    delta::dds::ParticipantOptions po;
    po.name = "simrobot";
    delta::sim::SimParams params;
    delta::Vec3 home(0.0, 0.0, -1.2);
    delta::dds::set_default_security_role("simrobot");
    std::string robot_path = delta::sim::default_robot_config_path();
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (delta::dds::parse_security_option(argc, argv, i)) continue;
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
        return argv[++i];
      };
      if (a == "--domain")
        po.domain = delta::dds::parse_domain(value());
      else if (a == "--home")
        home = point(a, value());
      else if (a == "--robot")
        robot_path = value();
      else if (a == "--servo-hz")
        params.servo.natural_frequency_hz = number(a, value());
      else if (a == "--servo-zeta")
        params.servo.damping_ratio = number(a, value());
      else if (a == "--mode-hz")
        params.mode.frequency_hz = number(a, value());
      else if (a == "--mode-zeta")
        params.mode.damping_ratio = number(a, value());
      else if (a == "--substep")
        params.substep_s = number(a, value());
      else if (a == "--no-velocity-ff")
        params.servo.velocity_feedforward = false;
      else if (a == "--accel-ff")
        params.servo.acceleration_feedforward = true;
      else if (a == "--help" || a == "-h") {
        std::cout << "usage: delta-simrobot [--domain N] [--home X,Y,Z] [--servo-hz 30] [--servo-zeta 0.7]\n"
                     "                [--mode-hz 12] [--mode-zeta 0.02] [--no-velocity-ff] [--accel-ff]\n"
                     "                [--substep 1e-4]\n"
                  << delta::dds::security_usage();
        std::cout
            << "usage: delta-simrobot [--domain N] [--robot FILE] [--home X,Y,Z] [--servo-hz 30]\n"
               "                [--servo-zeta 0.7]\n"
               "                [--mode-hz 12] [--mode-zeta 0.02] [--no-velocity-ff] [--accel-ff]\n"
               "                [--substep 1e-4]\n";
        return 0;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "' (see --help)");
      }
    }
    delta::sim::validate(params);
    const delta::sim::RobotConfig robot = delta::sim::load_robot_config(robot_path);
    const delta::IkResult ik = delta::inverse_kinematics(robot.geometry, home);
    if (!ik.ok()) throw std::invalid_argument("--home: " + ik.message);
    for (int j = 0; j < 3; ++j)
      if (ik.joints_rad[j] < robot.q_min_rad || ik.joints_rad[j] > robot.q_max_rad)
        throw std::invalid_argument("--home: joint " + std::to_string(j + 1) +
                                    " outside the robot's joint_range_deg (" + robot_path + ")");
    delta::dds::Participant participant(po);
    delta::simrobot::SimRobotNode node(participant, robot, params, ik.joints_rad);
    std::cerr << "simrobot: on DDS domain " << participant.domain() << ", robot config "
              << robot_path << ", following executor '" << robot.executor << "', servo "
              << params.servo.natural_frequency_hz << " Hz, platform mode "
              << params.mode.frequency_hz << " Hz\n";
    node.run(shutdown);
    std::cerr << "simrobot: shutting down; " << node.setpoints_applied() << " setpoints applied, "
              << node.setpoints_missed() << " missed, " << node.setpoints_rejected()
              << " rejected\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "simrobot: " << e.what() << "\n";
    return 1;
  }
}
