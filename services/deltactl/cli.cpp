#include "cli.hpp"

#include <filesystem>
#include <ios>

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "planning/config.hpp"
#include "planning/json.hpp"
#include "planning/plan_io.hpp"

namespace delta::deltactl {

CliError usage_error(const std::string& message) {
  return CliError("invalid_argument", message, Exit::invalid);
}

Args::Args(const std::vector<std::string>& words, const std::vector<FlagSpec>& spec) {
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    const FlagSpec* f = nullptr;
    for (const FlagSpec& s : spec)
      if (s.name == w) f = &s;
    if (!f) {
      if (w.rfind("--", 0) == 0) throw usage_error("unknown flag '" + w + "' (see --help)");
      throw usage_error("unexpected argument '" + w + "' (flags start with --; see --help)");
    }
    if (values_.count(w)) throw usage_error(w + " given twice");
    std::vector<std::string> v;
    for (int k = 0; k < f->values; ++k) {
      // A value may be negative ("-0.02") but is never another flag.
      if (i + 1 >= words.size() || words[i + 1].rfind("--", 0) == 0)
        throw usage_error(
            w + " needs " + std::to_string(f->values) + (f->values == 1 ? " value" : " values") +
            (f->help.empty() ? "" : " (" + f->help + ")") + ", got " + std::to_string(k));
      v.push_back(words[++i]);
    }
    values_[w] = std::move(v);
  }
}

const std::string& Args::text(const std::string& flag, int i) const {
  const auto it = values_.find(flag);
  if (it == values_.end() || i >= static_cast<int>(it->second.size()))
    throw usage_error("missing " + flag);
  return it->second[static_cast<std::size_t>(i)];
}

void Args::require(const std::string& flag) const {
  if (!has(flag)) throw usage_error("missing " + flag + " (see --help)");
}

double Args::number(const std::string& flag, int i) const {
  const std::string& t = text(flag, i);
  double v = 0;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  if (b == e || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
    throw usage_error(flag + ": got '" + t + "'; allowed: a finite number");
  return v;
}

double Args::timeout_seconds(const std::string& flag) const {
  const double v = number(flag);
  if (!(v > 0 && v <= kMaxTimeoutS))
    throw usage_error(flag + ": got '" + text(flag) + "'; allowed: a number in (0, " +
                      std::to_string(static_cast<long>(kMaxTimeoutS)) + "] [s]");
  return v;
}

std::int64_t Args::integer(const std::string& flag, std::int64_t lo, std::int64_t hi) const {
  const std::string& t = text(flag);
  std::int64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v < lo || v > hi)
    throw usage_error(flag + ": got '" + t + "'; allowed: " + allowed);
  return v;
}

std::uint64_t Args::unsigned_integer(const std::string& flag) const {
  const std::string& t = text(flag);
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || t[0] == '-' || r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw usage_error(flag + ": got '" + t + "'; allowed: an integer in [0, 18446744073709551615]");
  return v;
}

Vec3 Args::vec3(const std::string& flag) const {
  return Vec3(number(flag, 0), number(flag, 1), number(flag, 2));
}

bool wants_json(const std::vector<std::string>& words) {
  for (const std::string& w : words)
    if (w == "--json") return true;
  return false;
}

std::string usage(const std::string& command, const std::string& summary,
                  const std::vector<FlagSpec>& spec) {
  std::string s = "usage: deltactl " + command + " [flags]\n  " + summary + "\nflags:\n";
  for (const FlagSpec& f : spec) {
    std::string line = "  " + f.name;
    if (!f.help.empty()) line += " " + f.help;
    s += line + "\n";
  }
  return s + "  --help  this text\n";
}

DeltaGeometry geometry_of(const Args& args) {
  if (!args.has("--config")) return DeltaGeometry::paper_default();
  return planning::load_config(args.text("--config")).geometry;
}

std::string fixed(const Vec3& v, int precision) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(precision);
  os << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return os.str();
}

void print_json(const std::string& object) {
  std::cout << object << "\n" << std::flush;
}

int run_command(const std::string& command, const std::string& summary,
                const std::vector<FlagSpec>& spec, const std::vector<std::string>& words,
                const std::function<int(const Args&, bool json)>& body) {
  const bool json = wants_json(words);
  for (const std::string& w : words)
    if (w == "--help" || w == "-h") {
      std::cout << usage(command, summary, spec);
      return 0;
    }
  std::string status, message;
  Exit code = Exit::internal;
  try {
    const Args args(words, spec);
    return body(args, json);
  } catch (const CliError& e) {
    status = e.status();
    message = e.what();
    code = e.exit();
  } catch (const planning::ConfigError& e) {
    status = "config_error";
    message = e.what();
    code = Exit::invalid;
  } catch (const planning::IoError& e) {
    status = "io_error";
    message = e.what();
    code = Exit::io_error;
  } catch (const std::filesystem::filesystem_error& e) {
    status = "io_error";
    message = e.what();
    code = Exit::io_error;
  } catch (const std::ios_base::failure& e) {
    status = "io_error";
    message = e.what();
    code = Exit::io_error;
  } catch (const std::invalid_argument& e) {
    status = "invalid_argument";
    message = e.what();
    code = Exit::invalid;
  } catch (const std::exception& e) {
    status = "internal_error";
    message = e.what();
    code = Exit::internal;
  }
  if (json) {
    planning::JsonWriter w;
    w.begin_object().member("status", status).member("message", message).end_object();
    print_json(w.str());
  } else {
    std::cerr << "deltactl " << command << ": " << status << ": " << message << "\n";
  }
  return static_cast<int>(code);
}

}  // namespace delta::deltactl
