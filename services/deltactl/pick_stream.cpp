#include "pick_stream.hpp"

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>

#include "planning/json.hpp"
#include "planning/safe_files.hpp"
#include "report/figures.hpp"
#include "report/gnuplot.hpp"

namespace delta::deltactl::stream {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::picked:
      return "picked";
    case Outcome::missed:
      return "missed";
    case Outcome::too_late:
      return "too_late";
    case Outcome::failed:
      return "failed";
  }
  return "?";
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const std::size_t i = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return values[std::min(i, values.size() - 1)];
}

Summary summarize(const std::vector<PickRecord>& records, double duration_s) {
  Summary s;
  s.duration_s = duration_s;
  s.objects = static_cast<long>(records.size());
  std::vector<double> latency, replan, planner, p50s;
  for (const PickRecord& r : records) {
    s.picked += r.outcome == Outcome::picked;
    s.missed += r.outcome == Outcome::missed;
    s.too_late += r.outcome == Outcome::too_late;
    s.failed += r.outcome == Outcome::failed;
    if (r.latency_ms >= 0) latency.push_back(r.latency_ms);
    if (r.latency_ms >= 0 && r.warm_started) replan.push_back(r.latency_ms);
    if (r.planner_ms >= 0) planner.push_back(r.planner_ms);
    if (r.tracking_samples > 0) {
      p50s.push_back(r.tracking_p50_m);
      s.tracking_max_m = std::max(s.tracking_max_m, r.tracking_max_m);
    }
  }
  s.picks_per_min = duration_s > 0 ? 60.0 * static_cast<double>(s.picked) / duration_s : 0;
  s.planned = static_cast<long>(latency.size());
  s.latency_p50_ms = percentile(latency, 50);
  s.latency_p99_ms = percentile(latency, 99);
  s.latency_max_ms = percentile(latency, 100);
  s.replanned = static_cast<long>(replan.size());
  s.replan_p50_ms = percentile(replan, 50);
  s.replan_p99_ms = percentile(replan, 99);
  s.replan_max_ms = percentile(replan, 100);
  s.planner_p50_ms = percentile(planner, 50);
  s.planner_p99_ms = percentile(planner, 99);
  s.tracked = static_cast<long>(p50s.size());
  s.tracking_p50_m = percentile(p50s, 50);
  return s;
}

std::string summary_text(const Summary& s) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << std::fixed << std::setprecision(1) << "picks/min: " << s.picks_per_min << " over "
     << s.duration_s << " s\n"
     << "objects: " << s.objects << ": picked " << s.picked << ", missed " << s.missed
     << ", too late " << s.too_late << ", failed " << s.failed << "\n"
     << std::setprecision(2) << "planning latency (request to reply, " << s.planned
     << " plans): p50 " << s.latency_p50_ms << " ms, p99 " << s.latency_p99_ms << " ms, max "
     << s.latency_max_ms << " ms\n"
     << "replanning latency (warm-started, " << s.replanned << " plans): p50 " << s.replan_p50_ms
     << " ms, p99 " << s.replan_p99_ms << " ms, max " << s.replan_max_ms << " ms\n"
     << "planner's own time (every plan): p50 " << s.planner_p50_ms << " ms, p99 "
     << s.planner_p99_ms << " ms\n"
     << std::setprecision(3) << "tracking error (" << s.tracked
     << " picks, median of each pick's median): p50 " << s.tracking_p50_m * 1e3 << " mm, max "
     << s.tracking_max_m * 1e3 << " mm\n";
  return os.str();
}

std::string summary_json(const Summary& s) {
  planning::JsonWriter j;
  j.begin_object()
      .member("status", "ok")
      .member("duration_s", s.duration_s)
      .member("picks_per_min", s.picks_per_min)
      .member("objects", s.objects)
      .member("picked", s.picked)
      .member("missed", s.missed)
      .member("too_late", s.too_late)
      .member("failed", s.failed)
      .member("latency_p50_ms", s.latency_p50_ms)
      .member("latency_p99_ms", s.latency_p99_ms)
      .member("latency_max_ms", s.latency_max_ms)
      .member("replanned", s.replanned)
      .member("replan_p50_ms", s.replan_p50_ms)
      .member("replan_p99_ms", s.replan_p99_ms)
      .member("replan_max_ms", s.replan_max_ms)
      .member("planner_p50_ms", s.planner_p50_ms)
      .member("planner_p99_ms", s.planner_p99_ms)
      .member("tracking_p50_m", s.tracking_p50_m)
      .member("tracking_max_m", s.tracking_max_m)
      .end_object();
  return j.str();
}

namespace {

std::string csv_text(const std::vector<PickRecord>& records) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << "object_id,seen_s,outcome,latency_ms,planner_ms,warm_started,start_s,touch_s,depart_s,end_s,"
        "tracking_samples,tracking_p50_m,tracking_max_m,reason\n"
     << std::setprecision(10);
  for (const PickRecord& r : records) {
    std::string reason = r.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    os << r.object_id << ',' << r.seen_s << ',' << to_string(r.outcome) << ',' << r.latency_ms
       << ',' << r.planner_ms << ',' << (r.warm_started ? 1 : 0) << ',' << r.start_s << ',' << r.touch_s << ','
       << r.depart_s << ',' << r.end_s << ',' << r.tracking_samples << ',' << r.tracking_p50_m
       << ',' << r.tracking_max_m << ',' << reason << '\n';
  }
  return os.str();
}

/// The tracking target the datasheets quote for a belt speed [m].
double tracking_target_m(double belt_speed_m_s) {
  return belt_speed_m_s <= 0.2 ? 1.0e-3 : 1.5e-3;
}

}  // namespace

void write_csv(const std::string& path, const std::vector<PickRecord>& records) {
  planning::write_file_safely(path, csv_text(records));
}

void write_report(const std::string& dir, const std::vector<PickRecord>& records, const Summary& s,
                  double belt_speed_m_s) {
  const report::Gnuplot gp = report::Gnuplot::find();  // before anything is written
  planning::OutputFolder folder(dir, planning::FolderKind::execution, "--report");
  folder.write("picks.csv", csv_text(records));
  folder.write("stream.json", summary_json(s) + "\n");
  // The figures and report.md in report/, as beside every execution's files.
  const std::string report_dir = folder.staging() + "/report";
  std::filesystem::create_directory(report_dir);
  const report::FigureWriter w(gp, report_dir);
  const std::string csv = folder.staging() + "/picks.csv";
  const report::Figure timeline = w.pick_timeline(csv);
  const report::Figure tracking = w.pick_tracking(csv, tracking_target_m(belt_speed_m_s));
  std::ostringstream md;
  md.imbue(std::locale::classic());
  md << "# Pick stream\n\nBelt speed " << belt_speed_m_s << " m/s.\n\n```\n"
     << summary_text(s) << "```\n\n";
  for (const report::Figure& f : {timeline, tracking})
    md << "## " << f.title << "\n\n![" << f.title << "](" << f.file << ")\n\n"
       << f.caption << "\n\n";
  md << "Data: `../picks.csv` (one row per object), `../stream.json` (the figures above).\n";
  planning::write_file_safely(report_dir + "/report.md", md.str());
  folder.commit();
}

}  // namespace delta::deltactl::stream
