// deltactl execute: runs a plan directory's trajectory (optimized, baseline or both) on the
// executor over DDS and reports the execution: tracking error, residual vibration, setpoint
// period figures. --out DIR writes execution.csv (optimized) / baseline_execution.csv.

#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "commands.hpp"
#include "planning/json.hpp"
#include "planning/plan_io.hpp"
#include "planning/safe_files.hpp"
#include "planning/problem.hpp"
#ifdef DELTA_DELTACTL_EXECUTE
#include "remote_cli.hpp"
#include "remote_execute.hpp"
#endif

namespace delta::deltactl {

namespace {

const std::vector<FlagSpec> kExecuteFlags = {
    {"--plan", 1, "DIR  plan directory (plan.yaml) or a plan.yaml file"},
    {"--which", 1, "WHAT  optimized (default), baseline, or both (baseline first)"},
    {"--time-scale", 1, "S  wall time per trajectory time: 1 real time, >1 slower, <1 faster (0.05..100)"},
    {"--rate", 1, "HZ  control rate (default 1000)"},
    {"--residual", 1, "S  residual-vibration window after the motion [s] (default 0.5)"},
    {"--out", 1, "DIR  write execution.csv / baseline_execution.csv there"},
    {"--force", 0, "with --out: replace existing execution files there (default: refuse)"},
    {"--domain", 1, "N  DDS domain (default $DELTA_DOMAIN or 0)"},
    {"--timeout", 1, "S  longest wait for the final status [s] (default: from the duration)"},
    {"--security", 1, "DIR  DDS-Security keystore (default $DELTA_SECURITY; none: open DDS)"},
    {"--security-role", 1,
     "ROLE  identity in the keystore (default $DELTA_SECURITY_ROLE or operator)"},
    {"--security-protection", 1, "P  encrypt|sign (default $DELTA_SECURITY_PROTECTION or encrypt)"},
    {"--json", 0, "print one JSON object"},
};

#ifdef DELTA_DELTACTL_EXECUTE
std::string num(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

/// The traces of one command's executions: (file name, rows).
using Traces = std::vector<std::pair<std::string, std::vector<sim::ExecutionRow>>>;

/// Writes the traces into out_dir together, with the folder's other files (the plan) kept, or
/// nothing: its report/ described the older data and is left out (README, "Output folders").
void write_traces(const std::string& out_dir, const Traces& traces, bool json) {
  planning::OutputFolder folder(out_dir, planning::FolderKind::execution, "--out");
  std::vector<std::string> names;
  for (const auto& [name, rows] : traces) names.push_back(name);
  folder.carry_files(names);
  for (const auto& [name, rows] : traces)
    sim::write_execution_csv((std::filesystem::path(folder.staging()) / name).string(), rows);
  folder.commit();
  if (!json)
    for (const auto& [name, rows] : traces)
      std::cout << "wrote " << (std::filesystem::path(out_dir) / name).string() << "\n";
}

/// The executor's plan for one of the plan directory's trajectories.
sim::ExecutionPlan plan_of(const planning::PlanFile& pf, bool baseline, const std::string& path) {
  sim::ExecutionPlan p;
  p.geometry = pf.task.geometry;
  p.limits = pf.task.limits;
  if (baseline) {
    p.key_points_m = pf.task.key_points;
    try {
      p.intervals_s = planning::compute_baseline(pf.task).intervals_s;  // deterministic
    } catch (const std::runtime_error& e) {  // the file's task cannot have produced this plan
      throw CliError("config_error", path + ": task.key_points: " + e.what(), Exit::invalid);
    }
  } else {
    p.key_points_m = pf.key_points_m;
    p.intervals_s = pf.intervals_s;
  }
  return p;
}
#endif

}  // namespace

int cmd_execute(const Words& words) {
  return run_command(
      "execute", "run a plan on the executor (simulated robot) and report the execution",
      kExecuteFlags, words, [](const Args& args, bool json) -> int {
        args.require("--plan");
        std::string path = args.text("--plan");
        if (std::filesystem::is_directory(path)) path = (std::filesystem::path(path) / "plan.yaml").string();
        if (!std::filesystem::exists(path)) throw planning::IoError("cannot read '" + path + "'");
        const std::string which = args.has("--which") ? args.text("--which") : "optimized";
        if (which != "optimized" && which != "baseline" && which != "both")
          throw usage_error("--which = '" + which + "': allowed optimized, baseline, both");
#ifndef DELTA_DELTACTL_EXECUTE
        (void)json;
        throw CliError("unavailable", "deltactl was built without DDS (DELTA_WITH_DDS=OFF): no executor", Exit::failed);
#else
        ExecuteOptions o;
        apply_security_flags(args);
        if (args.has("--domain")) o.domain = static_cast<int>(args.integer("--domain", 0, 232));
        if (args.has("--time-scale")) o.time_scale = args.number("--time-scale");
        if (args.has("--rate")) o.rate_hz = args.number("--rate");
        if (args.has("--residual")) o.residual_s = args.number("--residual");
        if (args.has("--timeout")) o.timeout_s = args.timeout_seconds("--timeout");
        if (!(o.time_scale >= 0.05 && o.time_scale <= 100))
          throw usage_error("--time-scale = " + num(o.time_scale) + ": allowed [0.05, 100]");
        if (!(o.rate_hz >= 100 && o.rate_hz <= 10000))
          throw usage_error("--rate = " + num(o.rate_hz) + ": allowed [100, 10000] Hz");
        if (!(o.residual_s > 0 && o.residual_s <= 10))
          throw usage_error("--residual = " + num(o.residual_s) + ": allowed (0, 10] s");
        const std::string out_dir = args.has("--out") ? args.text("--out") : "";
        if (args.has("--force") && out_dir.empty()) throw usage_error("--force needs --out DIR");
        if (!out_dir.empty()) {  // before anything moves
          std::vector<std::string> files;
          if (which != "optimized") files.push_back("baseline_execution.csv");
          if (which != "baseline") files.push_back("execution.csv");
          planning::check_output(
              {out_dir, files, args.has("--force"), "--out", planning::FolderKind::execution});
        }
        o.trace = !out_dir.empty();

        const planning::PlanFile pf = planning::load_plan_file(path);
        std::vector<std::string> runs;
        if (which == "baseline" || which == "both") runs.push_back("baseline");
        if (which == "optimized" || which == "both") runs.push_back("optimized");

        planning::JsonWriter j;
        j.begin_object().key("executions").begin_array();
        int exit_code = 0;
        std::string first_error_status;
        Traces traces;
        Session session(o.domain, "deltactl-execute");  // one participant for every run
        for (const std::string& label : runs) {
          o.label = label;
          const sim::ExecutionPlan plan = plan_of(pf, label == "baseline", path);
          const ExecuteOutcome r = execute_remote(session, plan, o, json ? nullptr : &std::cerr);
          if (!r.replied)
            throw CliError(r.exit_code == 130 ? "interrupted" : "no_reply", r.error,
                           static_cast<Exit>(r.exit_code));
          std::string csv;
          if (!out_dir.empty() && !r.rows.empty()) {  // written together after the last run
            const std::string name = label == "baseline" ? "baseline_execution.csv" : "execution.csv";
            csv = (std::filesystem::path(out_dir) / name).string();
            traces.emplace_back(name, r.rows);
          }
          if (json) {
            j.begin_object()
                .member("label", label)
                .member("state", r.state)
                .member("status", r.status)
                .member("message", r.message)
                .member("duration_s", r.duration_s)
                .member("progress", r.progress)
                .member("peak_tracking_error_deg", Vec3(r.peak_tracking_error_rad * 180.0 / kPi))
                .member("motion_vibration_peak_m_s2", r.motion_peak_m_s2)
                .member("residual_vibration_peak_m_s2", r.residual_peak_m_s2)
                .member("residual_vibration_rms_m_s2", r.residual_rms_m_s2)
                .member("residual_window_s", o.residual_s)
                .member("setpoint_period_p50_us", r.period_p50_s * 1e6)
                .member("setpoint_period_p99_us", r.period_p99_s * 1e6)
                .member("setpoint_period_max_us", r.period_max_s * 1e6)
                .member("time_scale", o.time_scale)
                .member("setpoints", static_cast<std::uint64_t>(r.setpoints))
                .member("states", static_cast<std::uint64_t>(r.states))
                .member("csv", csv)
                .end_object();
          } else {
            std::cout << label << ": " << r.state << " (" << r.status << ") " << r.message << "\n";
            if (r.state == "done" || r.state == "stopped") {
              std::cout << "  motion               " << num(r.duration_s) << " s"
                        << (r.state == "stopped" ? " (stopped at " + num(r.progress * 100, 3) + "%)" : "") << "\n"
                        << "  peak tracking error  " << fixed(r.peak_tracking_error_rad * 180.0 / kPi, 4) << " deg\n"
                        << "  vibration in motion  peak " << num(r.motion_peak_m_s2) << " m/s^2\n"
                        << "  residual vibration   peak " << num(r.residual_peak_m_s2) << " m/s^2, RMS "
                        << num(r.residual_rms_m_s2) << " m/s^2 over " << num(o.residual_s) << " s\n"
                        << "  setpoint period      p50 " << num(r.period_p50_s * 1e6) << " us, p99 "
                        << num(r.period_p99_s * 1e6) << " us, max " << num(r.period_max_s * 1e6)
                        << " us (time scale " << num(o.time_scale) << ")\n"
                        << "  states               " << r.states << "/" << r.setpoints << "\n";
            }
          }
          if (r.exit_code != 0 && exit_code == 0) exit_code = r.exit_code, first_error_status = r.status;
          if (r.interrupted) break;
        }
        j.end_array();
        if (!traces.empty()) write_traces(out_dir, traces, json);
        j.member("status", exit_code == 0 ? std::string("ok") : first_error_status);
        j.end_object();
        if (json) print_json(j.str());
        return exit_code;
#endif
      });
}

}  // namespace delta::deltactl
