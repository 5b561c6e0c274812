#pragma once
// The time-jerk Pareto front of a task in one request (docs/design.md §3 "The Pareto front").

#include <stdexcept>
#include <string>
#include <vector>

#include "planning/planner.hpp"

namespace delta::planning {

/// pareto_front's error when no search finds a feasible plan (an infeasible request, as a
/// BaselineError's limits_unmet; the planner answers STATUS_INFEASIBLE).
class ParetoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One point of the front: a dense-verified plan.
struct ParetoPoint {
  double duration_s = 0;            ///< kappa_1 [s]
  double jerk_rms_sum = 0;          ///< kappa_2 [rad/s^3]
  double objective_value = 0;       ///< the configured objective at this point
  std::vector<double> intervals_s;  ///< h_1..h_n
  std::vector<Vec3> key_points_m;
  TrajectoryMetrics metrics;  ///< dense metrics (violation 0)
};

struct ParetoResult {
  std::vector<ParetoPoint> points;  ///< by increasing duration (so decreasing kappa_2)
  int chosen = -1;                  ///< the point best under the configured objective
  PlanResult plan;                  ///< the chosen point as a whole plan (answer = that point)
  int plans = 0;                    ///< searches run
  std::int64_t evaluations = 0;     ///< over all searches
  double wall_time_ms = 0;
};

/// N in [2, 100] points. With shape and scale, one shape's front is analytic: kappa_2 kappa_1^3
/// does not depend on the scale, and a feasible plan stays feasible when slowed down. So the
/// searches (shape-scale, cfg's algorithm, budget and seed) are one min-time plan (the fastest
/// point), the configured objective's plan, and min-jerk plans at N - 2 durations spaced
/// geometrically up to max(baseline duration, T_max); point k at duration T_k then takes, among
/// every shape found whose plan is no longer than T_k, the one with the smallest kappa_2 kappa_1^3,
/// slowed to T_k, and verified densely. Durations strictly increase and kappa_2 strictly
/// decreases: no point dominates another. Throws ConfigError / std::invalid_argument on bad input,
/// ParetoError if no search found a feasible plan. `progress` sees every search's iterations;
/// when it returns false the front stops at once and returns no point, its plan the stopped
/// search's (cancelled).
ParetoResult pareto_front(const TaskConfig& cfg, int points, const PlanOptions& options = {},
                          const ProgressFn& progress = {});

/// pareto.csv: point, duration_s, kappa2_deg_s3, objective, chosen (1/0), dense violation,
/// intervals_s (space-separated), as text (written into a plan folder by deltactl plan --out).
std::string pareto_csv(const std::vector<ParetoPoint>& points, int chosen);

/// The "pareto" JSON array member of `deltactl plan --pareto N --json`: [{duration_s,
/// kappa2_deg_s3, objective, chosen, violation}, ...].
std::string pareto_json(const std::vector<ParetoPoint>& points, int chosen);

}  // namespace delta::planning
