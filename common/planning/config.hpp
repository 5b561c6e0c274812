#pragma once
// The planning task: geometry, key points, limits, search box, objective and optimizer settings,
// loaded from YAML (deploy/config/paper.yaml) with every field validated.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "math/errors.hpp"
#include "math/geometry.hpp"
#include "planning/path_constraints.hpp"

namespace YAML {
class Node;
}

namespace delta::planning {

/// A configuration error: names the field, the value received and what is allowed. The one
/// message format of every invalid input: "<field>: got <value>; allowed: <allowed>".
class ConfigError : public std::invalid_argument {
 public:
  /// `outside_workspace`: the value is a point the robot cannot reach (a status of its own,
  /// STATUS_UNREACHABLE, rather than an invalid argument).
  ConfigError(std::string field, std::string value, std::string allowed,
              bool outside_workspace = false);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }
  bool outside_workspace() const { return outside_workspace_; }

 private:
  std::string field_, value_, allowed_;
  bool outside_workspace_ = false;
};

/// "<field>: got <value>; allowed: <allowed>" (ConfigError's message, for errors of other types).
using ::delta::error_message;

struct FieldNaming;

/// Joint limits, per joint, SI.
struct JointLimits {
  Vec3 velocity_rad_s;       ///< |q'| bound per joint [rad/s]
  Vec3 acceleration_rad_s2;  ///< |q''| bound per joint [rad/s^2]
  Vec3 jerk_rad_s3;          ///< |q'''| bound per joint [rad/s^3]
};

enum class ObjectiveMode { weighted, min_jerk, min_time };
/// "weighted", "min-jerk" or "min-time" (the spelling of the file format and the CLI).
const char* to_string(ObjectiveMode m);
/// Parses "weighted", "min-jerk" or "min-time"; false if none.
bool parse_objective_mode(const std::string& text, ObjectiveMode& out);

/// What the optimizer searches (docs/design.md §3 "Shape and scale"): shape-scale = the interval
/// ratios and offsets, with the objective's optimal time scale in closed form (feasible by
/// construction); paper = the intervals themselves and offsets, limits as penalties (the paper).
enum class Formulation { shape_scale, paper };
/// "shape-scale" or "paper".
const char* to_string(Formulation f);
/// Parses "shape-scale" or "paper"; false if neither.
bool parse_formulation(const std::string& text, Formulation& out);

/// Objective settings (docs/design.md §3).
/// min-time: f = k1/k1_0 (the shortest feasible duration).
struct ObjectiveConfig {
  ObjectiveMode mode = ObjectiveMode::weighted;
  double time_weight = 0.5;   ///< w_t in [0, 1]
  double jerk_weight = 0.5;   ///< w_j in [0, 1], w_t + w_j > 0
  double max_duration_s = 0;  ///< min-jerk: the cycle-time cap T_max [s] (> 0 required there)
};

/// Optimizer settings.
struct OptimizerConfig {
  std::string algorithm = "iboa+";  ///< the default when a file or request names none
  int population = 50;
  int iterations = 50;
  std::uint64_t seed = 1;
};

/// How candidates are checked.
struct SamplingConfig {
  int grid_per_span = 8;       ///< search-grid samples per knot span
  double dense_step_s = 1e-4;  ///< dense verification spacing [s], <= 1e-4
  /// The search grid checks against limits * (1 - grid_margin), in [0, 0.01], so that an answer
  /// at the edge of the grid check still passes the dense verification (grid peaks are within
  /// about 1e-5 of the dense ones; the margin covers that with room).
  double grid_margin = 1e-3;
};

/// The whole task.
struct TaskConfig {
  DeltaGeometry geometry = DeltaGeometry::paper_default();
  std::vector<Vec3> key_points;  ///< n+1 >= 3 key points [m]
  JointLimits limits;
  Vec3 offset_box_m = Vec3(0.0, 0.05, 0.05);  ///< half-width of each intermediate point's box [m]
  double interval_min_factor = 0.3;  ///< h_i lower bound as a fraction of the baseline's h_i
  double interval_max_factor = 2.0;  ///< h_i upper bound as a multiple of the baseline's h_i
  Formulation formulation = Formulation::shape_scale;
  ObjectiveConfig objective;
  OptimizerConfig optimizer;
  SamplingConfig sampling;
  /// A pick request (planning/pick.hpp): when enabled, key_points and point_box_m are generated
  /// from it and its path constraints are checked; the YAML then has `pick:` instead of
  /// `key_points` and `offset_box_m`.
  PickRequest pick;
  /// Per key point box half-widths [m] (first and last 0); empty = offset_box_m for each
  /// intermediate point.
  std::vector<Vec3> point_box_m;
};

/// Limits scaled by `factor` (all joints and orders).
JointLimits scaled(const JointLimits& l, double factor);

/// rad in degrees, as the shortest decimal whose deg2rad() is exactly rad (so a limit read as
/// 2000 deg/s^2 prints as 2000, not 1999.9999999999998).
double clean_rad2deg(double rad);

/// "[x, y, z]" with shortest round-trip numbers (for messages).
std::string format_point(const Vec3& p);

/// Builds a geometry after checking each length through the range table and r_t < r; throws
/// ConfigError naming the field as `naming` spells it.
DeltaGeometry checked_geometry(double r, double r_t, double l1, double l2);
DeltaGeometry checked_geometry(double r, double r_t, double l1, double l2,
                               const FieldNaming& naming);

/// Loads and validates a YAML file. Throws ConfigError (or ConfigError for an unreadable file,
/// field "file").
TaskConfig load_config(const std::string& path);
/// Validates a parsed YAML document.
TaskConfig parse_config(const YAML::Node& root);
/// Checks every field against the range table (planning/fields.hpp) and the cross-field rules
/// (reachability of key points, weights, ...); throws ConfigError with YAML paths.
void validate(const TaskConfig& cfg);
/// The same, naming fields as `naming` says (IDL paths over DDS, flags in deltactl).
void validate(const TaskConfig& cfg, const FieldNaming& naming);
/// Serializes back to YAML text (degrees at the edges, as in the file format).
std::string to_yaml(const TaskConfig& cfg);

}  // namespace delta::planning
