#pragma once
// A topic type whose samples are raw bytes, registered under another type's name, and the CDR
// bytes of a typed sample: for tests that put undecodable payloads on a real topic (the services
// must drop them) without including Fast DDS outside common/dds.

#include <cstdint>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <functional>
#include <vector>

namespace delta::dds {

using Bytes = std::vector<std::uint8_t>;

/// Raw bytes under the type name `name` (e.g. "delta::idl::PlanRequest"); never decodes.
class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = Bytes;
  explicit RawType(const char* name) {
    setName(name);
    m_typeSize = 4u << 20;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const Bytes& b = *static_cast<Bytes*>(data);
    if (b.size() > payload->max_size) return false;
    if (!b.empty()) std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<Bytes*>(data)->size()); };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// The CDR bytes of a sample (encapsulation included); empty if it cannot be encoded.
template <class PubSub>
Bytes encode(typename PubSub::type sample) {
  static PubSub ps;  // once: constructing one computes the type's maximum size over every bound
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ps.getSerializedSizeProvider(&sample)());
  if (!ps.serialize(&sample, &payload)) return {};
  return Bytes(payload.data, payload.data + payload.length);
}

/// Decodes CDR bytes (as encode() gives them) into `out`; false if they do not decode.
template <class PubSub>
bool decode(const Bytes& bytes, typename PubSub::type& out) {
  static PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  try {
    return ps.deserialize(&payload, &out);
  } catch (...) {  // Fast CDR throws on a truncated buffer
    return false;
  }
}

}  // namespace delta::dds
