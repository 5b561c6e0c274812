#include "planning/admission.hpp"

#include <algorithm>
#include <cmath>

#include "math/types.hpp"
#include "planning/fields.hpp"
#include "planning/json.hpp"

namespace delta::planning::admission {
namespace {

std::string num(double v) {
  return format_double(v);
}

const FieldSpec& limit_spec(int order) {
  return field_spec(order == 1   ? "limits.velocity_deg_s"
                    : order == 2 ? "limits.acceleration_deg_s2"
                                 : "limits.jerk_deg_s3");
}

}  // namespace

void check_length(double m, const std::string& field) {
  const FieldSpec& spec = field_spec("geometry.L1");  // every length of the geometry
  if (!in_range(spec, m)) throw ConfigError(field, num(m), allowed_text(spec));
}

void check_limit_deg(double deg, int order, const std::string& field) {
  const FieldSpec& spec = limit_spec(order);
  const double rad = std::isfinite(deg) ? deg2rad(deg) : deg;
  if (!in_range(spec, rad)) throw ConfigError(field, num(deg), allowed_text(spec));
}

double search_samples(const TaskConfig& cfg) {
  const auto spans =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(cfg.key_points.size()) - 1);
  return static_cast<double>(cfg.optimizer.population) *
         (static_cast<double>(cfg.optimizer.iterations) + 1.0) *
         static_cast<double>(spans * cfg.sampling.grid_per_span);
}

void check_task(const TaskConfig& cfg) {
  // The key points, the dense step and the robot's numbers are ranges of the request's table
  // (planning/fields.cpp), checked before this.
  const auto n_kp = static_cast<std::int64_t>(cfg.key_points.size());
  const std::int64_t spans = std::max<std::int64_t>(1, n_kp - 1);
  const std::int64_t grid = spans * cfg.sampling.grid_per_span;
  if (grid > kMaxGridSamples)
    throw ConfigError("sampling.grid_per_span",
                      std::to_string(cfg.sampling.grid_per_span) + " (x " + std::to_string(spans) +
                          " spans = " + std::to_string(grid) + " grid samples per candidate)",
                      "at most " + std::to_string(kMaxGridSamples) +
                          " grid samples per candidate (admission limit)");
  const double work = search_samples(cfg);
  if (work > kMaxSearchSamples)
    throw ConfigError(
        "optimizer.iterations",
        std::to_string(cfg.optimizer.iterations) + " (population " +
            std::to_string(cfg.optimizer.population) + " x (iterations + 1) x " +
            std::to_string(grid) + " grid samples = " + num(work) + ")",
        "at most " + num(kMaxSearchSamples) + " grid samples per search (admission limit)");
}

void check_duration(double duration_s, const std::string& field, const std::string& why) {
  if (std::isfinite(duration_s) && duration_s <= kMaxDurationS) return;
  throw ConfigError(field, why.empty() ? num(duration_s) + " s" : why,
                    "a trajectory of at most " + num(kMaxDurationS) + " s (admission limit)");
}

void check_dense(double duration_s, double step_s, const std::string& field) {
  if (!(std::isfinite(step_s) && step_s >= kMinDenseStepS))
    throw ConfigError(
        field, num(step_s),
        "a number >= " + num(kMinDenseStepS) + " [s] (admission limit on the dense step)");
  const double samples = std::floor(duration_s / step_s) + 2.0;
  if (!(std::isfinite(samples) && samples <= static_cast<double>(kMaxDenseSamples)))
    throw ConfigError(
        field, num(step_s) + " s over " + num(duration_s) + " s (" + num(samples) + " samples)",
        "at most " + std::to_string(kMaxDenseSamples) +
            " dense samples per check (admission limit)");
}

void check_baseline(const TaskConfig& cfg, const std::vector<double>& h) {
  double duration = 0;
  for (double v : h) duration += v;
  if (!(std::isfinite(duration) && duration <= kMaxDurationS))
    throw ConfigError("limits", "a baseline of " + num(duration) + " s",
                      "limits and key points whose baseline lasts at most " + num(kMaxDurationS) +
                          " s (admission limit)");
  const double longest = cfg.interval_max_factor * duration;
  double shortest = h.empty() ? 0.0 : h.front();
  for (double v : h) shortest = std::min(shortest, v);
  const double span = cfg.interval_min_factor * shortest;
  const double needed = kMinDenseSamplesPerSpan * cfg.sampling.dense_step_s;
  if (!(span >= needed))
    throw ConfigError(
        "intervals.min_factor",
        num(cfg.interval_min_factor) + " (shortest span " + num(span) + " s)",
        "a factor that keeps every span >= " + std::to_string(kMinDenseSamplesPerSpan) +
            " dense steps = " + num(needed) + " s (admission limit)");
  check_dense(longest, cfg.sampling.dense_step_s, "sampling.dense_step_s");
}

}  // namespace delta::planning::admission
