#pragma once
// The book-keeping of `deltactl pick-stream` without DDS: what became of every object the belt
// reported, the stream's figures (picks per minute, planning latency, tracking error) and the
// report (CSV, timeline and tracking-error figures). docs/executor.md, "Pick streams".

#include <cstdint>
#include <string>
#include <vector>

namespace delta::deltactl::stream {

/// What became of one object. Every object the belt reported ends in exactly one of these.
enum class Outcome {
  picked,    ///< planned, executed, the pick window tracked
  missed,    ///< no pick could reach it: it left the reach before the robot was free (the
             ///< planner found no intercept, or the stream was above the cell's capacity)
  too_late,  ///< a plan came, but after the moment it had to be handed to the executor
  failed,    ///< planned in time, but the execution was refused, stopped or failed
};
const char* to_string(Outcome o);

/// One object of the stream.
struct PickRecord {
  std::uint64_t object_id = 0;
  double seen_s = 0;  ///< when the belt reported it, from the stream's start [s]
  Outcome outcome = Outcome::missed;
  std::string reason;          ///< why it was missed, too late or failed ("" when picked)
  double latency_ms = -1;      ///< plan request -> reply [ms]; < 0: not planned
  double planner_ms = -1;      ///< the planner's own time for the pick (in the reply) [ms]
  bool warm_started = false;   ///< the planner started from an earlier answer of the stream
  double start_s = 0;          ///< the pick's motion start, from the stream's start [s]
  double touch_s = 0;          ///< the touch [s]
  double depart_s = 0;         ///< the end of the dwell: the lift starts [s]
  double end_s = 0;            ///< the place, at rest [s]
  long tracking_samples = 0;   ///< measured samples in the pick window
  double tracking_p50_m = -1;  ///< the window's median |tool - object| [m]; < 0: none
  double tracking_max_m = -1;  ///< its maximum [m]
};

/// The figures of a stream.
struct Summary {
  double duration_s = 0;  ///< from the stream's start to the last place (or its end) [s]
  long objects = 0, picked = 0, missed = 0, too_late = 0, failed = 0;
  double picks_per_min = 0;  ///< picked / duration
  long planned = 0;          ///< objects with a planning latency
  double latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;
  long replanned = 0;  ///< warm-started plans (the stream's replanning; the first pick is cold)
  double replan_p50_ms = 0, replan_p99_ms = 0, replan_max_ms = 0;  ///< their latency
  double planner_p50_ms = 0, planner_p99_ms = 0;  ///< the planner's own time, every plan
  long tracked = 0;           ///< picks with tracking samples
  double tracking_p50_m = 0;  ///< the median of the picks' medians [m]
  double tracking_max_m = 0;  ///< the largest error of any pick [m]
};

/// Nearest-rank percentile (p in [0, 100]) of `values`; 0 for none.
double percentile(std::vector<double> values, double p);

/// The figures of `records` over `duration_s`.
Summary summarize(const std::vector<PickRecord>& records, double duration_s);

/// The figures as the lines deltactl prints.
std::string summary_text(const Summary& s);
/// The figures as one JSON object (no trailing newline).
std::string summary_json(const Summary& s);

/// picks.csv: one row per object.
void write_csv(const std::string& path, const std::vector<PickRecord>& records);

/// Writes picks.csv and stream.json into `dir`, and into dir/report/ the timeline
/// (pick_timeline.png: each pick's approach, dwell and lift against the belt's objects), the
/// tracking error (pick_tracking.png: each pick's median and largest error against the target)
/// and report.md. The folder is replaced whole (planning::OutputFolder). Throws
/// report::GnuplotError or planning::IoError.
void write_report(const std::string& dir, const std::vector<PickRecord>& records, const Summary& s,
                  double belt_speed_m_s);

}  // namespace delta::deltactl::stream
