#include "remote_session.hpp"

namespace delta::deltactl {

Session::Session(int domain, const std::string& participant_name)
    : client_(client::ClientOptions{domain, "deltactl", participant_name, ""}), bridge_([this] {
        while (!done_.load()) {
          if (interrupt_.wait_for(std::chrono::milliseconds(50))) {
            token_.cancel("interrupted");
            return;
          }
        }
      }) {}

Session::~Session() {
  done_.store(true);
  if (bridge_.joinable()) bridge_.join();
}

client::CallOptions Session::call(double timeout_s, double discovery_timeout_s) const {
  client::CallOptions c;
  c.timeout_s = timeout_s;
  c.discovery_timeout_s = discovery_timeout_s;
  c.cancel = token_;
  return c;
}

}  // namespace delta::deltactl
