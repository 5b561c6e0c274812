#pragma once
// The flags of deltactl's remote modes and the glue between cli.hpp and remote.hpp (header-only,
// so that a build without DDS keeps the flags and says clearly that the mode is not built in).

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli.hpp"
#include "remote.hpp"

namespace delta::deltactl {

/// --security, --security-role, --security-protection (every remote mode; docs/security.md).
inline std::vector<FlagSpec> security_flags() {
  return {{"--security", 1, "DIR  DDS-Security keystore (default $DELTA_SECURITY; none: open DDS)"},
          {"--security-role", 1,
           "ROLE  identity in the keystore (default $DELTA_SECURITY_ROLE or operator)"},
          {"--security-protection", 1,
           "P  encrypt|sign (default $DELTA_SECURITY_PROTECTION or encrypt)"}};
}

/// Hands the security flags to the DDS layer (common/dds/security.hpp reads DELTA_SECURITY,
/// DELTA_SECURITY_ROLE, DELTA_SECURITY_PROTECTION); deltactl's role is "operator" by default.
inline void apply_security_flags(const Args& args) {
  if (args.has("--security")) {
    const std::string dir = args.text("--security");
    if (dir.empty()) throw usage_error("--security: got ''; allowed: a keystore folder");
    setenv("DELTA_SECURITY", dir.c_str(), 1);
  }
  if (args.has("--security-role")) {
    const std::string role = args.text("--security-role");
    const std::string roles = " planner kinematics executor simrobot worker operator monitor ";
    if (role.empty() || role.find(' ') != std::string::npos ||
        roles.find(" " + role + " ") == std::string::npos)
      throw usage_error("--security-role: got '" + role + "'; allowed:" + roles);
    setenv("DELTA_SECURITY_ROLE", role.c_str(), 1);
  }
  if (args.has("--security-protection")) {
    const std::string p = args.text("--security-protection");
    if (p != "encrypt" && p != "sign")
      throw usage_error("--security-protection: got '" + p + "'; allowed: encrypt, sign");
    setenv("DELTA_SECURITY_PROTECTION", p.c_str(), 1);
  }
  setenv("DELTA_SECURITY_ROLE", "operator", 0);
}

/// --domain, --timeout and the security flags (every remote mode).
inline std::vector<FlagSpec> remote_connection_flags() {
  std::vector<FlagSpec> f = {
      {"--domain", 1, "N  DDS domain of the services (default $DELTA_DOMAIN or 0)"},
      {"--timeout", 1, "S  longest wait for the service's reply [s]"}};
  for (auto& s : security_flags()) f.push_back(s);
  return f;
}

/// --remote plus the connection flags (ik, fk, verify).
inline std::vector<FlagSpec> with_remote_flags(std::vector<FlagSpec> spec, const std::string& service) {
  spec.push_back({"--remote", 0, "ask the " + service + " service over DDS instead of computing here"});
  for (auto& f : remote_connection_flags()) spec.push_back(f);
  return spec;
}

/// The RemoteOptions of --domain / --timeout.
inline RemoteOptions remote_options_of(const Args& args, double default_timeout_s) {
  RemoteOptions o;
  o.timeout_s = default_timeout_s;
  apply_security_flags(args);
  if (args.has("--domain")) o.domain = static_cast<int>(args.integer("--domain", 0, 232));
  if (args.has("--timeout")) o.timeout_s = args.timeout_seconds("--timeout");
  o.discovery_timeout_s = std::min(o.discovery_timeout_s, o.timeout_s);
  return o;
}

/// True if this deltactl has the remote modes (built with DELTA_WITH_DDS).
inline constexpr bool kHasRemote =
#ifdef DELTA_DELTACTL_REMOTE
    true;
#else
    false;
#endif

/// The error of a remote mode in a build without DDS.
inline CliError remote_not_built(const std::string& what) {
  return usage_error(what + " needs DDS, and this deltactl was built with DELTA_WITH_DDS=OFF");
}

/// Throws the CliError of a kinematics call that did not succeed.
inline void throw_if_failed(const RemoteKinematics& r) {
  if (!r.replied)
    throw CliError(r.exit_code == 130 ? "interrupted" : "no_reply", r.error, static_cast<Exit>(r.exit_code));
  if (r.exit_code != 0) throw CliError(r.status, r.message, static_cast<Exit>(r.exit_code));
}

}  // namespace delta::deltactl
