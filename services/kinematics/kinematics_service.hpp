#pragma once
// Kinematics service: IK, FK and dense trajectory verification as request/reply
// (delta/kinematics/request -> delta/kinematics/reply).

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
  long served() const { return server_.served(); }
  long repeats() const { return server_.repeats(); }  ///< repeated requests answered without recomputing

 private:
  dds::Server<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType> server_;
};

}  // namespace delta::kinematics_service
