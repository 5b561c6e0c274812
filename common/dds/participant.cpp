#include "dds/participant.hpp"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dds/security.hpp"
#include "dds/topics.hpp"

#ifndef DELTA_QOS_DEFAULT_FILE
#define DELTA_QOS_DEFAULT_FILE ""
#endif

namespace delta::dds {

namespace {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::mutex g_profiles_mutex;
std::string g_profiles_file;
bool g_profiles_loaded = false;

fdds::DomainParticipantFactory* factory() {
  return fdds::DomainParticipantFactory::get_instance();
}

bool has_delta_profiles() {
  fdds::DomainParticipantQos qos;
  return factory()->get_participant_qos_from_profile(profiles::kParticipant, qos) ==
         ReturnCode::RETCODE_OK;
}

bool readable(const std::string& path) {
  return std::ifstream(path).good();
}

void load_file(const std::string& path, const std::string& origin) {
  if (!readable(path)) {
    throw std::runtime_error("QoS profiles: " + origin + " = '" + path + "' cannot be read");
  }
  if (factory()->load_XML_profiles_file(path) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("QoS profiles: " + origin + " = '" + path +
                             "' is not valid Fast DDS XML");
  }
}

}  // namespace

void ensure_profiles_loaded() {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  if (g_profiles_loaded) return;
  if (const char* env = std::getenv("DELTA_QOS_FILE"); env && *env) {
    load_file(env, "DELTA_QOS_FILE");
    g_profiles_file = env;
  } else {
    factory()->load_profiles();  // FASTRTPS_DEFAULT_PROFILES_FILE / DEFAULT_FASTRTPS_PROFILES.xml
    if (has_delta_profiles()) {
      const char* def = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      g_profiles_file = def ? def : "DEFAULT_FASTRTPS_PROFILES.xml";
    } else {
      load_file(DELTA_QOS_DEFAULT_FILE, "the built-in default QoS file");
      g_profiles_file = DELTA_QOS_DEFAULT_FILE;
    }
  }
  if (!has_delta_profiles()) {
    throw std::runtime_error("QoS profiles: '" + g_profiles_file +
                             "' has no participant profile '" + profiles::kParticipant + "'");
  }
  g_profiles_loaded = true;
}

std::string loaded_profiles_file() {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  return g_profiles_file;
}

int parse_domain(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  long value = -1;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < 0 || value > 232) {
    throw std::invalid_argument(what + " = '" + text + "': expected a DDS domain id in [0, 232]");
  }
  return static_cast<int>(value);
}

int domain_from_env() {
  const char* env = std::getenv("DELTA_DOMAIN");
  if (!env || !*env) return 0;
  return parse_domain(env, "DELTA_DOMAIN");
}

std::string participant_profile_from_env() {
  const char* env = std::getenv("DELTA_DDS_PROFILE");
  return (env && *env) ? std::string(env) : std::string(profiles::kParticipant);
}

std::string client_participant_profile() {
  const char* env = std::getenv("DELTA_DDS_PROFILE");
  return (env && *env) ? std::string(env) : std::string(profiles::kParticipantClient);
}

namespace {
/// DELTA_DDS_TEST_DROP_PERCENT=N (tests only): UDPv4 through Fast DDS's test transport, which drops
/// N % of the user DATA and DATA_FRAG submessages and of all HEARTBEAT, ACKNACK and GAP
/// submessages (discovery data is kept), and no intraprocess shortcut.
void apply_test_loss(fdds::DomainParticipantQos& qos) {
  const char* env = std::getenv("DELTA_DDS_TEST_DROP_PERCENT");
  if (!env || !*env) return;
  std::size_t used = 0;
  long pct = -1;
  try {
    pct = std::stol(env, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != std::string(env).size() || pct < 0 || pct > 100) {
    throw std::invalid_argument(std::string("DELTA_DDS_TEST_DROP_PERCENT = '") + env +
                                "': expected an integer percentage in [0, 100]");
  }
  auto lib = eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  auto t = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  const auto p = static_cast<uint8_t>(pct);
  t->dropDataMessagesPercentage = p;
  t->dropDataFragMessagesPercentage = p;
  t->dropHeartbeatMessagesPercentage = p;
  t->dropAckNackMessagesPercentage = p;
  t->dropGapMessagesPercentage = p;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(t);
}
}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : domain_(options.domain >= 0 ? options.domain : domain_from_env()), name_(options.name) {
  ensure_profiles_loaded();
  const std::string profile =
      options.profile.empty() ? participant_profile_from_env() : options.profile;
  fdds::DomainParticipantQos qos = factory()->get_default_participant_qos();
  if (factory()->get_participant_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("DDS participant profile '" + profile + "' not found in '" +
                             loaded_profiles_file() + "'");
  }
  if (!name_.empty()) qos.name(name_);
  apply_test_loss(qos);
  // DDS-Security (docs/security.md): --security / DELTA_SECURITY; throws naming a missing file.
  const SecuritySettings security = security_settings();
  apply_security(security, qos);
  if (security.enabled()) security_listener_ = make_security_listener(security.role);
  discovery_.next = security_listener_.get();
  participant_ = factory()->create_participant(static_cast<fdds::DomainId_t>(domain_), qos,
                                               &discovery_, fdds::StatusMask::none());
  if (!participant_ && security.enabled()) {
    throw_error("create participant (profile " + profile + ") with DDS-Security role " +
                security.role + " of keystore " + security.dir +
                ": Fast DDS refused its files (see its error above: a certificate expired or not "
                "signed by ca/identity_ca.pem, a key that does not match, or a governance or "
                "permissions document whose signature does not verify against "
                "ca/permissions_ca.pem)");
  }
  if (!participant_) throw_error("create participant (profile " + profile + ")");
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory()->delete_participant(participant_);
    participant_ = nullptr;
    throw_error("create publisher/subscriber");
  }
}

std::string guid_prefix_text(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
  std::ostringstream os;
  os << p;
  return os.str();
}

void Participant::Discovery::on_participant_discovery(
    fdds::DomainParticipant* p, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const std::string prefix = guid_prefix_text(info.info.m_guid.guidPrefix);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      names.erase(prefix);
    } else {
      names[prefix] = info.info.m_participantName.to_string();
    }
  }
  if (next) next->on_participant_discovery(p, std::move(info));  // DDS-Security's log
}

std::string Participant::participant_name(const std::string& guid_prefix) const {
  std::lock_guard<std::mutex> lock(discovery_.mutex);
  const auto it = discovery_.names.find(guid_prefix);
  return it == discovery_.names.end() ? std::string() : it->second;
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  factory()->delete_participant(participant_);
}

void Participant::throw_error(const std::string& what) const {
  throw std::runtime_error("DDS: cannot " + what + " on domain " + std::to_string(domain_) +
                           (name_.empty() ? std::string() : " (participant " + name_ + ")"));
}

fdds::Topic* Participant::create_topic_locked(const std::string& name,
                                              const std::string& type_name) {
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw_error("create topic " + name + " of type " + type_name);
  topics_[name] = t;
  return t;
}

fdds::DataWriterQos Participant::writer_qos(const std::string& profile) const {
  fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("DDS data_writer profile '" + profile + "' not found in '" +
                             loaded_profiles_file() + "'");
  }
  return qos;
}

fdds::DataReaderQos Participant::reader_qos(const std::string& profile) const {
  fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw std::runtime_error("DDS data_reader profile '" + profile + "' not found in '" +
                             loaded_profiles_file() + "'");
  }
  return qos;
}

}  // namespace delta::dds
