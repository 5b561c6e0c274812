#include "remote_execute.hpp"

#include <cmath>
#include <ostream>

namespace delta::deltactl {

ExecuteOutcome execute_remote(Session& session, const sim::ExecutionPlan& plan,
                              const ExecuteOptions& o, std::ostream* progress_out) {
  client::ExecuteSettings s;
  s.time_scale = o.time_scale;
  s.rate_hz = o.rate_hz;
  s.residual_s = o.residual_s;
  s.trace = o.trace;
  s.label = o.label;
  std::string last_phase;
  int last_decile = -1;
  const auto show = [&](const client::ExecutionUpdate& u) {
    const int decile = static_cast<int>(std::floor(u.progress * 10));
    if (progress_out && (u.phase != last_phase || decile != last_decile)) {
      *progress_out << "executor: " << u.state << ", phase " << u.phase << ", "
                    << static_cast<int>(std::round(u.progress * 100)) << "% of " << u.duration_s
                    << " s\n";
      progress_out->flush();
      last_phase = u.phase;
      last_decile = decile;
    }
  };
  const auto stopping = [&] {
    if (progress_out) *progress_out << "interrupted: asking the executor to stop\n";
  };
  return session.client().execute(plan, s, session.call(o.timeout_s, o.discovery_timeout_s), show,
                                  stopping);
}

}  // namespace delta::deltactl
