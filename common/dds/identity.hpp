#pragma once
// Client identities on the wire (docs/dds.md, "The wire contract"): a client id is
// "<label>#<24 hex digits: the GUID prefix of the client's participant>#<32 hex digits: 128 random
// bits>". The random part makes it unguessable; the GUID prefix binds it to the participant that
// writes it: a server accepts a request, a cancel or a stop only from the participant named in
// its client id.

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <string>

#include "dds/endpoint.hpp"

namespace delta::dds {

/// The GUID prefix of a local participant.
PeerId participant_peer(const Participant& participant);

/// The participant that wrote a received sample.
inline PeerId sender_of(const fdds::SampleInfo& info) {
  return peer_of(info.publication_handle);
}

/// "<label>#<prefix hex>#<random hex>" for a client on `participant`.
std::string bound_client_id(const Participant& participant, const std::string& label);

/// 24 lower-case hex digits of a GUID prefix.
std::string peer_hex(const PeerId& peer);

/// "" if client_id is well formed and names `sender`; else why not (for an error message).
std::string client_id_problem(const std::string& client_id, const PeerId& sender);

}  // namespace delta::dds
