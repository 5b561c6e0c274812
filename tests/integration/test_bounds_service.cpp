// Sizes over DDS with the real services: a sample larger than its type's maximum size is dropped
// before any memory is allocated for it, a sequence over its IDL bound is refused by its path,
// and the services keep serving either way.

#include <thread>

#include "dds/bounded.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

constexpr auto kCall = 60s;

idl::KinematicsRequest ik_request(const planning::TaskConfig& cfg, std::size_t points) {
  idl::KinematicsRequest r;
  r.op(idl::KINEMATICS_IK);
  r.geometry(dds::to_idl(cfg.geometry));
  r.inputs().assign(points, dds::to_idl(cfg.key_points.front()));
  return r;
}

TEST_F(SystemTest, OversizedRequestsAreDroppedBeforeTheyAreAllocatedAndServicesKeepServing) {
  Process& planner = start_planner();
  Process& kinematics = start_kinematics();
  PlanClient& plans = plan_client();
  KinematicsClient& kin = kinematics_client();
  ASSERT_TRUE(plans.wait_for_service(10s));
  ASSERT_TRUE(kin.wait_for_service(10s));
  const planning::TaskConfig cfg = small_task();
  {  // warm both services up: one plan (with its verification), one IK
    idl::PlanRequest req = plan_request(cfg);
    auto r = plans.call(req, kCall);
    ASSERT_TRUE(r.ok()) << r.error.message;
    ASSERT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
    idl::KinematicsRequest ik = ik_request(cfg, 1);
    auto k = kin.call(ik, kCall);
    ASSERT_TRUE(k.ok()) << k.error.message;
  }
  std::this_thread::sleep_for(500ms);
  const long planner_idle_kb = status_kb(planner.pid(), "VmRSS");
  const long kinematics_idle_kb = status_kb(kinematics.pid(), "VmRSS");
  ASSERT_GT(planner_idle_kb, 0);
  ASSERT_GT(kinematics_idle_kb, 0);
  {
    // 4 million key points (96 MB) in a PlanRequest, 4 million points in a KinematicsRequest:
    // both far beyond their types' maximum sizes (a few kB and 2.9 MB).
    idl::PlanRequest huge = plan_request(cfg);
    huge.task().key_points_m().resize(4'000'000);
    ASSERT_FALSE(plans.send(huge));
    idl::KinematicsRequest big = ik_request(cfg, 4'000'000);
    ASSERT_FALSE(kin.send(big));
    std::this_thread::sleep_for(3s);
  }
  // Both keep serving, and neither ever held the sample.
  idl::PlanRequest req = plan_request(cfg);
  auto r = plans.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
  idl::KinematicsRequest ik = ik_request(cfg, 1);
  auto k = kin.call(ik, kCall);
  ASSERT_TRUE(k.ok()) << k.error.message;
  EXPECT_EQ(k.reply->header().status(), idl::STATUS_OK) << k.reply->header().message();
  const long planner_peak_kb = status_kb(planner.pid(), "VmHWM");
  const long kinematics_peak_kb = status_kb(kinematics.pid(), "VmHWM");
  std::cout << "planner RSS idle " << planner_idle_kb << " kB, peak " << planner_peak_kb
            << " kB; kinematics RSS idle " << kinematics_idle_kb << " kB, peak "
            << kinematics_peak_kb << " kB\n";
  EXPECT_LT(planner_peak_kb, 2 * planner_idle_kb);
  EXPECT_LT(kinematics_peak_kb, 2 * kinematics_idle_kb);
}

TEST_F(SystemTest, SequencesOverTheirBoundAreRefusedByTheirPath) {
  start_planner();
  start_kinematics();
  PlanClient& plans = plan_client();
  KinematicsClient& kin = kinematics_client();
  const planning::TaskConfig cfg = small_task();
  // Within the type's maximum size (so Fast DDS delivers it), beyond the sequence's bound.
  idl::PlanRequest req = plan_request(cfg);
  req.task().key_points_m().resize(idl::MAX_KEY_POINTS + 1, req.task().key_points_m().front());
  auto r = plans.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(dds::str(r.reply->header().message()),
            "task.key_points_m: 65 elements; allowed: at most 64");

  idl::KinematicsRequest ik = ik_request(cfg, idl::MAX_KINEMATICS_INPUTS + 1);
  auto k = kin.call(ik, kCall);
  ASSERT_TRUE(k.ok()) << k.error.message;
  EXPECT_EQ(k.reply->header().status(), idl::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(dds::str(k.reply->header().message()), "inputs: 10001 elements; allowed: at most 10000");

  // Both keep serving.
  idl::PlanRequest ok = plan_request(cfg);
  auto o = plans.call(ok, kCall);
  ASSERT_TRUE(o.ok()) << o.error.message;
  EXPECT_EQ(o.reply->header().status(), idl::STATUS_OK) << o.reply->header().message();
}

}  // namespace
}  // namespace delta::testing
