#pragma once
// SIGINT/SIGTERM handling for services: construct first in main() (before any DDS entity, so that
// every thread inherits the blocked mask); a dedicated thread waits for the signal. A service's
// stop is bounded: with an exit deadline, a process whose clean stop (main returning, which
// destroys this object last) has not finished that long after the signal says so on stderr and
// exits at once with 128 + the signal's number (docs/dds.md, "Stopping").

#include <signal.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace delta::dds {

/// The exit deadline of every service: the clean stop's budget within the 2 s a stop may take.
inline constexpr std::chrono::milliseconds kServiceExitDeadline{1500};

class ShutdownSignal {
 public:
  /// Blocks SIGINT and SIGTERM in this thread (and threads created later) and starts the waiter.
  /// exit_deadline > 0: after a signal the process ends within it (see above); 0: no deadline.
  explicit ShutdownSignal(std::chrono::milliseconds exit_deadline = std::chrono::milliseconds(0),
                          const char* name = "service");
  /// Stops the waiter and restores the signal mask the constructing thread had.
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// True once a signal arrived or request() was called.
  bool requested() const { return requested_.load(); }
  /// Asks for shutdown from inside the process.
  void request();
  /// Waits up to timeout; true if shutdown was requested.
  bool wait_for(std::chrono::milliseconds timeout);
  /// The signal received (0 if none or request()).
  int signal_number() const { return signal_.load(); }

 private:
  void enforce_deadline(int sig);

  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::chrono::milliseconds exit_deadline_;
  const char* name_;
  bool finished_ = false;  ///< the destructor was reached (under mutex_)
  std::condition_variable finished_cv_;
  std::thread waiter_;
  sigset_t previous_mask_;
};

}  // namespace delta::dds
