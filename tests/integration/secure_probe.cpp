// delta-secure-probe: an intruder for the DDS-Security tests (tests/integration/security_test.sh).
//   delta-secure-probe --domain N --seconds S [--security DIR] [--security-role ROLE]
// Joins the domain with whatever credentials it is given (none = an open participant), listens on
// the plan, execution and setpoint topics, and every 100 ms writes a StopRequest and an
// ExecuteRequest from client "intruder-probe" and a PlanRequest. At the end it prints one line:
//   probe: participant=ok matched=M received=R written=W denied=D
// (matched: remote endpoints matched by all its readers and writers; denied: entities its own
// permissions refused). Exit 0, or 3 when the participant itself could not be created.

#include <chrono>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ExecutionPubSubTypes.h"
#include "PlanPubSubTypes.h"
#include "dds/endpoint.hpp"
#include "dds/participant.hpp"
#include "dds/security.hpp"
#include "dds/topics.hpp"

namespace {

/// Creates an entity, or counts (and prints) the refusal.
template <class T, class... Args>
std::unique_ptr<T> try_make(int& denied, const std::string& what, Args&&... args) {
  try {
    return std::make_unique<T>(std::forward<Args>(args)...);
  } catch (const std::exception& e) {
    ++denied;
    std::cout << "probe: denied " << what << ": " << e.what() << std::endl;
    return nullptr;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double seconds = 5;
  try {
    delta::dds::set_default_security_role("operator");
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (delta::dds::parse_security_option(argc, argv, i)) continue;
      if (a == "--domain" && i + 1 < argc) {
        domain = delta::dds::parse_domain(argv[++i]);
      } else if (a == "--seconds" && i + 1 < argc) {
        seconds = std::stod(argv[++i]);
      } else {
        std::cerr << "probe: unknown argument '" << a << "'\n";
        return 2;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "probe: " << e.what() << "\n";
    return 2;
  }

  std::unique_ptr<delta::dds::Participant> p;
  try {
    p = std::make_unique<delta::dds::Participant>(
        delta::dds::ParticipantOptions{domain, "delta-secure-probe", ""});
  } catch (const std::exception& e) {
    std::cout << "probe: participant refused: " << e.what() << std::endl;
    return 3;
  }
  int denied = 0;
  namespace t = delta::dds::topics;
  namespace pr = delta::dds::profiles;
  auto plan_replies = try_make<delta::dds::Reader<delta::idl::PlanReplyPubSubType>>(
      denied, t::kPlanReply, *p, t::kPlanReply, pr::kReply);
  auto progress = try_make<delta::dds::Reader<delta::idl::PlanProgressPubSubType>>(
      denied, t::kPlanProgress, *p, t::kPlanProgress, pr::kStream);
  auto status = try_make<delta::dds::Reader<delta::idl::ExecutionStatusPubSubType>>(
      denied, t::kExecStatus, *p, t::kExecStatus, pr::kReply);
  auto setpoints = try_make<delta::dds::Reader<delta::idl::JointSetpointPubSubType>>(
      denied, t::kExecSetpoint, *p, t::kExecSetpoint, pr::kStream);
  auto exec = try_make<delta::dds::Writer<delta::idl::ExecuteRequestPubSubType>>(
      denied, t::kExecRequest, *p, t::kExecRequest, pr::kRequest);
  auto stop = try_make<delta::dds::Writer<delta::idl::StopRequestPubSubType>>(
      denied, t::kExecStop, *p, t::kExecStop, pr::kRequest);
  auto plan = try_make<delta::dds::Writer<delta::idl::PlanRequestPubSubType>>(
      denied, t::kPlanRequest, *p, t::kPlanRequest, pr::kRequest);

  long received = 0, written = 0;
  auto drain = [&](auto& reader) {
    if (!reader) return;
    while (reader->take(delta::dds::Millis(0))) ++received;
  };
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::milliseconds(static_cast<long>(seconds * 1000));
  unsigned long long id = 0;
  while (std::chrono::steady_clock::now() < end) {
    ++id;
    if (stop) {
      delta::idl::StopRequest s;
      s.header().client_id("intruder-probe");
      s.header().request_id(id);
      s.target_request_id(0);
      written += stop->write(s) ? 1 : 0;
    }
    if (exec) {
      delta::idl::ExecuteRequest r;
      r.header().client_id("intruder-probe");
      r.header().request_id(id);
      r.label("intruder");
      written += exec->write(r) ? 1 : 0;
    }
    if (plan) {
      delta::idl::PlanRequest r;
      r.header().client_id("intruder-probe");
      r.header().request_id(id);
      written += plan->write(r) ? 1 : 0;
    }
    drain(plan_replies);
    drain(progress);
    drain(status);
    drain(setpoints);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  int matched = 0;
  if (plan_replies) matched += plan_replies->matched();
  if (progress) matched += progress->matched();
  if (status) matched += status->matched();
  if (setpoints) matched += setpoints->matched();
  if (exec) matched += exec->matched();
  if (stop) matched += stop->matched();
  if (plan) matched += plan->matched();
  std::cout << "probe: participant=ok matched=" << matched << " received=" << received
            << " written=" << written << " denied=" << denied << std::endl;
  return 0;
}
