#include "planner_service.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/service_cli.hpp"
#include "lanes.hpp"
#include "planning/deadline.hpp"

namespace delta::planner_service {

namespace {

idl::PlanReply error_reply(idl::Status status, const std::string& message) {
  idl::PlanReply r;
  r.header().status(status);
  dds::assign_text(r.header().message(), message);
  return r;
}

std::string request_name(const dds::RequestContext& ctx) {
  return ctx.client_id + "/" + std::to_string(ctx.request_id);
}

}  // namespace

PlannerService::PlannerService(dds::Participant& participant, PlannerOptions options)
    : options_(options),
      progress_(participant, dds::topics::kPlanProgress, dds::profiles::kStream),
      kinematics_(participant, "kinematics", dds::topics::kKinematicsRequest,
                  dds::topics::kKinematicsReply,
                  [] {
                    dds::ClientOptions o;
                    o.request_profile = dds::profiles::kRequestFast;
                    return o;
                  }(),
                  dds::make_client_id("planner")) {
  dispatcher_ = std::make_unique<IslandDispatcher>(participant, options_.islands);
  dds::ServerOptions so;
  so.lane_threads = {options_.threads, options_.light_threads};  // kHeavyLane, kLightLane
  so.cancel_orphans = true;  // a plan whose client went away stops (reply: cancelled)
  // Replies written synchronously: no hand-off to Fast DDS's sender thread on the latency path
  // (docs/dds.md, "Figures"); a large reply fragments in the calling worker thread.
  so.reply_profile = dds::profiles::kServiceReplyFast;
  using PlanServer = dds::Server<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;
  server_ = std::make_unique<PlanServer>(
      participant, "planner", dds::topics::kPlanRequest, dds::topics::kPlanReply,
      [this](const idl::PlanRequest& req, const dds::RequestContext& ctx) {
        return handle(req, ctx);
      },
      so,
      [this](const idl::PlanRequest& req) {
        if (!req.belt().enabled()) return false;
        const std::string stream = dds::str(req.belt().stream_id());
        std::lock_guard<std::mutex> lock(history_mutex_);
        return served_inline(req, !stream.empty() && history_.size(stream) > 0);
      },
      PlanServer::LaneOf(&lane_of));
  cancel_ = std::make_unique<dds::Reader<idl::CancelRequestPubSubType>>(
      participant, dds::topics::kPlanCancel, dds::profiles::kRequest, dds::ReaderOptions{},
      [this](dds::Received<idl::CancelRequest>&& r) {
        // Only the participant a client id is bound to may cancel that client's requests.
        if (const std::string why = dds::client_id_problem(dds::str(r.data.header().client_id()), dds::sender_of(r.info));
            !why.empty()) {
          dds::log_line("planner", "cancel refused: header.client_id = '" + dds::str(r.data.header().client_id()) + "': " + why);
          return;
        }
        const bool known = server_->cancel(dds::str(r.data.header().client_id()), r.data.target_request_id());
        dds::log_line("planner", "cancel " + dds::str(r.data.header().client_id()) + "/" +
                                     std::to_string(r.data.target_request_id()) +
                                     (known ? "" : " (not queued or running)"));
      });
}

PlannerService::~PlannerService() {
  cancel_.reset();  // no more cancels into a stopping server
  server_->stop();
}

idl::PlanReply PlannerService::handle(const idl::PlanRequest& req, const dds::RequestContext& ctx) {
  const std::string name = request_name(ctx);
  if (const std::string why = dds::bound_problem(req); !why.empty()) {
    dds::log_line("planner", name + " rejected: " + why);
    return error_reply(idl::STATUS_INVALID_ARGUMENT, why);
  }
  PlanJob job;
  try {
    job = job_from_request(req);
  } catch (const planning::ConfigError& e) {
    dds::log_line("planner", name + " rejected: " + e.what());
    return error_reply(
        e.outside_workspace() ? idl::STATUS_UNREACHABLE : idl::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const std::invalid_argument& e) {
    dds::log_line("planner", name + " rejected: " + e.what());
    return error_reply(idl::STATUS_INVALID_ARGUMENT, e.what());
  }
  if (ctx.cancelled()) return error_reply(idl::STATUS_CANCELLED, "cancelled before it started");
  if (job.belt) return plan_belt(req, job, ctx, name);
  dds::log_line("planner", name + " planning: " + job.config.optimizer.algorithm + ", population " +
                               std::to_string(job.config.optimizer.population) + ", " +
                               std::to_string(job.config.optimizer.iterations) + " iterations, seed " +
                               std::to_string(job.config.optimizer.seed));

  const planning::ProgressFn on_progress = progress_publisher(req, ctx);

  if (job.options.islands.islands > 1 && job.options.islands.max_workers > 0) {
    // Islands go to the worker processes (planner/island_dispatch); in-process when none is left.
    job.options.island_runner = [this, &name, &job](const planning::TaskConfig& cfg,
                                                    const optim::AlgorithmOptions& a,
                                                    const planning::Baseline& b) {
      return std::make_unique<RemoteIslandRunner>(*dispatcher_, name, dds::to_idl(cfg, a), b,
                                                  job.options.islands.max_workers);
    };
  }
  planning::PlanResult result;
  planning::ParetoResult front;
  try {
    if (job.pareto_points > 0) {
      front =
          planning::pareto_front(job.config, job.pareto_points, job.options,
                                 [&](const planning::PlanProgress&) { return !ctx.cancelled(); });
      result = front.plan;
    } else {
      result = planning::plan(job.config, job.options, on_progress);
    }
  } catch (const planning::ConfigError& e) {
    return error_reply(idl::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const std::invalid_argument& e) {
    return error_reply(idl::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const planning::TimeLimitExceeded& e) {
    dds::log_line("planner", name + " " + e.what());
    return error_reply(idl::STATUS_TIMEOUT, e.what());
  } catch (const planning::BaselineError& e) {
    // compute_baseline: a key point or the path is out of reach, or no time scale meets the
    // limits.
    return error_reply(e.unreachable() ? idl::STATUS_UNREACHABLE : idl::STATUS_INFEASIBLE,
                       e.what());
  } catch (const planning::ParetoError& e) {
    // pareto_front: no search found a feasible plan.
    return error_reply(idl::STATUS_INFEASIBLE, e.what());
  }

  idl::PlanReply reply = reply_from_result(result, job.options.islands);
  if (job.pareto_points > 0) add_pareto(reply, front);
  if (result.cancelled) {
    if (ctx.cancelled()) {
      reply.cancelled(true);
      reply.header().status(idl::STATUS_CANCELLED);
    } else {
      reply.time_limited(true);  // the only other early stop
      dds::assign_text(reply.header().message(), dds::str(reply.header().message()) + "; allowed planning time " +
                             dds::number_text(job.options.time_limit_s) +
                             " s reached: this is the best feasible plan found so far");
    }
  }
  verify(job, result, reply);
  dds::log_line("planner", name + " done: " + dds::status_name(reply.header().status()) + ": " +
                               dds::str(reply.header().message()));
  return reply;
}

planning::ProgressFn PlannerService::progress_publisher(const idl::PlanRequest& req,
                                                        const dds::RequestContext& ctx) {
  struct State {
    std::mutex mutex;
    dds::Clock::time_point last = dds::Clock::now() - std::chrono::hours(1);
  };
  const auto state = std::make_shared<State>();
  const auto period =
      std::chrono::duration_cast<dds::Clock::duration>(std::chrono::duration<double>(
          1.0 / std::max(1e-3, options_.progress_rate_hz)));
  return [this, state, period, header = req.header(), &ctx](const planning::PlanProgress& p) {
    const auto now = dds::Clock::now();
    std::lock_guard<std::mutex> lock(state->mutex);
    if (now - state->last >= period || p.iteration >= p.iterations) {
      state->last = now;
      idl::PlanProgress msg;
      msg.header(header);
      msg.iteration(p.iteration);
      msg.iterations(p.iterations);
      msg.evaluations(p.evaluations);
      msg.best_objective(p.best_objective);
      msg.elapsed_s(p.elapsed_s);
      progress_.write(msg);
    }
    return !ctx.cancelled();
  };
}

idl::PlanReply PlannerService::plan_belt(const idl::PlanRequest& req, const PlanJob& job,
                                        const dds::RequestContext& ctx, const std::string& name) {
  const auto start = dds::Clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(dds::Clock::now() - start).count();
  };
  planning::BeltPickOptions o;
  if (!job.stream_id.empty()) {
    std::lock_guard<std::mutex> lock(history_mutex_);
    o.warm = history_.nearest(job.stream_id, job.belt_request);
  }
  const double limit_s = job.options.time_limit_s;
  bool timed_out = false;
  const planning::ProgressFn publish = progress_publisher(req, ctx);
  o.progress = [&](const planning::PlanProgress& progress) {
    timed_out = timed_out || (limit_s > 0 && elapsed_s() >= limit_s);
    return publish(progress) && !timed_out;
  };
  planning::BeltPickPlan p;
  try {
    p = planning::plan_belt_pick(job.config, job.belt_request, o);
  } catch (const planning::ConfigError& e) {
    return error_reply(e.outside_workspace() ? idl::STATUS_UNREACHABLE : idl::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const std::invalid_argument& e) {  // an algorithm's parameter check
    return error_reply(idl::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const planning::BaselineError& e) {
    return error_reply(e.unreachable() ? idl::STATUS_UNREACHABLE : idl::STATUS_INFEASIBLE, e.what());
  }
  // A search stopped early depends on the timing: it stays out of the history, which must give
  // the same shapes for the same requests.
  if (!job.stream_id.empty() && !p.stopped) {
    std::lock_guard<std::mutex> lock(history_mutex_);
    history_.record(job.stream_id, job.belt_request, p);
  }
  idl::PlanReply reply = reply_from_belt_pick(p, static_cast<int>(o.warm.size()), job.config);
  reply.wall_time_ms(1e3 * elapsed_s());
  if (p.stopped && ctx.cancelled()) {
    reply.cancelled(true);
    reply.header().status(idl::STATUS_CANCELLED);
  } else if (p.stopped) {
    reply.time_limited(true);
    dds::assign_text(reply.header().message(),
                     dds::str(reply.header().message()) + "; allowed planning time " +
                         dds::number_text(limit_s) +
                         " s reached: this is the best feasible plan found so far");
  }
  dds::log_line("planner", name + " belt pick of object " + std::to_string(p.object_id) + ": " +
                               dds::status_name(reply.header().status()) + ", " +
                               dds::number_text(reply.wall_time_ms()) + " ms: " +
                               dds::str(reply.header().message()));
  return reply;
}

void PlannerService::verify(const PlanJob& job, const planning::PlanResult& result,
                            idl::PlanReply& reply) {
  idl::KinematicsRequest vreq = verify_request(job.config, result);
  // A time limit bounds this phase too (docs/design.md, "Time limit").
  const double limit_s = job.options.time_limit_s;
  const auto limit = std::chrono::milliseconds(static_cast<long>(std::ceil(1000 * limit_s)));
  const bool limited = limit_s > 0 && limit < options_.verify_timeout;
  auto r = kinematics_.call(vreq, limited ? limit : options_.verify_timeout);
  if (!r.ok()) {
    idl::Verification v;
    v.performed(false);
    v.status(r.error.kind == dds::CallError::Kind::timeout ? idl::STATUS_TIMEOUT : idl::STATUS_UNAVAILABLE);
    if (limited && r.error.kind == dds::CallError::Kind::timeout)
      r.error.message = "time_limit_s = " + dds::number_text(limit_s) +
                        " s reached during the verification by the kinematics service";
    dds::assign_text(v.message(), r.error.message);
    reply.verification(v);
    dds::assign_text(reply.header().message(), dds::str(reply.header().message()) + "; NOT verified by the kinematics service: " +
                           r.error.message);
    return;
  }
  reply.verification(verification_from_reply(*r.reply));
  if (reply.feasible() && !r.reply->feasible()) {
    // The independent check disagrees with the planner's own: the answer must not be trusted.
    reply.header().status(r.reply->header().status() == idl::STATUS_OK ? idl::STATUS_LIMITS_VIOLATED
                                                                       : r.reply->header().status());
    dds::assign_text(reply.header().message(), dds::str(reply.header().message()) +
                           "; the kinematics service rejects the answer: " + dds::str(r.reply->header().message()));
  } else {
    dds::assign_text(reply.header().message(), dds::str(reply.header().message()) + "; verified by the kinematics service (" +
                           std::to_string(r.reply->samples()) + " samples)");
  }
}

}  // namespace delta::planner_service
