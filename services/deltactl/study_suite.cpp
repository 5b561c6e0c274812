#include "study_suite.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "planning/minimax_refine.hpp"
#include "planning/problem.hpp"
#include "planning/task_suite.hpp"
#include "study/writers.hpp"

namespace delta::deltactl {

namespace {

/// An immutable, thread-safe problem shared by the runs of one task.
struct View final : optim::Problem {
  std::shared_ptr<const planning::TrajectoryProblem> p;
  std::string name() const override { return p->name(); }
  optim::Bounds bounds() const override { return p->bounds(); }
  optim::Evaluation evaluate(const Eigen::VectorXd& x) const override { return p->evaluate(x); }
};

}  // namespace

std::function<std::int64_t(optim::OptimResult&)> planning_finish(
    std::shared_ptr<const planning::TrajectoryProblem> problem) {
  if (!planning::minimax_refine_applies(*problem)) return {};
  return [problem](optim::OptimResult& out) {
    return planning::refine_search_result(*problem, out,
                                          planning::default_refine_evaluations(*problem))
        .evaluations;
  };
}

namespace {

/// The best value per task of <dir>/<mode>/runs.csv (feasible runs only); empty if absent.
std::map<std::string, double> read_references(const std::string& dir, const std::string& mode) {
  std::map<std::string, double> best;
  std::ifstream f(dir + "/" + mode + "/runs.csv");
  if (!f) return best;
  std::string line;
  std::getline(f, line);  // header: problem,contender,run,seed,value,feasible,evaluations
  while (std::getline(f, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string w; std::getline(ss, w, ',');) c.push_back(w);
    if (c.size() < 6 || c[5] != "1") continue;
    const double v = std::strtod(c[4].c_str(), nullptr);
    auto it = best.find(c[0]);
    if (it == best.end() || v < it->second) best[c[0]] = v;
  }
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string pct(double g) {
  if (!std::isfinite(g)) return "n/a";
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << 100.0 * g << "%";
  return os.str();
}

}  // namespace

int run_task_suite(const SuiteOptions& o) {
  const std::vector<planning::SuiteTask> tasks =
      planning::make_task_suite(o.base, o.tasks, o.task_seed);
  namespace fs = std::filesystem;
  if (o.write) fs::create_directories(o.out_dir);
  if (o.write) {
    std::ofstream f(o.out_dir + "/tasks.csv");
    f << std::setprecision(17)
      << "task,door_height_m,span_m,baseline_duration_s,max_duration_s,key_points_m\n";
    for (const auto& t : tasks) {
      f << t.name << "," << t.door_height_m << "," << t.span_m << "," << t.baseline_duration_s
        << "," << t.config.objective.max_duration_s << ",\"";
      for (const Vec3& p : t.config.key_points) f << planning::format_point(p) << " ";
      f << "\"\n";
    }
  }
  std::ostringstream table;  // Markdown
  table << "| mode | algorithm | median gap (median over tasks) | worst task | worst gap | "
           "tasks within 1% |\n|---|---|---|---|---|---|\n";
  std::ofstream csv;
  if (o.write) {
    csv.open(o.out_dir + "/suite.csv");
    csv << "mode,contender,task,median_value,reference,median_gap\n" << std::setprecision(17);
  }
  for (planning::ObjectiveMode mode : o.modes) {
    const std::string mname = planning::to_string(mode);
    std::vector<study::ProblemCase> cases;
    for (const auto& t : tasks) {
      planning::TaskConfig cfg = t.config;
      cfg.objective.mode = mode;
      auto problem =
          std::make_shared<const planning::TrajectoryProblem>(cfg, planning::compute_baseline(cfg));
      cases.push_back({t.name,
                       [problem](int) -> std::unique_ptr<optim::Problem> {
                         auto v = std::make_unique<View>();
                         v->p = problem;
                         return v;
                       },
                       planning_finish(problem)});
    }
    const study::Result r =
        study::run_study(cases, o.contenders, o.settings,
                         [&](const std::string& p, const std::string& c, int done, int total) {
                           std::cerr << "\r[" << mname << " " << done << "/" << total << "] " << p
                                     << " " << c << "          " << std::flush;
                         });
    std::cerr << "\n";
    if (o.write)
      study::write_all(o.out_dir + "/" + mname, r,
                       "Task suite, " + mname + " (" + std::to_string(tasks.size()) +
                           " tasks, population " + std::to_string(o.settings.population) + ", " +
                           std::to_string(o.settings.iterations) + " iterations)",
                       o.command);
    const std::map<std::string, double> ref = o.reference_dir.empty()
                                                  ? std::map<std::string, double>{}
                                                  : read_references(o.reference_dir, mname);
    for (const std::string& c : r.contenders) {
      std::vector<double> gaps;
      std::string worst_task = "-";
      double worst = -std::numeric_limits<double>::infinity();
      int within = 0;
      for (const auto& t : tasks) {
        std::vector<double> vals;
        for (const auto& run : r.runs)
          if (run.problem == t.name && run.contender == c)
            vals.push_back(run.feasible ? run.value : std::numeric_limits<double>::infinity());
        const double med = median(vals);
        const auto it = ref.find(t.name);
        const double g = it == ref.end() ? std::numeric_limits<double>::quiet_NaN()
                                         : (med - it->second) / std::abs(it->second);
        if (csv.is_open())
          csv << mname << "," << c << "," << t.name << "," << med << ","
              << (it == ref.end() ? std::numeric_limits<double>::quiet_NaN() : it->second) << ","
              << g << "\n";
        if (std::isnan(g)) continue;
        gaps.push_back(g);
        if (g <= 0.01) ++within;
        if (g > worst) {
          worst = g;
          worst_task = t.name;
        }
      }
      table << "| " << mname << " | " << c << " | " << pct(median(gaps)) << " | " << worst_task
            << " | " << (gaps.empty() ? "n/a" : pct(worst)) << " | " << within << "/" << gaps.size()
            << " |\n";
    }
  }
  std::cout << table.str();
  if (o.write) {
    std::ofstream md(o.out_dir + "/suite.md");
    md << "# Task suite (" << tasks.size() << " tasks from seed " << o.task_seed << "; population "
       << o.settings.population << ", " << o.settings.iterations << " iterations, "
       << o.settings.runs << " runs per task)\n\n"
       << "Command: `" << o.command << "`\n\n"
       << "Gap of a task = (median over runs of the best objective - reference) / reference; the "
          "reference is the best value of the long runs in `"
       << (o.reference_dir.empty() ? std::string("(none)") : o.reference_dir)
       << "`. Tasks: tasks.csv; per-task gaps: suite.csv.\n\n"
       << table.str();
    std::cout << "wrote " << o.out_dir << "/suite.md\n";
  }
  return 0;
}

}  // namespace delta::deltactl
