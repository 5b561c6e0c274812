#pragma once
// Admission limits: the bounds on the work and the sizes any request may ask for (a plan over
// DDS, a config file, a CLI command, an execution). Every limit lives here, once, and every
// violation is a ConfigError naming the field, the value and the limit (README, "Admission
// limits"; docs/design.md).

#include <cstdint>
#include <string>
#include <vector>

#include "planning/config.hpp"

namespace delta::planning {

namespace admission {

/// Longest baseline of a task and longest execution [s] (candidates, up to intervals.max_factor
/// times the baseline, are bounded by kMaxDenseSamples).
inline constexpr double kMaxDurationS = 60.0;
/// Smallest dense verification step [s]: finer steps (or denormals) are refused, not rounded.
inline constexpr double kMinDenseStepS = 1e-6;
/// Most samples one dense verification may take (duration / step + 1).
inline constexpr std::int64_t kMaxDenseSamples = 2'000'000;
/// Floor on dense samples per knot span: every span of every candidate (its shortest allowed
/// interval, intervals.min_factor x the baseline's) holds at least this many dense samples.
inline constexpr int kMinDenseSamplesPerSpan = 16;
/// Most key points of a task or an execution.
inline constexpr int kMaxKeyPoints = 64;
/// Most search-grid samples of one candidate (grid_per_span x spans).
inline constexpr int kMaxGridSamples = 4096;
/// Most grid samples of a whole search: population x (iterations + 1) x grid samples.
inline constexpr double kMaxSearchSamples = 4e9;
/// Most samples of a sampled trajectory in a message (ExecuteRequest.samples, traces).
inline constexpr int kMaxMessageSamples = 100'000;

/// Ranges of the robot's numbers a task may carry (physical sanity, and no overflow in the unit
/// conversions and the kinematics): lengths of the geometry [m] and joint limits [deg/s^k].
inline constexpr double kMinLengthM = 1e-3, kMaxLengthM = 100.0;
inline constexpr double kMinLimitDeg = 1e-3;  ///< every order [deg/s, deg/s^2, deg/s^3]
inline constexpr double kMaxVelocityDegS = 1e6, kMaxAccelerationDegS2 = 1e8, kMaxJerkDegS3 = 1e10;

/// Checks one geometry length against the request's range (planning/fields.hpp, which holds the
/// ranges above); throws ConfigError naming `field`. For files other than a task (robot.yaml).
void check_length(double m, const std::string& field);
/// Checks one joint limit in degrees; `order` 1 = velocity, 2 = acceleration, 3 = jerk.
void check_limit_deg(double deg, int order, const std::string& field);
/// The search work of a task: population x (iterations + 1) x grid samples per candidate (the
/// figure kMaxSearchSamples bounds; the planner's lanes compare it with their threshold).
double search_samples(const TaskConfig& cfg);
/// Checks the sizes and the search work of a task (before any planning). Throws ConfigError.
void check_task(const TaskConfig& cfg);
/// Checks a task against its baseline intervals (before they are verified): the baseline's
/// duration, the dense samples of the longest candidate (max_factor x the baseline) and the
/// shortest span (min_factor x its shortest interval) must fit the limits above. Throws
/// ConfigError.
void check_baseline(const TaskConfig& cfg, const std::vector<double>& baseline_intervals_s);
/// Checks a dense verification of a trajectory of `duration_s` at `step_s`: the step's floor and
/// the sample count. `field` names the step in the message. Throws ConfigError.
void check_dense(double duration_s, double step_s, const std::string& field);
/// Checks one trajectory's duration against kMaxDurationS. Throws ConfigError naming `field`.
void check_duration(double duration_s, const std::string& field, const std::string& why = {});

}  // namespace admission
}  // namespace delta::planning
