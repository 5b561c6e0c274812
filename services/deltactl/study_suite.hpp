#pragma once
// deltactl study --suite tasks: every contender on a seeded suite of pick-and-place tasks, per
// objective mode, with each algorithm's gap to committed long-run references
// (docs/algorithms.md "Task suite").

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planning/config.hpp"
#include "planning/problem.hpp"
#include "study/study.hpp"

namespace delta::deltactl {

struct SuiteOptions {
  planning::TaskConfig base;  ///< geometry, limits, boxes, sampling (formulation: shape-scale)
  int tasks = 20;
  std::uint64_t task_seed = 1;
  std::vector<planning::ObjectiveMode> modes;
  std::vector<study::Contender> contenders;
  study::Settings settings;
  std::string out_dir;        ///< the study's folder (written)
  std::string reference_dir;  ///< a suite study folder whose runs are the references ("" = none)
  std::string command;        ///< the command line, quoted in the report
  bool write = true;
};

/// Runs the suite; prints the gap table; writes <out_dir>/{tasks.csv, suite.csv, suite.md} and
/// <out_dir>/<mode>/{report.md, runs.csv, summary.csv, curves.csv}. Returns 0, or throws.
int run_task_suite(const SuiteOptions& options);

/// The study's finishing stage of a trajectory problem: the planner's minimax refinement
/// (planning/minimax_refine.hpp) with its default budget in the min-time and min-jerk modes,
/// none otherwise (empty function). Every contender's runs get it, so the study measures what
/// the planner answers.
std::function<std::int64_t(optim::OptimResult&)> planning_finish(
    std::shared_ptr<const planning::TrajectoryProblem> problem);

}  // namespace delta::deltactl
