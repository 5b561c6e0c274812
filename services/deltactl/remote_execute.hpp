#pragma once
// deltactl execute over DDS (client library): sends a trajectory to the executor, follows its
// status stream with progress lines, sends a StopRequest on Ctrl-C, and returns the final status
// (with the trace when asked).

#include <iosfwd>
#include <string>

#include "client/client.hpp"
#include "remote_session.hpp"

namespace delta::deltactl {

/// Options of one remote execution.
struct ExecuteOptions {
  int domain = -1;                  ///< DDS domain; -1 = $DELTA_DOMAIN (default 0)
  double time_scale = 1.0;          ///< wall period = period * time_scale
  double rate_hz = 1000.0;          ///< control rate [Hz]
  double residual_s = 0.5;          ///< residual window after the motion [s]
  bool trace = false;               ///< ask for the per-tick trace (execution.csv)
  std::string label;                ///< free text ("baseline", "optimized")
  double timeout_s = 0;             ///< longest wait for the final status; 0 = from the duration
  double discovery_timeout_s = 10;  ///< longest wait for the executor to appear [s]
};

/// The final status of an execution, or why there is none: the client library's.
using ExecuteOutcome = client::ExecuteOutcome;

/// Runs `plan` on the executor over `session` (several executions of one command share it);
/// progress lines go to `progress_out` (may be null). Never throws for remote failures (they are
/// in the outcome).
ExecuteOutcome execute_remote(Session& session, const sim::ExecutionPlan& plan,
                              const ExecuteOptions& options, std::ostream* progress_out);

}  // namespace delta::deltactl
