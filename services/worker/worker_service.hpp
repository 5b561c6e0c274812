#pragma once
// Island worker (docs/design.md §4): takes the IslandTasks addressed to it on delta/optim/task,
// evolves each island for the task's generations (optim::evolve_island, the same code the planner
// runs in-process, so a result is bit-identical wherever it is computed) and answers an
// IslandResult on delta/optim/result; a malformed task gets an error result naming the field. It
// announces itself on delta/optim/worker (WorkerStatus): MANUAL_BY_TOPIC liveliness asserted by a
// heartbeat thread with a short lease, and a status sample well within the writer's deadline (Fast
// DDS notes in docs/dds.md: bug #4373 makes the automatic kinds useless for telling one dead
// process of several; the writer's own DataWriterListener takes the missed-deadline calls, bug
// #3423).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "IslandPubSubTypes.h"
#include "dds/endpoint.hpp"
#include "dds/island_convert.hpp"

namespace delta::worker_service {

/// Test-only fault injection (hidden command-line flags): each is 0 (off) or n >= 1, meaning
/// "from this worker's n-th task on".
struct FaultInjection {
  long nan_from = 0;   ///< answer with a NaN member (--inject-nan N)
  long hang_from = 0;  ///< never answer, stay alive and keep asserting liveliness (--inject-hang N)
  long malformed_from = 0;  ///< answer with a fitness entry missing (--inject-malformed N)
};

struct WorkerOptions {
  std::string id;                                ///< worker id; "" = worker-<host>-<pid>
  int threads = 1;                               ///< island tasks run at once (its capacity)
  std::chrono::milliseconds heartbeat{200};      ///< liveliness assertion period (lease 1 s)
  std::chrono::milliseconds status_period{400};  ///< status sample period (deadline 1 s)
  /// A task's start or end is announced at once unless a status sample went out less than this
  /// long ago; then the next heartbeat announces it (short tasks: a sample per task each way
  /// cost the worker and the planner more than the DDS traffic of the tasks themselves).
  std::chrono::milliseconds status_gap{50};
  /// After answering a task, a compute thread waits this long for the next one by yielding the
  /// CPU (sched_yield) before it sleeps: the next epoch's task follows a result within a fraction
  /// of a millisecond, and on a virtual machine a thread woken on an idle, halted CPU can start
  /// milliseconds late (docs/islands.md, "Benchmarks"). 0 = sleep at once.
  std::chrono::microseconds spin{2000};
  FaultInjection inject;
};

class WorkerService {
 public:
  WorkerService(dds::Participant& participant, WorkerOptions options);
  ~WorkerService();
  WorkerService(const WorkerService&) = delete;
  WorkerService& operator=(const WorkerService&) = delete;

  /// Announces STOPPING, abandons running tasks (their results are not sent) and joins threads.
  void stop();
  const std::string& id() const { return id_; }
  std::uint64_t tasks_done() const { return tasks_done_.load(); }
  std::uint64_t tasks_rejected() const { return tasks_rejected_.load(); }

 private:
  struct Running {
    std::string plan_id;
    long island = -1;
    long epoch = -1;
  };
  /// An island's state as this worker's last task of it left it: the next task of the island
  /// may be resident (only its immigrant travels).
  struct Kept {
    dds::IslandJob job;  // the problem and settings (job.task's state moved out)
    optim::PopulationState state;
    int next_epoch = 0;
    std::chrono::steady_clock::time_point used;
  };
  /// At most this many kept islands and this much of their states (the least recently used goes
  /// first; the latest is always kept), none unused longer than kKeptFor.
  static constexpr std::size_t kMaxKept = 1024;
  static constexpr std::size_t kMaxKeptBytes = std::size_t{256} << 20;
  static constexpr std::chrono::seconds kKeptFor{120};

  /// The job of a task: decoded and checked (a whole task), or the kept island continued (a
  /// resident one). Throws ConfigError for a malformed task; a resident task with nothing kept
  /// sets `missing` and returns an empty job.
  dds::IslandJob job_of(const idl::IslandTask& task, std::string& missing);
  void keep(const dds::IslandJob& job, optim::PopulationState state);
  /// Lets kept islands go: unused for kKeptFor, then the least recently used beyond the bounds.
  void let_go();
  void let_go_locked();  // with kept_mutex_ held

  void on_task(dds::Received<idl::IslandTask>&& sample);  // listener thread: filter and queue
  void compute_loop(std::size_t slot);
  void spin_for_next_task() const;  // WorkerOptions::spin
  void heartbeat_loop();
  /// The answer to a task; `note` gets the log line of a task done (logged once it is sent).
  idl::IslandResult handle(const idl::IslandTask& task, long ordinal, std::string& note);
  void publish_status();
  void publish_status_change();  // publish_status(), or leave it to the heartbeat (status_gap)
  void send(idl::IslandResult& result, const idl::IslandTask& task);

  WorkerOptions options_;
  std::string id_;
  std::string host_;
  long pid_ = 0;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<idl::IslandTask> queue_;
  std::atomic<int> queued_{0};  // queue_.size(), read without the mutex while a slot spins
  std::vector<Running> running_;  // one slot per compute thread
  bool stopping_ = false;
  long received_ = 0;  // tasks taken from the queue (ordinal for fault injection)

  std::mutex kept_mutex_;
  std::map<std::pair<std::string, int>, Kept> kept_;  // by (plan id, island)

  std::atomic<std::uint64_t> tasks_done_{0};
  std::atomic<std::uint64_t> tasks_rejected_{0};
  std::atomic<bool> stop_flag_{false};
  std::uint64_t seq_ = 0;
  std::mutex write_mutex_;
  std::chrono::steady_clock::time_point last_status_{};  // guarded by write_mutex_
  std::atomic<bool> status_changed_{false};  // a change not yet announced (the heartbeat will)

  dds::Writer<idl::WorkerStatusPubSubType> status_;
  dds::Writer<idl::IslandResultPubSubType> results_;
  std::unique_ptr<dds::Reader<idl::IslandTaskPubSubType>> tasks_;
  std::vector<std::thread> compute_;
  std::thread heartbeat_;
};

}  // namespace delta::worker_service
