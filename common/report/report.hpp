#pragma once
// `deltactl report DIR`: reads what a plan, study or execution wrote in DIR, renders the paper's
// figures with gnuplot and writes a one-page report.md beside them.

#include <optional>
#include <string>
#include <vector>

#include "report/figures.hpp"
#include "report/inputs.hpp"

namespace delta::report {

/// Figures of a sampled trajectory, computed from its samples (degrees: a report's edge).
struct TrajectorySummary {
  double duration_s = 0;  ///< last minus first sample time [s]
  double jerk_rms_sum_deg_s3 =
      0;  ///< kappa_2 = sum_j sqrt(1/T int q'''_j^2 dt), trapezoid [deg/s^3]
  double peak_velocity_deg_s = 0;       ///< max over joints and samples of |q'| [deg/s]
  double peak_acceleration_deg_s2 = 0;  ///< max |q''| [deg/s^2]
  double peak_jerk_deg_s3 = 0;          ///< max |q'''| [deg/s^3]
};
TrajectorySummary summarize(const TrajectoryData& d);

/// Figures of an execution.
struct ExecutionSummary {
  double motion_end_s = 0;             ///< time of the first settling row [s] (end if none)
  double settle_window_s = 0;          ///< length of the settling window [s] (0 = none)
  double residual_peak_m_s2 = 0;       ///< max |vibration| (3-D norm) after the motion [m/s^2]
  double residual_rms_m_s2 = 0;        ///< RMS of |vibration| after the motion [m/s^2]
  double motion_peak_m_s2 = 0;         ///< max |vibration| during the motion [m/s^2]
  double peak_tracking_error_deg = 0;  ///< max over joints and rows of |err| [deg]
};
ExecutionSummary summarize(const ExecutionData& e);

/// Where and how to write the report.
struct ReportOptions {
  std::string out_dir;  ///< "" = <in_dir>/report
  FigureOptions figures;
  std::string gnuplot;  ///< gnuplot executable; "" = $DELTA_GNUPLOT or "gnuplot" on PATH
  /// The folder report.md names as its input; "" = the input folder (plan --report draws the
  /// report in the new plan folder's staging folder, before the plan folder is swapped in).
  std::string named_dir;
};

/// What was written.
struct ReportResult {
  std::string out_dir;          ///< absolute
  std::string report_path;      ///< <out_dir>/report.md
  std::vector<Figure> figures;  ///< in the order of the report
};

/// Reads in_dir (load_input), checks gnuplot, renders every figure the files allow and writes
/// report.md. Throws DataError for missing/malformed input, GnuplotError when gnuplot is missing
/// or fails, std::invalid_argument for bad options.
ReportResult write_report(const std::string& in_dir, const ReportOptions& options = {});
/// The same from input already read.
ReportResult write_report(const ReportInput& input, const ReportOptions& options);

}  // namespace delta::report
