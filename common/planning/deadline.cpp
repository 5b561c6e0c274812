#include "planning/deadline.hpp"

#include "planning/json.hpp"

namespace delta::planning {

namespace {
thread_local PhaseDeadline* g_innermost = nullptr;
}  // namespace

TimeLimitExceeded::TimeLimitExceeded(double limit_s, const std::string& phase)
    : std::runtime_error("time_limit_s = " + format_double(limit_s) + " s reached during " + phase +
                         ": no plan within the allowed time"),
      phase_(phase) {}

PhaseDeadline::PhaseDeadline(double limit_s, std::string phase)
    : limit_s_(limit_s),
      phase_(std::move(phase)),
      until_(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(limit_s > 0 ? limit_s : 0))),
      outer_(g_innermost) {
  g_innermost = this;
}

PhaseDeadline::~PhaseDeadline() {
  g_innermost = outer_;
}

void PhaseDeadline::check() {
  const PhaseDeadline* d = g_innermost;
  if (d && d->limit_s_ > 0 && std::chrono::steady_clock::now() >= d->until_)
    throw TimeLimitExceeded(d->limit_s_, d->phase_);
}

}  // namespace delta::planning
