// delta-belt: the simulated belt and vision system. Publishes every object that appears on the
// belt on delta/belt/objects (id, position at a time stamp, belt velocity, place target), seeded.
//   delta-belt [--domain N] [--name S] [--seed N] [--speed V] [--rate R] [--spread W]
//              [--entry X,Y,Z] [--place X,Y,Z] [--count N] [--tags A,B] [--security DIR]
// Stops on SIGINT/SIGTERM, or after --count objects.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "belt_service.hpp"
#include "dds/security.hpp"
#include "dds/service_cli.hpp"
#include "dds/shutdown.hpp"
#include "planning/config.hpp"
#include "planning/json.hpp"

namespace {

using delta::dds::CliOption;

/// "X,Y,Z" [m] (dds::flag_point: the error names the flag).
delta::Vec3 point(const std::string& flag, const std::string& text) {
  const auto p = delta::dds::flag_point(flag, text);
  return delta::Vec3(p[0], p[1], p[2]);
}

/// An integer in [0, 2^64); throws ConfigError naming the flag.
std::uint64_t unsigned_integer(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || text[0] == '-' || text[0] == '+')
    throw delta::planning::ConfigError(flag, "'" + text + "'", "an integer in [0, 2^64)");
  return v;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) out.push_back(part);
  if (text.back() == ',') out.emplace_back();
  return out;
}

delta::belt::BeltConfig config_of(const delta::dds::ServiceCli& cli) {
  delta::belt::BeltConfig c;
  c.name = cli.values.at("--name");
  c.seed = unsigned_integer("--seed", cli.values.at("--seed"));
  c.speed_m_s = delta::dds::flag_number("--speed", cli.values.at("--speed"));
  c.rate_hz = delta::dds::flag_number("--rate", cli.values.at("--rate"));
  c.spread_m = delta::dds::flag_number("--spread", cli.values.at("--spread"));
  c.entry_m = point("--entry", cli.values.at("--entry"));
  c.place_m = point("--place", cli.values.at("--place"));
  const std::string count = cli.values.at("--count");
  c.count = count.empty() || count[0] == '-'
                ? -1
                : static_cast<long long>(
                      std::min<std::uint64_t>(unsigned_integer("--count", count), 2000000000ULL));
  if (c.count < 0)
    throw delta::planning::ConfigError("--count", "'" + count + "'",
                                       "an integer in [0, 1000000000]");
  c.tags = split(cli.values.at("--tags"));
  delta::belt::validate(c);  // the ranges live there, with the messages
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  delta::dds::ShutdownSignal shutdown(delta::dds::kServiceExitDeadline, "belt");
  // The belt is simulated cell hardware: it joins with the simrobot identity unless told otherwise.
  if (!std::getenv("DELTA_SECURITY_ROLE")) delta::dds::set_security_options("", "simrobot", "");
  const auto cli = delta::dds::parse_service_cli(
      argc, argv, "delta-belt",
      "Simulated belt and vision: publishes the objects on the belt (delta/belt/objects).", 1,
      {{"--name", "S", "the belt's name on the topic", "belt1"},
       {"--seed", "N", "seed of the lateral offsets", "1"},
       {"--speed", "V", "belt speed along +x [m/s], [0, 2]", "0.2"},
       {"--rate", "R", "objects per second, (0, 50]", "2"},
       {"--spread", "W", "width of the lateral band of objects [m], [0, 0.6]", "0.2"},
       {"--entry", "X,Y,Z", "where objects appear (the band's centre) [m]", "-0.4,0.15,-1.25"},
       {"--place", "X,Y,Z", "place target [m], reachable", "-0.02,-0.30,-1.25"},
       {"--count", "N", "stop after N objects (0: until stopped)", "0"},
       {"--tags", "A,B", "free labels, at most 4 of 1-31 characters", ""}});
  delta::belt::BeltConfig config;
  try {
    config = config_of(cli);
  } catch (const std::invalid_argument& e) {
    std::cerr << "delta-belt: " << e.what() << "\n";
    return 2;
  }
  try {
    delta::dds::Participant participant({cli.domain, "delta-belt", ""});
    delta::belt::BeltService service(participant, config);
    delta::dds::log_line("belt", "ready on DDS domain " + std::to_string(cli.domain) + ": belt '" +
                                     config.name + "', seed " + std::to_string(config.seed) + ", " +
                                     delta::planning::format_double(config.speed_m_s) + " m/s, " +
                                     delta::planning::format_double(config.rate_hz) +
                                     " objects/s, spread " +
                                     delta::planning::format_double(config.spread_m) + " m");
    service.run(shutdown);
    delta::dds::log_line(
        "belt",
        "stopping" +
            (shutdown.signal_number() ? " (signal " + std::to_string(shutdown.signal_number()) + ")"
                                      : std::string(" (count reached)")) +
            ", published " + std::to_string(service.published()));
  } catch (const std::exception& e) {
    delta::dds::log_line("belt", std::string("fatal: ") + e.what());
    return 1;
  }
  return 0;
}
