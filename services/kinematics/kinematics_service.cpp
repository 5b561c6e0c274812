#include "kinematics_service.hpp"

#include <cmath>
#include <string>
#include <thread>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/convert.hpp"
#include "dds/service_cli.hpp"
#include "math/kinematics.hpp"
#include "planning/trajectory.hpp"

namespace delta::kinematics_service {

namespace {

constexpr std::size_t kMaxInputs = idl::MAX_KINEMATICS_INPUTS;  ///< points per IK/FK request
constexpr double kMaxDuration_s = 600.0;    ///< longest trajectory verified [s]

idl::KinematicsReply error(idl::Status status, const std::string& message) {
  idl::KinematicsReply r;
  r.header().status(status);
  dds::assign_text(r.header().message(), message);
  return r;
}

idl::KinematicsReply solve_points(const idl::KinematicsRequest& req, const DeltaGeometry& g) {
  const bool ik = req.op() == idl::KINEMATICS_IK;
  if (req.inputs().empty()) {
    return error(idl::STATUS_INVALID_ARGUMENT, "inputs = empty: expected 1 to " +
                                                   std::to_string(kMaxInputs) +
                                                   (ik ? " points [m]" : " joint triples [rad]"));
  }
  if (req.inputs().size() > kMaxInputs) {
    return error(idl::STATUS_INVALID_ARGUMENT, "inputs = " + std::to_string(req.inputs().size()) +
                                                   " values: expected at most " +
                                                   std::to_string(kMaxInputs));
  }
  idl::KinematicsReply rep;
  rep.op(req.op());
  std::string first_failure;
  for (std::size_t i = 0; i < req.inputs().size(); ++i) {
    const std::string field = "inputs[" + std::to_string(i) + "]";
    const Vec3 in = dds::finite_from_idl(req.inputs()[i], field);  // throws ConfigError on NaN
    idl::KinematicsResult res;
    if (ik) {
      const IkResult r = inverse_kinematics(g, in);
      res.status(r.ok() ? idl::STATUS_OK : idl::STATUS_UNREACHABLE);
      res.value(dds::to_idl(r.joints_rad));
      dds::assign_text(res.message(), r.message);
    } else {
      const FkResult r = forward_kinematics(g, in);
      res.status(r.ok() ? idl::STATUS_OK : idl::STATUS_UNREACHABLE);
      res.value(dds::to_idl(r.point_m));
      dds::assign_text(res.message(), r.message);
    }
    if (res.status() != idl::STATUS_OK && first_failure.empty()) {
      first_failure = field + ": " + dds::str(res.message());
    }
    rep.results().push_back(res);
  }
  if (first_failure.empty()) {
    rep.header().status(idl::STATUS_OK);
    dds::assign_text(rep.header().message(), "ok");
  } else {
    rep.header().status(idl::STATUS_UNREACHABLE);
    dds::assign_text(rep.header().message(), first_failure);
  }
  return rep;
}

idl::KinematicsReply verify(const idl::KinematicsRequest& req, const DeltaGeometry& g) {
  const dds::TrajectoryValue t = dds::trajectory_from_idl(req.trajectory());
  const planning::JointLimits limits = dds::limits_from_idl(req.limits());
  double step = req.dense_step_s();
  if (step == 0.0) step = 1e-4;
  if (!std::isfinite(step) || !(step > 0.0) || step > 1e-4) {
    throw planning::ConfigError("dense_step_s", dds::number_text(req.dense_step_s()),
                                "0 (= 1e-4) or in (0, 1e-4] [s]");
  }
  double duration = 0;
  for (double h : t.intervals_s) duration += h;
  if (duration > kMaxDuration_s) {
    throw planning::ConfigError("trajectory.intervals_s",
                                "total " + dds::number_text(duration) + " s",
                                "at most " + dds::number_text(kMaxDuration_s) + " s in total");
  }
  const QuinticNurbs curve = planning::build_curve(t.key_points_m, t.intervals_s);
  const planning::PickRequest path = dds::pick_from_idl(req.path(), g, "path");
  const planning::TrajectoryMetrics m = planning::verify_dense(g, curve, limits, step, path);
  idl::KinematicsReply rep;
  rep.op(req.op());
  rep.metrics(dds::to_idl(m));
  rep.samples(static_cast<std::uint32_t>(planning::dense_sample_count(curve.duration(), step)));
  rep.feasible(planning::meets_all(m));
  if (!m.reachable) {
    rep.header().status(idl::STATUS_UNREACHABLE);
    const std::string path_text = planning::worst_path_violation(m.path, path);
    dds::assign_text(rep.header().message(), "trajectory leaves the workspace (a sample has no IK solution)" +
                         (path_text.empty() ? "" : "; path constraints: " + path_text));
  } else if (m.violation > 0.0 || m.path.violation > 0.0) {
    rep.header().status(idl::STATUS_LIMITS_VIOLATED);
    dds::assign_text(rep.header().message(), planning::worst_violation(m, limits, path));
  } else {
    rep.header().status(idl::STATUS_OK);
    dds::assign_text(rep.header().message(), "ok: within every limit" +
                         std::string(path.enabled ? " and path constraint" : "") + " at " +
                         dds::number_text(step) + " s spacing");
  }
  return rep;
}

}  // namespace

idl::KinematicsReply handle(const idl::KinematicsRequest& req) {
  if (const std::string why = dds::bound_problem(req); !why.empty())
    return error(idl::STATUS_INVALID_ARGUMENT, why);
  try {
    const DeltaGeometry g = dds::geometry_from_idl(req.geometry());
    switch (req.op()) {
      case idl::KINEMATICS_IK:
      case idl::KINEMATICS_FK:
        return solve_points(req, g);
      case idl::KINEMATICS_VERIFY:
        return verify(req, g);
    }
    return error(idl::STATUS_INVALID_ARGUMENT,
                 "op = " + std::to_string(static_cast<unsigned>(req.op())) +
                     ": expected 0 (IK), 1 (FK) or 2 (VERIFY)");
  } catch (const planning::ConfigError& e) {
    return error(idl::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const std::invalid_argument& e) {
    return error(idl::STATUS_INVALID_ARGUMENT, e.what());
  }
}

namespace {

constexpr std::size_t kInlineInputs = 64;  ///< IK/FK points served in the receive callback, at most

using Server = dds::Server<idl::KinematicsRequestPubSubType, idl::KinematicsReplyPubSubType>;

Server::Handler handler(std::chrono::milliseconds inject_delay) {
  return [inject_delay](const idl::KinematicsRequest& req, const dds::RequestContext& ctx) {
    if (inject_delay.count() > 0) {
      dds::log_line("kinematics", "request " + std::to_string(ctx.request_id) + " of " +
                                      ctx.client_id + ": held " +
                                      std::to_string(inject_delay.count()) +
                                      " ms (--inject-delay-ms)");
      std::this_thread::sleep_for(inject_delay);
    }
    return handle(req);
  };
}

// IK and FK of a few points are served in the receive callback: no hand-off to a worker thread on
// the latency path (docs/dds.md, "Latency"). Verifications (milliseconds), large batches and held
// requests go to the workers.
Server::InlineIf inline_if(std::chrono::milliseconds inject_delay) {
  return [inject_delay](const idl::KinematicsRequest& req) {
    return inject_delay.count() == 0 && req.op() != idl::KINEMATICS_VERIFY &&
           req.inputs().size() <= kInlineInputs;
  };
}

dds::ServerOptions options(int threads, bool hot) {
  dds::ServerOptions o;
  o.threads = threads;
  o.request_profile = hot ? dds::profiles::kRequestHot : dds::profiles::kRequest;
  o.reply_profile = hot ? dds::profiles::kReplyHot : dds::profiles::kServiceReplyFast;
  if (hot) o.liveliness_period = std::chrono::milliseconds(0);  // best effort: no liveliness
  return o;
}

}  // namespace

KinematicsService::KinematicsService(dds::Participant& participant, int threads,
                                     std::chrono::milliseconds inject_delay)
    : server_(participant, "kinematics", dds::topics::kKinematicsRequest,
              dds::topics::kKinematicsReply, handler(inject_delay), options(threads, false),
              inline_if(inject_delay)),
      hot_(participant, "kinematics", dds::topics::kKinematicsHotRequest,
           dds::topics::kKinematicsHotReply, handler(inject_delay), options(1, true),
           inline_if(inject_delay)) {}

}  // namespace delta::kinematics_service
