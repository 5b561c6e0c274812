#include "sim/chain.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "math/kinematics.hpp"

namespace delta::sim {
namespace {

JointJet jet_at(const CheckedPlan& plan, double t_s) {
  JointJet jj;
  if (joint_jet(plan.plan.geometry, plan.motion.evaluate(t_s), jj) >= 0)
    throw std::invalid_argument("chain: a plan's end point is out of reach (not a checked plan)");
  return jj;
}

// The worst joint of a difference: its index and |value|.
std::pair<int, double> worst(const Vec3& d) {
  int j = 0;
  const double v = d.cwiseAbs().maxCoeff(&j);
  return {j, v};
}

}  // namespace

JointJet plan_start(const CheckedPlan& plan) {
  return jet_at(plan, 0.0);
}

JointJet plan_end(const CheckedPlan& plan) {
  JointJet jj = jet_at(plan, plan.motion.duration());
  jj.qd.setZero(), jj.qdd.setZero(), jj.qddd.setZero();  // as Execution streams it: at rest
  return jj;
}

std::string chain_mismatch(const DeltaGeometry& g, const JointJet& previous_end,
                           const JointJet& next_start, const ChainTolerance& tol) {
  const auto [jq, dq] = worst(next_start.q - previous_end.q);
  const auto [jv, dv] = worst(next_start.qd - previous_end.qd);
  const auto [ja, da] = worst(next_start.qdd - previous_end.qdd);
  if (dq <= tol.q_rad && dv <= tol.qd_rad_s && da <= tol.qdd_rad_s2) return {};
  const FkResult a = forward_kinematics(g, previous_end.q), b = forward_kinematics(g, next_start.q);
  std::ostringstream os;
  os << std::setprecision(3) << "plan starts ";
  if (dq > tol.q_rad) {
    if (a.ok() && b.ok()) os << 1e3 * (b.point_m - a.point_m).norm() << " mm / ";
    os << std::setprecision(2) << dq << " rad (joint " << jq + 1 << ") from where the previous ends";
  } else {
    os << "where the previous ends" << std::setprecision(2);
  }
  if (dv > tol.qd_rad_s) os << "; velocity differs by " << dv << " rad/s (joint " << jv + 1 << ")";
  if (da > tol.qdd_rad_s2)
    os << "; acceleration differs by " << da << " rad/s^2 (joint " << ja + 1 << ")";
  os << " (allowed: " << tol.q_rad << " rad, " << tol.qd_rad_s << " rad/s, " << tol.qdd_rad_s2
     << " rad/s^2)";
  return os.str();
}

std::vector<OfflineResult> simulate_chain(const std::vector<CheckedPlan>& plans,
                                          const ExecutionOptions& options, const SimParams& sim) {
  std::vector<OfflineResult> out;
  if (plans.empty()) return out;
  const JointJet j0 = plan_start(plans.front());
  SimRobot robot(plans.front().plan.geometry, sim, j0.q);
  JointJet previous_end;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    ExecutionOptions o = options;
    o.chained_start = i > 0;
    if (i > 0) {
      const std::string why =
          chain_mismatch(plans[i].plan.geometry, previous_end, plan_start(plans[i]));
      if (!why.empty()) throw std::invalid_argument("plans[" + std::to_string(i) + "]: " + why);
    }
    Execution ex(plans[i], o, robot.state().q);
    if (i + 1 < plans.size()) ex.continue_chain();
    for (Setpoint sp = ex.next(); sp.phase != Phase::done; sp = ex.next()) {
      const double err = sp.tracking ? tracking_error_m(robot.state(), sp.target_m) : 0.0;
      robot.advance({sp.joints.q, sp.joints.qd, sp.joints.qdd}, options.period_s);
      ex.on_state({sp.seq, robot.state().q, robot.state().vib_acc, sp.tracking, err});
    }
    ex.finish();
    previous_end = ex.end_jet();
    out.push_back({ex.metrics(), ex.rows()});
  }
  return out;
}

}  // namespace delta::sim
