#pragma once
// One plan end to end, shared by `deltactl plan --local`, the planning service and the study:
// baseline, optimization, dense verification, result. No DDS here.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "optim/islands.hpp"
#include "optim/optimizer.hpp"
#include "planning/fields.hpp"
#include "planning/problem.hpp"

namespace delta::planning {

/// Progress of a running plan (feeds the DDS progress topic and the CLI's progress bar).
struct PlanProgress {
  int iteration = 0;
  int iterations = 0;  ///< total planned
  std::int64_t evaluations = 0;
  double best_objective = 0;
  double elapsed_s = 0;
};
/// Return false to cancel; the plan then completes with the best feasible candidate so far.
using ProgressFn = std::function<bool(const PlanProgress&)>;

/// How a plan ended. The core gives ok, limits_violated or infeasible; the planning service
/// adds cancelled, and unreachable or limits_violated when its independent verification rejects
/// the answer. Spelled as the JSON and the IDL's Status spell it ("limits_violated", ...).
enum class PlanStatus { ok, limits_violated, infeasible, unreachable, cancelled };
/// "ok", "limits_violated", "infeasible", "unreachable", "cancelled".
const char* to_string(PlanStatus s);
/// The status named `text` (as to_string spells it); false if there is none.
bool parse_plan_status(const std::string& text, PlanStatus& out);

/// Everything a plan reports (the JSON fields of `deltactl plan --json`).
struct PlanResult {
  PlanStatus status = PlanStatus::ok;
  std::string message;
  std::string algorithm;
  std::uint64_t seed = 0;
  std::string objective;            ///< "weighted" or "min-jerk"
  bool feasible = false;            ///< dense verification of the answer passed
  double objective_value = 0;       ///< f of the answer
  TrajectoryMetrics metrics;        ///< dense metrics of the answer
  std::vector<double> intervals_s;  ///< h_1..h_n
  std::vector<Vec3> key_points_m;   ///< the answer's key points
  Eigen::VectorXd decision;         ///< the decision vector
  Baseline baseline;
  std::vector<optim::IterationLog> log;
  std::int64_t evaluations = 0;
  double wall_time_ms = 0;
  bool cancelled = false;  ///< stopped early (cancel or time limit)
  int islands = 1;         ///< K used (island model, docs/design.md §4)
  int workers_used = 0;    ///< distinct worker processes that ran an epoch (0 in-process)
  std::vector<optim::IslandFault> faults;  ///< worker faults detected and handled
};

/// Builds the runner of a plan's islands from what it plans (the task with its population, the
/// algorithm options and the baseline); nullptr = the planner's own threads. The planning service
/// sets one that hands islands to worker processes (services/planner/island_dispatch).
using IslandRunnerFactory = std::function<std::unique_ptr<optim::IslandRunner>(
    const TaskConfig& cfg, const optim::AlgorithmOptions& algorithm, const Baseline& baseline)>;

/// Options of one plan beyond the task config.
struct PlanOptions {
  PlanOptions() { algorithm.population = 0; }
  optim::AlgorithmOptions
      algorithm;  ///< population etc. (population overrides cfg if > 0; 0 here by default)
  double time_limit_s = 0;  ///< 0 = none; else stop and answer with the best so far [s]
  /// Island model (docs/design.md §4). K = 1 is the single population of Optimizer::minimize; K > 1
  /// runs optim::minimize_islands, whose result depends on K (and E) but not on threads/workers.
  optim::IslandSettings islands;  ///< K, E (used when K > 1) and W
  IslandRunnerFactory island_runner;  ///< remote runner hook (K > 1); empty = in-process threads
};

/// Checks the island options for a population through the range table (planning/fields.hpp):
/// K in [1, population], E in [1, 100000000], W in [0, 4096]. Throws ConfigError naming the
/// field by its request path ("islands.islands", ...); a `prefix` other than "islands." is put
/// before it.
void check_island_options(const optim::IslandSettings& islands, int population,
                          const std::string& prefix = "");
void check_island_options(const optim::IslandSettings& islands, int population,
                          const FieldNaming& naming);

/// Plans the task with cfg.optimizer.algorithm ("none" = the baseline). Throws ConfigError /
/// std::invalid_argument on invalid input; expected outcomes are in PlanResult::status.
/// The optimizer searches on the grid; in min-time and min-jerk (shape-scale) the minimax
/// refinement follows (planning/minimax_refine.hpp; not after a cancel or the time limit; its
/// evaluations are in PlanResult::evaluations); the answer is verified densely. If the
/// optimizer's best fails the dense check, the most recent earlier best that passes is taken,
/// and never anything worse than the baseline (the message says which). Same config and seed -> same result (a
/// time limit or a cancel makes the stopping point, and so the result, timing-dependent).
PlanResult plan(const TaskConfig& cfg, const PlanOptions& options = {},
                const ProgressFn& progress = {});

}  // namespace delta::planning
