// The kinematics service as a real process: IK, FK, verification and their errors.

#include <cmath>
#include <limits>

#include "dds/bounded.hpp"
#include "math/kinematics.hpp"
#include "pick_fixtures.hpp"
#include "planning/problem.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

constexpr auto kCall = 60s;

idl::KinematicsRequest request(idl::KinematicsOp op, const planning::TaskConfig& cfg) {
  idl::KinematicsRequest r;
  r.op(op);
  r.geometry(dds::to_idl(cfg.geometry));
  r.limits(dds::to_idl(cfg.limits));
  return r;
}

TEST_F(SystemTest, KinematicsIkFkAndErrors) {
  start_kinematics();
  KinematicsClient& client = kinematics_client();
  const planning::TaskConfig cfg = small_task();
  idl::KinematicsRequest ik = request(idl::KINEMATICS_IK, cfg);
  for (const Vec3& p : cfg.key_points) ik.inputs().push_back(dds::to_idl(p));
  auto r = client.call(ik, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  ASSERT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
  ASSERT_EQ(r.reply->results().size(), cfg.key_points.size());

  idl::KinematicsRequest fk = request(idl::KINEMATICS_FK, cfg);
  for (const auto& res : r.reply->results()) fk.inputs().push_back(res.value());
  auto f = client.call(fk, kCall);
  ASSERT_TRUE(f.ok()) << f.error.message;
  ASSERT_EQ(f.reply->header().status(), idl::STATUS_OK);
  for (std::size_t i = 0; i < cfg.key_points.size(); ++i) {
    EXPECT_NEAR((dds::from_idl(f.reply->results()[i].value()) - cfg.key_points[i]).norm(), 0.0,
                1e-9);
  }

  idl::KinematicsRequest far = request(idl::KINEMATICS_IK, cfg);
  far.inputs().push_back(dds::to_idl(Vec3(0, 0, -1.2)));
  far.inputs().push_back(dds::to_idl(Vec3(0, 0, -5.0)));
  auto u = client.call(far, kCall);
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(u.reply->header().status(), idl::STATUS_UNREACHABLE);
  EXPECT_NE(dds::str(u.reply->header().message()).find("inputs[1]"), std::string::npos)
      << u.reply->header().message();
  EXPECT_EQ(u.reply->results()[0].status(), idl::STATUS_OK);
  EXPECT_EQ(u.reply->results()[1].status(), idl::STATUS_UNREACHABLE);

  idl::KinematicsRequest nan = request(idl::KINEMATICS_IK, cfg);
  nan.inputs().push_back(dds::to_idl(Vec3(0, std::nan(""), -1.2)));
  auto n = client.call(nan, kCall);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(dds::str(n.reply->header().message()).find("inputs[0].y"), std::string::npos)
      << n.reply->header().message();

  idl::KinematicsRequest bad_op = request(static_cast<idl::KinematicsOp>(9), cfg);
  auto b = client.call(bad_op, kCall);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(dds::str(b.reply->header().message()).find("op = 9"), std::string::npos);

  idl::KinematicsRequest bad_geo = ik;
  bad_geo.header().request_id(0);  // a new request (a copied id would get the cached reply)
  bad_geo.geometry().lower_arm_m(-1);
  auto g = client.call(bad_geo, kCall);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(dds::str(g.reply->header().message()).find("geometry.lower_arm_m"), std::string::npos);

  idl::KinematicsRequest empty = request(idl::KINEMATICS_FK, cfg);
  auto e = client.call(empty, kCall);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  // Still serving after all of that.
  ik.header().request_id(0);
  auto again = client.call(ik, kCall);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.reply->header().status(), idl::STATUS_OK);
}

TEST_F(SystemTest, KinematicsVerifiesTheBaselineAndRejectsAFasterOne) {
  start_kinematics();
  KinematicsClient& client = kinematics_client();
  const planning::TaskConfig cfg = small_task();
  const planning::Baseline base = planning::compute_baseline(cfg);
  idl::KinematicsRequest v = request(idl::KINEMATICS_VERIFY, cfg);
  v.trajectory(dds::to_idl_trajectory(cfg.key_points, base.intervals_s));
  auto ok = client.call(v, kCall);
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  EXPECT_EQ(ok.reply->header().status(), idl::STATUS_OK) << ok.reply->header().message();
  EXPECT_TRUE(ok.reply->feasible());
  EXPECT_NEAR(ok.reply->metrics().duration_s(), base.metrics.duration_s, 1e-12);

  std::vector<double> faster = base.intervals_s;
  for (double& h : faster) h *= 0.8;
  v.trajectory(dds::to_idl_trajectory(cfg.key_points, faster));
  v.header().request_id(0);
  auto bad = client.call(v, kCall);
  ASSERT_TRUE(bad.ok());
  EXPECT_EQ(bad.reply->header().status(), idl::STATUS_LIMITS_VIOLATED);
  EXPECT_FALSE(bad.reply->feasible());
  EXPECT_NE(dds::str(bad.reply->header().message()).find("joint"), std::string::npos)
      << bad.reply->header().message();

  v.trajectory().intervals_s().pop_back();
  v.header().request_id(0);
  auto mism = client.call(v, kCall);
  ASSERT_TRUE(mism.ok());
  EXPECT_EQ(mism.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(dds::str(mism.reply->header().message()).find("trajectory.intervals_s"), std::string::npos);
}

TEST_F(SystemTest, KinematicsVerificationNamesEachBrokenPathConstraint) {
  start_kinematics();
  KinematicsClient& client = kinematics_client();
  // The standard cycle's baseline meets its path constraints ...
  const planning::TaskConfig cfg = planning::named_task("standard-cycle");
  const planning::Baseline base = planning::compute_baseline(cfg);
  idl::KinematicsRequest v = request(idl::KINEMATICS_VERIFY, cfg);
  v.trajectory(dds::to_idl_trajectory(cfg.key_points, base.intervals_s));
  v.path(dds::to_idl(cfg.pick));
  auto ok = client.call(v, kCall);
  ASSERT_TRUE(ok.ok()) << ok.error.message;
  EXPECT_EQ(ok.reply->header().status(), idl::STATUS_OK) << ok.reply->header().message();
  EXPECT_TRUE(ok.reply->feasible());
  // ... and each hand-made trajectory that breaks one is refused, naming it.
  for (const test::BrokenPath& b : test::broken_paths()) {
    idl::KinematicsRequest r = request(idl::KINEMATICS_VERIFY, b.task);
    r.trajectory(dds::to_idl_trajectory(b.key_points, b.intervals));
    r.path(dds::to_idl(b.task.pick));
    auto rep = client.call(r, kCall);
    ASSERT_TRUE(rep.ok()) << b.constraint << ": " << rep.error.message;
    // A broken shape may also leave the reachable workspace: that is reported as unreachable,
    // and the message still names the broken path constraint.
    EXPECT_EQ(rep.reply->header().status(), rep.reply->metrics().reachable()
                                                ? idl::STATUS_LIMITS_VIOLATED
                                                : idl::STATUS_UNREACHABLE)
        << b.constraint;
    EXPECT_FALSE(rep.reply->feasible()) << b.constraint;
    EXPECT_NE(dds::str(rep.reply->header().message()).find(b.constraint + ":"), std::string::npos)
        << rep.reply->header().message();
  }
  // A malformed path block is an error naming its field.
  idl::KinematicsRequest bad = v;
  bad.header().request_id(0);
  bad.path().lift_m(-1);
  auto e = client.call(bad, kCall);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(dds::str(e.reply->header().message()).find("path.lift_m"), std::string::npos)
      << e.reply->header().message();
}

}  // namespace
}  // namespace delta::testing
