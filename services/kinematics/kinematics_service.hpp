#pragma once
// Kinematics service: IK, FK and dense trajectory verification as request/reply
// (delta/kinematics/request -> delta/kinematics/reply).

#include "KinematicsPubSubTypes.h"
#include "dds/request_reply.hpp"

namespace delta::kinematics_service {

/// Serves one request (pure function of the request; used by the server and by tests).
idl::KinematicsReply handle(const idl::KinematicsRequest& request);

/// The service: a DDS server over the participant, `threads` workers.
class KinematicsService {
 public:
  KinematicsService(dds::Participant& participant, int threads);
  long served() const { return server_.served(); }
  long repeats() const { return server_.repeats(); }  ///< repeated requests answered without recomputing

 private:
  dds::Server<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType> server_;
};

}  // namespace delta::kinematics_service
