#pragma once
// The one table of a plan request's fields: for each, its path in the YAML file, its deltactl
// flag, its IDL path (under PlanRequest), its range and its unit. The YAML parser, deltactl's
// flags and the IDL decoder all check values through it (planning::validate), so a value is
// refused with the same message whichever way it came; only the spelling of the path (and of the
// unit, for the per-joint limits: degrees in the file, radians in the IDL) differs.

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "optim/optimizer.hpp"

namespace delta::planning {

class ConfigError;

/// The ways a request reaches the planner; each spells field paths its own way.
enum class Spelling { yaml, cli, idl };

/// How a field is indexed (the components of a vector or the items of a list).
enum class FieldIndex {
  none,       ///< a scalar
  component,  ///< a 3-vector: YAML `[i]`, IDL `.x/.y/.z`
  item,       ///< an item of a list: `[i]` in both
};

/// What a field holds.
enum class FieldKind {
  real,     ///< a number
  integer,  ///< an integer
  count,    ///< the number of items of a list (shown as "N points")
  text,     ///< a name (no numeric range; FieldSpec::note is the allowed text)
};

/// One field of the request.
struct FieldSpec {
  const char* key;   ///< stable name: the YAML path, or the IDL path if not in the file
  const char* yaml;  ///< path in the YAML file ("" = not in the file)
  const char* cli;   ///< deltactl flag ("" = none)
  const char* idl;   ///< path under idl::PlanRequest ("" = none)
  FieldKind kind;
  double lo, hi;  ///< range (hi = infinity for none)
  bool lo_open, hi_open;
  const char* unit;       ///< unit of the stored (SI) value, "" = none
  const char* yaml_unit;  ///< unit in the YAML file if it differs (deg/s, ...), else ""
  FieldIndex index;       ///< how its components are named
  const char* note;       ///< appended to the allowed range, e.g. "(0 = none)"
  /// The stored value times this is the value in the YAML file (rad -> deg); 1 otherwise.
  double yaml_factor;
};

/// Every field with a range (the table; docs/design.md §2 lists it).
const std::vector<FieldSpec>& request_fields();
/// The field named `key` (FieldSpec::key); throws std::logic_error for an unknown key.
const FieldSpec& field_spec(const std::string& key);

/// How errors name fields: the spelling, a path prefix (e.g. "task." over DDS; "islands." is the
/// IDL's own prefix and is part of the table), and for the CLI the flags that were given (a field
/// a flag did not set came from the file and keeps its YAML path).
struct FieldNaming {
  Spelling spelling = Spelling::yaml;
  std::string prefix;
  std::set<std::string> flags_given;  ///< Spelling::cli only

  /// The path of a field (with its index, `index` < 0 = none) in this naming.
  std::string path(const FieldSpec& f, int index = -1) const;
  /// The unit of a field's values in this naming.
  std::string unit(const FieldSpec& f) const;
  /// A value (stored, SI) as this naming shows it.
  std::string value(const FieldSpec& f, double stored) const;
};

/// "an integer in [4, 10000]", "a number in (0, 1] [s]", ... in the naming's unit.
std::string allowed_text(const FieldSpec& f, const FieldNaming& naming = {});

/// True if `stored` is finite and in the field's range.
bool in_range(const FieldSpec& f, double stored);

/// Throws ConfigError(path, value, allowed range) unless `stored` is in range.
void check_field(const FieldSpec& f, double stored, const FieldNaming& naming = {}, int index = -1);
/// The same for an integer received as such (no rounding of a large value).
void check_field(const FieldSpec& f, std::int64_t stored, const FieldNaming& naming = {},
                 int index = -1);

/// Checks the algorithm options that have ranges (fractional order, secondary evaluations).
void check_algorithm_options(const optim::AlgorithmOptions& options,
                             const FieldNaming& naming = {});

/// Renames the field of an error raised in the YAML spelling to `naming` (table fields and their
/// indices; any other path only gets the prefix).
ConfigError respelled(const ConfigError& e, const FieldNaming& naming);

}  // namespace delta::planning
