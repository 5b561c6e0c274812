#pragma once
// The paper's figures for one plan, study or execution, each a gnuplot script and data file
// written under <out>/gnuplot/ and rendered to <out>/<name>.png. Degrees at this edge.

#include <string>
#include <vector>

#include "report/gnuplot.hpp"
#include "report/inputs.hpp"

namespace delta::report {

/// Size of the pictures.
struct FigureOptions {
  int width_px = 1000;  ///< PNG width [px], 320..4000
  int height_px = 600;  ///< PNG height [px], 240..4000 (two-panel figures are 4/3 as tall)
};

/// One rendered figure.
struct Figure {
  std::string file;     ///< PNG file name, relative to the output directory
  std::string title;    ///< short title for the report
  std::string caption;  ///< what it shows, and which figure of the paper it corresponds to
  int width_px = 0;     ///< PNG width [px]
  int height_px = 0;    ///< PNG height [px]
};

/// Which derivative of the joint angle a joint figure shows.
enum class JointOrder { angle, velocity, acceleration, jerk };

/// "optimized (IBOA)" etc.: how the figures and tables name the plan's answer.
std::string optimized_label(const ReportInput& in);

/// Text for a gnuplot enhanced-text string, its markup characters (_ ^ @ & ~ { } \\) escaped.
std::string enhanced_text(const std::string& text);

/// Writes and renders figures into one output directory.
class FigureWriter {
 public:
  /// Creates <out_dir>/gnuplot/. Throws std::invalid_argument on a bad size.
  FigureWriter(Gnuplot gnuplot, std::string out_dir, FigureOptions options = {});

  /// Joint angle/velocity/acceleration/jerk against time, optimized solid and baseline dashed,
  /// the limits drawn (Figs. 7 and 9). Needs in.optimized or in.baseline.
  Figure joints(const ReportInput& in, JointOrder order) const;
  /// The Cartesian path in 3-D with key points and offset boxes (Figs. 10a, 11a).
  Figure path_3d(const ReportInput& in) const;
  /// The path in the YOZ plane with key points and offset boxes (Figs. 10b, 11b).
  Figure path_yoz(const ReportInput& in) const;
  /// Pick requests: each path constraint's margin against time (optimized solid, baseline
  /// dashed; lengths in mm, passive angles in deg). Needs in.task->pick_task.
  Figure path_margins(const ReportInput& in) const;
  /// The plan's own convergence: best objective and feasible share per iteration.
  Figure plan_convergence(const ConvergenceData& c, const std::string& algorithm) const;
  /// Convergence of every algorithm of a study, one panel per problem (Fig. 8).
  Figure study_convergence(const StudyData& s) const;
  /// Box plots of each run's best objective per algorithm, one panel per problem (Fig. 6).
  Figure study_boxplot(const StudyData& s) const;
  /// Trajectory study: kappa_1 against kappa_2 of every run per algorithm, and the baseline.
  Figure study_trajectory(const StudyData& s) const;
  /// The time-jerk Pareto front of `deltactl plan --pareto N` (pareto.csv: point, duration_s,
  /// kappa2_deg_s3, objective, chosen, ...), the chosen plan marked. Throws on a malformed file.
  Figure pareto_front(const std::string& pareto_csv) const;
  /// A pick stream's timeline (picks.csv of `deltactl pick-stream --report`): each object's
  /// sighting, and each pick's approach, dwell on the object and lift, against time; missed and
  /// late objects marked. Throws report::DataError on a malformed file.
  Figure pick_timeline(const std::string& picks_csv) const;
  /// A pick stream's tracking error: each pick's median and largest |tool - object| during its
  /// pick window [mm], against `target_m` drawn as a line.
  Figure pick_tracking(const std::string& picks_csv, double target_m) const;
  /// Box plot of each algorithm's rank over the problems (needs two problems or more).
  Figure study_ranks(const StudyData& s) const;
  /// Platform vibration against time, baseline above optimized (Figs. 14 and 15).
  Figure vibration(const ReportInput& in) const;
  /// The path-preserving stop: the planned path against the braking trajectory (FK of the
  /// commanded and measured joints of execution.csv's stop rows), in the YOZ plane.
  Figure stop_path(const ReportInput& in) const;

 private:
  Figure render(const std::string& name, const std::string& title, const std::string& caption,
                const std::string& body, int height_px, int width_px = 0) const;
  std::string data_path(const std::string& name) const;  ///< absolute path of gnuplot/<name>

  Gnuplot gnuplot_;
  std::string out_dir_;
  FigureOptions options_;
};

}  // namespace delta::report
