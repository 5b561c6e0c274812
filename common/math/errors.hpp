#pragma once
// The one format of every error about an input, from the math up to the services:
// "<field>: got <value>; allowed: <allowed>" (planning::ConfigError carries the three parts).

#include <string>

namespace delta {

/// "<field>: got <value>; allowed: <allowed>".
inline std::string error_message(const std::string& field, const std::string& value,
                                 const std::string& allowed) {
  return field + ": got " + value + "; allowed: " + allowed;
}

}  // namespace delta
