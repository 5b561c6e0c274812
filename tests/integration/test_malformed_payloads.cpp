// Malformed payloads on the request topics: bytes that are not a valid CDR encoding of the
// request type (empty, random, truncated valid requests, absurd sequence lengths, out-of-range
// booleans) written with a raw type of the same name. The services must drop them and keep serving.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "ExecutionPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "belt_fixtures.hpp"
#include "dds/exec_convert.hpp"
#include "dds/raw_type.hpp"
#include "planning/pick.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

using dds::Bytes;
using dds::RawType;

struct RawPlanRequest : RawType {
  RawPlanRequest() : RawType("delta::idl::PlanRequest") {}
};
struct RawKinematicsRequest : RawType {
  RawKinematicsRequest() : RawType("delta::idl::KinematicsRequest") {}
};
struct RawExecuteRequest : RawType {
  RawExecuteRequest() : RawType("delta::idl::ExecuteRequest") {}
};

/// The CDR bytes of a sample (encapsulation included).
template <class PubSub>
Bytes encode(typename PubSub::type sample) {
  Bytes b = dds::encode<PubSub>(std::move(sample));
  EXPECT_FALSE(b.empty());
  return b;
}

/// Seeded malformed variants of a valid encoding.
std::vector<Bytes> malformed(const Bytes& valid, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Bytes> out;
  out.push_back({});                       // empty
  out.push_back({0x00});                   // shorter than the encapsulation
  out.push_back({0x00, 0x01, 0x00, 0x00}); // encapsulation only
  out.push_back({0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff});  // string length 4 GiB
  {
    Bytes b{0x00, 0x01, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 'x', 0x00, 0x00, 0x00};
    for (int i = 0; i < 8; ++i) b.push_back(0x01);                   // request id
    for (int i = 0; i < 4; ++i) b.push_back(0xff);                   // sequence length
    out.push_back(b);
  }
  for (std::size_t cut = 5; cut < valid.size(); cut += std::max<std::size_t>(1, valid.size() / 40)) {
    out.emplace_back(valid.begin(), valid.begin() + static_cast<long>(cut));  // truncated
  }
  for (int i = 0; i < 40; ++i) {  // valid prefix, random tail
    Bytes b = valid;
    const std::size_t from = 4 + rng() % (valid.size() - 4);
    for (std::size_t k = from; k < b.size(); ++k) b[k] = static_cast<std::uint8_t>(rng());
    out.push_back(b);
  }
  for (int i = 0; i < 40; ++i) {  // single flipped bytes (booleans become 2..255, lengths explode)
    Bytes b = valid;
    b[4 + rng() % (valid.size() - 4)] = static_cast<std::uint8_t>(2 + rng() % 254);
    out.push_back(b);
  }
  for (int i = 0; i < 20; ++i) {  // pure noise
    Bytes b(1 + rng() % 3000);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    out.push_back(b);
  }
  return out;
}

/// A valid belt pick request: the standard cycle's pick for the place and the heights, an object
/// upstream of its pick point at 0.2 m/s, the tool on the place.
planning::TaskConfig belt_task() {
  planning::TaskConfig cfg = planning::named_task("standard-cycle");
  cfg.optimizer.population = 8;
  cfg.optimizer.iterations = 4;
  return cfg;
}
idl::PlanRequest belt_request(idl::PlanRequest r) {
  const planning::TaskConfig cfg = belt_task();
  r.belt().enabled(true);
  r.belt().object_id(1);
  r.belt().object_position_m(dds::to_idl(Vec3(cfg.pick.pick_m + Vec3(-0.26, 0, 0))));
  r.belt().object_velocity_m_s(dds::to_idl(Vec3(0.2, 0, 0)));
  r.belt().start_m(dds::to_idl(cfg.pick.place_m));
  r.belt().dwell_s(0.05);
  r.belt().stream_id("raw");
  return r;
}

TEST_F(SystemTest, ServicesSurviveMalformedPayloadsAndKeepServing) {
  Process& kin = start_kinematics();
  Process& planner = start_planner();
  PlanClient& client = plan_client();  // on the fixture's participant (created first)
  // The raw writers live on their own participant: one participant cannot register two types
  // under one name.
  dds::Participant& raw = add_participant("delta-it-raw");
  dds::Writer<RawPlanRequest> plan_raw(raw, dds::topics::kPlanRequest, dds::profiles::kRequest);
  dds::Writer<RawKinematicsRequest> kin_raw(raw, dds::topics::kKinematicsRequest, dds::profiles::kRequest);
  ASSERT_TRUE(plan_raw.wait_for_readers(1, 30s));
  ASSERT_TRUE(kin_raw.wait_for_readers(1, 30s));

  // A client id bound to the raw participant, so that decoded garbage reaches validation.
  const std::string raw_id = dds::bound_client_id(raw, "raw");
  idl::PlanRequest good_plan = plan_request(small_task());
  good_plan.header().client_id(raw_id);
  good_plan.header().request_id(1);
  idl::KinematicsRequest good_kin;
  good_kin.op(idl::KINEMATICS_VERIFY);
  good_kin.geometry(dds::to_idl(small_task().geometry));
  good_kin.header().client_id(raw_id);
  good_kin.header().request_id(1);
  std::vector<Bytes> bad_plans = malformed(encode<idl::PlanRequestPubSubType>(good_plan), 1);
  // A belt pick request's variants too (its section decodes into the belt pick's checks).
  idl::PlanRequest good_belt = belt_request(plan_request(belt_task()));
  good_belt.header().client_id(raw_id);
  good_belt.header().request_id(2);
  for (Bytes& b : malformed(encode<idl::PlanRequestPubSubType>(good_belt), 3))
    bad_plans.push_back(std::move(b));
  const auto bad_kins = malformed(encode<idl::KinematicsRequestPubSubType>(good_kin), 2);
  const char* only = std::getenv("MALFORMED_RANGE");  // "from:to" (debugging a finding)
  std::size_t from = 0, to = 1u << 30;
  if (only) std::sscanf(only, "%zu:%zu", &from, &to);
  for (std::size_t i = from; i < std::min(to, bad_plans.size()); ++i) plan_raw.write(bad_plans[i]);
  for (std::size_t i = from; i < std::min(to, bad_kins.size()); ++i) kin_raw.write(bad_kins[i]);
  // Delivery of the garbage is Fast DDS's business (an empty payload is never acknowledged, for
  // one): wait a little for it, whatever the outcome, then check that the services still serve.
  plan_raw.wait_for_acknowledgments(5s);
  kin_raw.wait_for_acknowledgments(5s);
  std::this_thread::sleep_for(1s);  // let the services chew on whatever decoded
  EXPECT_TRUE(kin.running());
  EXPECT_TRUE(planner.running());

  idl::PlanRequest req = plan_request(small_task());
  auto r = client.call(req, 60s);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
  EXPECT_TRUE(r.reply->verification().performed());
  idl::PlanRequest belt = belt_request(plan_request(belt_task()));
  auto b = client.call(belt, 60s);
  ASSERT_TRUE(b.ok()) << b.error.message;
  EXPECT_EQ(b.reply->header().status(), idl::STATUS_OK) << b.reply->header().message();
  EXPECT_TRUE(b.reply->belt_pick().enabled());
  EXPECT_TRUE(kin.running());
  EXPECT_TRUE(planner.running());
}

// The executor with a belt pick's plan and a chain id: garbage built from a valid chained belt
// pick request is dropped or refused, and the executor still answers (no drive here: FAILED,
// naming the state topic).
TEST_F(SystemTest, ExecutorSurvivesMalformedBeltPickPayloadsAndKeepsServing) {
  Process& executor = start(DELTA_EXECUTOR_EXE);
  using ExecClient = dds::Client<idl::ExecuteRequestPubSubType, idl::ExecutionStatusPubSubType>;
  ExecClient client(participant(), "executor", dds::topics::kExecRequest, dds::topics::kExecStatus,
                    test_client_options(), dds::make_client_id("it-malformed"));
  dds::Participant& raw = add_participant("delta-it-raw");
  dds::Writer<RawExecuteRequest> exec_raw(raw, dds::topics::kExecRequest, dds::profiles::kRequest);
  ASSERT_TRUE(exec_raw.wait_for_readers(1, 30s));
  idl::ExecuteRequest good =
      exec::make_request(test::belt_execution_plan(test::belt_chain(0.2, 1).front()), 1.0, 1000.0,
                         0.5, "", false, "c1");
  good.header().client_id(dds::bound_client_id(raw, "raw"));
  good.header().request_id(1);
  const auto bad = malformed(encode<idl::ExecuteRequestPubSubType>(good), 3);
  for (const Bytes& b : bad) exec_raw.write(b);
  exec_raw.wait_for_acknowledgments(5s);
  std::this_thread::sleep_for(1s);
  EXPECT_TRUE(executor.running());
  ASSERT_TRUE(client.wait_for_service(30s));
  idl::ExecuteRequest req =
      exec::make_request(test::belt_execution_plan(test::belt_chain(0.2, 1).front()), 1.0, 1000.0,
                         0.5, "", false, "c2");
  // A mutated copy that still decodes to a valid request may hold the executor for its 2 s wait
  // for a drive: busy until then.
  auto r = client.call(req, 60s);  // the first status is the final one: no drive
  for (int i = 0; i < 30 && r.ok() && r.reply->header().status() == idl::STATUS_BUSY; ++i) {
    std::this_thread::sleep_for(500ms);
    req.header().request_id(0);  // a new request
    r = client.call(req, 60s);
  }
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->state(), idl::EXECUTION_FAILED) << r.reply->header().message();
  EXPECT_NE(dds::str(r.reply->header().message()).find("delta/exec/state"), std::string::npos);
  EXPECT_TRUE(executor.running());
}

}  // namespace
}  // namespace delta::testing
