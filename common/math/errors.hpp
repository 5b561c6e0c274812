#pragma once
// The one format of every error about an input, from the math up to the services:
// "<field>: got <value>; allowed: <allowed>" (planning::ConfigError carries the three parts).

#include <string>

namespace delta {

/// `text` with every control character (below 0x20 except none, and 0x7f) written as \xNN, so
/// that a message quoting an input is one printable line and never ends at an embedded NUL.
inline std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

/// "<field>: got <value>; allowed: <allowed>", each part printable().
inline std::string error_message(const std::string& field, const std::string& value,
                                 const std::string& allowed) {
  return printable(field) + ": got " + printable(value) + "; allowed: " + printable(allowed);
}

}  // namespace delta
