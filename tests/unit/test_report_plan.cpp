// delta::report on the real thing: a small plan of the paper's task by the planner
// (planning::plan + write_plan_dir), both trajectories run on the simulated robot (common/sim),
// then the report. Checks the files' contracts and that the report's numbers are the planner's.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "planning/config.hpp"
#include "planning/plan_io.hpp"
#include "planning/planner.hpp"
#include "report/inputs.hpp"
#include "report/report.hpp"
#include "sim/execution.hpp"
#include "study/study.hpp"
#include "study/writers.hpp"

namespace fs = std::filesystem;
using namespace delta;

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

planning::TaskConfig paper_task() {
  planning::TaskConfig cfg;  // default geometry (docs/design.md §3)
  cfg.key_points = {{-0.02, 0.30, -1.25},  {-0.02, 0.30, -1.20},
                    {-0.02, 0.12, -1.15},  {-0.02, -0.12, -1.15},
                    {-0.02, -0.30, -1.20}, {-0.02, -0.30, -1.25}};  // Table 5
  cfg.limits.velocity_rad_s = Vec3::Constant(deg2rad(600));         // Table 6
  cfg.limits.acceleration_rad_s2 = Vec3::Constant(deg2rad(2000));
  cfg.limits.jerk_rad_s3 = Vec3::Constant(deg2rad(15000));
  cfg.optimizer.algorithm = "iboa";
  cfg.optimizer.population = 12;  // small: this checks the files, not the optimizer
  cfg.optimizer.iterations = 6;
  cfg.optimizer.seed = 3;
  planning::validate(cfg);
  return cfg;
}

sim::OfflineResult execute(const planning::TaskConfig& cfg, const std::vector<Vec3>& key_points,
                           const std::vector<double>& intervals, const fs::path& csv) {
  sim::ExecutionPlan p;
  p.geometry = cfg.geometry;
  p.key_points_m = key_points;
  p.intervals_s = intervals;
  p.limits = cfg.limits;
  const sim::CheckedPlan checked = sim::check_plan(p);
  EXPECT_TRUE(checked.ok()) << checked.message;
  sim::OfflineResult r =
      sim::simulate_execution(checked, sim::ExecutionOptions{}, sim::SimParams{});
  sim::write_execution_csv(csv.string(), r.rows);
  return r;
}

}  // namespace

TEST(ReportContract, ColumnsAreThoseThePlannerAndExecutorWrite) {
  EXPECT_EQ(join(report::trajectory_columns()), planning::kTrajectoryCsvHeader);
  EXPECT_EQ(join(report::convergence_columns()), planning::kConvergenceCsvHeader);
  EXPECT_EQ(join(report::execution_columns()), sim::kExecutionCsvHeader);
}

TEST(ReportOfRealPlan, NumbersAreThePlannersAndFiguresAreDrawn) {
  const fs::path dir = fs::temp_directory_path() /
                       ("delta_report_plan_test_" + std::to_string(::getpid())) / "paper";
  fs::remove_all(dir);
  const planning::TaskConfig cfg = paper_task();
  planning::PlanOptions opt;
  opt.algorithm.population = cfg.optimizer.population;
  const planning::PlanResult plan = planning::plan(cfg, opt);
  ASSERT_EQ(std::string(to_string(plan.status)), "ok") << plan.message;
  ASSERT_TRUE(plan.feasible);
  planning::write_plan_dir(dir.string(), plan, cfg);
  const sim::OfflineResult run =
      execute(cfg, plan.key_points_m, plan.intervals_s, dir / "execution.csv");
  const sim::OfflineResult base =
      execute(cfg, cfg.key_points, plan.baseline.intervals_s, dir / "baseline_execution.csv");

  const report::ReportInput in = report::load_input(dir.string());
  ASSERT_TRUE(in.task && in.plan && in.optimized && in.baseline && in.convergence && in.execution &&
              in.baseline_execution);
  // The report's reading of the files is the planner's result.
  EXPECT_EQ(in.plan->algorithm, "iboa");
  EXPECT_EQ(in.task->key_points_m.size(), 6u);
  ASSERT_TRUE(in.task->limits);
  EXPECT_NEAR(in.task->limits->jerk[2], 15000, 1e-9);
  EXPECT_NEAR(in.task->offset_box_m[1], 0.05, 1e-15);
  ASSERT_EQ(in.plan->key_points_m.size(), 6u);
  for (int i = 0; i < 6; ++i)
    for (int a = 0; a < 3; ++a)
      EXPECT_DOUBLE_EQ(in.plan->key_points_m[i][a], plan.key_points_m[i][a]);
  EXPECT_DOUBLE_EQ(*in.plan->optimized.duration_s, plan.metrics.duration_s);
  EXPECT_DOUBLE_EQ(*in.plan->baseline->jerk_rms_sum_deg_s3,
                   rad2deg(plan.baseline.metrics.jerk_rms_sum));
  EXPECT_EQ(in.convergence->iteration.size(), plan.log.size());

  // A second way of computing the figures: from the 1 ms samples against the dense verification.
  const report::TrajectorySummary so = report::summarize(*in.optimized);
  EXPECT_NEAR(so.duration_s, plan.metrics.duration_s, 1e-3);  // the samples end at the last ms
  EXPECT_NEAR(so.jerk_rms_sum_deg_s3, rad2deg(plan.metrics.jerk_rms_sum),
              0.01 * rad2deg(plan.metrics.jerk_rms_sum));
  EXPECT_NEAR(so.peak_velocity_deg_s, rad2deg(plan.metrics.peak_velocity.maxCoeff()),
              0.005 * rad2deg(plan.metrics.peak_velocity.maxCoeff()));
  EXPECT_NEAR(so.peak_jerk_deg_s3, rad2deg(plan.metrics.peak_jerk.maxCoeff()),
              0.02 * rad2deg(plan.metrics.peak_jerk.maxCoeff()));
  EXPECT_LE(so.peak_jerk_deg_s3, 15000 * (1 + 1e-9));
  // Residual vibration as the executor measured it.
  const report::ExecutionSummary eo = report::summarize(*in.execution);
  const report::ExecutionSummary eb = report::summarize(*in.baseline_execution);
  EXPECT_NEAR(eo.residual_peak_m_s2, run.metrics.residual_peak_m_s2,
              1e-9 + 1e-6 * run.metrics.residual_peak_m_s2);
  EXPECT_NEAR(eb.residual_peak_m_s2, base.metrics.residual_peak_m_s2,
              1e-9 + 1e-6 * base.metrics.residual_peak_m_s2);
  EXPECT_NEAR(eo.residual_rms_m_s2, run.metrics.residual_rms_m_s2,
              1e-9 + 1e-3 * run.metrics.residual_rms_m_s2);
  EXPECT_GT(eo.residual_peak_m_s2, 0);

  report::ReportOptions ro;
  const report::ReportResult r = report::write_report(in, ro);
  EXPECT_EQ(r.figures.size(), 8u);
  for (const auto& f : r.figures) {
    const fs::path png = fs::path(r.out_dir) / f.file;
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 20000u) << png;
    EXPECT_EQ(read(png).compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)), 0) << png;
  }
  const std::string md = read(r.report_path);
  EXPECT_NE(md.find("| algorithm | IBOA |"), std::string::npos) << md;
  EXPECT_NE(md.find("residual vibration, peak"), std::string::npos) << md;
  EXPECT_EQ(md.find("†"), std::string::npos) << "every table value should come from plan.json\n"
                                             << md;
  if (!::testing::Test::HasFailure()) fs::remove_all(dir.parent_path());
}

TEST(ReportOfRealStudy, EveryContenderAndProblemOfTheStudyIsDrawn) {
  const fs::path dir = fs::temp_directory_path() /
                       ("delta_report_study_test_" + std::to_string(::getpid())) / "study";
  fs::remove_all(dir);
  study::Settings st;
  st.runs = 4;
  st.population = 10;
  st.iterations = 15;
  const study::Result res = study::run_study(study::benchmark_cases({"F1", "F9", "F10"}),
                                             study::parse_contenders("all"), st);
  study::write_all(dir.string(), res, "test study", "");

  const auto data = report::load_study(dir.string());
  ASSERT_TRUE(data);
  EXPECT_EQ(data->contenders, res.contenders);
  ASSERT_EQ(data->problems.size(), 3u);
  for (const auto& p : data->problems)
    for (const auto& c : res.contenders) {
      const report::StudyCell* cell = data->cell(p.name, c);
      ASSERT_TRUE(cell) << p.name << "/" << c;
      EXPECT_EQ(cell->runs_value.size(), 4u);
      EXPECT_DOUBLE_EQ(cell->median_best.back(), res.cell(p.name, c).median) << p.name << "/" << c;
    }
  const report::ReportResult r = report::write_report(dir.string());
  ASSERT_EQ(r.figures.size(), 3u);
  for (const auto& f : r.figures)
    EXPECT_GT(fs::file_size(fs::path(r.out_dir) / f.file), 20000u) << f.file;
  const std::string md = read(r.report_path);
  EXPECT_NE(md.find("| algorithm | F1 | F9 | F10 |"), std::string::npos) << md;
  for (const char* c : {"| IBOA |", "| BOA |", "| HPSOBOA |", "| WOA |", "| GA |", "| PSO |"})
    EXPECT_NE(md.find(c), std::string::npos) << c << "\n" << md;
  if (!::testing::Test::HasFailure()) fs::remove_all(dir.parent_path());
}

TEST(ReportOfRealPlan, StopFigureShowsThePathAgainstTheBrakingTrajectory) {
  const fs::path dir = fs::temp_directory_path() /
                       ("delta_report_stop_test_" + std::to_string(::getpid())) / "paper";
  fs::remove_all(dir);
  planning::TaskConfig cfg = paper_task();
  cfg.optimizer.population = 10;  // a short search: the figure is about the execution
  cfg.optimizer.iterations = 5;
  const planning::PlanResult plan = planning::plan(cfg, planning::PlanOptions{});
  ASSERT_EQ(std::string(to_string(plan.status)), "ok") << plan.message;
  planning::write_plan_dir(dir.string(), plan, cfg);
  // The plan on the simulated robot, stopped at t = 1.2 s.
  sim::ExecutionPlan p;
  p.geometry = cfg.geometry;
  p.key_points_m = plan.key_points_m;
  p.intervals_s = plan.intervals_s;
  p.limits = cfg.limits;
  const sim::CheckedPlan checked = sim::check_plan(p);
  ASSERT_TRUE(checked.ok()) << checked.message;
  JointJet j0;
  joint_jet(cfg.geometry, checked.curve.evaluate(0.0), j0);
  sim::SimRobot robot(cfg.geometry, sim::SimParams{}, j0.q);
  sim::Execution ex(checked, sim::ExecutionOptions{}, j0.q);
  for (;;) {
    const sim::Setpoint sp = ex.next();
    if (sp.phase == sim::Phase::done) break;
    if (sp.phase == sim::Phase::motion && sp.motion_t_s >= 1.2) ex.request_stop();
    robot.advance({sp.joints.q, sp.joints.qd, sp.joints.qdd}, 1e-3);
    ex.on_state({sp.seq, robot.state().q, robot.state().vib_acc});
  }
  ex.finish();
  ASSERT_TRUE(ex.metrics().stop_on_path);
  sim::write_execution_csv((dir / "execution.csv").string(), ex.rows());

  const report::ReportResult r = report::write_report(dir.string(), report::ReportOptions{});
  const auto f = std::find_if(r.figures.begin(), r.figures.end(),
                              [](const report::Figure& x) { return x.file == "stop_path.png"; });
  ASSERT_NE(f, r.figures.end());
  const fs::path png = fs::path(r.out_dir) / f->file;
  ASSERT_TRUE(fs::exists(png)) << png;
  EXPECT_GT(fs::file_size(png), 10000u) << png;
  const std::string md = read(r.report_path);
  EXPECT_NE(md.find("Path-preserving stop"), std::string::npos) << md;
  std::cout << f->caption << "\n";
  if (!::testing::Test::HasFailure()) fs::remove_all(dir.parent_path());
}
