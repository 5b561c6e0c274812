// `deltactl ik|fk|verify --remote`: the kinematics service over DDS.

#include <cmath>

#include "KinematicsPubSubTypes.h"
#include "dds/convert.hpp"
#include "dds/request_reply.hpp"
#include "dds/shutdown.hpp"
#include "remote.hpp"
#include "remote_convert.hpp"

namespace delta::deltactl {

namespace {

using KinClient = dds::Client<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;

RemoteKinematics call(idl::KinematicsRequest& req, const RemoteOptions& remote) {
  RemoteKinematics out;
  dds::ShutdownSignal interrupt;  // SIGINT/SIGTERM end the wait (exit 130); before any DDS thread
  dds::Participant participant({remote.domain, "deltactl", dds::client_participant_profile()});
  dds::ClientOptions co;
  co.request_profile = dds::profiles::kRequestFast;
  co.interrupt = &interrupt;
  co.discovery_timeout = std::chrono::milliseconds(static_cast<long>(std::ceil(remote.discovery_timeout_s * 1000)));
  KinClient client(participant, "kinematics", dds::topics::kKinematicsRequest,
                   dds::topics::kKinematicsReply, co, dds::make_client_id("deltactl"));
  auto r = client.call(req, std::chrono::milliseconds(static_cast<long>(std::ceil(remote.timeout_s * 1000))));
  if (!r.ok()) {
    out.error = r.error.message;
    out.exit_code = r.error.kind == dds::CallError::Kind::interrupted ? 130 : 3;
    return out;
  }
  kinematics_from_reply(*r.reply, out);
  return out;
}

idl::KinematicsRequest base(idl::KinematicsOp op, const DeltaGeometry& g) {
  idl::KinematicsRequest req;
  req.op(op);
  req.geometry(dds::to_idl(g));
  return req;
}

}  // namespace

RemoteKinematics remote_ik(const DeltaGeometry& g, const std::vector<Vec3>& points_m,
                           const RemoteOptions& remote) {
  idl::KinematicsRequest req = base(idl::KINEMATICS_IK, g);
  for (const Vec3& p : points_m) req.inputs().push_back(dds::to_idl(p));
  return call(req, remote);
}

RemoteKinematics remote_fk(const DeltaGeometry& g, const std::vector<Vec3>& joints_rad,
                           const RemoteOptions& remote) {
  idl::KinematicsRequest req = base(idl::KINEMATICS_FK, g);
  for (const Vec3& q : joints_rad) req.inputs().push_back(dds::to_idl(q));
  return call(req, remote);
}

RemoteKinematics remote_verify(const DeltaGeometry& g, const planning::JointLimits& limits,
                               const std::vector<Vec3>& key_points_m,
                               const std::vector<double>& intervals_s, double dense_step_s,
                               const RemoteOptions& remote) {
  idl::KinematicsRequest req = base(idl::KINEMATICS_VERIFY, g);
  req.trajectory(dds::to_idl_trajectory(key_points_m, intervals_s));
  req.limits(dds::to_idl(limits));
  req.dense_step_s(dense_step_s);
  return call(req, remote);
}

}  // namespace delta::deltactl
