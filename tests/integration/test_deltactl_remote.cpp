// deltactl's remote modes (remote.hpp) against the real services.

#include <sstream>

#include "planning/plan_io.hpp"
#include "remote.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

deltactl::RemoteOptions remote_options(int domain) {
  deltactl::RemoteOptions o;
  o.domain = domain;
  o.timeout_s = 120;
  o.discovery_timeout_s = 30;
  return o;
}

TEST_F(SystemTest, RemotePlanShowsProgressLinesAndMatchesTheLocalPlan) {
  start_kinematics();
  start_planner();
  planning::TaskConfig cfg = small_task(13);
  planning::PlanOptions opt;
  opt.algorithm.population = cfg.optimizer.population;
  std::ostringstream progress;
  const deltactl::RemotePlan p = deltactl::remote_plan(cfg, opt, {}, remote_options(domain_),
                                                       deltactl::ProgressStyle::lines, progress);
  ASSERT_TRUE(p.replied) << p.error;
  EXPECT_EQ(p.status, "ok") << p.message;
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_TRUE(p.verified);
  EXPECT_TRUE(p.verification_feasible);
  EXPECT_NE(progress.str().find("progress: "), std::string::npos) << progress.str();
  EXPECT_NE(progress.str().find("5/5 iterations"), std::string::npos) << progress.str();
  const planning::PlanResult local = planning::plan(cfg, opt);
  EXPECT_EQ(p.result.decision, local.decision);
  EXPECT_EQ(p.result.intervals_s, local.intervals_s);
  const std::string json = deltactl::with_remote_members(planning::plan_json(p.result, cfg), p);
  EXPECT_NE(json.find("\"transport\":\"dds\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"workers_used\":"), std::string::npos);
  EXPECT_EQ(json.back(), '}');
}

TEST_F(SystemTest, RemotePlanErrorsNameTheServiceAndTheField) {
  planning::TaskConfig cfg = small_task();
  planning::PlanOptions opt;
  std::ostringstream progress;
  deltactl::RemoteOptions o = remote_options(domain_);
  o.discovery_timeout_s = 1;
  const deltactl::RemotePlan none = deltactl::remote_plan(cfg, opt, 0, o, deltactl::ProgressStyle::none, progress);
  EXPECT_FALSE(none.replied);
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_NE(none.error.find("no planner service"), std::string::npos) << none.error;

  start_kinematics();
  start_planner();
  planning::PlanOptions bad = opt;
  bad.islands.islands = 0;
  const deltactl::RemotePlan invalid =
      deltactl::remote_plan(cfg, bad, 0, remote_options(domain_), deltactl::ProgressStyle::none, progress);
  ASSERT_TRUE(invalid.replied) << invalid.error;
  EXPECT_EQ(invalid.status, "invalid_argument");
  EXPECT_EQ(invalid.exit_code, 2);
  EXPECT_NE(invalid.message.find("islands.islands"), std::string::npos) << invalid.message;
}

TEST_F(SystemTest, RemoteIkFkVerify) {
  start_kinematics();
  const planning::TaskConfig cfg = small_task();
  const auto ik = deltactl::remote_ik(cfg.geometry, cfg.key_points, remote_options(domain_));
  ASSERT_TRUE(ik.replied) << ik.error;
  ASSERT_EQ(ik.exit_code, 0) << ik.message;
  std::vector<Vec3> q;
  for (const auto& r : ik.points) q.push_back(r.value);
  const auto fk = deltactl::remote_fk(cfg.geometry, q, remote_options(domain_));
  ASSERT_TRUE(fk.replied) << fk.error;
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR((fk.points[i].value - cfg.key_points[i]).norm(), 0, 1e-9);
  const planning::Baseline b = planning::compute_baseline(cfg);
  const auto v = deltactl::remote_verify(cfg.geometry, cfg.limits, cfg.key_points, b.intervals_s, 0,
                                         remote_options(domain_));
  ASSERT_TRUE(v.replied) << v.error;
  EXPECT_TRUE(v.feasible);
  EXPECT_EQ(v.exit_code, 0);
  const auto far = deltactl::remote_ik(cfg.geometry, {Vec3(0, 0, -4)}, remote_options(domain_));
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_EQ(far.status, "unreachable");
}

}  // namespace
}  // namespace delta::testing
