#pragma once
// Planning service: validates PlanRequests, plans, publishes progress, has the kinematics service
// verify the answer, and replies (delta/plan/*). Serves several clients at once on two lanes by
// admitted cost (lanes.hpp), each a worker pool round-robin between clients; honours cancel
// requests and time limits, and answers a repeated request id with the same reply.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "convert.hpp"
#include "dds/request_reply.hpp"
#include "island_dispatch.hpp"
#include "planning/belt_pick_history.hpp"

namespace delta::planner_service {

struct PlannerOptions {
  int threads = 2;        ///< heavy plans served at once
  int light_threads = 1;  ///< light plans (lanes.hpp) served at once, beside the heavy ones
  std::chrono::milliseconds verify_timeout{10000};  ///< wait for the kinematics service
  double progress_rate_hz = 20;                   ///< progress samples per second at most
  DispatchOptions islands;                        ///< island coordinator (worker waits, deadlines)
};

class PlannerService {
 public:
  PlannerService(dds::Participant& participant, PlannerOptions options);
  ~PlannerService();
  PlannerService(const PlannerService&) = delete;
  PlannerService& operator=(const PlannerService&) = delete;

  long served() const { return server_->served(); }
  const IslandDispatcher& dispatcher() const { return *dispatcher_; }

 private:
  idl::PlanReply handle(const idl::PlanRequest& req, const dds::RequestContext& ctx);
  void verify(const PlanJob& job, const planning::PlanResult& result, idl::PlanReply& reply);
  /// A belt pick, warm-started from its stream's history (docs/design.md "Warm start").
  idl::PlanReply plan_belt(const idl::PlanRequest& req, const PlanJob& job,
                           const dds::RequestContext& ctx, const std::string& name);
  /// Publishes a request's progress at most progress_rate_hz times a second (and its last
  /// generation); false once the request is cancelled.
  planning::ProgressFn progress_publisher(const idl::PlanRequest& req,
                                          const dds::RequestContext& ctx);

  PlannerOptions options_;
  std::mutex history_mutex_;
  planning::BeltPickHistory history_;  // the pick streams' last answers (guarded by the mutex)
  dds::Writer<idl::PlanProgressPubSubType> progress_;
  dds::Client<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType> kinematics_;
  std::unique_ptr<IslandDispatcher> dispatcher_;  // before server_: plans use it
  std::unique_ptr<dds::Server<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>> server_;
  std::unique_ptr<dds::Reader<idl::CancelRequestPubSubType>> cancel_;
};

}  // namespace delta::planner_service
