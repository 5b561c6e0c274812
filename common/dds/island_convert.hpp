#pragma once
// IDL <-> math conversions of the island messages (IslandTask, IslandResult, IslandFault), shared
// by the worker service and the planner's island dispatch. Conversions from IDL validate every
// field and throw planning::ConfigError naming it (as its IDL path, e.g. "state.x.rows").

#include <memory>
#include <string>

#include "Island.h"
#include "Plan.h"
#include "dds/convert.hpp"
#include "optim/islands.hpp"
#include "planning/problem.hpp"

namespace delta::dds {

/// An island task as the math wants it: the problem's description, the algorithm and the work.
struct IslandJob {
  std::string plan_id;                ///< "<client_id>/<request_id>" of the plan
  std::string worker_id;              ///< the worker it was addressed to
  planning::TaskConfig config;        ///< the plan's task
  optim::AlgorithmOptions algorithm;  ///< the plan's algorithm settings
  planning::Baseline baseline;        ///< the plan's baseline (the objective's normaliser)
  optim::IslandTask task;             ///< island, epoch, generations, budget, seed, state
  std::shared_ptr<const planning::TrajectoryProblem> problem;  ///< built from config + baseline
};

/// The IDL task of one island for one epoch (header left for the caller): whole (the plan task,
/// the baseline, the state and the replay steps) or, with `resident`, only the counters and the
/// immigrant, for the worker that kept the island's state after the epoch before.
idl::IslandTask to_idl_task(const std::string& plan_id, const std::string& worker_id,
                            const idl::PlanTask& plan_task, const planning::Baseline& baseline,
                            const optim::IslandTask& task, bool resident = false);

/// Validates every field of a task: header, plan id, the plan task (task_from_idl), the algorithm
/// (not "none"), the baseline (one finite interval > 0 per span, finite positive duration and
/// jerk), generations in [1, total_iterations], total_iterations equal to the task's iteration
/// budget, and the state (shapes, finite members inside the bounds, iteration + generations within
/// the budget), the replay steps (epochs increasing, before the task's; generations >= 1) and the
/// immigrants (one member each, finite and inside the bounds). Throws ConfigError naming the
/// field. Not for a resident task (resident_task_from_idl).
IslandJob island_job_from_idl(const idl::IslandTask& task);

/// A resident task against the job whose island state the worker kept (`kept`, the state after
/// the epoch before): the same checks of the counters and the immigrant; the returned job's task
/// has that state. Throws ConfigError naming the field.
IslandJob resident_job_from_idl(const idl::IslandTask& task, const IslandJob& kept,
                                optim::PopulationState state);

/// The result message of an outcome (header left for the caller).
idl::IslandResult to_idl_result(const std::string& worker_id, const std::string& plan_id,
                                const optim::IslandTask& task, const optim::IslandOutcome& outcome,
                                double compute_time_s);

/// The outcome carried by a result, for the task it answers: island and epoch must match, shapes
/// must fit the dimension (throws ConfigError naming the field): the whole state (has_state) or
/// the summary. Values are not checked here (optim::check_outcome does that, so that NaN is
/// reported as such).
optim::IslandOutcome outcome_from_idl(const idl::IslandResult& result,
                                      const optim::IslandTask& task);

idl::IslandFault to_idl(const optim::IslandFault& f);
optim::IslandFault from_idl(const idl::IslandFault& f);

}  // namespace delta::dds
