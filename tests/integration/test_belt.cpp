// delta-belt (services/belt) as a real process: the objects it publishes on delta/belt/objects
// (ids in order, the configured velocity, place target and tags, lateral offsets in the band,
// stamps one period apart), the same seed giving the same objects and another seed other ones,
// the model against the topic, every bad flag refused naming it, and SIGTERM ending it.

#include <sys/wait.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "BeltPubSubTypes.h"
#include "belt_model.hpp"
#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/endpoint.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

class BeltTest : public SystemTest {
 protected:
  /// Starts a belt that publishes `count` objects and collects them (bounded wait).
  std::vector<idl::BeltObject> objects_of(std::vector<std::string> args, std::size_t count) {
    dds::Reader<idl::BeltObjectPubSubType> reader(participant(), dds::topics::kBeltObjects,
                                                  dds::profiles::kReply);
    args.insert(args.end(), {"--count", std::to_string(count)});
    Process& belt = start(DELTA_BELT_EXE, args);
    std::vector<idl::BeltObject> out;
    const auto end = std::chrono::steady_clock::now() + 60s;
    while (out.size() < count && std::chrono::steady_clock::now() < end) {
      if (auto r = reader.take(200ms)) out.push_back(r->data);
    }
    // With --count it stops by itself once the objects are out.
    for (int i = 0; i < 100 && belt.running(); ++i) std::this_thread::sleep_for(50ms);
    EXPECT_FALSE(belt.running());
    EXPECT_TRUE(WIFEXITED(belt.exit_status()) && WEXITSTATUS(belt.exit_status()) == 0);
    return out;
  }
  static std::string output_of(const Process& p) {
    std::ifstream in(p.log_path());
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

TEST_F(BeltTest, PublishesSeededObjectsWithTheBeltsVelocityAndPlaceTarget) {
  const std::vector<std::string> args = {
      "--seed",   "42",     "--speed", "0.35",          "--rate",  "20",
      "--spread", "0.3",    "--entry", "-0.5,0.1,-1.2", "--place", "0,-0.3,-1.2",
      "--name",   "line-a", "--tags",  "boxes,small"};
  const std::vector<idl::BeltObject> a = objects_of(args, 12);
  ASSERT_EQ(a.size(), 12u);
  belt::BeltConfig c;
  c.seed = 42;
  c.speed_m_s = 0.35;
  c.rate_hz = 20;
  c.spread_m = 0.3;
  c.entry_m = Vec3(-0.5, 0.1, -1.2);
  bool lateral_varies = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const idl::BeltObject& o = a[i];
    EXPECT_EQ(dds::bound_problem(o), "");
    EXPECT_EQ(o.id(), i + 1);
    EXPECT_EQ(dds::str(o.belt()), "line-a");
    EXPECT_EQ(o.seed(), 42u);
    EXPECT_EQ(o.velocity_m_s().x(), 0.35);
    EXPECT_EQ(o.velocity_m_s().y(), 0.0);
    EXPECT_EQ(o.place_m().y(), -0.3);
    ASSERT_EQ(o.tags().size(), 2u);
    EXPECT_EQ(dds::str(o.tags()[1]), "small");
    EXPECT_EQ(o.position_m().x(), -0.5);
    EXPECT_EQ(o.position_m().z(), -1.2);
    EXPECT_GE(o.position_m().y(), 0.1 - 0.15);
    EXPECT_LE(o.position_m().y(), 0.1 + 0.15);
    // The topic carries the model's object (the same seed and id replay it).
    EXPECT_EQ(o.position_m().y(), belt::object_at(c, o.id()).position_m.y());
    if (i > 0) {
      // The schedule, not a timing (epoch seconds in a double: 0.24 us resolution).
      EXPECT_NEAR(o.stamp_s() - a[i - 1].stamp_s(), 0.05, 1e-6);
      lateral_varies = lateral_varies || o.position_m().y() != a[i - 1].position_m().y();
    }
  }
  EXPECT_TRUE(lateral_varies);
  EXPECT_GT(a[0].stamp_s(), 1.7e9);  // the Unix epoch

  // The same seed: the same objects (but for the time stamps); another seed: other offsets.
  const std::vector<idl::BeltObject> b = objects_of(args, 12);
  ASSERT_EQ(b.size(), 12u);
  for (std::size_t i = 0; i < b.size(); ++i)
    EXPECT_EQ(b[i].position_m().y(), a[i].position_m().y());
  std::vector<std::string> other = args;
  other[1] = "43";
  const std::vector<idl::BeltObject> d = objects_of(other, 12);
  ASSERT_EQ(d.size(), 12u);
  int same = 0;
  for (std::size_t i = 0; i < d.size(); ++i) same += d[i].position_m().y() == a[i].position_m().y();
  EXPECT_EQ(same, 0);
}

TEST_F(BeltTest, RefusesEveryBadFlagNamingIt) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--speed", "2.5"}, "--speed: got 2.5; allowed: a number in [0, 2] [m/s]"},
      {{"--speed", "-0.1"}, "--speed: got -0.1; allowed"},
      {{"--rate", "0"}, "--rate: got 0; allowed: a number in (0, 50] [objects/s]"},
      {{"--rate", "fast"}, "--rate: got 'fast'; allowed: a number"},
      {{"--spread", "0.7"}, "--spread: got 0.7; allowed: a number in [0, 0.6] [m]"},
      {{"--spread", "nan"}, "--spread: got nan"},
      {{"--place", "0,0,-3"}, "--place: got 0,0,-3; allowed: a point the robot reaches"},
      {{"--place", "0,0"}, "--place: got '0,0'; allowed: X,Y,Z in m"},
      {{"--entry", "0,0,x"}, "--entry: got '0,0,x'"},
      {{"--count", "-3"}, "--count: got '-3'; allowed: an integer in [0, 1000000000]"},
      {{"--seed", "-1"}, "--seed: got '-1'; allowed: an integer in [0, 2^64)"},
      {{"--name", "a b"}, "--name: got 'a b'; allowed: 1 to 31 letters"},
      {{"--tags", "a,b,c,d,e"}, "--tags: got 5 tags; allowed: at most 4"},
      {{"--tags", "a,,b"}, "--tags[1]: got ''; allowed: 1 to 31 characters"},
      {{"--tags", std::string(32, 't')}, "--tags[0]: got '" + std::string(32, 't') + "'"},
      {{"--bogus", "1"}, "unknown option '--bogus'"},
  };
  for (const auto& [args, expected] : cases) {
    Process& p = start(DELTA_BELT_EXE, args);
    for (int i = 0; i < 200 && p.running(); ++i) std::this_thread::sleep_for(20ms);
    ASSERT_FALSE(p.running()) << args[0];
    EXPECT_TRUE(WIFEXITED(p.exit_status()) && WEXITSTATUS(p.exit_status()) == 2) << args[0];
    EXPECT_NE(output_of(p).find(expected), std::string::npos) << output_of(p);
  }
}

TEST_F(BeltTest, SigtermStopsItCleanly) {
  dds::Reader<idl::BeltObjectPubSubType> reader(participant(), dds::topics::kBeltObjects,
                                                dds::profiles::kReply);
  Process& belt = start(DELTA_BELT_EXE, {"--rate", "2"});
  ASSERT_TRUE(reader.take(30s).has_value());  // it runs: the first object came
  const auto t0 = std::chrono::steady_clock::now();
  const int status = belt.stop(2000ms);  // SIGTERM, SIGKILL only after 2 s
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "delta-belt stopped " << took_s << " s after SIGTERM\n";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_NE(output_of(belt).find("stopping (signal 15), published "), std::string::npos)
      << output_of(belt);
}

}  // namespace
}  // namespace delta::testing
