#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <locale>
#include <numbers>
#include <sstream>

#include "planning/safe_files.hpp"

namespace delta::report {
namespace fs = std::filesystem;
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double peak_abs(const Series3& s) {
  double m = 0;
  for (const auto& v : s)
    for (double x : v)
      if (!std::isnan(x)) m = std::max(m, std::abs(x));
  return m;
}

/// Fixed-point-or-scientific number text for the tables, '.' decimals.
std::string fmt(double v, int digits = 4) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(digits);
  os << v;
  return os.str();
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string change(double before, double after) {
  if (before == 0) return "";
  const double pct = 100.0 * (after - before) / before;
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.setf(std::ios::fixed);
  os.precision(1);
  os << (pct > 0 ? "+" : "") << pct << " %";
  return os.str();
}

/// One row of the comparison table: a value from plan.json when it has one, else from samples.
struct Cell {
  std::optional<double> value;
  bool from_samples = false;
};
Cell pick(const std::optional<double>& reported, const std::optional<double>& sampled) {
  if (reported) return {reported, false};
  if (sampled) return {sampled, true};
  return {};
}
std::string show(const Cell& c, int digits = 4) {
  if (!c.value) return "–";
  return fmt(*c.value, digits) + (c.from_samples ? " †" : "");
}

std::string relative(const std::string& from_dir, const std::string& path) {
  std::error_code ec;
  const auto r = fs::relative(fs::absolute(path), fs::absolute(from_dir), ec);
  return ec || r.empty() ? fs::absolute(path).string() : r.string();
}

}  // namespace

TrajectorySummary summarize(const TrajectoryData& d) {
  TrajectorySummary s;
  s.duration_s = d.t_s.back() - d.t_s.front();
  if (s.duration_s > 0) {
    for (int j = 0; j < 3; ++j) {
      const Series& x = d.dddq_rad_s3[j];
      double integral = 0;  // Eq. 2's kappa_2 term by the trapezoid rule on the samples
      for (std::size_t r = 1; r < x.size(); ++r)
        if (!std::isnan(x[r]) && !std::isnan(x[r - 1]))  // unreachable samples are left out
          integral += 0.5 * (x[r] * x[r] + x[r - 1] * x[r - 1]) * (d.t_s[r] - d.t_s[r - 1]);
      s.jerk_rms_sum_deg_s3 += std::sqrt(integral / s.duration_s) * kDeg;
    }
  }
  s.peak_velocity_deg_s = peak_abs(d.dq_rad_s) * kDeg;
  s.peak_acceleration_deg_s2 = peak_abs(d.ddq_rad_s2) * kDeg;
  s.peak_jerk_deg_s3 = peak_abs(d.dddq_rad_s3) * kDeg;
  return s;
}

ExecutionSummary summarize(const ExecutionData& e) {
  ExecutionSummary s;
  const std::size_t n = e.t_s.size();
  s.motion_end_s = e.settle_begin < n ? e.t_s[e.settle_begin] : e.t_s.back();
  s.settle_window_s = e.settle_begin < n ? e.t_s.back() - e.t_s[e.settle_begin] : 0;
  double sum_sq = 0;
  std::size_t count = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const double m =
        std::sqrt(e.vib_m_s2[0][r] * e.vib_m_s2[0][r] + e.vib_m_s2[1][r] * e.vib_m_s2[1][r] +
                  e.vib_m_s2[2][r] * e.vib_m_s2[2][r]);
    if (r >= e.settle_begin) {
      s.residual_peak_m_s2 = std::max(s.residual_peak_m_s2, m);
      sum_sq += m * m;
      ++count;
    } else {
      s.motion_peak_m_s2 = std::max(s.motion_peak_m_s2, m);
    }
  }
  if (count > 0) s.residual_rms_m_s2 = std::sqrt(sum_sq / static_cast<double>(count));
  s.peak_tracking_error_deg = peak_abs(e.err_rad) * kDeg;
  return s;
}

ReportResult write_report(const std::string& in_dir, const ReportOptions& options) {
  const ReportInput input = load_input(in_dir);
  return write_report(input, options);
}

namespace {

/// The figures of the report, in its order; each is drawn by w as it is made.
std::vector<Figure> make_figures(const ReportInput& in, const FigureWriter& w) {
  std::vector<Figure> figs;
  if (in.optimized || in.baseline) {
    for (JointOrder o :
         {JointOrder::angle, JointOrder::velocity, JointOrder::acceleration, JointOrder::jerk})
      figs.push_back(w.joints(in, o));
    figs.push_back(w.path_3d(in));
    figs.push_back(w.path_yoz(in));
    if (in.task && in.task->pick_task) figs.push_back(w.path_margins(in));
  }
  if (in.convergence)
    figs.push_back(w.plan_convergence(*in.convergence, in.plan ? in.plan->algorithm : ""));
  if (!in.dir.empty() && fs::exists(fs::path(in.dir) / "pareto.csv"))
    figs.push_back(w.pareto_front((fs::path(in.dir) / "pareto.csv").string()));
  if (in.study) {
    const StudyData& st = *in.study;
    auto any_cell = [&](auto pred) {
      return std::any_of(st.problems.begin(), st.problems.end(), [&](const StudyProblem& p) {
        return std::any_of(p.cells.begin(), p.cells.end(), pred);
      });
    };
    if (any_cell([](const StudyCell& c) { return !c.row.empty(); }))
      figs.push_back(w.study_convergence(st));
    if (any_cell([](const StudyCell& c) { return !c.runs_value.empty(); })) {
      figs.push_back(w.study_boxplot(st));
      std::size_t ranked = 0;
      for (const auto& p : st.problems)
        ranked += std::count_if(p.cells.begin(), p.cells.end(),
                                [](const StudyCell& c) { return !c.runs_value.empty(); }) >= 2;
      if (ranked >= 2) figs.push_back(w.study_ranks(st));
    }
    if (!st.trajectory_runs.empty()) figs.push_back(w.study_trajectory(st));
  }
  if (in.execution || in.baseline_execution) figs.push_back(w.vibration(in));
  if (in.execution && in.optimized && in.task &&
      std::find(in.execution->phase.begin(), in.execution->phase.end(), "stop") !=
          in.execution->phase.end())
    figs.push_back(w.stop_path(in));
  return figs;
}

/// The title and the line saying how the report was made.
void write_title(std::ostream& md, const ReportInput& in, bool is_plan, const std::string& named) {
  md << "# "
     << (is_plan    ? "Trajectory report"
         : in.study ? "Study report"
                    : "Execution report")
     << "\n\n"
     << "Made by `deltactl report "
     << fs::path(named.empty() ? in.dir : named).lexically_normal().string()
     << "` from the files listed at the end; "
     << "the gnuplot scripts and their data are in `gnuplot/` (run `gnuplot gnuplot/NAME.gp` here "
        "to redraw one).\n\n";
}

/// "Request": the task's settings and key points, then the plan's result.
void write_request_section(std::ostream& md, const ReportInput& in) {
  md << "## Request\n\n";
  if (in.task) {
    const TaskInfo& t = *in.task;
    const std::string alg =
        !t.algorithm.empty() ? t.algorithm : (in.plan ? in.plan->algorithm : "");
    md << "| setting | value |\n|---|---|\n";
    if (!alg.empty()) md << "| algorithm | " << upper(alg) << " |\n";
    if (t.population > 0)
      md << "| population × iterations | " << t.population << " × " << t.iterations << " |\n";
    const auto seed = t.seed ? t.seed : (in.plan ? in.plan->seed : std::nullopt);
    if (seed) md << "| seed | " << *seed << " |\n";
    if (!t.objective.empty()) {
      md << "| objective | " << t.objective;
      if (t.objective == "weighted" && t.time_weight && t.jerk_weight)
        md << " (w_t = " << fmt(*t.time_weight) << ", w_j = " << fmt(*t.jerk_weight) << ")";
      if (t.max_duration_s && *t.max_duration_s > 0)
        md << ", T_max = " << fmt(*t.max_duration_s) << " s";
      md << " |\n";
    }
    if (t.limits) {
      const auto& l = *t.limits;
      auto trip = [](const std::array<double, 3>& v) {
        return v[0] == v[1] && v[1] == v[2]
                   ? fmt(v[0], 6)
                   : fmt(v[0], 6) + " / " + fmt(v[1], 6) + " / " + fmt(v[2], 6);
      };
      md << "| joint limits: velocity, acceleration, jerk | " << trip(l.velocity) << " deg/s, "
         << trip(l.acceleration) << " deg/s², " << trip(l.jerk) << " deg/s³ |\n";
    }
    md << "| offset box (half-width x, y, z) | " << fmt(t.offset_box_m[0]) << ", "
       << fmt(t.offset_box_m[1]) << ", " << fmt(t.offset_box_m[2]) << " m |\n\n";
    md << "| key point | x [m] | y [m] | z [m] |"
       << (in.plan && !in.plan->key_points_m.empty() ? " optimized x, y, z [m] |" : "")
       << "\n|---|---|---|---|" << (in.plan && !in.plan->key_points_m.empty() ? "---|" : "")
       << "\n";
    for (std::size_t i = 0; i < t.key_points_m.size(); ++i) {
      const auto& p = t.key_points_m[i];
      md << "| p" << i + 1 << " | " << fmt(p[0]) << " | " << fmt(p[1]) << " | " << fmt(p[2])
         << " |";
      if (in.plan && !in.plan->key_points_m.empty()) {
        if (i < in.plan->key_points_m.size()) {
          const auto& o = in.plan->key_points_m[i];
          md << " " << fmt(o[0]) << ", " << fmt(o[1]) << ", " << fmt(o[2]) << " |";
        } else {
          md << " – |";
        }
      }
      md << "\n";
    }
    md << "\n";
  }
  if (in.plan) {
    const PlanInfo& p = *in.plan;
    md << "Result: status **" << p.status << "**";
    if (p.feasible)
      md << ", " << (*p.feasible ? "feasible under the dense verification" : "**not feasible**");
    if (p.objective_value) md << ", objective f = " << fmt(*p.objective_value, 6);
    if (p.evaluations) md << ", " << *p.evaluations << " evaluations";
    if (p.wall_time_ms) md << ", " << fmt(*p.wall_time_ms) << " ms";
    md << ".";
    if (p.cycle_time_s && p.picks_per_min)
      md << " Full cycle (pick -> place -> pick with the dwells, the return being the motion "
            "reversed in time): **"
         << fmt(*p.cycle_time_s, 5) << " s, " << fmt(*p.picks_per_min, 5) << " picks/min**.";
    if (!p.message.empty()) md << " " << p.message;
    md << "\n\n";
    if (!p.time_intervals_s.empty()) {
      md << "Time intervals h_i [s]:";
      for (double h : p.time_intervals_s) md << " " << fmt(h, 5);
      md << "\n\n";
    }
  }
}

/// "Baseline against optimized": the comparison table of the trajectories and executions.
void write_comparison_section(std::ostream& md, const ReportInput& in, bool is_plan) {
  std::optional<TrajectorySummary> so, sb;
  if (in.optimized) so = summarize(*in.optimized);
  if (in.baseline) sb = summarize(*in.baseline);
  const PlanFigures none;
  const PlanFigures& po = in.plan ? in.plan->optimized : none;
  const PlanFigures& pb = in.plan && in.plan->baseline ? *in.plan->baseline : none;
  auto s_opt = [](const std::optional<TrajectorySummary>& s, double TrajectorySummary::*m) {
    return s ? std::optional<double>((*s).*m) : std::nullopt;
  };
  struct Row {
    std::string name;
    Cell base, opt;
    int digits;
    std::string limit = {};  ///< the limit the row is held to, "" if none
  };
  std::vector<Row> rows = {
      {"duration κ1 [s]", pick(pb.duration_s, s_opt(sb, &TrajectorySummary::duration_s)),
       pick(po.duration_s, s_opt(so, &TrajectorySummary::duration_s)), 5},
      {"κ2 = Σ RMS jerk [deg/s³]",
       pick(pb.jerk_rms_sum_deg_s3, s_opt(sb, &TrajectorySummary::jerk_rms_sum_deg_s3)),
       pick(po.jerk_rms_sum_deg_s3, s_opt(so, &TrajectorySummary::jerk_rms_sum_deg_s3)), 5},
      {"peak velocity [deg/s]",
       pick(pb.max_velocity_deg_s, s_opt(sb, &TrajectorySummary::peak_velocity_deg_s)),
       pick(po.max_velocity_deg_s, s_opt(so, &TrajectorySummary::peak_velocity_deg_s)), 5},
      {"peak acceleration [deg/s²]",
       pick(pb.max_acceleration_deg_s2, s_opt(sb, &TrajectorySummary::peak_acceleration_deg_s2)),
       pick(po.max_acceleration_deg_s2, s_opt(so, &TrajectorySummary::peak_acceleration_deg_s2)),
       5},
      {"peak jerk [deg/s³]",
       pick(pb.max_jerk_deg_s3, s_opt(sb, &TrajectorySummary::peak_jerk_deg_s3)),
       pick(po.max_jerk_deg_s3, s_opt(so, &TrajectorySummary::peak_jerk_deg_s3)), 5},
  };
  if (!is_plan) rows.clear();
  if (const auto limits = limits_of(in); limits && is_plan) {
    auto text = [](const std::array<double, 3>& v) {
      return v[0] == v[1] && v[1] == v[2]
                 ? fmt(v[0], 6)
                 : fmt(v[0], 6) + " / " + fmt(v[1], 6) + " / " + fmt(v[2], 6);
    };
    rows[2].limit = text(limits->velocity);
    rows[3].limit = text(limits->acceleration);
    rows[4].limit = text(limits->jerk);
  }
  std::optional<ExecutionSummary> eo, eb;
  if (in.execution) eo = summarize(*in.execution);
  if (in.baseline_execution) eb = summarize(*in.baseline_execution);
  auto e_opt = [](const std::optional<ExecutionSummary>& s, double ExecutionSummary::*m) {
    return s ? Cell{std::optional<double>((*s).*m), false} : Cell{};
  };
  if (eo || eb) {
    rows.push_back({"residual vibration, peak [m/s²]",
                    e_opt(eb, &ExecutionSummary::residual_peak_m_s2),
                    e_opt(eo, &ExecutionSummary::residual_peak_m_s2), 4});
    rows.push_back({"residual vibration, RMS [m/s²]",
                    e_opt(eb, &ExecutionSummary::residual_rms_m_s2),
                    e_opt(eo, &ExecutionSummary::residual_rms_m_s2), 4});
    rows.push_back({"vibration during the motion, peak [m/s²]",
                    e_opt(eb, &ExecutionSummary::motion_peak_m_s2),
                    e_opt(eo, &ExecutionSummary::motion_peak_m_s2), 4});
    rows.push_back({"peak tracking error [deg]",
                    e_opt(eb, &ExecutionSummary::peak_tracking_error_deg),
                    e_opt(eo, &ExecutionSummary::peak_tracking_error_deg), 4});
  }
  const bool any_samples = std::any_of(rows.begin(), rows.end(), [](const Row& r) {
    return r.base.from_samples || r.opt.from_samples;
  });
  md << "## Baseline against optimized\n\n"
     << "| quantity | baseline | " << (is_plan ? optimized_label(in) : "optimized")
     << " | change | limit |\n|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    md << "| " << r.name << " | " << show(r.base, r.digits) << " | " << show(r.opt, r.digits)
       << " | " << (r.base.value && r.opt.value ? change(*r.base.value, *r.opt.value) : "") << " | "
       << r.limit << " |\n";
  }
  md << "\n";
  if (any_samples)
    md << "† computed here from the CSV samples (κ2 by the trapezoid rule), where plan.json "
          "gives no value. ";
  if (eo || eb)
    md << "Residual vibration: the 3-D norm of the platform's vibration acceleration from the "
          "end of the motion "
          "(the rows whose `phase` is `residual`; for other writers, from the first change of "
          "`phase`) to the end of the record.";
  md << "\nThe baseline is this project's own (key points as given, chord-length intervals "
        "scaled to the "
        "shortest feasible uniform time), not the paper's 0.28 s motion.\n\n";
}

/// "Study": the median best objectives, then the trajectory problem's table.
void write_study_section(std::ostream& md, const StudyData& st) {
  // The median best objective of each (problem, contender), the best of a problem in bold;
  // problems as rows unless the study has fewer problems than contenders.
  struct Entry {
    std::string text;
  };
  std::vector<std::vector<Entry>> grid(st.problems.size(),
                                       std::vector<Entry>(st.contenders.size()));
  for (std::size_t pi = 0; pi < st.problems.size(); ++pi) {
    std::vector<std::optional<double>> med;
    double best = INFINITY;
    for (const auto& c : st.contenders) {
      const StudyCell* cell = st.cell(st.problems[pi].name, c);
      if (!cell || cell->runs_value.empty()) {
        med.emplace_back();
        continue;
      }
      Series v = cell->runs_value;
      std::sort(v.begin(), v.end());
      const std::size_t m = v.size() / 2;
      med.emplace_back(v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]));
      best = std::min(best, *med.back());
    }
    for (std::size_t k = 0; k < med.size(); ++k) {
      if (!med[k]) {
        grid[pi][k].text = "–";
        continue;
      }
      const StudyCell* cell = st.cell(st.problems[pi].name, st.contenders[k]);
      const std::string v = fmt(*med[k], 5);
      grid[pi][k].text = *med[k] == best ? "**" + v + "**" : v;
      if (cell && cell->feasible_runs < static_cast<int>(cell->runs_value.size()))
        grid[pi][k].text += " (" + std::to_string(cell->feasible_runs) + "/" +
                            std::to_string(cell->runs_value.size()) + " feasible)";
    }
  }
  md << "## Study: median best objective over runs (lower is better; best in bold)\n\n";
  if (st.problems.size() >= st.contenders.size()) {
    md << "| problem |";
    for (const auto& c : st.contenders) md << " " << upper(c) << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < st.contenders.size(); ++k) md << "---|";
    md << "\n";
    for (std::size_t pi = 0; pi < st.problems.size(); ++pi) {
      md << "| " << st.problems[pi].name << " |";
      for (const auto& e : grid[pi]) md << " " << e.text << " |";
      md << "\n";
    }
  } else {
    md << "| algorithm |";
    for (const auto& p : st.problems) md << " " << p.name << " |";
    md << "\n|---|";
    for (std::size_t pi = 0; pi < st.problems.size(); ++pi) md << "---|";
    md << "\n";
    for (std::size_t k = 0; k < st.contenders.size(); ++k) {
      md << "| " << upper(st.contenders[k]) << " |";
      for (std::size_t pi = 0; pi < st.problems.size(); ++pi) md << " " << grid[pi][k].text << " |";
      md << "\n";
    }
  }
  if (!st.trajectory_runs.empty()) {
    md << "\n### Trajectory problem: duration and jerk before and after (the paper's Tables 7 "
          "and 8)\n\n"
       << "Baseline: κ1 = " << fmt(st.baseline_kappa1_s, 5)
       << " s, κ2 = " << fmt(st.baseline_kappa2_deg_s3, 5) << " deg/s³.\n\n"
       << "| algorithm | runs | pass dense check | median κ1 [s] | κ1 change | median κ2 "
          "[deg/s³] | "
          "κ2 change |\n|---|---|---|---|---|---|---|\n";
    auto median = [](Series v) {
      std::sort(v.begin(), v.end());
      const std::size_t m = v.size() / 2;
      return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    };
    for (const auto& c : st.contenders) {
      Series k1, k2;
      int dense = 0;
      for (const auto& r : st.trajectory_runs)
        if (r.contender == c) {
          k1.push_back(r.kappa1_s);
          k2.push_back(r.kappa2_deg_s3);
          dense += r.feasible_dense ? 1 : 0;
        }
      if (k1.empty()) continue;
      const double m1 = median(k1), m2 = median(k2);
      md << "| " << upper(c) << " | " << k1.size() << " | " << dense << " | " << fmt(m1, 5) << " | "
         << change(st.baseline_kappa1_s, m1) << " | " << fmt(m2, 5) << " | "
         << change(st.baseline_kappa2_deg_s3, m2) << " |\n";
    }
  }
  md << "\nThe study's own tables (mean, std, Wilcoxon p, Friedman ranks) are in its `report.md` "
        "and "
        "`summary.csv`.\n\n";
}

/// "Figures" and "Sources".
void write_figures_and_sources(std::ostream& md, const ReportInput& in, const ReportResult& res,
                               const std::string& drawn_in) {
  md << "## Figures\n\n";
  for (const Figure& f : res.figures)
    md << "### " << f.title << "\n\n![" << f.title << "](" << f.file << ")\n\n"
       << f.caption << "\n\n";

  md << "## Sources\n\n";
  // Relative to the folder the report is drawn in (beside the final one, so the same path; when
  // the report is drawn inside a plan's own staging folder, its sources are there too).
  auto src = [&](const std::string& p) { md << "- `" << relative(drawn_in, p) << "`\n"; };
  if (in.task) src(in.task->path);
  if (in.plan) src(in.plan->path);
  if (in.optimized) src(in.optimized->path);
  if (in.baseline) src(in.baseline->path);
  if (in.convergence) src(in.convergence->path);
  if (in.execution) src(in.execution->path);
  if (in.baseline_execution) src(in.baseline_execution->path);
  if (in.study && !in.study->runs_path.empty()) src(in.study->runs_path);
  if (in.study && !in.study->curves_path.empty()) src(in.study->curves_path);
  if (in.study && !in.study->trajectory_path.empty()) src(in.study->trajectory_path);
}

}  // namespace

ReportResult write_report(const ReportInput& in, const ReportOptions& options) {
  ReportResult res;
  res.out_dir = fs::absolute(options.out_dir.empty() ? (fs::path(in.dir) / "report").string()
                                                     : options.out_dir)
                    .lexically_normal()
                    .string();
  const Gnuplot gp = Gnuplot::find(options.gnuplot);  // before anything is written
  // The whole report folder is drawn in a staging folder beside it and swapped in at the end: a
  // failure leaves the older report as it was, and no figure of it survives the new one.
  planning::OutputFolder folder(res.out_dir, planning::FolderKind::report,
                                options.out_dir.empty() ? "report folder" : "--out");
  const FigureWriter w(gp, folder.staging(), options.figures);
  res.figures = make_figures(in, w);

  std::ostringstream md;
  md.imbue(std::locale::classic());
  const bool is_plan = in.optimized || in.baseline;
  write_title(md, in, is_plan, options.named_dir);
  if (in.task || in.plan) write_request_section(md, in);
  if (is_plan || in.execution || in.baseline_execution) write_comparison_section(md, in, is_plan);
  if (in.study) write_study_section(md, *in.study);
  write_figures_and_sources(md, in, res, folder.staging());

  res.report_path = (fs::path(res.out_dir) / "report.md").string();
  folder.write("report.md", md.str());
  folder.commit();
  return res;
}

}  // namespace delta::report
