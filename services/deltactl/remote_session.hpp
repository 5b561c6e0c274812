#pragma once
// One deltactl command's connection to the system: the client library's Client (one participant
// for the whole command, so `execute --which both` discovers the executor once) and the
// SIGINT/SIGTERM handling that turns a signal into a cancel of the call in progress (the plan is
// cancelled at the planner, the execution stopped; exit 130).

#include <atomic>
#include <string>
#include <thread>

#include "client/client.hpp"
#include "dds/shutdown.hpp"

namespace delta::deltactl {

class Session {
 public:
  /// domain -1 = $DELTA_DOMAIN; participant_name is what discovery tools and the services' logs
  /// show. Blocks SIGINT/SIGTERM before any DDS thread starts.
  explicit Session(int domain, const std::string& participant_name = "deltactl");
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  client::Client& client() { return client_; }
  /// Limits of a call whose cancel a signal triggers (reason "interrupted").
  client::CallOptions call(double timeout_s, double discovery_timeout_s) const;
  /// True once SIGINT or SIGTERM arrived.
  bool interrupted() const { return interrupt_.requested(); }

 private:
  dds::ShutdownSignal interrupt_;  // first: every later thread inherits the blocked signals
  client::CancelToken token_;
  std::atomic<bool> done_{false};
  client::Client client_;
  std::thread bridge_;  // waits for the signal and cancels token_ (started last: nothing can throw
                        // after it)
};

}  // namespace delta::deltactl
