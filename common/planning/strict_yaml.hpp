#pragma once
// Strict YAML for every file the system reads (task configs, plan files, the robot config): a
// regular file, exactly one document, no tags, no aliases, and numbers written as numbers
// (a quoted "600" is text, not a number). Anything else is a ConfigError naming the file.

#include <string>

namespace YAML {
class Node;
}

namespace delta::planning {

/// Loads `path` as one strict YAML document. Throws ConfigError (field "file", or the key path of
/// a tagged / aliased node) naming the path and what is wrong.
YAML::Node load_strict_yaml(const std::string& path);

/// Parses `text` as one strict YAML document; `name` is used in messages.
YAML::Node parse_strict_yaml(const std::string& text, const std::string& name);

/// True if a scalar node was written quoted (or as a block literal): text, not a number.
bool is_quoted_scalar(const YAML::Node& n);

}  // namespace delta::planning
