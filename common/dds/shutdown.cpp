#include "dds/shutdown.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>

namespace delta::dds {

namespace {
sigset_t shutdown_set() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // internal wake-up used by the destructor
  return set;
}
}  // namespace

ShutdownSignal::ShutdownSignal(std::chrono::milliseconds exit_deadline, const char* name)
    : exit_deadline_(exit_deadline), name_(name) {
  sigset_t set = shutdown_set();
  pthread_sigmask(SIG_BLOCK, &set, &previous_mask_);
  waiter_ = std::thread([this] {
    sigset_t s = shutdown_set();
    int sig = 0;
    while (sigwait(&s, &sig) == 0) {
      if (sig == SIGUSR2 && requested_.load()) return;
      if (sig == SIGINT || sig == SIGTERM) {
        signal_.store(sig);
        request();
        if (exit_deadline_.count() > 0) enforce_deadline(sig);
      }
      if (requested_.load()) return;
    }
  });
}

void ShutdownSignal::enforce_deadline(int sig) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (finished_cv_.wait_for(lock, exit_deadline_, [&] { return finished_; })) return;
  // The clean stop is stuck in some work that does not see the signal: end the process now.
  std::fprintf(stderr, "%s: still stopping %.1f s after signal %d: exiting now\n", name_,
               static_cast<double>(exit_deadline_.count()) / 1000.0, sig);
  std::fflush(stderr);
  ::_exit(128 + sig);
}

ShutdownSignal::~ShutdownSignal() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
  }
  finished_cv_.notify_all();
  request();
  if (waiter_.joinable()) {
    pthread_kill(waiter_.native_handle(), SIGUSR2);
    waiter_.join();
  }
  pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
}

void ShutdownSignal::request() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_.store(true);
  }
  cv_.notify_all();
}

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [&] { return requested_.load(); });
}

}  // namespace delta::dds
