#pragma once
// Shared command line and logging of the service processes (planner, kinematics, worker, ...).

#include <array>
#include <map>
#include <string>
#include <vector>

namespace delta::dds {

/// One extra option of a service: "--name VALUE".
struct CliOption {
  std::string name;          ///< e.g. "--max-workers"
  std::string value_name;    ///< e.g. "N"
  std::string help;          ///< one line
  std::string default_value; ///< "" = none
};

/// Parsed command line: --domain N (default $DELTA_DOMAIN or 0), --threads N, the extras.
struct ServiceCli {
  int domain = 0;                            ///< DDS domain id
  int threads = 1;                           ///< worker threads
  std::map<std::string, std::string> values; ///< extra options by name (with defaults)
  /// An extra option as an integer in [lo, hi]; throws std::invalid_argument naming it.
  long integer(const std::string& name, long lo, long hi) const;
  /// An extra option as a finite number in [lo, hi]; throws std::invalid_argument naming it.
  double number(const std::string& name, double lo, double hi) const;
};

/// A number given to a flag (the whole text); throws std::invalid_argument
/// "FLAG: got 'TEXT'; allowed: a number". Its range is the caller's.
double flag_number(const std::string& flag, const std::string& text);
/// "X,Y,Z" given to a flag, three numbers [m]; throws std::invalid_argument
/// "FLAG: got 'TEXT'; allowed: X,Y,Z in m".
std::array<double, 3> flag_point(const std::string& flag, const std::string& text);

/// Parses argv. --help prints usage and exits 0; a bad option prints the error and exits 2.
ServiceCli parse_service_cli(int argc, char** argv, const std::string& service,
                             const std::string& description, int default_threads,
                             const std::vector<CliOption>& extras = {});

/// Writes "2024-01-01T12:00:00.123 service: message" to stderr (one line, thread-safe).
void log_line(const std::string& service, const std::string& message);

}  // namespace delta::dds
