#pragma once
// delta::client's one place for IDL <-> math conversions (internal: programs use client.hpp).

#include "ExecutionPubSubTypes.h"
#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "client/client.hpp"

namespace delta::client {

/// The PlanRequest of a task (header left for the client to fill).
idl::PlanRequest plan_request(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
                              int pareto_points);

/// The PlanRequest of a belt pick: cfg as the task with pick.pick as task.pick (enabled), the
/// belt section from `pick` (header left for the client to fill).
idl::PlanRequest pick_request(const planning::TaskConfig& cfg, const planning::BeltPickRequest& pick,
                              const std::string& stream_id);

/// Fills `out` (status, the decoded plan and its metrics) from a belt pick's reply.
void pick_from_reply(const idl::PlanReply& reply, PickOutcome& out);

/// Fills `out` (result, status, verification, islands) from a reply.
void plan_from_reply(const idl::PlanReply& reply, PlanOutcome& out);

/// Fills `out` (status, points or metrics) from a kinematics reply.
void kinematics_from_reply(const idl::KinematicsReply& reply, KinematicsOutcome& out);

/// Fills `out` from the final status of an execution (exit code: see ExecuteOutcome).
void execute_from_status(const idl::ExecutionStatus& st, ExecuteOutcome& out);

/// The progress sample as the client shows it.
PlanProgress progress_from_idl(const idl::PlanProgress& p);

/// Exit code of a reply status (see PlanOutcome::exit_code).
int exit_code_of(idl::Status status);

}  // namespace delta::client
