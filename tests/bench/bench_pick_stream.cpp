// Warm-started pick streams over DDS with the real planner (printed figures, never a test): the
// objects of two seeded belts (0.2 and 0.5 m/s, delta-belt's generator: entry, lateral spread)
// planned one after the other on a stream each (client::Client::plan_pick, stream ids), and
// per pick the request -> reply latency and the quality against a cold plan of the same pick at
// the full default budget (50 x 50, in-process). Quality: the configured objective (Eq. 5, the
// mean of both segments) of each plan, both normalized by the cold plan's baselines; the gap is
// (warm - cold) / cold.
// Usage: bench_pick_stream [--objects N] [--budgets B,B,...] [--first PxI] [--domain D]
//                          [--seed S]
//   N objects in all (half per belt, default 200); each budget ([ALGORITHM:]PxI, default
//   8x4,pso:8x8,pso:16x6; the planner's default algorithm iboa+ without one) is one run of both
//   streams; a stream's first pick (no history) runs at --first (default 50x50, iboa+).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "belt_model.hpp"
#include "client/client.hpp"
#include "planning/belt_pick.hpp"
#include "planning/pick.hpp"
#include "process.hpp"

namespace delta::bench {
namespace {

struct Budget {
  std::string algorithm;  // "" = the planner's default (iboa+)
  int population = 8, iterations = 4;
};

std::string arg(int argc, char** argv, const std::string& name, const std::string& def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return def;
}

// "PxI" or "ALGORITHM:PxI" (pso:8x8).
Budget parse_budget(const std::string& s) {
  Budget b;
  const std::size_t colon = s.find(':');
  if (colon != std::string::npos) b.algorithm = s.substr(0, colon);
  const std::string size = colon == std::string::npos ? s : s.substr(colon + 1);
  if (std::sscanf(size.c_str(), "%dx%d", &b.population, &b.iterations) != 2) {
    std::fprintf(stderr,
                 "bench_pick_stream: budget '%s': expected [ALGORITHM:]PxI (8x4, pso:8x8)\n",
                 s.c_str());
    std::exit(2);
  }
  return b;
}

// The nearest-rank quantile: the ceil(q n)-th smallest value.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

planning::TaskConfig task(const Budget& b, std::uint64_t seed, const Vec3& place) {
  planning::TaskConfig cfg = planning::named_task("standard-cycle");
  cfg.optimizer.population = b.population;
  cfg.optimizer.iterations = b.iterations;
  cfg.optimizer.seed = seed;
  if (!b.algorithm.empty()) cfg.optimizer.algorithm = b.algorithm;
  cfg.pick.place_m = place;
  return cfg;
}

// The objects of one belt as delta-belt generates them, each planned when it is seen, the tool
// at rest on the place.
std::vector<planning::BeltPickRequest> belt_objects(double speed, int count, std::uint64_t seed,
                                                    const planning::TaskConfig& cfg) {
  belt::BeltConfig b;
  b.seed = seed;
  b.speed_m_s = speed;
  b.place_m = cfg.pick.place_m;
  std::vector<planning::BeltPickRequest> out;
  for (int id = 1; id <= count; ++id) {
    const belt::ObjectSighting o = belt::object_at(b, static_cast<std::uint64_t>(id));
    planning::BeltPickRequest r;
    r.pick = cfg.pick;
    r.object.id = o.id;
    r.object.position_m = o.position_m;
    r.object.stamp_s = o.offset_s;
    r.object.velocity_m_s = o.velocity_m_s;
    r.start_m = cfg.pick.place_m;
    r.start_time_s = o.offset_s;
    out.push_back(r);
  }
  return out;
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

// The objective of `p` normalized by the cold plan's baselines (the same yardstick for both).
double yardstick(const planning::TaskConfig& cfg, const planning::BeltPickPlan& p,
                 const planning::BeltPickPlan& cold) {
  const planning::BeltPickShape& s = cold.shape;
  return 0.5 * (planning::belt_segment_objective(cfg.objective, p.approach_metrics,
                                                 sum(s.approach.reference_intervals_s),
                                                 s.approach.reference_jerk_rms_sum) +
                planning::belt_segment_objective(cfg.objective, p.lift_metrics,
                                                 sum(s.lift.reference_intervals_s),
                                                 s.lift.reference_jerk_rms_sum));
}

struct Run {
  std::vector<double> latency_ms, warm_latency_ms, planner_ms, gap_pct;
  int warm = 0, fell_back = 0, failed = 0;
  double planner_cpu_ms = 0;  // the planner process's CPU time (user + system) over the run
};

// CPU time (user + system) of a process so far [ms], from /proc/<pid>/stat.
double cpu_ms(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) stime = std::atof(field.c_str());
  }
  return 1e3 * (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

void print(const Budget& b, const Run& r) {
  std::printf(
      "| %5s %3dx%-3d | %4zu | %6.2f | %6.2f | %6.2f | %6.2f | %6.2f | %6.2f | %6.2f | %6.2f | "
      "%7.2f "
      "| %7.2f | %4d | %3d | %3d |\n",
      b.algorithm.empty() ? "iboa+" : b.algorithm.c_str(), b.population, b.iterations,
      r.latency_ms.size(), quantile(r.latency_ms, 0.5), quantile(r.latency_ms, 0.99),
      quantile(r.latency_ms, 1.0), quantile(r.warm_latency_ms, 0.5),
      quantile(r.warm_latency_ms, 0.99), quantile(r.planner_ms, 0.5), quantile(r.planner_ms, 0.99),
      r.planner_cpu_ms / static_cast<double>(std::max<std::size_t>(1, r.latency_ms.size())),
      quantile(r.gap_pct, 0.5), quantile(r.gap_pct, 1.0), r.warm, r.fell_back, r.failed);
}

int run(int argc, char** argv) {
  const int objects = std::atoi(arg(argc, argv, "--objects", "200").c_str());
  const int domain = std::atoi(arg(argc, argv, "--domain", "110").c_str());
  const auto seed = static_cast<std::uint64_t>(std::atoll(arg(argc, argv, "--seed", "1").c_str()));
  const Budget first = parse_budget(arg(argc, argv, "--first", "50x50"));
  std::vector<Budget> budgets;
  std::stringstream list(arg(argc, argv, "--budgets", "8x4,pso:8x8,pso:16x6"));
  for (std::string item; std::getline(list, item, ',');) budgets.push_back(parse_budget(item));
  const Vec3 place = planning::named_task("standard-cycle").pick.place_m;

  const std::string dir = std::filesystem::temp_directory_path() /
                          ("delta-bench-pick-stream-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  testing::Process planner(DELTA_PLANNER_EXE, {"--domain", std::to_string(domain)},
                           dir + "/planner.log");
  client::Client c({domain, "bench-pick", "bench-pick", ""});
  client::CallOptions call;
  call.timeout_s = 60;
  call.discovery_timeout_s = 30;
  if (c.connect(client::Service::planner, call) != client::CallStatus::ok) {
    std::fprintf(stderr, "bench_pick_stream: no planner on domain %d\n", domain);
    return 1;
  }
  const planning::TaskConfig reference = task({"", 50, 50}, seed, place);
  std::printf(
      "Belt pick streams over DDS: %d objects (half at 0.2, half at 0.5 m/s, seed %llu), "
      "domain %d, %u cores; a stream's first pick at %dx%d; cold reference 50x50 "
      "in-process\n\n",
      objects, static_cast<unsigned long long>(seed), domain, std::thread::hardware_concurrency(),
      first.population, first.iterations);
  std::printf(
      "| budget        | n    | p50 ms | p99 ms | max ms | warm p50 | warm p99 | planner p50 | "
      "planner p99 | "
      "planner CPU ms/pick | gap med %% | gap worst %% | warm | fb | bad |\n");
  std::vector<std::vector<planning::BeltPickRequest>> belts;
  std::vector<std::vector<planning::BeltPickPlan>> cold(2);
  for (double speed : {0.2, 0.5})
    belts.push_back(belt_objects(speed, objects / 2, seed, reference));
  for (std::size_t k = 0; k < belts.size(); ++k)
    for (const planning::BeltPickRequest& r : belts[k])
      cold[k].push_back(planning::plan_belt_pick(reference, r));
  int stream = 0;
  for (const Budget& b : budgets) {
    Run run;
    const double cpu0 = cpu_ms(planner.pid());
    for (std::size_t k = 0; k < belts.size(); ++k) {
      const std::string id = "bench-" + std::to_string(getpid()) + "-" + std::to_string(stream++);
      for (std::size_t i = 0; i < belts[k].size(); ++i) {
        const planning::TaskConfig cfg = task(i == 0 ? first : b, seed, place);
        const client::PickOutcome out = c.plan_pick(cfg, belts[k][i], id, call);
        if (out.call != client::CallStatus::ok || out.status != "ok" || !out.plan.feasible) {
          ++run.failed;
          std::fprintf(stderr, "pick %zu of belt %zu: %s %s %s\n", i, k, out.status.c_str(),
                       out.error.c_str(), out.message.c_str());
          continue;
        }
        run.latency_ms.push_back(out.latency_ms);
        run.planner_ms.push_back(out.planner_ms);
        if (out.plan.warm_started) {
          ++run.warm;
          run.warm_latency_ms.push_back(out.latency_ms);
        } else if (out.warm_shapes > 0) {
          ++run.fell_back;
        }
        const double jc = cold[k][i].objective_value;
        run.gap_pct.push_back(100 * (yardstick(reference, out.plan, cold[k][i]) - jc) / jc);
      }
    }
    run.planner_cpu_ms = cpu_ms(planner.pid()) - cpu0;
    print(b, run);
  }
  std::printf(
      "\nwarm: picks searched from the stream's shapes; fb: had shapes but a segment was "
      "planned cold; bad: no feasible plan. Latency: request written -> reply taken, "
      "client::Client::plan_pick; planner CPU: the planner process's user + system time "
      "over the run per pick (the first picks at %dx%d included).\n",
      first.population, first.iterations);
  planner.stop();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return 0;
}

}  // namespace
}  // namespace delta::bench

int main(int argc, char** argv) {
  return delta::bench::run(argc, argv);
}
