#pragma once
// The planner's one place for IDL <-> math conversions: a PlanRequest into a validated plan job,
// a PlanResult (+ the kinematics verification) into a PlanReply.

#include <string>

#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "dds/convert.hpp"
#include "planning/pareto.hpp"
#include "planning/planner.hpp"

namespace delta::planner_service {

/// A validated request.
struct PlanJob {
  planning::TaskConfig config;
  planning::PlanOptions options;  ///< with the island settings (options.islands)
  int pareto_points = 0;  ///< 0 = one plan, else N in [2, 100] (planning::pareto_front)
  bool belt = false;      ///< a belt pick (planning::plan_belt_pick) of `belt_request`
  planning::BeltPickRequest belt_request;
  std::string stream_id;  ///< "" = no warm start
};

/// The belt section of a request (enabled), validated with planning::validate_belt_pick and the
/// range table, named by IDL paths ("belt.dwell_s", "belt.object_position_m.x"); the pick's
/// place, heights and tolerances from `pick` (task.pick, enabled).
planning::BeltPickRequest belt_from_idl(const idl::BeltPickTask& belt,
                                        const planning::PickRequest& pick,
                                        const DeltaGeometry& g);

/// The reply body of a belt pick (status ok, or limits_violated for a plan that fails the dense
/// check; warm_shapes: how many shapes its search started from).
idl::PlanReply reply_from_belt_pick(const planning::BeltPickPlan& plan, int warm_shapes,
                                    const planning::TaskConfig& cfg);

/// Validates every field of the request; throws planning::ConfigError naming the field (as its
/// IDL path, e.g. "task.key_points_m[2].z") and the value.
PlanJob job_from_request(const idl::PlanRequest& request);

/// The reply body of a plan (header status/message set from the result; the server echoes the
/// request header).
idl::PlanReply reply_from_result(const planning::PlanResult& result,
                                 const optim::IslandSettings& islands);

/// Fills the reply's pareto points and chosen index.
void add_pareto(idl::PlanReply& reply, const planning::ParetoResult& front);

/// The kinematics VERIFY request for a plan's answer.
idl::KinematicsRequest verify_request(const planning::TaskConfig& cfg, const planning::PlanResult& r);

/// The Verification block from the kinematics reply.
idl::Verification verification_from_reply(const idl::KinematicsReply& reply);

}  // namespace delta::planner_service
