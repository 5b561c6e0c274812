#pragma once
// The planner as island coordinator (docs/design.md §4). IslandDispatcher lives as long as
// the planning service: it owns the task writer (delta/optim/task), the result reader
// (delta/optim/result) and the worker-status reader (delta/optim/worker), and keeps the registry
// of workers (ready = status alive by MANUAL_BY_TOPIC liveliness and deadline, not stopping, and
// its task reader and result writer matched with ours). RemoteIslandRunner is one plan's
// optim::IslandRunner: each epoch it hands the islands to ready workers (up to the plan's W at
// once, up to each worker's capacity), collects and checks the results, and re-runs an island
// elsewhere from the epoch's start state when its worker dies (liveliness lost or unmatched), hangs
// (the task's deadline passes), or answers an error, a malformed or a NaN island; with no worker
// left the islands run on the planner's own threads. A result depends only on the task, so none of
// this changes the plan: it only shows in workers_used() and faults().

#include <chrono>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "Plan.h"
#include "dds/participant.hpp"
#include "optim/islands.hpp"
#include "planning/problem.hpp"

namespace delta::planner_service {

struct DispatchOptions {
  /// A plan's first epoch waits up to this long for min(W, K) ready workers.
  std::chrono::milliseconds worker_wait{2000};
  /// Deadline of a task while no task of the plan has come back yet (nothing to scale from).
  std::chrono::milliseconds first_task_timeout{60000};
  /// The shortest deadline of a task.
  std::chrono::milliseconds min_task_timeout{3000};
  /// Deadline = max(min_task_timeout, factor x the plan's slowest seconds per generation so far x
  /// the task's generations).
  double deadline_factor = 5.0;
  /// A worker whose last status sample is older than this is taken for lost (a backup for missed
  /// liveliness events; the status is written every 0.4 s and its deadline is 1 s).
  std::chrono::milliseconds status_stale{2500};
  int local_threads = 0;  ///< in-process fallback threads (0 = min(islands, hardware))
  /// While the last island of an epoch is out (the others are back), the plan's thread waits for
  /// it this long by yielding the CPU (sched_yield) before it sleeps: on a virtual machine a
  /// thread woken on an idle, halted CPU can start milliseconds late (docs/islands.md). 0 = sleep.
  std::chrono::microseconds spin{2000};
};

/// A worker as the dispatcher sees it.
struct WorkerView {
  std::string id;
  std::string host;
  long pid = 0;
  bool ready = false;        ///< alive, not stopping, matched both ways
  int capacity = 1;          ///< tasks it runs at once
  int in_flight = 0;         ///< tasks of any plan it holds now
  bool quarantined = false;  ///< given no new islands: after a deadline until it reports a task
                             ///< done, after a NaN / malformed / error answer until it restarts
};

class RemoteIslandRunner;

class IslandDispatcher {
 public:
  IslandDispatcher(dds::Participant& participant, DispatchOptions options = {});
  ~IslandDispatcher();
  IslandDispatcher(const IslandDispatcher&) = delete;
  IslandDispatcher& operator=(const IslandDispatcher&) = delete;

  /// Every worker seen, by id.
  std::vector<WorkerView> workers() const;
  /// Number of ready workers.
  int ready_count() const;
  /// Waits until at least n workers are ready; false on timeout.
  bool wait_for_workers(int n, std::chrono::milliseconds timeout) const;
  const DispatchOptions& options() const;

  /// The endpoints and the registry (defined in island_dispatch.cpp).
  struct Impl;

 private:
  friend class RemoteIslandRunner;  // one way: a plan's runner works on the registry
  std::unique_ptr<Impl> impl_;
};

/// One plan's runner over the dispatcher's workers (see the file comment).
class RemoteIslandRunner final : public optim::IslandRunner {
 public:
  /// plan_id names the plan in tasks and logs; task and baseline describe the problem exactly as
  /// the planner's own problem was built (workers rebuild it from them); max_workers W >= 1.
  RemoteIslandRunner(IslandDispatcher& dispatcher, std::string plan_id, idl::PlanTask task,
                     planning::Baseline baseline, int max_workers);
  ~RemoteIslandRunner() override;

  std::vector<optim::IslandOutcome> run(const optim::Optimizer& optimizer,
                                        const optim::Problem& problem,
                                        const std::vector<optim::IslandTask>& tasks,
                                        const optim::StopFn& stop) override;
  std::vector<optim::IslandFault> faults() const override { return plan_.faults; }
  int workers_used() const override { return static_cast<int>(plan_.used.size()); }
  /// The workers keep the islands between epochs (resident tasks), so an outcome may carry a
  /// summary only.
  bool keeps_states() const override { return true; }

  /// What the plan carries from epoch to epoch.
  struct PlanRecord {
    std::string plan_id;
    idl::PlanTask task;
    planning::Baseline baseline;
    int max_workers = 1;
    bool waited = false;                // the first epoch's wait for workers is done
    double seconds_per_generation = 0;  // slowest accepted task so far [s]
    std::set<std::string> excluded;     // workers that faulted in this plan
    std::set<std::string> used;         // workers that returned an accepted island
    /// island -> (the worker that kept its state, the epoch that state is ready for)
    std::map<int, std::pair<std::string, int>> keepers;
    std::vector<optim::IslandFault> faults;
  };

 private:
  /// The first epoch waits (up to DispatchOptions::worker_wait) for min(W, K) ready workers.
  void wait_for_first_workers(int islands);

  IslandDispatcher& dispatcher_;
  PlanRecord plan_;
};

}  // namespace delta::planner_service
