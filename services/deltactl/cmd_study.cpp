// deltactl study: the paper's §6 comparative study as a reproducible experiment, written as
// Markdown and CSV (docs/algorithms.md, "Study").
//
//   deltactl study [--suite benchmarks|trajectory] [--functions F1,F3,...|all]
//                  [--algorithms LIST] [--reference LABEL] [--runs N] [--setting
//                  paper|classic|both]
//                  [--population N] [--iterations N] [--seed S] [--equal-evaluations]
//                  [--threads N] [--config FILE] [--out DIR] [--tag NAME] [--no-write]

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "optim/benchmark_functions.hpp"
#include "planning/config.hpp"
#include "planning/problem.hpp"
#include "report/report.hpp"
#include "study/study.hpp"
#include "study/writers.hpp"
#include "study_suite.hpp"

namespace delta::deltactl {
namespace {

const char* const kStudyUsage =
    "usage: deltactl study [--suite benchmarks|trajectory|tasks] [--functions F1,F3,...|all]\n"
    "                      [--algorithms LIST] [--reference LABEL] [--runs N]\n"
    "                      [--setting paper|classic|both] [--population N] [--iterations N]\n"
    "                      [--seed S] [--equal-evaluations] [--threads N] [--config FILE]\n"
    "                      [--out DIR] [--tag NAME] [--no-write] [--report]\n"
    "  benchmarks: F1-F23, every algorithm x runs at (population 20, 50 iterations) = paper\n"
    "  and (30, 500) = classic; trajectory: the task of --config (default\n"
    "  deploy/config/paper.yaml) at its population x iterations (50 x 50).\n"
    "  tasks: a seeded suite of pick-and-place tasks (--tasks N, default 20; --task-seed S)\n"
    "  per objective mode (--modes weighted,min-time,min-jerk), gaps to the long runs of\n"
    "  --references DIR (default docs/results/tasks-p50-i2500-reference).\n"
    "  --objective MODE, --formulation F: override the config (trajectory and tasks).\n"
    "  LIST: comma-separated iboa, iboa+, boa, hpsoboa, woa, ga, pso, pagmo-<peer>,\n"
    "  iboa/<modifier> or iboa+/<modifier> (no-chaos, no-memory, no-secondary, paper-memory,\n"
    "  elite-qn, persistent-qn, qn=<evaluations>, v=<order>) or the groups all, pagmo,\n"
    "  ablation, orders. Default: all (plus pagmo when built with it).\n"
    "  Writes report.md, runs.csv, summary.csv, curves.csv (and trajectory.csv) under\n"
    "  DIR/<suite>-p<N>-i<T>[-NAME]/ (default DIR docs/results); --report also draws its\n"
    "  figures into <that folder>/report/ (deltactl report).\n";

struct StudyUsageError {
  std::string message;
};

long parse_long(const std::string& flag, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > hi)
    throw StudyUsageError{flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "], got '" + text + "'"};
  return v;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string w; std::getline(ss, w, ',');)
    if (!w.empty()) out.push_back(w);
  return out;
}

std::string quote_command(const std::vector<std::string>& args) {
  std::string c = "deltactl study";
  for (const auto& a : args) c += " " + a;
  return c;
}

/// κ1, κ2 of every run's answer under the dense verification (Tables 7 and 8).
void write_trajectory_csv(const std::string& path, const study::Result& r,
                          const planning::TrajectoryProblem& problem) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("study: cannot write " + path);
  const auto& b = problem.baseline().metrics;
  f << std::setprecision(17)
    << "contender,run,objective,feasible_grid,feasible_dense,kappa1_s,kappa2_deg_s3,"
       "baseline_kappa1_s,baseline_kappa2_deg_s3\n";
  const double deg = 180.0 / 3.14159265358979323846;
  for (const auto& run : r.runs) {
    const planning::TrajectoryMetrics m = problem.dense_metrics(run.best_x);
    f << run.contender << "," << run.run << "," << run.value << "," << (run.feasible ? 1 : 0) << ","
      << (m.violation <= 0.0 ? 1 : 0) << "," << m.duration_s << "," << m.jerk_rms_sum * deg << ","
      << b.duration_s << "," << b.jerk_rms_sum * deg << "\n";
  }
}

/// The options of `deltactl study`, as parsed from its words.
struct StudyArgs {
  std::string suite = "benchmarks", functions = "all", algorithms, setting = "both";
  std::string config = "deploy/config/paper.yaml", out = "docs/results";
  std::string reference = "iboa", tag;
  int runs = 30, population = 0, iterations = 0, threads = 1;
  std::uint64_t seed = 1;
  bool equal_evaluations = false, write = true, with_report = false;
  int tasks = 20;
  std::uint64_t task_seed = 1;
  std::vector<planning::ObjectiveMode> modes = {planning::ObjectiveMode::weighted,
                                                planning::ObjectiveMode::min_time,
                                                planning::ObjectiveMode::min_jerk};
  std::string references = "docs/results/tasks-p50-i2500-reference";
  planning::ObjectiveMode objective = planning::ObjectiveMode::weighted;
  planning::Formulation formulation = planning::Formulation::shape_scale;
  bool has_objective = false, has_formulation = false;
};

/// The options of the tasks suite and of the objective (--tasks ... --formulation) into o;
/// false if a is none of them.
bool parse_task_option(const std::string& a, const std::function<const std::string&()>& value,
                       StudyArgs& o) {
  if (a == "--tasks") {
    o.tasks = static_cast<int>(parse_long(a, value(), 1, 1000));
  } else if (a == "--task-seed") {
    o.task_seed = static_cast<std::uint64_t>(parse_long(a, value(), 0, 2147483647L));
  } else if (a == "--modes") {
    o.modes.clear();
    for (const std::string& m : split(value())) {
      planning::ObjectiveMode mode;
      if (!planning::parse_objective_mode(m, mode))
        throw StudyUsageError{"--modes: expected weighted, min-time or min-jerk, got '" + m + "'"};
      o.modes.push_back(mode);
    }
  } else if (a == "--references") {
    o.references = value();
  } else if (a == "--objective") {
    const std::string m = value();
    planning::ObjectiveMode mode;
    if (!planning::parse_objective_mode(m, mode))
      throw StudyUsageError{"--objective: expected weighted, min-time or min-jerk, got '" + m +
                            "'"};
    o.objective = mode;
    o.has_objective = true;
  } else if (a == "--formulation") {
    const std::string f = value();
    if (!planning::parse_formulation(f, o.formulation))
      throw StudyUsageError{"--formulation: expected shape-scale or paper, got '" + f + "'"};
    o.has_formulation = true;
  } else {
    return false;
  }
  return true;
}

/// Parses the words after "study" into o; false if they ask for the usage (--help), which it
/// prints. Throws StudyUsageError.
bool parse_study_args(const std::vector<std::string>& args, StudyArgs& o) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const std::function<const std::string&()> value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw StudyUsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kStudyUsage;
      return false;
    } else if (a == "--suite") {
      o.suite = value();
      if (o.suite != "benchmarks" && o.suite != "trajectory" && o.suite != "tasks")
        throw StudyUsageError{"--suite: expected benchmarks, trajectory or tasks, got '" + o.suite +
                              "'"};
    } else if (parse_task_option(a, value, o)) {
    } else if (a == "--functions") {
      o.functions = value();
    } else if (a == "--algorithms") {
      o.algorithms = value();
    } else if (a == "--reference") {
      o.reference = value();
    } else if (a == "--runs") {
      o.runs = static_cast<int>(parse_long(a, value(), 1, 10000));
    } else if (a == "--setting") {
      o.setting = value();
      if (o.setting != "paper" && o.setting != "classic" && o.setting != "both")
        throw StudyUsageError{"--setting: expected paper, classic or both, got '" + o.setting +
                              "'"};
    } else if (a == "--population") {
      o.population = static_cast<int>(parse_long(a, value(), 3, 100000));
    } else if (a == "--iterations") {
      o.iterations = static_cast<int>(parse_long(a, value(), 1, 1000000));
    } else if (a == "--seed") {
      o.seed = static_cast<std::uint64_t>(parse_long(a, value(), 0, 2147483647L));
    } else if (a == "--threads") {
      o.threads = static_cast<int>(parse_long(a, value(), 1, 256));
    } else if (a == "--equal-evaluations") {
      o.equal_evaluations = true;
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--tag") {
      o.tag = value();
    } else if (a == "--no-write") {
      o.write = false;
    } else if (a == "--report") {
      o.with_report = true;
    } else {
      throw StudyUsageError{"unknown option '" + a + "'"};
    }
  }
  return true;
}

/// `--suite tasks`: the seeded task suite (study_suite.hpp).
int run_tasks(const StudyArgs& o, const std::vector<study::Contender>& contenders,
              const std::vector<std::string>& args) {
  SuiteOptions so;
  so.base = planning::load_config(o.config);
  so.base.formulation = o.has_formulation ? o.formulation : planning::Formulation::shape_scale;
  so.tasks = o.tasks;
  so.task_seed = o.task_seed;
  so.modes = o.has_objective ? std::vector<planning::ObjectiveMode>{o.objective} : o.modes;
  so.contenders = contenders;
  so.settings.runs = o.runs;
  so.settings.population = o.population > 0 ? o.population : so.base.optimizer.population;
  so.settings.iterations = o.iterations > 0 ? o.iterations : so.base.optimizer.iterations;
  so.settings.seed = o.seed;
  so.settings.reference = o.reference;
  so.settings.equal_evaluations = o.equal_evaluations;
  so.settings.threads = o.threads;
  so.settings.curves = false;
  so.out_dir = o.out + "/tasks-p" + std::to_string(so.settings.population) + "-i" +
               std::to_string(so.settings.iterations) + (o.tag.empty() ? "" : "-" + o.tag);
  so.reference_dir = o.references;
  so.command = quote_command(args);
  so.write = o.write;
  return run_task_suite(so);
}

/// The problems of the benchmarks or trajectory suite and their (population, iterations)
/// settings; trajectory is set for the trajectory suite.
struct StudyPlan {
  std::vector<std::pair<int, int>> sizes;
  std::vector<study::ProblemCase> cases;
  std::shared_ptr<planning::TrajectoryProblem> trajectory;
};

StudyPlan study_plan(const StudyArgs& o) {
  StudyPlan sp;
  if (o.suite == "benchmarks") {
    if (o.population > 0 || o.iterations > 0) {
      sp.sizes.push_back(
          {o.population > 0 ? o.population : 20, o.iterations > 0 ? o.iterations : 50});
    } else {
      if (o.setting != "classic") sp.sizes.push_back({20, 50});
      if (o.setting != "paper") sp.sizes.push_back({30, 500});
    }
    sp.cases = study::benchmark_cases(o.functions == "all" ? std::vector<std::string>{}
                                                           : split(o.functions));
    return sp;
  }
  planning::TaskConfig cfg = planning::load_config(o.config);
  if (o.has_objective) cfg.objective.mode = o.objective;
  if (o.has_formulation) cfg.formulation = o.formulation;
  auto trajectory =
      std::make_shared<planning::TrajectoryProblem>(cfg, planning::compute_baseline(cfg));
  sp.trajectory = trajectory;
  sp.sizes.push_back({o.population > 0 ? o.population : cfg.optimizer.population,
                      o.iterations > 0 ? o.iterations : cfg.optimizer.iterations});
  sp.cases.push_back({"trajectory", [trajectory](int) -> std::unique_ptr<optim::Problem> {
                        // The problem is immutable and thread-safe; each run gets a view.
                        struct View final : optim::Problem {
                          std::shared_ptr<planning::TrajectoryProblem> p;
                          std::string name() const override { return p->name(); }
                          optim::Bounds bounds() const override { return p->bounds(); }
                          optim::Evaluation evaluate(const Eigen::VectorXd& x) const override {
                            return p->evaluate(x);
                          }
                        };
                        auto v = std::make_unique<View>();
                        v->p = trajectory;
                        return v;
                      },
                      planning_finish(trajectory)});
  return sp;
}

/// One (population, iterations) setting of the study: runs it, prints its figures, writes it.
void run_setting(const StudyArgs& o, const StudyPlan& sp,
                 const std::vector<study::Contender>& contenders, int pop, int its,
                 const std::vector<std::string>& args) {
  study::Settings s;
  s.runs = o.runs;
  s.population = pop;
  s.iterations = its;
  s.seed = o.seed;
  s.reference = o.reference;
  s.equal_evaluations = o.equal_evaluations;
  s.threads = o.threads;
  const auto t0 = std::chrono::steady_clock::now();
  const study::Result r =
      study::run_study(sp.cases, contenders, s,
                       [&](const std::string& p, const std::string& c, int done, int total) {
                         std::cerr << "\r[" << done << "/" << total << "] " << p << " " << c
                                   << "          " << std::flush;
                       });
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::int64_t evals = 0;
  for (const auto& run : r.runs) evals += run.evaluations;
  std::cerr << "\n";
  const std::string name = o.suite + "-p" + std::to_string(pop) + "-i" + std::to_string(its) +
                           (o.tag.empty() ? "" : "-" + o.tag);
  std::cout << name << ": " << r.runs.size() << " runs, " << evals << " evaluations in "
            << std::setprecision(3) << secs << " s (" << std::setprecision(4)
            << static_cast<double>(evals) / secs << " evaluations/s, " << o.threads
            << " thread(s))\n";
  if (r.friedman) {
    std::cout << "Friedman mean ranks:";
    for (std::size_t k = 0; k < r.contenders.size(); ++k)
      std::cout << " " << r.contenders[k] << "=" << std::setprecision(3)
                << r.friedman->mean_ranks[k];
    std::cout << "\n";
  }
  if (!o.write) return;
  const std::string dir = o.out + "/" + name;
  study::write_all(dir, r,
                   o.suite == "benchmarks"
                       ? "Benchmark study F1-F23 (population " + std::to_string(pop) + ", " +
                             std::to_string(its) + " iterations)"
                       : "Trajectory study (population " + std::to_string(pop) + ", " +
                             std::to_string(its) + " iterations)",
                   quote_command(args));
  if (sp.trajectory) write_trajectory_csv(dir + "/trajectory.csv", r, *sp.trajectory);
  std::cout << "wrote " << dir << "/report.md\n";
  if (o.with_report) std::cout << "report: " << report::write_report(dir).report_path << "\n";
}

}  // namespace

/// `deltactl study`; args are the words after "study". Returns the process exit code.
int cmd_study(const std::vector<std::string>& args) {
  try {
    StudyArgs o;
    if (!parse_study_args(args, o)) return 0;
    if (o.with_report && !o.write)
      throw StudyUsageError{"--report needs the files (drop --no-write)"};
    const std::vector<study::Contender> contenders = study::parse_contenders(
        o.algorithms.empty() ? (study::has_pagmo_peers() ? "all,pagmo" : "all") : o.algorithms);
    if (o.suite == "tasks") return run_tasks(o, contenders, args);
    const StudyPlan sp = study_plan(o);
    for (const auto& [pop, its] : sp.sizes) run_setting(o, sp, contenders, pop, its, args);
    return 0;
  } catch (const StudyUsageError& e) {
    std::cerr << "deltactl study: " << e.message << "\n" << kStudyUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "deltactl study: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace delta::deltactl
