#pragma once
// Kinematics service: IK, FK and dense trajectory verification as request/reply
// (delta/kinematics/request -> delta/kinematics/reply), and the same on the hot path
// (delta/kinematics/hot/*: best effort, application retries; docs/dds.md, "Latency").

#include <chrono>

#include "KinematicsPubSubTypes.h"
#include "dds/request_reply.hpp"

namespace delta::kinematics_service {

/// Serves one request (pure function of the request; used by the server and by tests).
idl::KinematicsReply handle(const idl::KinematicsRequest& request);

/// The service: a DDS server over the participant, `threads` workers.
class KinematicsService {
 public:
  /// inject_delay > 0 (test-only, hidden flag --inject-delay-ms): every request is held that long
  /// before it is computed, with a log line, so that tests can kill the service mid-call.
  KinematicsService(dds::Participant& participant, int threads,
                    std::chrono::milliseconds inject_delay = std::chrono::milliseconds(0));
  long served() const { return server_.served() + hot_.served(); }
  /// Repeated requests answered without recomputing.
  long repeats() const { return server_.repeats() + hot_.repeats(); }

 private:
  using Server = dds::Server<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;
  Server server_;  ///< reliable topics
  Server hot_;     ///< hot path

};

}  // namespace delta::kinematics_service
