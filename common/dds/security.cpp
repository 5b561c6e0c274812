#include "dds/security.hpp"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/common/Token.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dds/service_cli.hpp"

namespace delta::dds {

namespace {

namespace rtps = eprosima::fastrtps::rtps;

std::mutex g_mutex;
std::string g_default_role;
std::string g_cli_dir, g_cli_role, g_cli_protection;
std::atomic<long> g_rejected{0};

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

bool known_role(const std::string& role) {
  return std::find(std::begin(kSecurityRoles), std::end(kSecurityRoles), role) !=
         std::end(kSecurityRoles);
}

std::string roles_list() {
  std::string s;
  for (const char* r : kSecurityRoles) s += (s.empty() ? "" : ", ") + std::string(r);
  return s;
}

/// Throws naming the file if it is missing, not a regular file, or cannot be read.
std::string checked_file(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  const auto abs = std::filesystem::absolute(path, ec);
  const std::string p = (ec ? path : abs).lexically_normal().string();
  if (!std::filesystem::exists(p, ec)) {
    throw std::runtime_error("DDS-Security: " + what + " '" + p + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(p, ec)) {
    throw std::runtime_error("DDS-Security: " + what + " '" + p + "' is not a file");
  }
  std::ifstream in(p, std::ios::binary);
  char c = 0;
  if (!in || !in.get(c)) {
    throw std::runtime_error("DDS-Security: " + what + " '" + p + "' cannot be read" +
                             (in ? " (empty)" : " (permission denied?)"));
  }
  return p;
}

/// "/C=XX/O=Delta/CN=planner" (OpenSSL's one-line form in the identity token) -> RFC 2253.
std::string rfc2253(const std::string& oneline) {
  if (oneline.empty() || oneline[0] != '/') return oneline;
  std::vector<std::string> parts;
  std::stringstream ss(oneline.substr(1));
  std::string part;
  while (std::getline(ss, part, '/')) parts.push_back(part);
  std::string out;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) out += (out.empty() ? "" : ",") + *it;
  return out;
}

std::string guid_text(const rtps::GUID_t& guid) {
  std::ostringstream os;
  os << guid.guidPrefix;
  return os.str();
}

/// Logs each rejected remote participant once. Authentication failures arrive through
/// onParticipantAuthentication; a participant without DDS-Security is never authenticated (its
/// security attributes do not match) and is logged at discovery; one whose permissions are not
/// valid (e.g. signed by another CA) gets no callback at all, so a participant that is discovered
/// but not authorized within kAuthorizeWithin is logged as not authorized.
class SecurityListener : public fdds::DomainParticipantListener {
 public:
  static constexpr std::chrono::seconds kAuthorizeWithin{5};

  explicit SecurityListener(std::string service) : service_(std::move(service)) {
    thread_ = std::thread([this] { watch(); });
  }
  ~SecurityListener() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const rtps::ParticipantProxyData& d = info.info;
    const rtps::GUID_t guid = d.m_guid;
    std::lock_guard<std::mutex> lock(mutex_);
    switch (info.status) {
      case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: {
        if (authorized_.count(guid) || logged_.count(guid)) return;
        Pending p;
        p.name = d.m_participantName.to_string();
        if (const std::string* sn =
                rtps::DataHolderHelper::find_property_value(d.identity_token_, "dds.cert.sn")) {
          p.subject = rfc2253(*sn);
        }
        if (d.identity_token_.is_nil()) {
          reject_locked(guid, p, "no DDS-Security identity (unauthenticated participant)");
          return;
        }
        p.since = std::chrono::steady_clock::now();
        pending_[guid] = p;
        break;
      }
      case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
      case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
        pending_.erase(guid);
        authorized_.erase(guid);
        break;
      default:
        break;
    }
  }

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   rtps::ParticipantAuthenticationInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      authorized_.insert(info.guid);
      pending_.erase(info.guid);
      if (logged_.count(info.guid)) {  // a slow handshake, logged as not authorized before
        log_line(service_, "participant " + guid_text(info.guid) + " authorized after all");
      }
      return;
    }
    Pending p;
    if (auto it = pending_.find(info.guid); it != pending_.end()) p = it->second;
    pending_.erase(info.guid);
    reject_locked(info.guid, p,
                  "authentication failed (identity not signed by the identity CA, "
                  "expired, or handshake refused)");
  }

 private:
  struct Pending {
    std::string name, subject;
    std::chrono::steady_clock::time_point since;
  };

  void reject_locked(const rtps::GUID_t& guid, const Pending& p, const std::string& why) {
    if (!logged_.insert(guid).second) return;
    ++g_rejected;
    log_line(service_, "rejected participant " + guid_text(guid) + " subject '" +
                           (p.subject.empty() ? std::string("(none)") : p.subject) + "' name '" +
                           p.name + "': " + why);
  }

  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, std::chrono::milliseconds(500));
      const auto now = std::chrono::steady_clock::now();
      for (auto it = pending_.begin(); it != pending_.end();) {
        if (now - it->second.since >= kAuthorizeWithin) {
          reject_locked(it->first, it->second,
                        "not authorized within " + std::to_string(kAuthorizeWithin.count()) +
                            " s (handshake failed on its side: identity of another CA, or "
                            "permissions not signed by the permissions CA, not granting this "
                            "domain, or not matching its certificate)");
          it = pending_.erase(it);
        } else {
          ++it;
        }
      }
    }
  }

  std::string service_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::map<rtps::GUID_t, Pending> pending_;
  std::set<rtps::GUID_t> authorized_, logged_;
  std::thread thread_;
};

}  // namespace

void set_default_security_role(const std::string& role) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_default_role = role;
}

void set_security_options(const std::string& dir, const std::string& role,
                          const std::string& protection) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!dir.empty()) g_cli_dir = dir;
  if (!role.empty()) g_cli_role = role;
  if (!protection.empty()) g_cli_protection = protection;
}

bool parse_security_option(int argc, char** argv, int& i) {
  const std::string arg = argv[i];
  if (arg != "--security" && arg != "--security-role" && arg != "--security-protection")
    return false;
  if (i + 1 >= argc || std::string(argv[i + 1]).empty()) {
    throw std::invalid_argument(arg + ": missing value");
  }
  const std::string value = argv[++i];
  if (arg == "--security") set_security_options(value, "", "");
  if (arg == "--security-role") set_security_options("", value, "");
  if (arg == "--security-protection") set_security_options("", "", value);
  return true;
}

std::string security_usage() {
  return "  --security DIR  DDS-Security keystore (default $DELTA_SECURITY; none = open DDS)\n"
         "  --security-role ROLE  identity in the keystore (default $DELTA_SECURITY_ROLE or this "
         "program's role)\n"
         "  --security-protection encrypt|sign  payload protection (default "
         "$DELTA_SECURITY_PROTECTION or encrypt)\n";
}

SecuritySettings security_settings() {
  std::lock_guard<std::mutex> lock(g_mutex);
  SecuritySettings s;
  s.dir = !g_cli_dir.empty() ? g_cli_dir : env("DELTA_SECURITY");
  const bool role_from_cli = !g_cli_role.empty();
  s.role = role_from_cli ? g_cli_role : env("DELTA_SECURITY_ROLE");
  if (s.role.empty()) s.role = g_default_role;
  const bool prot_from_cli = !g_cli_protection.empty();
  const std::string prot = prot_from_cli ? g_cli_protection : env("DELTA_SECURITY_PROTECTION");
  if (!prot.empty()) s.protection = prot;
  if (s.protection != "encrypt" && s.protection != "sign") {
    throw std::invalid_argument(
        std::string(prot_from_cli ? "--security-protection" : "DELTA_SECURITY_PROTECTION") +
        " = '" + s.protection + "': expected encrypt or sign");
  }
  if (!s.enabled()) return s;
  if (s.role.empty()) {
    throw std::invalid_argument(
        "DDS-Security: keystore '" + s.dir +
        "' given but no role (--security-role or DELTA_SECURITY_ROLE: " + roles_list() + ")");
  }
  if (!known_role(s.role)) {
    throw std::invalid_argument(
        std::string(role_from_cli ? "--security-role" : "DELTA_SECURITY_ROLE") + " = '" + s.role +
        "': expected one of " + roles_list());
  }
  return s;
}

KeystoreFiles keystore_files(const SecuritySettings& s) {
  namespace fs = std::filesystem;
  const fs::path dir(s.dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error("DDS-Security: keystore '" + s.dir + "' is not a folder");
  }
  KeystoreFiles f;
  f.identity_ca = checked_file(dir / "ca" / "identity_ca.pem", "identity CA certificate");
  f.permissions_ca = checked_file(dir / "ca" / "permissions_ca.pem", "permissions CA certificate");
  f.governance = checked_file(
      dir / (s.protection == "sign" ? "governance-sign.p7s" : "governance.p7s"), "governance");
  f.certificate = checked_file(dir / s.role / "cert.pem", "certificate of role " + s.role);
  f.private_key = checked_file(dir / s.role / "key.pem", "private key of role " + s.role);
  f.permissions = checked_file(dir / s.role / "permissions.p7s", "permissions of role " + s.role);
  return f;
}

void apply_security(const SecuritySettings& s, fdds::DomainParticipantQos& qos) {
  if (!s.enabled()) return;
  const KeystoreFiles f = keystore_files(s);
  auto& props = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) {
    props.emplace_back(name, value);
  };
  // file:// is cut off as 7 characters: an absolute path gives file:///abs/path.
  auto uri = [](const std::string& path) { return "file://" + path; };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // A new session key every 1024 messages instead of 2.9.1's 32 (docs/security.md, "Cost").
  set("dds.sec.crypto.maxblockspersession", "1024");
}

std::unique_ptr<fdds::DomainParticipantListener> make_security_listener(
    const std::string& service) {
  return std::make_unique<SecurityListener>(service);
}

long rejected_participants() {
  return g_rejected.load();
}

}  // namespace delta::dds
