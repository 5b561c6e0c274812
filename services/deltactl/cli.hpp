#pragma once
// deltactl's shared command-line plumbing: flag parsing with errors that name the flag, status
// codes with their exit codes, and the one-JSON-object / human output convention.

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "math/geometry.hpp"

namespace delta::deltactl {

/// Exit codes shared by every command (and the remote modes).
enum class Exit : int {
  ok = 0,
  failed = 1,    ///< an expected negative outcome: unreachable, limits_violated
  invalid = 2,   ///< invalid_argument, config_error
  no_reply = 3,  ///< a remote service did not answer
  io_error = 4,  ///< a file could not be read or written
  internal = 5,  ///< a bug: an unexpected exception
  interrupted = 130,  ///< SIGINT/SIGTERM: the remote request was cancelled
};

/// Longest timeout any command accepts [s] (one week).
inline constexpr double kMaxTimeoutS = 604800.0;

/// An error that ends a command: a status code (JSON "status") and a message.
class CliError : public std::runtime_error {
 public:
  CliError(std::string status, const std::string& message, Exit exit)
      : std::runtime_error(message), status_(std::move(status)), exit_(exit) {}
  const std::string& status() const { return status_; }
  Exit exit() const { return exit_; }

 private:
  std::string status_;
  Exit exit_;
};

/// An invalid_argument CliError.
CliError usage_error(const std::string& message);

/// One flag a command accepts: its name (with the dashes) and its number of values.
struct FlagSpec {
  std::string name;  ///< e.g. "--point"
  int values = 0;    ///< 0 = a switch
  std::string help;  ///< e.g. "X Y Z  platform position [m]"
};

/// Parsed flags of one command. Unknown flags, positional words, missing or repeated values are
/// errors that name the flag.
class Args {
 public:
  Args(const std::vector<std::string>& words, const std::vector<FlagSpec>& spec);

  bool has(const std::string& flag) const { return values_.count(flag) != 0; }
  /// The i-th value of a flag (throws if absent).
  const std::string& text(const std::string& flag, int i = 0) const;
  /// A finite number (throws naming the flag and the text otherwise).
  double number(const std::string& flag, int i = 0) const;
  /// A timeout in seconds: a number in (0, kMaxTimeoutS] (every command's --timeout alike).
  double timeout_seconds(const std::string& flag) const;
  /// An integer in [lo, hi].
  std::int64_t integer(const std::string& flag, std::int64_t lo, std::int64_t hi) const;
  /// An unsigned 64-bit integer.
  std::uint64_t unsigned_integer(const std::string& flag) const;
  /// Three numbers as a vector.
  Vec3 vec3(const std::string& flag) const;
  /// Requires the flag (throws "missing --flag").
  void require(const std::string& flag) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
};

/// True if `--json` is among the words (checked before parsing so errors are JSON too).
bool wants_json(const std::vector<std::string>& words);

/// Usage text of a command from its flags.
std::string usage(const std::string& command, const std::string& summary,
                  const std::vector<FlagSpec>& spec);

/// Runs `body` with the shared error handling: a CliError, planning::ConfigError (config_error),
/// planning::IoError (io_error), std::invalid_argument (invalid_argument) or any other exception
/// (internal) is printed as `{"status":...,"message":...}` on stdout with --json, or as
/// "deltactl <command>: <status>: <message>" on stderr, and turned into its exit code.
/// `--help` prints the usage and returns 0.
int run_command(const std::string& command, const std::string& summary,
                const std::vector<FlagSpec>& spec, const std::vector<std::string>& words,
                const std::function<int(const Args&, bool json)>& body);

/// The geometry of `--config FILE`, or the default geometry (docs/design.md §3) without it.
DeltaGeometry geometry_of(const Args& args);

/// "[a, b, c]" with `precision` decimals (human output).
std::string fixed(const Vec3& v, int precision);

/// Prints one JSON object line on stdout.
void print_json(const std::string& object);

}  // namespace delta::deltactl
