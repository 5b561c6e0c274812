#pragma once
// The allowed time of a plan's phases (PlanOptions::time_limit_s, --time-limit): a scope on the
// calling thread that the dense checks poll (planning::verify_dense), so the baseline and the
// dense verification stop at the limit as the search does, with a TimeLimitExceeded naming the
// phase (docs/design.md, "Time limit").

#include <chrono>
#include <stdexcept>
#include <string>

namespace delta::planning {

/// The allowed time ran out in a phase that has no answer to give yet.
class TimeLimitExceeded : public std::runtime_error {
 public:
  TimeLimitExceeded(double limit_s, const std::string& phase);
  const std::string& phase() const { return phase_; }

 private:
  std::string phase_;
};

/// A phase with a time limit on this thread, from its construction; nested scopes stack (the
/// innermost one is checked). limit_s <= 0: no limit.
class PhaseDeadline {
 public:
  PhaseDeadline(double limit_s, std::string phase);
  ~PhaseDeadline();
  PhaseDeadline(const PhaseDeadline&) = delete;
  PhaseDeadline& operator=(const PhaseDeadline&) = delete;

  /// Throws TimeLimitExceeded if the innermost phase of this thread is past its limit.
  static void check();

 private:
  double limit_s_;
  std::string phase_;
  std::chrono::steady_clock::time_point until_;
  PhaseDeadline* outer_;
};

}  // namespace delta::planning
