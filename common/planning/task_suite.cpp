#include "planning/task_suite.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "optim/rng.hpp"
#include "planning/problem.hpp"

namespace delta::planning {

namespace {
constexpr double kMinSpan_m = 0.10, kMaxSpan_m = 0.60;
constexpr double kMinDoor_m = 0.025, kMaxDoor_m = 0.100;
constexpr double kMaxRadius_m = 0.40;               // pick/place centre within this of the axis
constexpr double kMinZ_m = -1.30, kMaxZ_m = -1.15;  // pick/place height
constexpr int kMaxDraws = 10000;
}  // namespace

std::vector<SuiteTask> make_task_suite(const TaskConfig& base, int count, std::uint64_t seed) {
  if (count < 1 || count > 1000)
    throw std::invalid_argument("count: got " + std::to_string(count) +
                                "; allowed: an integer in [1, 1000]");
  optim::Rng rng(seed);
  std::vector<SuiteTask> out;
  for (int draws = 0; static_cast<int>(out.size()) < count; ++draws) {
    if (draws >= kMaxDraws)
      throw std::runtime_error("task suite: no reachable task in " + std::to_string(kMaxDraws) +
                               " draws (geometry too small for the suite's workspace)");
    const double span = rng.uniform(kMinSpan_m, kMaxSpan_m);
    const double door = rng.uniform(kMinDoor_m, kMaxDoor_m);
    const double theta = rng.uniform(0.0, 2.0 * kPi);
    const double rc = kMaxRadius_m * std::sqrt(rng.uniform());
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    const double z = rng.uniform(kMinZ_m, kMaxZ_m);
    const Vec3 centre(rc * std::cos(phi), rc * std::sin(phi), z);
    const Vec3 d(span * std::cos(theta), span * std::sin(theta), 0.0);
    const Vec3 p = centre - 0.5 * d, q = centre + 0.5 * d;
    const Vec3 up(0, 0, 1);
    SuiteTask t;
    t.config = base;
    t.config.key_points = {p,
                           p + 0.5 * door * up,
                           p + 0.3 * d + door * up,
                           p + 0.7 * d + door * up,
                           q + 0.5 * door * up,
                           q};
    const double box = std::min(0.05, 0.5 * door);
    t.config.offset_box_m = Vec3(box, box, box);
    try {
      const Baseline b = compute_baseline(t.config);
      t.baseline_duration_s = b.metrics.duration_s;
    } catch (const std::exception&) {
      continue;  // unreachable: draw again
    }
    t.config.objective.max_duration_s = 0.7 * t.baseline_duration_s;
    t.door_height_m = door;
    t.span_m = span;
    char name[16];
    std::snprintf(name, sizeof name, "T%02d", static_cast<int>(out.size()) + 1);
    t.name = name;
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace delta::planning
