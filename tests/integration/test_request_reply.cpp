// The request/reply layer against the real services: a killed server ends the call as
// service_lost naming the service; a passive reader of the request topic is never taken for the
// server; a client id is bound to its participant; every request is answered exactly once when
// Fast DDS's test transport drops 10 % or 30 % of all messages and the client retries.

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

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

idl::KinematicsRequest ik_request(const planning::TaskConfig& cfg, double z) {
  idl::KinematicsRequest r = request(idl::KINEMATICS_IK, cfg);
  idl::Vector3 p;
  p.x(0.0);
  p.y(0.0);
  p.z(z);
  r.inputs().push_back(p);
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST_F(SystemTest, KilledKinematicsMidVerifyIsServiceLostNamingIt) {
  Process& kin = start_kinematics();
  KinematicsClient& client = kinematics_client();
  const planning::TaskConfig cfg = small_task();
  const planning::Baseline base = planning::compute_baseline(cfg);
  // The service is frozen (SIGSTOP) just before the request is written, so the request is
  // pending when the process is killed: admission limits bound one verification to well under
  // a second, too short to kill the process reliably while it computes.
  idl::KinematicsRequest v = request(idl::KINEMATICS_VERIFY, cfg);
  v.trajectory(dds::to_idl_trajectory(cfg.key_points, base.intervals_s));
  ASSERT_TRUE(client.wait_for_service(30s));
  ASSERT_EQ(::kill(kin.pid(), SIGSTOP), 0);
  ASSERT_FALSE(client.send(v));
  std::this_thread::sleep_for(300ms);
  kin.kill_now();
  const auto killed = dds::Clock::now();
  auto r = client.wait(v.header().request_id(), kCall);
  const double waited_s = std::chrono::duration<double>(dds::Clock::now() - killed).count();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.kind, dds::CallError::Kind::service_lost) << r.error.message;
  EXPECT_NE(r.error.message.find("kinematics service went away"), std::string::npos)
      << r.error.message;
  std::cerr << "kinematics killed: call ended after " << waited_s << " s\n";
  EXPECT_LT(waited_s, 20.0);  // bounded (the figure is about 1 s: liveliness lease)
}

// A process that only reads delta/kinematics/request, started at the same time as each client:
// the client must wait for the real server and lose no request.
TEST_F(SystemTest, PassiveReaderOfTheRequestTopicLosesNoRequest) {
  start_kinematics();
  {  // the service is up before the rounds start
    KinematicsClient& warm = kinematics_client();
    ASSERT_TRUE(warm.wait_for_service(30s));
  }
  const planning::TaskConfig cfg = small_task();
  int lost = 0;
  constexpr int kRounds = 50;
  for (int i = 0; i < kRounds; ++i) {
    dds::Participant passive({domain_, "delta-it-passive", ""});
    dds::Reader<idl::KinematicsRequestPubSubType> sniffer(passive, dds::topics::kKinematicsRequest,
                                                          dds::profiles::kRequest);
    dds::Participant fresh({domain_, "delta-it-fresh", ""});
    dds::ClientOptions o;
    o.request_profile = dds::profiles::kRequestFast;
    KinematicsClient client(fresh, "kinematics", dds::topics::kKinematicsRequest,
                            dds::topics::kKinematicsReply, o, "it-passive");
    idl::KinematicsRequest ik = ik_request(cfg, -0.8);
    auto r = client.call(ik, 20s);
    if (!r.ok()) {
      ++lost;
      std::cerr << "round " << i << ": " << r.error.message << "\n";
    }
  }
  EXPECT_EQ(lost, 0) << lost << " of " << kRounds << " requests lost";
}

// A request whose client id names another participant is refused, never served.
TEST_F(SystemTest, ClientIdBoundToAnotherParticipantIsRefused) {
  start_kinematics();
  KinematicsClient& owner = kinematics_client();
  dds::Participant& other = add_participant("delta-it-other");
  dds::ClientOptions o;
  o.request_profile = dds::profiles::kRequestFast;
  KinematicsClient thief(other, "kinematics", dds::topics::kKinematicsRequest,
                         dds::topics::kKinematicsReply, o, "it-thief");
  ASSERT_TRUE(thief.wait_for_service(30s));
  ASSERT_TRUE(owner.wait_for_service(30s));
  const planning::TaskConfig cfg = small_task();
  // The thief writes with the owner's id: the server drops it (it must neither compute it nor
  // answer the owner's id with anything), so the owner's own request 77 is served normally.
  idl::KinematicsRequest forged = ik_request(cfg, -0.8);
  forged.header().client_id(owner.client_id());
  forged.header().request_id(77);
  ASSERT_TRUE(thief.writer().write(forged));
  std::this_thread::sleep_for(300ms);
  idl::KinematicsRequest probe = ik_request(cfg, -0.8);
  probe.header().request_id(77);
  auto r = owner.call(probe, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
  // The thief's own requests are served as usual.
  idl::KinematicsRequest own = ik_request(cfg, -0.8);
  auto fine = thief.call(own, kCall);
  ASSERT_TRUE(fine.ok()) << fine.error.message;
  EXPECT_EQ(fine.reply->header().status(), idl::STATUS_OK) << fine.reply->header().message();
}

// The reply cache keeps at most cache_bytes of replies (the oldest go first): a repeated request
// whose reply is still cached is answered from it, one whose reply was evicted is computed again.
TEST_F(SystemTest, ReplyCacheIsBoundedByBytes) {
  dds::Participant& sp = add_participant("delta-it-cache-server");
  dds::Participant& cp = add_participant("delta-it-cache-client");
  const std::string req_topic = "delta-it/cache/request", rep_topic = "delta-it/cache/reply";
  constexpr std::size_t kRows = 5000;  // a plan's log of 5000 generations: about 180 kB
  std::atomic<int> computed{0};
  dds::ServerOptions so;
  so.cache_bytes = 600 << 10;  // room for 3 such replies
  using PlanServer = dds::Server<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;
  using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;
  PlanServer server(
      sp, "cache-test", req_topic, rep_topic,
      [&](const idl::PlanRequest&, const dds::RequestContext&) {
        ++computed;
        idl::PlanReply r;
        r.header().status(idl::STATUS_OK);
        r.log().resize(kRows);
        return r;
      },
      so);
  PlanClient client(cp, "cache-test", req_topic, rep_topic, dds::ClientOptions{}, "it-cache");
  ASSERT_TRUE(client.wait_for_service(30s));
  const auto call = [&](std::uint64_t id) {
    idl::PlanRequest q;
    q.header().request_id(id);
    auto r = client.call(q, kCall);
    ASSERT_TRUE(r.ok()) << r.error.message;
    EXPECT_EQ(r.reply->log().size(), kRows);
  };
  for (std::uint64_t id = 1; id <= 5; ++id) call(id);
  EXPECT_EQ(computed.load(), 5);
  call(5);  // cached
  EXPECT_EQ(computed.load(), 5);
  call(1);  // evicted by the byte bound (5 x 180 kB > 600 kB): computed again
  EXPECT_EQ(computed.load(), 6);
  server.stop();
}

class LossyTest : public SystemTest {
 protected:
  void TearDown() override {
    SystemTest::TearDown();
    unsetenv("DELTA_DDS_TEST_DROP_PERCENT");
  }
  void run(int percent) {
    // Every participant of this process and of the service drops `percent` % of all messages.
    setenv("DELTA_DDS_TEST_DROP_PERCENT", std::to_string(percent).c_str(), 1);
    Process& kin = start_kinematics();
    dds::ClientOptions o;
    o.request_profile = dds::profiles::kRequestFast;
    // 10 %: application retries on top of RTPS repair (repeats must not be recomputed); 30 %: RTPS
    // repair alone (with 0.15 s retries at 30 % the first call stalls: see docs/dds.md).
    o.retry_after = std::chrono::milliseconds(percent >= 30 ? 0 : 150);
    dds::Participant& p = participant();
    KinematicsClient client(p, "kinematics", dds::topics::kKinematicsRequest,
                            dds::topics::kKinematicsReply, o, "it-lossy");
    const auto t0 = dds::Clock::now();
    ASSERT_TRUE(client.wait_for_service(60s));
    const auto t1 = dds::Clock::now();
    const planning::TaskConfig cfg = small_task();
    constexpr int kRequests = 40;
    int answered = 0;
    for (int i = 0; i < kRequests; ++i) {
      idl::KinematicsRequest ik = ik_request(cfg, -0.75 - 0.002 * i);
      auto r = client.call(ik, kCall);
      ASSERT_TRUE(r.ok()) << "request " << i << ": " << r.error.message;
      EXPECT_EQ(r.reply->header().request().request_id(), ik.header().request_id());
      EXPECT_EQ(r.reply->header().status(), idl::STATUS_OK) << r.reply->header().message();
      ++answered;
    }
    EXPECT_EQ(answered, kRequests);
    std::cerr << percent << " % loss: discovery " << std::chrono::duration<double>(t1 - t0).count()
              << " s, " << kRequests << " calls "
              << std::chrono::duration<double>(dds::Clock::now() - t1).count() << " s, "
              << client.retries() << " retries, " << client.duplicates()
              << " duplicate replies dropped by the client\n";
    kin.stop(10000ms);
    // The service computed every request once: "served 40", however many repeats it saw.
    const std::string log = read_file(kin.log_path());
    EXPECT_NE(log.find("served " + std::to_string(kRequests) + ","), std::string::npos) << log;
  }
};

TEST_F(LossyTest, EveryRequestAnsweredExactlyOnceWith10PercentLoss) {
  run(10);
}
TEST_F(LossyTest, EveryRequestAnsweredExactlyOnceWith30PercentLoss) {
  run(30);
}

}  // namespace
}  // namespace delta::testing
