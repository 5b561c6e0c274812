#pragma once
// deltactl's one place for IDL <-> math conversions of its remote modes.

#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "remote.hpp"

namespace delta::deltactl {

/// The PlanRequest of a task (header left for the client to fill).
idl::PlanRequest plan_request(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                              int pareto_points);

/// Fills `out` (result, status, verification, islands) from a reply.
void plan_from_reply(const idl::PlanReply& reply, RemotePlan& out);

/// Fills `out` (status, points or metrics) from a kinematics reply.
void kinematics_from_reply(const idl::KinematicsReply& reply, RemoteKinematics& out);

/// Exit code of a reply status (see RemotePlan::exit_code).
int exit_code_of(idl::Status status);

}  // namespace delta::deltactl
