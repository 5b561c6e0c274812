#include "worker_service.hpp"

#include <sched.h>
#include <unistd.h>

#include <exception>
#include <limits>
#include <stdexcept>

#include "dds/bounded.hpp"
#include "dds/island_convert.hpp"
#include "dds/service_cli.hpp"
#include "dds/status.hpp"
#include "dds/topics.hpp"
#include "optim/islands.hpp"

namespace delta::worker_service {

namespace {

using Clock = std::chrono::steady_clock;

std::string task_name(const idl::IslandTask& t) {
  return dds::str(t.plan_id()) + " island " + std::to_string(t.island()) + " epoch " +
         std::to_string(t.epoch());
}

/// The memory of a kept state's matrices (what bounds the worker's kept islands).
std::size_t state_bytes(const optim::PopulationState& s) {
  std::size_t values = static_cast<std::size_t>(s.x.size() + s.aux.size() + s.best_x.size());
  for (const Eigen::MatrixXd& h : s.history) values += static_cast<std::size_t>(h.size());
  return sizeof(double) * values +
         sizeof(optim::Evaluation) * (s.fitness.size() + s.aux_fitness.size());
}

}  // namespace

WorkerService::WorkerService(dds::Participant& participant, WorkerOptions options)
    : options_(std::move(options)),
      id_(options_.id.empty() ? "worker-" + dds::host_name() + "-" + std::to_string(getpid())
                              : options_.id),
      host_(dds::host_name()),
      pid_(static_cast<long>(getpid())),
      status_(participant, dds::topics::kWorkerStatus, dds::profiles::kWorkerStatus),
      results_(participant, dds::topics::kIslandResult, dds::profiles::kReplyFast) {
  if (options_.threads < 1) throw std::invalid_argument("worker: threads must be >= 1");
  running_.resize(static_cast<std::size_t>(options_.threads));
  publish_status();  // announce before taking tasks
  tasks_ = std::make_unique<dds::Reader<idl::IslandTaskPubSubType>>(
      participant, dds::topics::kIslandTask, dds::profiles::kRequest, dds::ReaderOptions{},
      [this](dds::Received<idl::IslandTask>&& r) { on_task(std::move(r)); });
  for (int i = 0; i < options_.threads; ++i)
    compute_.emplace_back([this, i] { compute_loop(static_cast<std::size_t>(i)); });
  heartbeat_ = std::thread([this] { heartbeat_loop(); });
}

WorkerService::~WorkerService() {
  stop();
}

void WorkerService::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  stop_flag_ = true;
  cv_.notify_all();
  publish_status();
  tasks_.reset();  // no more tasks
  for (auto& t : compute_)
    if (t.joinable()) t.join();
  if (heartbeat_.joinable()) heartbeat_.join();
}

void WorkerService::on_task(dds::Received<idl::IslandTask>&& sample) {
  if (sample.data.worker_id() != id_) return;  // addressed to another worker
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    queue_.push_back(std::move(sample.data));
    queued_.fetch_add(1, std::memory_order_release);
  }
  cv_.notify_all();  // the heartbeat and a hung slot wait on the same condition
}

void WorkerService::spin_for_next_task() const {
  if (options_.spin.count() <= 0) return;
  const Clock::time_point until = Clock::now() + options_.spin;
  while (queued_.load(std::memory_order_acquire) == 0 && !stop_flag_ && Clock::now() < until)
    sched_yield();  // any runnable thread on this CPU goes first
}

void WorkerService::compute_loop(std::size_t slot) {
  bool answered = false;  // spin only between tasks, never while idle
  for (;;) {
    idl::IslandTask task;
    long ordinal = 0;
    if (answered) spin_for_next_task();
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      task = std::move(queue_.front());
      queue_.pop_front();
      queued_.fetch_sub(1, std::memory_order_release);
      ordinal = ++received_;
      running_[slot] = {dds::str(task.plan_id()), static_cast<long>(task.island()),
                        static_cast<long>(task.epoch())};
    }
    publish_status_change();
    const FaultInjection& inj = options_.inject;
    if (inj.hang_from > 0 && ordinal >= inj.hang_from) {
      dds::log_line("worker", id_ + ": injected hang on " + task_name(task));
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stopping_; });
      return;
    }
    std::string note;
    idl::IslandResult result = handle(task, ordinal, note);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_[slot] = {};
    }
    if (stop_flag_) return;  // abandoned: a partial epoch is never sent
    send(result, task);
    if (!note.empty()) dds::log_line("worker", note);  // after the answer: the planner waits for it
    publish_status_change();
    answered = true;
  }
}

dds::IslandJob WorkerService::job_of(const idl::IslandTask& t, std::string& missing) {
  if (!t.resident()) return dds::island_job_from_idl(t);
  const std::pair<std::string, int> key{dds::str(t.plan_id()), static_cast<int>(t.island())};
  Kept kept;
  {
    std::lock_guard<std::mutex> lock(kept_mutex_);
    auto it = kept_.find(key);
    if (it == kept_.end() || it->second.next_epoch != static_cast<int>(t.epoch())) {
      missing = "worker " + id_ + " keeps no state of " + task_name(t) + " (" +
                (it == kept_.end() ? std::string("none of this island")
                                   : "it holds the state before epoch " +
                                         std::to_string(it->second.next_epoch)) +
                "): send the whole task";
      return {};
    }
    kept = std::move(it->second);
    kept_.erase(it);  // comes back, one epoch on, when the task is done
  }
  return dds::resident_job_from_idl(t, kept.job, std::move(kept.state));
}

void WorkerService::keep(const dds::IslandJob& job, optim::PopulationState state) {
  std::lock_guard<std::mutex> lock(kept_mutex_);
  Kept& k = kept_[{job.plan_id, job.task.island}];
  k.job.plan_id = job.plan_id;
  k.job.worker_id = job.worker_id;
  k.job.config = job.config;
  k.job.algorithm = job.algorithm;
  k.job.baseline = job.baseline;
  k.job.problem = job.problem;
  k.state = std::move(state);
  k.next_epoch = job.task.epoch + 1;
  k.used = Clock::now();
  let_go_locked();
}

void WorkerService::let_go() {
  std::lock_guard<std::mutex> lock(kept_mutex_);
  let_go_locked();
}

void WorkerService::let_go_locked() {
  const Clock::time_point now = Clock::now();
  std::size_t bytes = 0;
  for (auto it = kept_.begin(); it != kept_.end();) {
    if (now - it->second.used > kKeptFor) {
      it = kept_.erase(it);
    } else {
      bytes += state_bytes(it->second.state);
      ++it;
    }
  }
  while (kept_.size() > 1 && (kept_.size() > kMaxKept || bytes > kMaxKeptBytes)) {
    auto oldest = kept_.begin();
    for (auto it = kept_.begin(); it != kept_.end(); ++it)
      if (it->second.used < oldest->second.used) oldest = it;
    bytes -= state_bytes(oldest->second.state);
    kept_.erase(oldest);
  }
}

idl::IslandResult WorkerService::handle(const idl::IslandTask& t, long ordinal,
                                        std::string& note) {
  const Clock::time_point t0 = Clock::now();
  idl::IslandResult r;
  dds::assign_id(r.worker_id(), id_, "worker_id");
  r.plan_id(t.plan_id());
  r.island(t.island());
  r.epoch(t.epoch());
  r.header().request(t.header());
  dds::IslandJob job;
  try {
    std::string missing;
    job = job_of(t, missing);
    if (!missing.empty()) {
      dds::log_line("worker", missing);
      r.header().status(idl::STATUS_UNAVAILABLE);
      dds::assign_text(r.header().message(), missing);
      return r;
    }
  } catch (const std::exception& e) {
    ++tasks_rejected_;
    dds::log_line("worker", id_ + ": rejected " + task_name(t) + ": " + e.what());
    r.header().status(idl::STATUS_INVALID_ARGUMENT);
    dds::assign_text(r.header().message(), e.what());
    return r;
  }
  try {
    const std::unique_ptr<optim::Optimizer> opt =
        optim::make_optimizer(job.config.optimizer.algorithm, job.algorithm);
    optim::IslandOutcome out =
        optim::evolve_island(*opt, *job.problem, job.task, [this] { return stop_flag_.load(); });
    if (static_cast<int>(out.log.size()) != job.task.generations ||
        out.state.iteration >= job.task.total_iterations) {
      // Stopped inside the epoch (the worker is stopping: never sent), or the island's last
      // epoch (no task continues it): not kept.
    } else if (job.task.need_state) {
      keep(job, out.state);
    } else {  // the coordinator wants the summary only: the state stays here
      keep(job, std::move(out.state));
      out.has_state = false;
      out.state = {};
    }
    const FaultInjection& inj = options_.inject;
    optim::PopulationState& sent = out.has_state ? out.state : out.summary.migrant;
    if (inj.nan_from > 0 && ordinal >= inj.nan_from && sent.x.size() > 0) {
      sent.x(0, 0) = std::numeric_limits<double>::quiet_NaN();
      dds::log_line("worker", id_ + ": injected NaN into " + task_name(t));
    }
    if (inj.malformed_from > 0 && ordinal >= inj.malformed_from && !sent.fitness.empty()) {
      sent.fitness.pop_back();
      dds::log_line("worker", id_ + ": injected malformed result into " + task_name(t));
    }
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    idl::IslandResult ok = dds::to_idl_result(id_, dds::str(t.plan_id()), job.task, out, secs);
    ok.header().request(t.header());
    ok.header().status(idl::STATUS_OK);
    dds::assign_text(ok.header().message(), "ok");
    ++tasks_done_;
    note = id_ + ": " + task_name(t) + ": " + std::to_string(t.generations()) +
           " generations of " + std::to_string(out.summary.members) + " members in " +
           dds::number_text(secs) + " s" + (t.resident() ? " (kept state)" : "") +
           (job.task.replay.empty() ? ""
                                    : " after replaying " + std::to_string(job.task.replay.size()) +
                                          " epochs");
    return ok;
  } catch (const std::exception& e) {
    dds::log_line("worker", id_ + ": failed " + task_name(t) + ": " + e.what());
    r.header().status(idl::STATUS_INTERNAL_ERROR);
    dds::assign_text(r.header().message(), std::string("worker ") + id_ + ": " + e.what());
    return r;
  }
}

void WorkerService::send(idl::IslandResult& result, const idl::IslandTask& task) {
  // The reply topic is transient-local, so a reader that matches late still gets it; waiting a
  // little for the match keeps the common case immediate.
  results_.wait_for_readers(1, std::chrono::milliseconds(2000));
  std::lock_guard<std::mutex> lock(write_mutex_);
  if (!results_.write(result))
    dds::log_line("worker", id_ + ": could not write the result of " + task_name(task));
}

void WorkerService::publish_status() {
  status_changed_ = false;  // before the sample is built: a change after this is announced again
  idl::WorkerStatus s;
  dds::assign_id(s.worker_id(), id_, "worker_id");
  dds::assign_id(s.host(), host_, "host");
  s.pid(static_cast<std::int32_t>(pid_));
  s.capacity(options_.threads);
  s.tasks_done(tasks_done_.load());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.state(stopping_ ? idl::WORKER_STOPPING : idl::WORKER_IDLE);
    dds::assign_id(s.plan_id(), "", "plan_id");
    s.island(-1);
    s.epoch(-1);
    for (const Running& r : running_) {
      if (r.island < 0) continue;
      if (!stopping_) s.state(idl::WORKER_BUSY);
      dds::assign_id(s.plan_id(), r.plan_id, "plan_id");
      s.island(static_cast<std::int32_t>(r.island));
      s.epoch(static_cast<std::int32_t>(r.epoch));
      break;
    }
  }
  std::lock_guard<std::mutex> lock(write_mutex_);
  s.seq(++seq_);
  last_status_ = Clock::now();
  status_.write(s);  // writing also asserts MANUAL_BY_TOPIC liveliness
}

void WorkerService::publish_status_change() {
  {
    std::lock_guard<std::mutex> lock(write_mutex_);
    if (Clock::now() - last_status_ < options_.status_gap) {
      status_changed_ = true;
      return;
    }
  }
  publish_status();
}

void WorkerService::heartbeat_loop() {
  Clock::time_point next_status = Clock::now() + options_.status_period;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (cv_.wait_for(lock, options_.heartbeat, [&] { return stopping_; })) return;
    }
    status_.assert_liveliness();
    let_go();  // an idle worker lets its kept islands go too
    if (status_changed_ || Clock::now() >= next_status) {
      publish_status();
      next_status = Clock::now() + options_.status_period;
    }
  }
}

}  // namespace delta::worker_service
