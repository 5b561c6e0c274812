#include "dds/service_cli.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <mutex>
#include <stdexcept>

#include "dds/participant.hpp"
#include "dds/security.hpp"

namespace delta::dds {

namespace {

long parse_long(const std::string& text, const std::string& what, long lo, long hi) {
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || v < lo || v > hi) {
    throw std::invalid_argument(what + " = '" + text + "': expected an integer in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

void usage(std::ostream& os, const std::string& service, const std::string& description,
           int default_threads, const std::vector<CliOption>& extras) {
  os << "usage: " << service << " [options]\n" << description << "\n\noptions:\n"
     << "  --domain N      DDS domain id in [0, 232] (default $DELTA_DOMAIN or 0)\n"
     << "  --threads N     worker threads (default " << default_threads << ")\n";
  for (const auto& o : extras) {
    std::string left = o.name + " " + o.value_name;
    if (left.size() < 15) left.resize(15, ' ');
    os << "  " << left << " " << o.help;
    if (!o.default_value.empty()) os << " (default " << o.default_value << ")";
    os << "\n";
  }
  os << security_usage();
  os << "  --help          this text\n\nenvironment: DELTA_DOMAIN, DELTA_DDS_PROFILE (participant "
        "profile), DELTA_QOS_FILE / FASTRTPS_DEFAULT_PROFILES_FILE (QoS XML), "
        "ROS_DISCOVERY_SERVER (discovery server address), DELTA_SECURITY, DELTA_SECURITY_ROLE, "
        "DELTA_SECURITY_PROTECTION (DDS-Security)\n";
}

}  // namespace

long ServiceCli::integer(const std::string& name, long lo, long hi) const {
  return parse_long(values.at(name), name, lo, hi);
}

double ServiceCli::number(const std::string& name, double lo, double hi) const {
  const std::string& text = values.at(name);
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
    throw std::invalid_argument(name + " = '" + text + "': expected a number in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

ServiceCli parse_service_cli(int argc, char** argv, const std::string& service,
                             const std::string& description, int default_threads,
                             const std::vector<CliOption>& extras) {
  ServiceCli cli;
  cli.threads = default_threads;
  for (const auto& o : extras) cli.values[o.name] = o.default_value;
  // The DDS-Security role of a service is its name without "delta-" (docs/security.md).
  set_default_security_role(service.rfind("delta-", 0) == 0 ? service.substr(6) : service);
  try {
    cli.domain = domain_from_env();
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(arg + ": missing value");
        return argv[++i];
      };
      if (arg == "--help" || arg == "-h") {
        usage(std::cout, service, description, default_threads, extras);
        std::exit(0);
      } else if (arg == "--domain") {
        cli.domain = parse_domain(value(), "--domain");
      } else if (arg == "--threads") {
        cli.threads = static_cast<int>(parse_long(value(), "--threads", 1, 64));
      } else if (parse_security_option(argc, argv, i)) {
      } else {
        bool known = false;
        for (const auto& o : extras) {
          if (o.name == arg) {
            cli.values[arg] = value();
            known = true;
          }
        }
        if (!known) throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
      }
    }
    security_settings();  // an unknown role or protection is a usage error
  } catch (const std::invalid_argument& e) {
    std::cerr << service << ": " << e.what() << "\n";
    std::exit(2);
  }
  return cli;
}

void log_line(const std::string& service, const std::string& message) {
  static std::mutex mutex;
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const long ms = static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  localtime_r(&t, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &tm);
  std::lock_guard<std::mutex> lock(mutex);
  std::fprintf(stderr, "%s.%03ld %s: %s\n", stamp, ms, service.c_str(), message.c_str());
  std::fflush(stderr);
}

double flag_number(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument(flag + ": got '" + text + "'; allowed: a number");
  return v;
}

std::array<double, 3> flag_point(const std::string& flag, const std::string& text) {
  std::array<double, 3> p{};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(',', start) : text.size();
    bool ok = end != std::string::npos && end > start;
    if (ok) {
      try {
        p[static_cast<std::size_t>(i)] = flag_number(flag, text.substr(start, end - start));
      } catch (const std::invalid_argument&) {
        ok = false;
      }
    }
    if (!ok || (i == 2 && text.find(',', start) != std::string::npos))
      throw std::invalid_argument(flag + ": got '" + text + "'; allowed: X,Y,Z in m");
    start = end + 1;
  }
  return p;
}

}  // namespace delta::dds
