// The bounds of the IDL contract without any DDS traffic: bounded strings written and read, the
// sequence bounds of every received type, and the types' maximum sizes (a sample at its bounds
// fits the payloads the readers preallocate, so a valid sample is never dropped).

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "dds/bounded.hpp"
#include "dds/bounds.hpp"
#include "dds/exec_convert.hpp"
#include "ExecutionPubSubTypes.h"
#include "IslandPubSubTypes.h"
#include "KinematicsPubSubTypes.h"
#include "PlanPubSubTypes.h"

namespace delta::dds {
namespace {

TEST(BoundedStrings, FreeTextIsShortenedWithAMarker) {
  EXPECT_EQ(str(text<16>("fits")), "fits");
  EXPECT_EQ(str(text<16>(std::string(16, 'a'))), std::string(16, 'a'));
  const std::string cut = str(text<16>(std::string(40, 'a')));
  EXPECT_EQ(cut, std::string(10, 'a') + " [...]");
  EXPECT_EQ(cut.size(), 16u);
}

TEST(BoundedStrings, ShorteningNeverSplitsAUtf8Character) {
  // "é" is two bytes (0xC3 0xA9); a cut at byte 10 would split the fifth one.
  std::string s;
  for (int i = 0; i < 20; ++i) s += "\xC3\xA9";
  const std::string cut = shorten(s, 16);
  EXPECT_EQ(cut, "\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9 [...]");
  EXPECT_LE(cut.size(), 16u);
}

TEST(BoundedStrings, IdsOverTheirBoundAreRefusedNotCut) {
  EXPECT_EQ(str(id<8>("abcdefg", "header.client_id")), "abcdefg");
  try {
    id<8>("abcdefgh", "header.client_id");
    FAIL() << "an 8-character id fit a string<8>";
  } catch (const std::length_error& e) {
    EXPECT_STREQ(e.what(), "header.client_id: 8 characters; allowed: fewer than 8");
  }
  EXPECT_EQ(id_problem(Bounded<8>("abcdefg"), "worker_id"), "");
  EXPECT_EQ(id_problem(Bounded<8>("abcdefghij"), "worker_id"),
            "worker_id: 8 characters or more; allowed: fewer than 8");
}

TEST(SequenceBounds, EveryReceivedTypeNamesTheSequenceOverItsBound) {
  idl::PlanRequest plan;
  EXPECT_EQ(bound_problem(plan), "");
  plan.task().key_points_m().resize(idl::MAX_KEY_POINTS);
  EXPECT_EQ(bound_problem(plan), "");
  plan.task().key_points_m().resize(idl::MAX_KEY_POINTS + 1);
  EXPECT_EQ(bound_problem(plan), "task.key_points_m: 65 elements; allowed: at most 64");

  idl::PlanReply reply;
  reply.pareto().resize(2);
  reply.pareto()[1].trajectory().intervals_s().resize(idl::MAX_INTERVALS + 1);
  EXPECT_EQ(bound_problem(reply), "pareto[1].trajectory.intervals_s: 64 elements; allowed: at most 63");

  idl::KinematicsRequest kin;
  kin.inputs().resize(idl::MAX_KINEMATICS_INPUTS + 1);
  EXPECT_EQ(bound_problem(kin), "inputs: 10001 elements; allowed: at most 10000");

  idl::ExecuteRequest exec;
  exec.samples().resize(idl::MAX_SAMPLES + 1);
  EXPECT_EQ(bound_problem(exec), "samples: 100001 elements; allowed: at most 100000");
  exec.samples().clear();
  exec.belt_pick().lift().key_points_m().resize(idl::MAX_KEY_POINTS + 1);
  EXPECT_EQ(bound_problem(exec), "belt_pick.lift.key_points_m: 65 elements; allowed: at most 64");
  exec.belt_pick().lift().key_points_m().clear();
  exec.belt_pick().approach().intervals_s().resize(idl::MAX_INTERVALS + 1);
  EXPECT_EQ(bound_problem(exec),
            "belt_pick.approach.intervals_s: 64 elements; allowed: at most 63");

  idl::ExecutionStatus status;
  status.trace().resize(idl::MAX_SAMPLES + 1);
  EXPECT_EQ(bound_problem(status), "trace: 100001 elements; allowed: at most 100000");

  idl::IslandTask task;
  task.state().history().resize(idl::MAX_HISTORY + 1);
  EXPECT_EQ(bound_problem(task), "state.history: 4 elements; allowed: at most 3");
  task.state().history().resize(1);
  task.state().history()[0].data().resize(idl::MAX_MATRIX_VALUES + 1);
  EXPECT_EQ(bound_problem(task),
            "state.history[0].data: 5120001 elements; allowed: at most 5120000");

  idl::IslandResult result;
  result.state().quasi_newton().resize(1);
  result.state().quasi_newton()[0].gradient().resize(idl::MAX_DECISION + 1);
  EXPECT_EQ(bound_problem(result),
            "state.quasi_newton[0].gradient: 257 elements; allowed: at most 256");
}

/// The serialized size of `sample` (encapsulation included) and its type's maximum size.
template <class PubSub>
void expect_fits(typename PubSub::type& sample, const char* what) {
  PubSub ps;
  const std::size_t size = ps.getSerializedSizeProvider(&sample)();
  EXPECT_LE(size, ps.m_typeSize) << what;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ps.m_typeSize);
  EXPECT_TRUE(ps.serialize(&sample, &payload)) << what;
}

TEST(SequenceBounds, ASampleAtItsBoundsFitsItsTypesMaximumSize) {
  const std::string message(idl::MAX_MESSAGE, 'm');
  idl::KinematicsReply kin;
  assign_text(kin.header().message(), message);
  kin.results().resize(idl::MAX_KINEMATICS_INPUTS);
  for (auto& r : kin.results()) assign_text(r.message(), message);
  expect_fits<idl::KinematicsReplyPubSubType>(kin, "KinematicsReply");

  idl::ExecuteRequest exec;
  exec.trajectory().key_points_m().resize(idl::MAX_KEY_POINTS);
  exec.trajectory().intervals_s().resize(idl::MAX_INTERVALS);
  exec.samples().resize(idl::MAX_SAMPLES);
  assign_text(exec.label(), message);
  for (idl::Trajectory* t : {&exec.belt_pick().approach(), &exec.belt_pick().lift()}) {
    t->key_points_m().resize(idl::MAX_KEY_POINTS);
    t->intervals_s().resize(idl::MAX_INTERVALS);
  }
  assign_id(exec.chain_id(), std::string(idl::MAX_ID - 1, 'c'), "chain_id");
  expect_fits<idl::ExecuteRequestPubSubType>(exec, "ExecuteRequest");

  idl::PlanReply plan;
  plan.log().resize(idl::MAX_LOG_ROWS);
  plan.faults().resize(idl::MAX_FAULTS);
  for (auto& f : plan.faults()) assign_text(f.detail(), message);
  plan.pareto().resize(idl::MAX_PARETO);
  for (auto& p : plan.pareto()) p.trajectory().key_points_m().resize(idl::MAX_KEY_POINTS);
  expect_fits<idl::PlanReplyPubSubType>(plan, "PlanReply");
}

}  // namespace
}  // namespace delta::dds

namespace delta::exec {
namespace {

TEST(SequenceBounds, ALongTraceKeepsEveryKthTickAndTheLastWithinItsBound) {
  std::vector<sim::ExecutionRow> rows(25);
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].t_s = static_cast<double>(i);
  std::size_t every = 0;
  EXPECT_EQ(trace_to_idl(rows, 25, every).size(), 25u);
  EXPECT_EQ(every, 1u);
  const std::vector<idl::ExecutionSample> t = trace_to_idl(rows, 10, every);
  EXPECT_EQ(every, 3u);  // rows 0, 3, ..., 24: 9 rows, the last one among them
  ASSERT_LE(t.size(), 10u);
  EXPECT_EQ(t.front().t_s(), 0.0);
  EXPECT_EQ(t[1].t_s(), 3.0);
  EXPECT_EQ(t.back().t_s(), 24.0);
  rows.resize(26);
  rows.back().t_s = 25.0;
  const std::vector<idl::ExecutionSample> u = trace_to_idl(rows, 10, every);
  ASSERT_LE(u.size(), 10u);
  EXPECT_EQ(u.back().t_s(), 25.0);  // the last row is always kept
}

}  // namespace
}  // namespace delta::exec
