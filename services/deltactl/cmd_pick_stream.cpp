// deltactl pick-stream: picks from a moving belt with the running system. Starts a delta-belt of
// its own (seeded objects at --rate per second on a belt at --belt-speed, for --duration), plans
// a pick of each object on the planning service (warm-started on one stream), runs the picks back
// to back as one chain on the executor, and prints picks/min, the objects picked, missed and too
// late, the planning latency and the tracking error. --report DIR draws the timeline and the
// tracking error (docs/executor.md, "Pick streams").

#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "commands.hpp"
#include "pick_stream.hpp"
#include "planning/config.hpp"
#include "planning/pick.hpp"
#include "planning/safe_files.hpp"
#ifdef DELTA_DELTACTL_EXECUTE
#include "remote_cli.hpp"
#include "remote_pick_stream.hpp"
#endif

namespace delta::deltactl {

namespace {

std::vector<FlagSpec> pick_stream_flags() {
  std::vector<FlagSpec> f = {
      {"--belt-speed", 1, "V  belt speed [m/s] (default 0.2), [0.05, 0.75]"},
      {"--rate", 1, "R  objects per second (default 1), (0, 5]"},
      {"--duration", 1, "S  how long the belt reports objects [s] (default 30), (0, 3600]"},
      {"--seed", 1, "N  seed of the belt's objects and of the plans (default 1)"},
      {"--spread", 1, "W  width of the band of objects across the belt [m] (default 0.2)"},
      {"--entry", 3, "X Y Z  where the objects are first seen, the band's centre [m] (default -0.7 0.15 -1.25)"},
      {"--dwell", 1, "S  the tool follows each object this long [s] (default 0.05)"},
      {"--config", 1, "FILE  pick task YAML (robot, limits, place, heights; default: standard-cycle)"},
      {"--algorithm", 1, "NAME  the warm-started picks' search (default pso)"},
      {"--population", 1, "N  each warm-started pick's population (default 8)"},
      {"--iterations", 1, "N  each warm-started pick's generations (default 4; a stream's first "
                          "pick, planned cold, gets iboa+ 50 x 50)"},
      {"--report", 1, "DIR  write picks.csv, stream.json, the timeline and tracking figures"},
      {"--force", 0, "with --report: replace an existing report folder's files"},
      {"--belt-exe", 1, "PATH  the delta-belt program (default: beside deltactl, else PATH)"},
      {"--domain", 1, "N  DDS domain (default $DELTA_DOMAIN or 0)"},
      {"--timeout", 1, "S  longest wait for the planner and the executor to appear [s] (default 10)"},
      {"--json", 0, "print one JSON object"},
  };
#ifdef DELTA_DELTACTL_EXECUTE
  for (const FlagSpec& s : security_flags()) f.push_back(s);
#endif
  return f;
}

double ranged(const Args& a, const std::string& flag, double fallback, double lo, double hi,
              bool lo_open) {
  if (!a.has(flag)) return fallback;
  const double v = a.number(flag);
  if (!((lo_open ? v > lo : v >= lo) && v <= hi)) {
    std::ostringstream os;
    os << flag << " = " << v << ": allowed " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    throw usage_error(os.str());
  }
  return v;
}

}  // namespace

int cmd_pick_stream(const Words& words) {
  const std::vector<FlagSpec> flags = pick_stream_flags();
  return run_command(
      "pick-stream", "pick objects from a moving belt with the running system", flags, words,
      [](const Args& args, bool json) -> int {
#ifndef DELTA_DELTACTL_EXECUTE
        (void)args;
        (void)json;
        throw CliError("unavailable", "deltactl was built without DDS (DELTA_WITH_DDS=OFF)",
                       Exit::failed);
#else
        PickStreamOptions o;
        apply_security_flags(args);
        if (args.has("--domain")) o.domain = static_cast<int>(args.integer("--domain", 0, 232));
        o.belt_speed_m_s = ranged(args, "--belt-speed", 0.2, 0.05, 0.75, false);
        o.rate_hz = ranged(args, "--rate", 1.0, 0.0, 5.0, true);
        o.duration_s = ranged(args, "--duration", 30.0, 0.0, 3600.0, true);
        o.spread_m = ranged(args, "--spread", 0.2, 0.0, 0.6, false);
        o.dwell_s = ranged(args, "--dwell", 0.05, 0.0, 1.0, false);
        o.discovery_timeout_s = args.has("--timeout") ? args.timeout_seconds("--timeout") : 10.0;
        if (args.has("--seed")) o.seed = args.unsigned_integer("--seed");
        if (args.has("--entry")) o.entry_m = args.vec3("--entry");
        o.cfg = args.has("--config") ? planning::load_config(args.text("--config"))
                                     : planning::named_task("standard-cycle");
        if (!o.cfg.pick.enabled)
          throw usage_error("--config = '" + args.text("--config") +
                            "': a pick task is needed (its pick section gives the place and the heights)");
        o.cfg.optimizer.population = static_cast<int>(
            args.has("--population") ? args.integer("--population", 4, 10000) : 8);
        o.cfg.optimizer.iterations = static_cast<int>(
            args.has("--iterations") ? args.integer("--iterations", 1, 100000) : 4);
        o.cfg.optimizer.algorithm = args.has("--algorithm") ? args.text("--algorithm") : "pso";
        o.cfg.optimizer.seed = o.seed;
        o.first_optimizer.seed = o.seed;
        if (args.has("--belt-exe")) o.belt_exe = args.text("--belt-exe");
        const std::string report = args.has("--report") ? args.text("--report") : "";
        if (args.has("--force") && report.empty()) throw usage_error("--force needs --report DIR");
        if (!report.empty())  // before anything moves
          planning::check_output({report, {"picks.csv", "stream.json", "report.md"},
                                  args.has("--force"), "--report",
                                  planning::FolderKind::execution});

        Session session(o.domain, "deltactl-pick-stream");
        const PickStreamResult r = run_pick_stream(session, o, json ? nullptr : &std::cerr);
        const stream::Summary s = stream::summarize(r.records, r.duration_s);
        if (!report.empty()) stream::write_report(report, r.records, s, o.belt_speed_m_s);
        if (json) {
          print_json(stream::summary_json(s));
        } else {
          std::cout << stream::summary_text(s);
          if (!report.empty()) std::cout << "wrote " << report << "/report/report.md\n";
        }
        if (r.interrupted) return static_cast<int>(Exit::interrupted);
        return s.failed > 0 ? static_cast<int>(Exit::failed) : 0;
#endif
      });
}

}  // namespace delta::deltactl
