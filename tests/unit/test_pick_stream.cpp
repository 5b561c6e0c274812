// deltactl pick-stream's book-keeping: the figures of a stream, every object counted once, the
// report's files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pick_stream.hpp"

namespace fs = std::filesystem;
using delta::deltactl::stream::Outcome;
using delta::deltactl::stream::PickRecord;

namespace {

PickRecord picked(std::uint64_t id, double start, double latency_ms, double p50_mm,
                  double max_mm) {
  PickRecord r;
  r.object_id = id;
  r.seen_s = start - 0.5;
  r.outcome = Outcome::picked;
  r.latency_ms = latency_ms;
  r.start_s = start;
  r.touch_s = start + 0.3;
  r.depart_s = start + 0.35;
  r.end_s = start + 0.6;
  r.tracking_samples = 50;
  r.tracking_p50_m = p50_mm * 1e-3;
  r.tracking_max_m = max_mm * 1e-3;
  return r;
}

PickRecord lost(std::uint64_t id, Outcome o, const std::string& reason) {
  PickRecord r;
  r.object_id = id;
  r.seen_s = static_cast<double>(id);
  r.outcome = o;
  r.reason = reason;
  return r;
}

}  // namespace

TEST(PickStream, PercentileIsNearestRank) {
  using delta::deltactl::stream::percentile;
  EXPECT_EQ(percentile({}, 50), 0);
  EXPECT_EQ(percentile({3, 1, 2}, 50), 2);
  EXPECT_EQ(percentile({1, 2, 3, 4}, 50), 2);
  EXPECT_EQ(percentile({1, 2, 3, 4}, 99), 4);
  EXPECT_EQ(percentile({5}, 0), 5);
}

TEST(PickStream, EveryObjectIsCountedOnceAndTheFiguresFollow) {
  std::vector<PickRecord> rs{picked(1, 1.0, 2.0, 0.2, 0.5), picked(2, 1.6, 4.0, 0.4, 0.9),
                             lost(3, Outcome::missed, "left the reach at 3.1 s"),
                             lost(4, Outcome::too_late, "reply 12 ms after its start"),
                             picked(5, 2.2, 3.0, 0.3, 0.7)};
  rs[3].latency_ms = 30;  // planned, but late: its latency counts
  rs[3].planner_ms = 29;
  rs[1].warm_started = rs[3].warm_started = rs[4].warm_started = true;  // the first is cold
  for (std::size_t i : {0u, 1u, 4u}) rs[i].planner_ms = rs[i].latency_ms - 0.5;
  const auto s = delta::deltactl::stream::summarize(rs, 30.0);
  EXPECT_EQ(s.objects, 5);
  EXPECT_EQ(s.picked + s.missed + s.too_late + s.failed, s.objects);
  EXPECT_EQ(s.picked, 3);
  EXPECT_EQ(s.missed, 1);
  EXPECT_EQ(s.too_late, 1);
  EXPECT_DOUBLE_EQ(s.picks_per_min, 6.0);
  EXPECT_EQ(s.planned, 4);
  EXPECT_DOUBLE_EQ(s.latency_p50_ms, 3.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 30.0);
  EXPECT_EQ(s.replanned, 3);  // warm-started: objects 2, 4 and 5
  EXPECT_DOUBLE_EQ(s.replan_p50_ms, 4.0);
  EXPECT_DOUBLE_EQ(s.replan_max_ms, 30.0);
  EXPECT_DOUBLE_EQ(s.planner_p50_ms, 2.5);
  EXPECT_DOUBLE_EQ(s.planner_p99_ms, 29.0);
  EXPECT_EQ(s.tracked, 3);
  EXPECT_DOUBLE_EQ(s.tracking_p50_m, 0.3e-3);
  EXPECT_DOUBLE_EQ(s.tracking_max_m, 0.9e-3);
  const std::string text = delta::deltactl::stream::summary_text(s);
  EXPECT_NE(text.find("picked 3, missed 1, too late 1, failed 0"), std::string::npos) << text;
  EXPECT_NE(text.find("replanning latency (warm-started, 3 plans): p50 4.00 ms"), std::string::npos)
      << text;
  EXPECT_NE(delta::deltactl::stream::summary_json(s).find("\"too_late\":1"), std::string::npos);
}

TEST(PickStream, ReportWritesTheTableAndBothFigures) {
  const fs::path dir = fs::temp_directory_path() / ("pick-stream-" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::vector<PickRecord> rs{picked(1, 1.0, 2.0, 0.2, 0.5),
                             lost(2, Outcome::missed, "out of reach, with a comma")};
  const auto s = delta::deltactl::stream::summarize(rs, 10.0);
  delta::deltactl::stream::write_report(dir.string(), rs, s, 0.2);
  for (const char* f : {"picks.csv", "stream.json", "report/report.md", "report/pick_timeline.png",
                        "report/pick_tracking.png"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  }
  std::ifstream in(dir / "picks.csv");
  std::stringstream all;
  all << in.rdbuf();
  EXPECT_NE(all.str().find("2,2,missed,"), std::string::npos) << all.str();
  EXPECT_NE(all.str().find("out of reach; with a comma"), std::string::npos) << all.str();
  fs::remove_all(dir);
}
