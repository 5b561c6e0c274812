#pragma once
// DDS-Security of every participant of the system (docs/security.md): the keystore folder and the
// role come from one option/environment pair, and this file turns them into the participant's
// PropertyPolicy (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC).
//
//   --security DIR            DELTA_SECURITY            keystore (deploy/security/make-keystore.sh)
//   --security-role ROLE      DELTA_SECURITY_ROLE       identity in it (default: the process's
//   role)
//   --security-protection P   DELTA_SECURITY_PROTECTION encrypt (default) | sign
//
// Without a keystore the participant is open (no security). With one, a missing or unreadable
// file, an unknown role or protection is an error naming it: never a silent open participant.

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <memory>
#include <string>

namespace delta::dds {

namespace fdds = eprosima::fastdds::dds;

/// Identities of a keystore (one certificate, key and permissions document each).
inline constexpr const char* kSecurityRoles[] = {"planner", "kinematics", "executor", "simrobot",
                                                 "worker",  "operator",   "monitor"};

/// Security of this process's participants.
struct SecuritySettings {
  std::string dir;                     ///< keystore folder; "" = security off
  std::string role;                    ///< identity in the keystore
  std::string protection = "encrypt";  ///< governance: "encrypt" or "sign" (sign-only)
  bool enabled() const { return !dir.empty(); }
};

/// The files of one role in a keystore (absolute paths).
struct KeystoreFiles {
  std::string identity_ca, permissions_ca, governance, certificate, private_key, permissions;
};

/// The role this process uses when neither --security-role nor DELTA_SECURITY_ROLE names one
/// (each service sets its own: "planner", "executor", ...; deltactl "operator").
void set_default_security_role(const std::string& role);

/// Command-line values; they override the environment. "" leaves the environment's value.
void set_security_options(const std::string& dir, const std::string& role,
                          const std::string& protection);

/// For hand-written parsers: if argv[i] is --security, --security-role or --security-protection,
/// stores its value (argv[i + 1]), advances i and returns true. Throws std::invalid_argument when
/// the value is missing.
bool parse_security_option(int argc, char** argv, int& i);

/// Help lines of the three options (two-space indented, one per line).
std::string security_usage();

/// The process's settings (command line, then environment, then the default role). Throws
/// std::invalid_argument naming the option or variable for an unknown role or protection, or a
/// keystore without a role.
SecuritySettings security_settings();

/// The files of settings.role in settings.dir; throws std::runtime_error naming the first file
/// that is missing or cannot be read.
KeystoreFiles keystore_files(const SecuritySettings& settings);

/// Adds the DDS-Security properties of `settings` (if enabled) to `qos`. Throws like
/// keystore_files.
void apply_security(const SecuritySettings& settings, fdds::DomainParticipantQos& qos);

/// Participant listener of a secure participant: logs once per remote participant that is
/// rejected (no DDS-Security, failed authentication, or not authorized within a few seconds), with
/// its subject name, as "<service>: rejected participant ...".
std::unique_ptr<fdds::DomainParticipantListener> make_security_listener(const std::string& service);

/// Number of remote participants the listener of this process has rejected so far.
long rejected_participants();

}  // namespace delta::dds
