#include "island_dispatch.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "dds/bounded.hpp"
#include "dds/endpoint.hpp"
#include "dds/island_convert.hpp"
#include "dds/service_cli.hpp"
#include "dds/status.hpp"
#include "dds/topics.hpp"
#include "IslandPubSubTypes.h"

namespace delta::planner_service {

namespace {

using Clock = std::chrono::steady_clock;

std::string seconds_text(double s) {
  std::ostringstream os;
  os.precision(3);
  os << s << " s";
  return os.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Dispatcher internals: the DDS endpoints, the registry of workers and the inbox of results.

struct IslandDispatcher::Impl {
  struct Worker {
    std::string id, host;
    long pid = 0;
    dds::Handle participant;    // its participant
    dds::Handle status_writer;  // its status writer
    dds::Handle instance;       // its status instance (key = worker id)
    bool alive = false;         // liveliness / deadline / matched
    bool stopping = false;
    int capacity = 1;
    int in_flight = 0;
    std::uint64_t tasks_done = 0;
    Clock::time_point last_sample;
    // Quarantine (no new islands for any plan): after a deadline until the worker reports a task
    // done again; after a NaN / malformed / error answer until it restarts (another pid).
    bool quarantined = false;
    bool lift_on_progress = false;
    std::uint64_t quarantine_tasks_done = 0;
    long quarantine_pid = 0;
  };

  Impl(dds::Participant& p, DispatchOptions o)
      : participant(p), options(o), client_id(dds::make_client_id("planner-islands")) {
    // The endpoints last: their callbacks use the registry above.
    task_writer = std::make_unique<dds::Writer<idl::IslandTaskPubSubType>>(
        p, dds::topics::kIslandTask, dds::profiles::kRequestFast,
        [this](const dds::MatchEvent& e) { count_match(task_readers, e.remote, e.change); });
    dds::ReaderOptions results;
    results.on_event = [this](const dds::ReaderEvent& e) {
      if (e.kind == dds::ReaderEvent::Kind::writer_matched ||
          e.kind == dds::ReaderEvent::Kind::writer_unmatched)
        count_match(result_writers, e.handle, e.change);
    };
    // An undecodable payload (dds::SafePubSubType) is dropped by the reader; its task's deadline
    // catches it.
    result_reader = std::make_unique<dds::Reader<idl::IslandResultPubSubType>>(
        p, dds::topics::kIslandResult, dds::profiles::kReply, results,
        [this](dds::Received<idl::IslandResult>&& r) { on_result(std::move(r.data)); });
    dds::ReaderOptions status;
    status.include_invalid = true;  // "instance not alive" samples mark a worker lost
    status.on_event = [this](const dds::ReaderEvent& e) { on_status_event(e); };
    status_reader = std::make_unique<dds::Reader<idl::WorkerStatusPubSubType>>(
        p, dds::topics::kWorkerStatus, dds::profiles::kWorkerStatus, status,
        [this](dds::Received<idl::WorkerStatus>&& r) {
          // A worker id at its bound may be a longer one cut to it: not a worker to trust.
          if (!r.valid() || (!dds::str(r.data.worker_id()).empty() &&
                             dds::id_problem(r.data.worker_id(), "worker_id").empty()))
            on_status(r);
        });
  }
  ~Impl() {
    status_reader.reset();
    result_reader.reset();
    task_writer.reset();
  }

  // --- listener side (short, under the mutex) --------------------------------------------------

  void count_match(std::map<dds::Handle, int>& set, const dds::Handle& h, int change) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      int& n = set[h.participant()];
      n += change;
      if (n <= 0) set.erase(h.participant());
      ++changes;
    }
    cv.notify_all();
  }

  void on_status_event(const dds::ReaderEvent& e) {
    using Kind = dds::ReaderEvent::Kind;
    switch (e.kind) {
      case Kind::liveliness_lost:
        set_alive_by_writer(e.handle, false, "liveliness lost");
        break;
      case Kind::liveliness_regained:
        set_alive_by_writer(e.handle, true, "liveliness regained");
        break;
      case Kind::deadline_missed:
        set_alive_by_instance(e.handle, false);
        break;
      case Kind::writer_unmatched:
        set_alive_by_writer(e.handle, false, "unmatched");
        break;
      case Kind::writer_matched:
        break;
    }
  }

  void on_result(idl::IslandResult&& r) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (r.header().request().client_id() != client_id) return;
      const std::uint64_t id = r.header().request().request_id();
      if (!expected.count(id)) return;  // late answer to a reassigned task, or a duplicate
      inbox[id] = std::move(r);
      ++changes;
    }
    cv.notify_all();
  }

  void on_status(const dds::Received<idl::WorkerStatus>& r) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!r.valid()) {  // instance not alive (writer gone or disposed)
        for (auto& [id, w] : workers)
          if (w.instance == r.instance()) mark(w, false, "status instance not alive");
      } else {
        update_worker(r.data, r.writer(), r.instance());
      }
      ++changes;
    }
    cv.notify_all();
  }

  void update_worker(const idl::WorkerStatus& st, const dds::Handle& writer,
                     const dds::Handle& instance) {
    Worker& w = workers[dds::str(st.worker_id())];
    const bool was_ready = is_ready(w);
    w.id = st.worker_id();
    w.host = st.host();
    w.pid = st.pid();
    w.participant = writer.participant();
    w.status_writer = writer;
    w.instance = instance;
    w.stopping = st.state() == idl::WORKER_STOPPING;
    w.capacity = std::max(1, static_cast<int>(st.capacity()));
    w.tasks_done = st.tasks_done();
    w.last_sample = Clock::now();
    w.alive = true;
    if (w.quarantined && (w.pid != w.quarantine_pid ||
                          (w.lift_on_progress && w.tasks_done > w.quarantine_tasks_done))) {
      w.quarantined = false;
      dds::log_line("planner", "worker " + w.id + ": quarantine lifted (" +
                                   (w.pid != w.quarantine_pid ? "restarted" : "answering again") +
                                   ")");
    }
    if (!was_ready && is_ready(w))
      dds::log_line("planner", "worker " + w.id + " (" + w.host + ", pid " + std::to_string(w.pid) +
                                   ", capacity " + std::to_string(w.capacity) + ") ready");
  }

  void mark(Worker& w, bool alive, const std::string& why) {
    if (w.alive != alive) dds::log_line("planner", "worker " + w.id + ": " + why);
    w.alive = alive;
    if (!alive) lost_reason[w.id] = why;
  }

  void set_alive_by_writer(const dds::Handle& h, bool alive, const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& [id, w] : workers)
        if (w.status_writer == h) mark(w, alive, why);
      ++changes;
    }
    cv.notify_all();
  }

  void set_alive_by_instance(const dds::Handle& h, bool alive) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& [id, w] : workers)
        if (w.instance == h) mark(w, alive, "status deadline missed");
      ++changes;
    }
    cv.notify_all();
  }

  // --- registry (call with the mutex held) -----------------------------------------------------

  /// Keeps every plan from giving `id` new islands (see Worker::quarantined).
  void quarantine(const std::string& id, optim::IslandFaultKind kind) {
    auto it = workers.find(id);
    if (it == workers.end()) return;
    Worker& w = it->second;
    w.quarantined = true;
    w.lift_on_progress = kind == optim::IslandFaultKind::deadline;
    w.quarantine_tasks_done = w.tasks_done;
    w.quarantine_pid = w.pid;
  }

  bool is_ready(const Worker& w) const {
    return w.alive && !w.stopping && task_readers.count(w.participant) &&
           result_writers.count(w.participant) &&
           Clock::now() - w.last_sample < options.status_stale;
  }
  bool ready(const std::string& id) const {
    auto it = workers.find(id);
    return it != workers.end() && is_ready(it->second);
  }
  int ready_count_locked() const {
    int n = 0;
    for (const auto& [id, w] : workers) n += is_ready(w);
    return n;
  }
  /// Why a worker is not ready (for fault reports).
  std::string not_ready_reason(const std::string& id) const {
    auto it = workers.find(id);
    if (it == workers.end()) return "unknown worker";
    const Worker& w = it->second;
    if (w.stopping) return "worker is stopping";
    if (!w.alive) {
      auto r = lost_reason.find(id);
      return r != lost_reason.end() ? r->second : "not alive";
    }
    if (Clock::now() - w.last_sample >= options.status_stale)
      return "no status for " +
             seconds_text(std::chrono::duration<double>(Clock::now() - w.last_sample).count());
    return "its DDS endpoints are no longer matched";
  }

  dds::Participant& participant;
  DispatchOptions options;
  std::string client_id;
  std::atomic<std::uint64_t> last_id{0};

  mutable std::mutex mutex;
  mutable std::condition_variable cv;
  std::map<std::string, Worker> workers;
  std::map<std::string, std::string> lost_reason;
  std::map<dds::Handle, int> task_readers;    // participants whose task reader matched ours
  std::map<dds::Handle, int> result_writers;  // participants whose result writer matched ours
  std::set<std::uint64_t> expected;
  std::map<std::uint64_t, idl::IslandResult> inbox;
  std::atomic<std::uint64_t> changes{0};  // written under the mutex; a spinning wait reads it without

  std::unique_ptr<dds::Writer<idl::IslandTaskPubSubType>> task_writer;
  std::unique_ptr<dds::Reader<idl::IslandResultPubSubType>> result_reader;
  std::unique_ptr<dds::Reader<idl::WorkerStatusPubSubType>> status_reader;
};

IslandDispatcher::IslandDispatcher(dds::Participant& participant, DispatchOptions options)
    : impl_(std::make_unique<Impl>(participant, options)) {}

IslandDispatcher::~IslandDispatcher() = default;

std::vector<WorkerView> IslandDispatcher::workers() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<WorkerView> out;
  for (const auto& [id, w] : impl_->workers)
    out.push_back(
        {w.id, w.host, w.pid, impl_->is_ready(w), w.capacity, w.in_flight, w.quarantined});
  return out;
}

int IslandDispatcher::ready_count() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->ready_count_locked();
}

bool IslandDispatcher::wait_for_workers(int n, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  const auto deadline = Clock::now() + timeout;
  while (impl_->ready_count_locked() < n) {
    const auto now = Clock::now();
    if (now >= deadline) return false;
    // Wake up at least every 100 ms: readiness also depends on the clock (stale status).
    impl_->cv.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(100)));
  }
  return true;
}

const DispatchOptions& IslandDispatcher::options() const {
  return impl_->options;
}

// ---------------------------------------------------------------------------------------------
// One plan's runner: each epoch is an EpochRun (collect answers, assign pending islands, fall back
// to the planner's threads, wait), over the dispatcher's registry and the plan's record.

namespace {

using optim::IslandFaultKind;

/// One epoch of one plan. Every method but the constructor runs with the dispatcher's mutex held
/// (`lock`), releasing it only to write a task or run islands in-process.
class EpochRun {
 public:
  EpochRun(IslandDispatcher::Impl& d, RemoteIslandRunner::PlanRecord& plan,
           const std::vector<optim::IslandTask>& tasks)
      : d_(d), plan_(plan), tasks_(tasks), out_(tasks.size()), done_(tasks.size(), false) {
    for (std::size_t i = 0; i < tasks.size(); ++i) pending_.push_back(i);
  }

  /// 1. Answers, lost workers and deadlines of the tasks in flight.
  void collect(const optim::Problem& problem) {
    const Clock::time_point now = Clock::now();
    for (auto it = flights_.begin(); it != flights_.end();) {
      const std::size_t i = it->second.task;
      const std::string worker = it->second.worker;
      auto res = d_.inbox.find(it->first);
      if (res != d_.inbox.end()) {
        idl::IslandResult r = std::move(res->second);
        const double elapsed = std::chrono::duration<double>(now - it->second.sent).count();
        const bool resident = it->second.resident;
        it = land(it);
        if (resident && r.header().status() == idl::STATUS_UNAVAILABLE) {
          // The worker no longer keeps the island (restarted, or it let the state go): not a
          // fault; the island goes out again whole.
          dds::log_line("planner", plan_.plan_id + ": " + dds::str(r.header().message()));
          whole_.insert(i);
          pending_.push_front(i);
          continue;
        }
        accept_or_fault(i, worker, r, elapsed, problem);
        continue;
      }
      if (!d_.ready(worker)) {
        const std::string why = d_.not_ready_reason(worker);
        it = land(it);
        record(i, worker, IslandFaultKind::liveliness_lost, why, false);
        pending_.push_front(i);
        continue;
      }
      const auto limit = timeout_of(work_of(tasks_[i]));
      if (now - it->second.sent > limit) {
        it = land(it);
        record(i, worker, IslandFaultKind::deadline,
               "no result within " + seconds_text(limit.count()) +
                   " (the worker is alive but silent)");
        pending_.push_front(i);
        continue;
      }
      ++it;
    }
  }

  /// 2. Hands out what is pending to ready workers: an island to the worker that kept its state
  /// after the epoch before when it has a free slot (a resident task: only the immigrant
  /// travels), else to a worker pick() chooses, whole; with nobody free the island waits.
  void assign(std::unique_lock<std::mutex>& lock) {
    for (bool sent = true; sent;) {
      sent = false;
      for (std::size_t p = 0; p < pending_.size() && !sent; ++p) {
        const std::size_t i = pending_[p];
        std::optional<std::string> w;
        const std::optional<std::string> keeper = keeper_of(i);
        bool resident = false;
        if (keeper && d_.workers[*keeper].in_flight < d_.workers[*keeper].capacity) {
          w = keeper;
          resident = true;
        } else {
          w = pick();  // no keeper, or a busy one while another worker is free: whole
          if (!w) continue;  // nobody free: wait (for the keeper or anyone)
        }
        pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(p));
        send(lock, i, *w, resident);
        sent = true;
      }
    }
  }

  /// 3. Nothing in flight and nobody to take the rest: the planner's own threads.
  void fallback(std::unique_lock<std::mutex>& lock, const optim::Optimizer& optimizer,
                const optim::Problem& problem, const optim::StopFn& stop) {
    if (pending_.empty() || !flights_.empty()) return;
    std::vector<optim::IslandTask> local;
    std::vector<std::size_t> which(pending_.begin(), pending_.end());
    pending_.clear();
    for (std::size_t i : which) local.push_back(tasks_[i]);
    for (std::size_t i : which) settle(i, "ran in-process");
    lock.unlock();
    const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    optim::ThreadIslandRunner threads(d_.options.local_threads > 0
                                          ? d_.options.local_threads
                                          : std::min(static_cast<int>(local.size()), hw));
    std::vector<optim::IslandOutcome> res = threads.run(optimizer, problem, local, stop);
    lock.lock();
    for (std::size_t k = 0; k < which.size(); ++k) {
      out_[which[k]] = std::move(res[k]);
      done_[which[k]] = true;
    }
  }

  bool all_done() const {
    return std::all_of(done_.begin(), done_.end(), [](bool b) { return b; });
  }

  /// 4. Waits for an answer or a change, at most until the next deadline (and 100 ms).
  void wait(std::unique_lock<std::mutex>& lock) {
    Clock::time_point wake = Clock::now() + std::chrono::milliseconds(100);
    for (const auto& [id, f] : flights_) {
      const auto due = f.sent + std::chrono::duration_cast<Clock::duration>(
                                    timeout_of(work_of(tasks_[f.task])));
      wake = std::min(wake, due);
    }
    const std::uint64_t seen = d_.changes;
    if (last_one_out() && spun_for_ != flights_.begin()->first) {
      // The epoch waits for one island only, which ran beside the others: yield the CPU rather
      // than sleep (DispatchOptions::spin), once per flight.
      spun_for_ = flights_.begin()->first;
      const Clock::time_point until = std::min(wake, Clock::now() + d_.options.spin);
      lock.unlock();
      while (d_.changes.load() == seen && Clock::now() < until) sched_yield();
      lock.lock();
      if (d_.changes != seen) return;
    }
    d_.cv.wait_until(lock, wake, [&] { return d_.changes != seen; });
  }

  /// Every island of the epoch but one is back, and that one has been out since before the first
  /// came back (it ran beside them, so it is due; not one handed out only after them).
  bool last_one_out() const {
    if (d_.options.spin.count() <= 0 || flights_.size() != 1 || !pending_.empty()) return false;
    return static_cast<std::size_t>(std::count(done_.begin(), done_.end(), true)) + 1 ==
               done_.size() &&
           done_.size() > 1 && flights_.begin()->second.sent < first_back_;
  }

  /// Ends the epoch: what is still in flight is dropped; when the plan stopped (cancel or time
  /// limit), what has not come back stays as it was before the epoch.
  std::vector<optim::IslandOutcome> finish(bool stopped) {
    for (auto it = flights_.begin(); it != flights_.end();) it = land(it);
    if (stopped) {
      for (std::size_t i = 0; i < tasks_.size(); ++i)
        if (!done_[i]) {  // nothing ran: the island stays as the coordinator knows it
          settle(i, "abandoned: the plan stopped");
          out_[i] = {};
          out_[i].has_state = false;
          out_[i].summary = optim::start_of(tasks_[i]);
        }
    }
    return std::move(out_);
  }

 private:
  struct Flight {
    std::size_t task;
    std::string worker;
    Clock::time_point sent;
    bool resident = false;  // the worker continues the state it kept
  };
  using FlightIt = std::map<std::uint64_t, Flight>::iterator;

  /// The generations a worker runs for a task: its epoch's and, sent whole, its replay's (a
  /// resident task replays nothing; the bound is then generous, never short).
  static int work_of(const optim::IslandTask& t) {
    int g = t.generations;
    for (const optim::IslandStep& s : t.replay) g += s.generations;
    return g;
  }

  std::chrono::duration<double> timeout_of(int generations) const {
    if (plan_.seconds_per_generation <= 0)
      return std::chrono::duration<double>(d_.options.first_task_timeout);
    const double s =
        std::max(std::chrono::duration<double>(d_.options.min_task_timeout).count(),
                 d_.options.deadline_factor * plan_.seconds_per_generation * generations);
    return std::chrono::duration<double>(s);
  }

  /// Checks an answer: its status, its decoding, its shapes and finiteness, and a spot check of
  /// two of its evaluations.
  optim::OutcomeCheck judge(const idl::IslandResult& r, std::size_t i,
                            const optim::Problem& problem, optim::IslandOutcome& o) const {
    if (r.header().status() != idl::STATUS_OK)
      return {IslandFaultKind::error,
              std::string(dds::status_name(r.header().status())) + ": " + dds::str(r.header().message())};
    try {
      o = dds::outcome_from_idl(r, tasks_[i]);
    } catch (const std::exception& e) {
      return {IslandFaultKind::malformed, e.what()};
    }
    optim::OutcomeCheck c = optim::check_outcome(tasks_[i], o);
    if (!c.ok()) return c;
    if (tasks_[i].need_state && !o.has_state)
      return {IslandFaultKind::malformed, "the task asked for the whole state; the result has a summary only"};
    const std::string spot = optim::spot_check(problem, o, tasks_[i].epoch * 7 + tasks_[i].island);
    if (!spot.empty()) return {IslandFaultKind::malformed, spot};
    return {};
  }

  void accept_or_fault(std::size_t i, const std::string& worker, const idl::IslandResult& r,
                       double elapsed, const optim::Problem& problem) {
    optim::IslandOutcome o;
    const optim::OutcomeCheck c = judge(r, i, problem, o);
    if (c.ok()) {
      if (std::none_of(done_.begin(), done_.end(), [](bool b) { return b; }))
        first_back_ = Clock::now();
      out_[i] = std::move(o);
      done_[i] = true;
      plan_.used.insert(worker);
      plan_.keepers[tasks_[i].island] = {worker, tasks_[i].epoch + 1};
      plan_.seconds_per_generation =
          std::max(plan_.seconds_per_generation, elapsed / std::max(1, work_of(tasks_[i])));
    } else {
      record(i, worker, c.kind, c.detail);
      pending_.push_front(i);
    }
  }

  void record(std::size_t i, const std::string& worker, IslandFaultKind kind,
              const std::string& detail, bool suspect = true) {
    const optim::IslandTask& t = tasks_[i];
    plan_.faults.push_back({worker, t.island, t.epoch, kind, detail, ""});
    open_fault_[i] = plan_.faults.size() - 1;
    plan_.excluded.insert(worker);
    if (suspect) d_.quarantine(worker, kind);  // alive but not to be trusted, by any plan
    chosen_.erase(worker);
    dds::log_line("planner", plan_.plan_id + ": island " + std::to_string(t.island) + " epoch " +
                                 std::to_string(t.epoch) + " on " + worker + ": " +
                                 optim::to_string(kind) + " (" + detail + ")");
  }

  void settle(std::size_t i, const std::string& action) {
    auto it = open_fault_.find(i);
    if (it == open_fault_.end()) return;
    plan_.faults[it->second].action = action;
    open_fault_.erase(it);
  }

  /// Ends a flight: the worker's slot is free, its late answers are dropped.
  FlightIt land(FlightIt it) {
    auto w = d_.workers.find(it->second.worker);
    if (w != d_.workers.end()) w->second.in_flight = std::max(0, w->second.in_flight - 1);
    d_.expected.erase(it->first);
    d_.inbox.erase(it->first);
    return flights_.erase(it);
  }

  /// The worker that kept island i's state after the epoch before, if this plan may still give
  /// it the island (ready, not excluded nor quarantined, within W) and it has not said it lost it.
  std::optional<std::string> keeper_of(std::size_t i) const {
    const optim::IslandTask& t = tasks_[i];
    if (whole_.count(i)) return std::nullopt;
    auto h = plan_.keepers.find(t.island);
    if (h == plan_.keepers.end() || h->second.second != t.epoch) return std::nullopt;
    const std::string& id = h->second.first;
    auto w = d_.workers.find(id);
    if (w == d_.workers.end() || plan_.excluded.count(id) || w->second.quarantined ||
        !d_.is_ready(w->second))
      return std::nullopt;
    if (!chosen_.count(id) && static_cast<int>(chosen_.size()) >= plan_.max_workers)
      return std::nullopt;
    return id;
  }

  /// Writes island i's task to worker w (resident: the counters and the immigrant only).
  void send(std::unique_lock<std::mutex>& lock, std::size_t i, const std::string& w,
            bool resident) {
    const std::uint64_t id = ++d_.last_id;
    chosen_.insert(w);
    d_.workers[w].in_flight += 1;
    d_.expected.insert(id);
    flights_[id] = {i, w, Clock::now(), resident};
    settle(i, "reassigned to " + w);
    lock.unlock();  // serialize and write without blocking the listeners
    idl::IslandTask msg =
        dds::to_idl_task(plan_.plan_id, w, plan_.task, plan_.baseline, tasks_[i], resident);
    dds::assign_id(msg.header().client_id(), d_.client_id, "header.client_id");
    msg.header().request_id(id);
    const bool written = d_.task_writer->write(msg);
    lock.lock();
    if (!written) {
      auto f = flights_.find(id);
      if (f != flights_.end()) land(f);
      record(i, w, IslandFaultKind::error,
             "the task could not be written on " + std::string(dds::topics::kIslandTask), false);
      pending_.push_front(i);
    }
  }

  /// A ready worker with a free slot: those this plan already uses first (least loaded, then by
  /// id), else a new one while fewer than W are in use.
  std::optional<std::string> pick() const {
    std::optional<std::string> best;
    int best_load = 0;
    bool best_chosen = false;
    for (const auto& [id, w] : d_.workers) {
      if (plan_.excluded.count(id) || w.quarantined || !d_.is_ready(w) || w.in_flight >= w.capacity)
        continue;
      const bool is_chosen = chosen_.count(id) > 0;
      if (!is_chosen && static_cast<int>(chosen_.size()) >= plan_.max_workers) continue;
      const int load = w.in_flight * 1000 / w.capacity;
      if (!best || (is_chosen && !best_chosen) || (is_chosen == best_chosen && load < best_load)) {
        best = id;
        best_load = load;
        best_chosen = is_chosen;
      }
    }
    return best;
  }

  IslandDispatcher::Impl& d_;
  RemoteIslandRunner::PlanRecord& plan_;
  const std::vector<optim::IslandTask>& tasks_;
  std::vector<optim::IslandOutcome> out_;
  std::vector<bool> done_;
  std::deque<std::size_t> pending_;
  std::map<std::size_t, std::size_t> open_fault_;  // task -> its latest fault, action unknown
  std::map<std::uint64_t, Flight> flights_;
  std::set<std::string> chosen_;  // workers this plan uses now (at most W)
  std::set<std::size_t> whole_;   // tasks to send whole: their keeper said it lost the state
  Clock::time_point first_back_ = Clock::time_point::max();  // the epoch's first accepted island
  std::uint64_t spun_for_ = 0;  // the flight the last spin waited for
};

}  // namespace

RemoteIslandRunner::RemoteIslandRunner(IslandDispatcher& dispatcher, std::string plan_id,
                                       idl::PlanTask task, planning::Baseline baseline,
                                       int max_workers)
    : dispatcher_(dispatcher) {
  plan_.plan_id = std::move(plan_id);
  plan_.task = std::move(task);
  plan_.baseline = std::move(baseline);
  plan_.max_workers = std::max(1, max_workers);
}

RemoteIslandRunner::~RemoteIslandRunner() = default;

void RemoteIslandRunner::wait_for_first_workers(int islands) {
  if (plan_.waited) return;
  plan_.waited = true;
  const int want = std::min(plan_.max_workers, islands);
  const auto wait = dispatcher_.options().worker_wait;
  if (!dispatcher_.wait_for_workers(want, wait))
    dds::log_line("planner", plan_.plan_id + ": " + std::to_string(dispatcher_.ready_count()) +
                                 " of the " + std::to_string(want) +
                                 " workers wanted are ready after " +
                                 seconds_text(std::chrono::duration<double>(wait).count()));
}

std::vector<optim::IslandOutcome> RemoteIslandRunner::run(
    const optim::Optimizer& optimizer, const optim::Problem& problem,
    const std::vector<optim::IslandTask>& tasks, const optim::StopFn& stop) {
  wait_for_first_workers(static_cast<int>(tasks.size()));
  IslandDispatcher::Impl& d = *dispatcher_.impl_;
  EpochRun epoch(d, plan_, tasks);
  std::unique_lock<std::mutex> lock(d.mutex);
  bool stopped = false;
  for (;;) {
    if (stop && stop()) {
      stopped = true;
      break;
    }
    epoch.collect(problem);
    epoch.assign(lock);
    epoch.fallback(lock, optimizer, problem, stop);
    if (epoch.all_done()) break;
    epoch.wait(lock);
  }
  return epoch.finish(stopped);
}

}  // namespace delta::planner_service
