#pragma once
// The comparative study of the paper's §6.1 as a reproducible experiment: every contender x
// every problem x R seeded runs, summary statistics, Wilcoxon signed-rank p of the reference
// (IBOA) against each contender, Friedman mean ranks. Problems come from factories, so the
// benchmark functions and the trajectory problem (delta::planning) plug in the same way.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "optim/optimizer.hpp"
#include "optim/statistics.hpp"

namespace delta::study {

/// A problem of the study; `make(run)` builds the instance of one run (F7's noise, or a
/// randomized task, may depend on the run; the same run index is used for every contender so
/// that runs are paired).
struct ProblemCase {
  std::string name;                                                   ///< e.g. "F7"
  std::function<std::unique_ptr<optim::Problem>(int run)> make;       ///< instance of run r
  /// Optional stage applied to every run's result after its search, whatever the contender
  /// (the trajectory problem's minimax refinement in the min-time and min-jerk modes, as the
  /// planner applies it): it may replace best and best_x and adds its evaluations to
  /// `evaluations`; it returns them. Must be deterministic and thread-safe.
  std::function<std::int64_t(optim::OptimResult& result)> finish;
};

/// One contender: an optim algorithm with options, or a pagmo2 peer.
struct Contender {
  std::string label;                 ///< column name in the reports, unique
  std::string algorithm;             ///< optim name (make_optimizer) or pagmo peer name
  optim::AlgorithmOptions options;   ///< population is overridden by the study's
  bool pagmo = false;                ///< true: run through delta::pagmo_peers
};

struct Settings {
  int runs = 30;                ///< seeded runs per (problem, contender), in [1, 10000]
  int population = 20;          ///< N for every contender
  int iterations = 50;          ///< generations (optim contenders)
  std::uint64_t seed = 1;       ///< master seed; run r uses Rng::derived(seed, r)
  std::string reference = "iboa";  ///< label that the Wilcoxon tests compare against
  /// false (the paper's protocol): optim contenders run `iterations` generations each.
  /// true: contenders other than the reference stop at the reference's mean evaluations.
  bool equal_evaluations = false;
  int threads = 1;              ///< worker threads over runs (results do not depend on it)
  bool curves = true;           ///< keep per-iteration best-so-far curves
};

/// One run.
struct RunRecord {
  std::string problem, contender;
  int run = 0;
  std::uint64_t seed = 0;
  double value = 0.0;            ///< best objective (merit when no feasible point was found)
  bool feasible = true;
  std::int64_t evaluations = 0;  ///< the search's and the finishing stage's
  std::int64_t finish_evaluations = 0;  ///< the finishing stage's (ProblemCase::finish)
  std::vector<double> curve;     ///< best so far after each log row
  std::vector<std::int64_t> curve_evaluations;  ///< evaluations at each log row
  Eigen::VectorXd best_x;        ///< the run's best point (for problem-specific metrics)
};

/// Statistics of one (problem, contender) cell over its runs.
struct CellSummary {
  std::string problem, contender;
  double mean = 0.0, std = 0.0, best = 0.0, median = 0.0, worst = 0.0;
  double mean_evaluations = 0.0;
  int feasible_runs = 0;
  optim::WilcoxonResult vs_reference;  ///< reference - contender; p = 1 for the reference
  int reference_wins = 0;              ///< runs where the reference was strictly better
  int reference_losses = 0;            ///< runs where the contender was strictly better
};

struct Result {
  Settings settings;
  std::vector<std::string> problems;    ///< in order
  std::vector<std::string> contenders;  ///< labels, in order
  std::vector<RunRecord> runs;          ///< problem-major, then contender, then run
  std::vector<CellSummary> cells;       ///< problem-major, then contender
  /// Over problems, on cell means; none with a single contender (nothing to rank).
  std::optional<optim::FriedmanResult> friedman;
  const CellSummary& cell(const std::string& problem, const std::string& contender) const;
};

/// Progress: called after each finished (problem, contender) cell with the count done / total.
using Progress = std::function<void(const std::string& problem, const std::string& contender,
                                    int done, int total)>;

/// Runs the study. Validates everything first (unique labels, known algorithms, the reference
/// among the contenders, ranges) and throws std::invalid_argument naming what is wrong.
/// Pagmo contenders need delta::pagmo_peers (has_pagmo_peers()); they always run at the
/// reference's mean evaluations on each problem (so the reference is run first).
Result run_study(const std::vector<ProblemCase>& problems, const std::vector<Contender>& contenders,
                 const Settings& settings, const Progress& progress = {});

/// Whether this build can run pagmo peers.
bool has_pagmo_peers();

/// F1-F23 (or the named subset) as problem cases; F7's noise is seeded by the run index.
std::vector<ProblemCase> benchmark_cases(const std::vector<std::string>& names = {});

/// The paper's contenders (iboa, boa, hpsoboa, woa, ga, pso), optionally with the pagmo peers.
std::vector<Contender> default_contenders(bool with_pagmo);

/// Parses a contender spec: an optim name ("iboa"), optionally with IBOA modifiers joined by
/// '/' ("iboa/no-chaos", "iboa/no-memory", "iboa/no-secondary", "iboa/paper-memory",
/// "iboa/elite-qn", "iboa/v=0.3"), or "pagmo-<peer>" ("pagmo-de"). The label is the spec itself.
/// Throws std::invalid_argument naming the spec and what is wrong.
Contender parse_contender(const std::string& spec);

/// Expands a comma-separated list of specs; the words "all" (the six optim algorithms),
/// "pagmo" (the seven peers), "ablation" (iboa and its four variants) and "orders"
/// (iboa/v=0.1 ... iboa/v=0.9) expand to groups. Duplicates are dropped, order kept.
std::vector<Contender> parse_contenders(const std::string& list);

/// Seed of run r: Rng::derived(seed, r).next_u64().
std::uint64_t run_seed(std::uint64_t seed, int run);

}  // namespace delta::study
