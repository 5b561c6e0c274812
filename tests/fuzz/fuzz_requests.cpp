// libFuzzer harness: the decoding of every request type the services accept, as the services
// decode them. The first byte picks the type, the rest is the sample as it arrives on the wire
// (CDR with its 4-byte encapsulation):
//   0 PlanRequest       -> planner_service::job_from_request (every field, then the cross-field
//                          rules)
//   1 KinematicsRequest -> kinematics_service::handle (the whole service: IK, FK or the dense
//                          verification; it answers every request, it never throws)
//   2 ExecuteRequest    -> exec::decode_request
//   3 CancelRequest, 4 StopRequest -> dds::client_id_problem (the only check before acting)
//   5 IslandTask        -> dds::island_job_from_idl (the worker's decoding), or for a resident
//                          task dds::resident_job_from_idl against the island it describes whole
// Allowed outcomes: the bytes are refused by the CDR decoder (false or a Fast CDR exception, both
// of which Fast DDS turns into a dropped sample), or the decoded request is accepted, or it is
// refused with planning::ConfigError carrying a message. Anything else is a finding.

#include <cstdint>
#include <cstring>
#include <exception>

#include "convert.hpp"
#include "dds/bounded.hpp"
#include "dds/exec_convert.hpp"
#include "dds/identity.hpp"
#include "dds/island_convert.hpp"
#include "ExecutionPubSubTypes.h"
#include "fuzz_input.hpp"
#include "IslandPubSubTypes.h"
#include "kinematics_service.hpp"
#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"

namespace {

using namespace delta;

/// Decodes `size` bytes as PubSub's type; false if the CDR decoder refuses them.
template <class PubSub>
bool decode(const std::uint8_t* data, std::size_t size, typename PubSub::type& out) {
  static PubSub ps;  // once: constructing one computes the maximum size over every bound
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return ps.deserialize(&payload, &out);
  } catch (const std::exception&) {  // Fast CDR's exceptions (a dropped sample in Fast DDS)
    return false;
  }
}

/// Runs a validating decoder: accepted, or ConfigError with a message.
template <class F>
void validated(const char* what, F&& f) {
  try {
    f();
  } catch (const planning::ConfigError& e) {
    fuzz::require_message(e, what);
  } catch (const std::exception& e) {
    fuzz::finding(what, std::string("threw an undocumented exception: ") + e.what());
  }
}

const delta::dds::PeerId kSender{1, 15, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 6;
  ++data;
  --size;
  switch (kind) {
    case 0: {
      idl::PlanRequest r;
      if (decode<idl::PlanRequestPubSubType>(data, size, r))
        validated("job_from_request", [&] { (void)planner_service::job_from_request(r); });
      break;
    }
    case 1: {
      idl::KinematicsRequest r;
      if (decode<idl::KinematicsRequestPubSubType>(data, size, r)) {
        try {
          const idl::KinematicsReply rep = kinematics_service::handle(r);
          if (rep.header().status() != idl::STATUS_OK && delta::dds::str(rep.header().message()).empty())
            fuzz::finding("kinematics_service::handle", "an error reply without a message");
        } catch (const std::exception& e) {
          fuzz::finding("kinematics_service::handle threw", e.what());
        }
      }
      break;
    }
    case 2: {
      idl::ExecuteRequest r;
      if (decode<idl::ExecuteRequestPubSubType>(data, size, r))
        validated("decode_request", [&] { (void)exec::decode_request(r); });
      break;
    }
    case 3: {
      idl::CancelRequest r;
      if (decode<idl::CancelRequestPubSubType>(data, size, r))
        (void)delta::dds::client_id_problem(delta::dds::str(r.header().client_id()), kSender);
      break;
    }
    case 4: {
      idl::StopRequest r;
      if (decode<idl::StopRequestPubSubType>(data, size, r))
        (void)delta::dds::client_id_problem(delta::dds::str(r.header().client_id()), kSender);
      break;
    }
    default: {
      idl::IslandTask r;
      if (!decode<idl::IslandTaskPubSubType>(data, size, r)) break;
      if (!r.resident()) {
        validated("island_job_from_idl", [&] { (void)delta::dds::island_job_from_idl(r); });
        break;
      }
      // A resident task, continued from the island the same bytes describe when sent whole.
      validated("resident_job_from_idl", [&] {
        idl::IslandTask whole = r;
        whole.resident(false);
        const delta::dds::IslandJob kept = delta::dds::island_job_from_idl(whole);
        (void)delta::dds::resident_job_from_idl(r, kept, kept.task.state);
      });
      break;
    }
  }
  return 0;
}
