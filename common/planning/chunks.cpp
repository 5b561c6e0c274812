#include "planning/chunks.hpp"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

namespace delta::planning {
namespace {

struct Job {
  int n = 0;
  const std::function<void(int)>* body = nullptr;
  std::atomic<int> next{0};  // the next index to claim
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::condition_variable finished;
  int done = 0;  // indices returned (under mutex)
  std::exception_ptr error;

  // Claims and runs indices until none is left; body is only touched for a claimed index, which
  // the caller waits for.
  void work() {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      std::exception_ptr e;
      if (!failed.load()) {
        try {
          (*body)(i);
        } catch (...) {
          e = std::current_exception();
          failed = true;
        }
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (e && !error) error = e;
      if (++done == n) finished.notify_all();
    }
  }
};

class Helper {
 public:
  Helper() : thread_([this] { loop(); }) {}
  ~Helper() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  Helper(const Helper&) = delete;
  Helper& operator=(const Helper&) = delete;

  /// Offers the job to the idle helper; false when it is busy with another caller's job.
  bool offer(const std::shared_ptr<Job>& job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (busy_ || stopping_) return false;
      busy_ = true;
      job_ = job;
    }
    wake_.notify_one();
    return true;
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stopping_ || job_ != nullptr; });
      if (stopping_) return;
      const std::shared_ptr<Job> job = std::move(job_);
      job_.reset();
      lock.unlock();
      job->work();
      lock.lock();
      busy_ = false;
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::shared_ptr<Job> job_;
  bool busy_ = false, stopping_ = false;
  std::thread thread_;
};

Helper& helper() {
  static Helper h;
  return h;
}

}  // namespace

void run_chunks(int n, const std::function<void(int)>& body) {
  if (n <= 0) return;
  auto job = std::make_shared<Job>();
  job->n = n;
  job->body = &body;
  if (n > 1) helper().offer(job);
  job->work();
  std::unique_lock<std::mutex> lock(job->mutex);
  job->finished.wait(lock, [&] { return job->done == n; });
  if (job->error) std::rethrow_exception(job->error);
}

}  // namespace delta::planning
