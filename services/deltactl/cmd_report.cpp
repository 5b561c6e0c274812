// deltactl report DIR [--out DIR2] [--width PX] [--height PX] [--gnuplot PATH] [--json]:
// the paper's figures and a one-page report.md for what a plan, study or execution wrote in DIR.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "planning/json.hpp"
#include "planning/plan_io.hpp"
#include "planning/safe_files.hpp"
#include "report/csv.hpp"
#include "report/gnuplot.hpp"
#include "report/report.hpp"

namespace delta::deltactl {
namespace {

const char* const kUsage =
    "usage: deltactl report DIR [--out DIR2 [--force]] [--width PX] [--height PX] [--gnuplot PATH]\n"
    "                [--json]\n"
    "  Renders the figures of a plan (plan.yaml, plan.json, trajectory.csv, baseline.csv,\n"
    "  convergence.csv), an execution (execution.csv, baseline_execution.csv) or a study in DIR\n"
    "  with gnuplot, and writes report.md beside them in DIR2 (default DIR/report). The report\n"
    "  folder is replaced whole; an explicit --out DIR2 that already holds a report is refused\n"
    "  unless --force, and one holding anything else always.\n";

struct UsageError {
  std::string message;
};

int parse_px(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < 1 || v > 100000)
    throw UsageError{flag + ": expected a number of pixels, got '" + text + "'"};
  return static_cast<int>(v);
}

int fail(bool json, const std::string& status, const std::string& message, int code) {
  if (json) {
    planning::JsonWriter w;
    w.begin_object().member("status", status).member("message", message).end_object();
    std::cout << w.str() << "\n";
  } else {
    std::cerr << "deltactl report: " << message << "\n";
  }
  return code;
}

}  // namespace

/// `deltactl report`; args are the words after "report". Returns the process exit code.
int cmd_report(const std::vector<std::string>& args) {
  bool json = false;
  for (const auto& a : args) json = json || a == "--json";
  report::ReportOptions options;
  bool force = false;
  std::string dir;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
        return args[++i];
      };
      if (a == "--json") continue;
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (a == "--force") {
        force = true;
      } else if (a == "--out") {
        options.out_dir = value();
      } else if (a == "--width") {
        options.figures.width_px = parse_px(a, value());
      } else if (a == "--height") {
        options.figures.height_px = parse_px(a, value());
      } else if (a == "--gnuplot") {
        options.gnuplot = value();
      } else if (!a.empty() && a[0] == '-') {
        throw UsageError{"unknown option '" + a + "'"};
      } else if (dir.empty()) {
        dir = a;
      } else {
        throw UsageError{"one directory expected, got '" + dir + "' and '" + a + "'"};
      }
    }
    if (dir.empty()) throw UsageError{"the directory to report on is missing"};
  } catch (const UsageError& e) {
    if (!json) std::cerr << kUsage;
    return fail(json, "invalid_argument", e.message, 2);
  }

  try {
    if (force && options.out_dir.empty()) return fail(json, "invalid_argument", "--force needs --out DIR", 2);
    // An explicit --out is checked like plan --out (DIR/report is DIR's own and is redrawn);
    // either is replaced whole, so neither may hold anything but a report.
    if (!options.out_dir.empty())
      planning::check_output(
          {options.out_dir, {"report.md"}, force, "--out", planning::FolderKind::report});
    else if (std::filesystem::is_directory(dir))  // a missing DIR is the report's DataError
      planning::check_output({dir + "/report", {}, true, "report folder", planning::FolderKind::report});
    const report::ReportResult r = report::write_report(dir, options);
    if (json) {
      planning::JsonWriter w;
      w.begin_object()
          .member("status", "ok")
          .member("report", r.report_path)
          .member("out_dir", r.out_dir);
      w.key("figures").begin_array();
      for (const auto& f : r.figures) w.value(r.out_dir + "/" + f.file);
      w.end_array().end_object();
      std::cout << w.str() << "\n";
    } else {
      std::cout << "report: " << r.report_path << "\n";
      for (const auto& f : r.figures)
        std::cout << "  " << r.out_dir << "/" << f.file << "  (" << f.title << ")\n";
    }
    return 0;
  } catch (const report::DataError& e) {
    return fail(json, "invalid_input", e.what(), 1);
  } catch (const report::GnuplotError& e) {
    return fail(json, "gnuplot_error", e.what(), 1);
  } catch (const planning::IoError& e) {
    return fail(json, "io_error", e.what(), 4);
  } catch (const std::invalid_argument& e) {
    return fail(json, "invalid_argument", e.what(), 2);
  } catch (const std::exception& e) {
    return fail(json, "error", e.what(), 1);
  }
}

}  // namespace delta::deltactl
