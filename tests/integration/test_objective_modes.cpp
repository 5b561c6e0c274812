// Every objective mode of the shape/scale formulation, the infeasible T_max error and the
// time-jerk Pareto front, over DDS with the real planner and kinematics services.

#include <cmath>

#include "dds/bounded.hpp"
#include "planning/planner.hpp"
#include "PlanPubSubTypes.h"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

constexpr auto kCall = 120s;  // generous: the machine may be busy

planning::TaskConfig shape_task(planning::ObjectiveMode mode, double max_duration_s = 2.0) {
  planning::TaskConfig cfg =
      planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/pick.yaml");
  cfg.optimizer.population = 10;
  cfg.optimizer.iterations = 5;
  cfg.optimizer.seed = 5;
  cfg.formulation = planning::Formulation::shape_scale;
  cfg.optimizer.algorithm = "iboa+";
  cfg.objective.mode = mode;
  cfg.objective.max_duration_s = max_duration_s;
  return cfg;
}

TEST_F(SystemTest, EveryObjectiveModeOverDdsIsVerifiedAndMatchesInProcess) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(30s));
  for (planning::ObjectiveMode mode :
       {planning::ObjectiveMode::weighted, planning::ObjectiveMode::min_time,
        planning::ObjectiveMode::min_jerk}) {
    const planning::TaskConfig cfg = shape_task(mode);
    idl::PlanRequest req = plan_request(cfg);
    auto r = client.call(req, kCall);
    ASSERT_TRUE(r.ok()) << r.error.message;
    const idl::PlanReply& rep = *r.reply;
    EXPECT_EQ(rep.header().status(), idl::STATUS_OK) << rep.header().message();
    EXPECT_EQ(rep.objective(), planning::to_string(mode));
    EXPECT_TRUE(rep.feasible());
    ASSERT_TRUE(rep.verification().performed()) << rep.verification().message();
    EXPECT_TRUE(rep.verification().feasible()) << rep.verification().message();
    if (mode == planning::ObjectiveMode::min_jerk) {
      EXPECT_LE(rep.metrics().duration_s(), 2.0);
    }
    // Shape only: n - 1 ratios + the offsets.
    EXPECT_EQ(rep.decision().size(), 4u + 8u);
    planning::PlanOptions opt;
    opt.algorithm.population = cfg.optimizer.population;
    const planning::PlanResult local = planning::plan(cfg, opt);
    EXPECT_EQ(rep.trajectory().intervals_s(), local.intervals_s) << planning::to_string(mode);
    EXPECT_EQ(rep.objective_value(), local.objective_value);
  }
}

TEST_F(SystemTest, UnreachableMaxDurationIsInfeasibleAndNamesTheShortestDuration) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(30s));
  idl::PlanRequest req = plan_request(shape_task(planning::ObjectiveMode::min_jerk, 0.2));
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  const idl::PlanReply& rep = *r.reply;
  EXPECT_EQ(rep.header().status(), idl::STATUS_INFEASIBLE) << rep.header().message();
  EXPECT_FALSE(rep.feasible());
  EXPECT_NE(dds::str(rep.header().message()).find("objective.max_duration_s: got 0.2 s; allowed: >= the "
                                        "shortest feasible duration found"),
            std::string::npos)
      << rep.header().message();
}

TEST_F(SystemTest, ParetoFrontOverDdsIsNonDominatedAndDenseVerified) {
  start_kinematics();
  start_planner();
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(30s));
  idl::PlanRequest req = plan_request(shape_task(planning::ObjectiveMode::weighted));
  req.pareto_points(5);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  const idl::PlanReply& rep = *r.reply;
  EXPECT_EQ(rep.header().status(), idl::STATUS_OK) << rep.header().message();
  ASSERT_EQ(rep.pareto().size(), 5u);
  ASSERT_GE(rep.pareto_chosen(), 0);
  ASSERT_LT(rep.pareto_chosen(), 5);
  for (std::size_t i = 0; i < rep.pareto().size(); ++i) {
    const auto& m = rep.pareto()[i].metrics();
    EXPECT_EQ(m.violation(), 0.0) << i;
    for (std::size_t j = 0; j < rep.pareto().size(); ++j) {
      if (i == j) continue;
      const auto& o = rep.pareto()[j].metrics();
      const bool dominates =
          o.duration_s() <= m.duration_s() && o.jerk_rms_sum() <= m.jerk_rms_sum() &&
          (o.duration_s() < m.duration_s() || o.jerk_rms_sum() < m.jerk_rms_sum());
      EXPECT_FALSE(dominates) << j << " dominates " << i;
    }
  }
  // The answer is the chosen point, verified by the kinematics service.
  const auto& chosen = rep.pareto()[static_cast<std::size_t>(rep.pareto_chosen())];
  EXPECT_EQ(rep.trajectory().intervals_s(), chosen.trajectory().intervals_s());
  EXPECT_TRUE(rep.verification().feasible()) << rep.verification().message();
  // A bad point count is a named error.
  req.pareto_points(1);
  req.header().request_id(0);  // a new request
  auto bad = client.call(req, kCall);
  ASSERT_TRUE(bad.ok()) << bad.error.message;
  EXPECT_EQ(bad.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(dds::str(bad.reply->header().message()).find("pareto_points"), std::string::npos)
      << bad.reply->header().message();
}

}  // namespace
}  // namespace delta::testing
