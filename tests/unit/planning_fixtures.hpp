#pragma once
// Shared helpers of the planning tests: the paper's task and seeded candidates around it.

#include <string>

#include "optim/rng.hpp"
#include "planning/config.hpp"
#include "planning/problem.hpp"

namespace delta::test {

/// deploy/config/paper.yaml of this source tree.
inline std::string paper_yaml_path() {
  return std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml";
}

/// The paper's task, loaded and validated.
inline planning::TaskConfig paper_config() {
  return planning::load_config(paper_yaml_path());
}

/// The paper's task in the shape-scale formulation with objective `mode` (min-jerk's T_max is
/// the caller's).
inline planning::TaskConfig shape_scale_config(planning::ObjectiveMode mode) {
  planning::TaskConfig cfg = paper_config();
  cfg.formulation = planning::Formulation::shape_scale;
  cfg.objective.mode = mode;
  return cfg;
}

/// A random decision vector between the baseline and a random point of the box: x = b + f (u - b),
/// u uniform in the bounds (the region the optimizer explores).
inline Eigen::VectorXd random_candidate(const planning::TrajectoryProblem& p, optim::Rng& rng,
                                        double f) {
  const optim::Bounds b = p.bounds();
  const Eigen::VectorXd base = p.baseline_vector();
  Eigen::VectorXd x(b.dimension());
  for (int i = 0; i < x.size(); ++i)
    x[i] = base[i] + f * (rng.uniform(b.lower[i], b.upper[i]) - base[i]);
  return x;
}

}  // namespace delta::test
