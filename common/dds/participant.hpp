#pragma once
// RAII owner of one DomainParticipant with its publisher, subscriber and topics, created from the
// project's XML QoS profiles (deploy/qos/delta_qos.xml).

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <string>

namespace delta::dds {

namespace fdds = eprosima::fastdds::dds;

namespace detail {
/// Set by SafePubSubType::deserialize when a payload could not be decoded (the reader's listener
/// takes samples on its own thread, so a thread-local flag tells it which sample to drop).
inline thread_local bool g_deserialize_failed = false;
}  // namespace detail

/// A fastddsgen type whose deserialize neither throws nor fails towards Fast DDS: an undecodable
/// payload becomes a default sample flagged in detail::g_deserialize_failed, and the Reader drops
/// it (counted in Reader::malformed()). The generated code catches only NotEnoughMemoryException;
/// fastcdr throws others (BadParamException for a bool byte that is not 0 or 1), which would
/// otherwise escape into Fast DDS's listener thread and end the process.
template <class PubSubType>
class SafePubSubType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    if (!ok) {
      *static_cast<typename PubSubType::type*>(data) = typename PubSubType::type();
      detail::g_deserialize_failed = true;
    }
    return true;
  }
};

/// A GUID prefix (a participant's identity) as text, e.g. "1.f.2.3.4.5.6.7.8.9.a.b".
std::string guid_prefix_text(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

/// Loads the "delta.*" QoS profiles once per process: DELTA_QOS_FILE if set, else whatever
/// FASTRTPS_DEFAULT_PROFILES_FILE loaded if it defines them, else the source tree's
/// deploy/qos/delta_qos.xml. Throws std::runtime_error if no file provides them.
void ensure_profiles_loaded();

/// The path of the XML file the profiles were loaded from ("" before ensure_profiles_loaded()).
std::string loaded_profiles_file();

/// DDS domain from DELTA_DOMAIN (default 0). Throws std::invalid_argument naming the variable and
/// value if it is not an integer in [0, 232].
int domain_from_env();

/// Parses a domain id given on a command line; throws std::invalid_argument naming `what`.
int parse_domain(const std::string& text, const std::string& what = "--domain");

/// Participant profile from DELTA_DDS_PROFILE (default "delta.participant").
std::string participant_profile_from_env();

/// Participant profile of a short-lived client: DELTA_DDS_PROFILE if set, else
/// "delta.participant.client" (UDPv4 only; docs/dds.md, "Client churn").
std::string client_participant_profile();

struct ParticipantOptions {
  int domain = -1;      ///< DDS domain id; -1 = domain_from_env()
  std::string name;     ///< participant name shown by discovery tools
  std::string profile;  ///< participant profile; "" = participant_profile_from_env()
};

/// Owns a participant, one publisher, one subscriber and the topics created through it. Entities
/// created from it (Writer, Reader, Client, Server) must be destroyed before it.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  int domain() const { return domain_; }
  const std::string& name() const { return name_; }

  /// Registers PubSubType's type (once) and returns the topic `name` (created once).
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport type(new SafePubSubType<PubSubType>());
    const std::string type_name = type.get_type_name();
    if (!registered_types_.count(type_name)) {
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw_error("register type " + type_name);
      }
      registered_types_[type_name] = type;
    }
    return create_topic_locked(name, type_name);
  }

  /// Name of a discovered participant by its GUID prefix (as writer_identity() gives it); "" if
  /// no such participant is known (not discovered yet, or gone).
  std::string participant_name(const std::string& guid_prefix) const;

  /// DataWriter QoS of a profile; throws std::runtime_error naming a missing profile.
  fdds::DataWriterQos writer_qos(const std::string& profile) const;
  /// DataReader QoS of a profile; throws std::runtime_error naming a missing profile.
  fdds::DataReaderQos reader_qos(const std::string& profile) const;

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  [[noreturn]] void throw_error(const std::string& what) const;
  fdds::Topic* create_topic_locked(const std::string& name, const std::string& type_name);

  // Discovery of remote participants: their names by GUID prefix (for writer identities).
  struct Discovery : fdds::DomainParticipantListener {
    void on_participant_discovery(
        fdds::DomainParticipant*,
        eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
    void onParticipantAuthentication(
        fdds::DomainParticipant* p,
        eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
      if (next) next->onParticipantAuthentication(p, std::move(info));
    }
#endif
    fdds::DomainParticipantListener* next = nullptr;  ///< the security listener, if any
    mutable std::mutex mutex;
    std::map<std::string, std::string> names;
  };

  int domain_ = 0;
  std::string name_;
  std::unique_ptr<fdds::DomainParticipantListener> security_listener_;  ///< outlives participant_
  Discovery discovery_;  ///< the participant's listener; forwards to security_listener_
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, fdds::TypeSupport> registered_types_;
};

}  // namespace delta::dds
