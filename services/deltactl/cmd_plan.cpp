// deltactl plan: plans the task of a config file. `--local` plans in this process (the networked
// mode over DDS is added by deltactl's remote modes).

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "cli.hpp"
#include "commands.hpp"
#include "planning/deadline.hpp"
#include "planning/fields.hpp"
#include "planning/json.hpp"
#include "planning/pick.hpp"
#include "planning/pareto.hpp"
#include "planning/plan_io.hpp"
#include "planning/safe_files.hpp"
#include "planning/planner.hpp"
#include "remote_cli.hpp"
#include "report/report.hpp"

namespace delta::deltactl {

namespace {

const std::vector<FlagSpec> kPlanFlags = {
    {"--config", 1, "FILE  task YAML (e.g. deploy/config/paper.yaml)"},
    {"--task", 1, "NAME  a built-in task: standard-cycle|cycle-90-400-90|paper-pick"},
    {"--pick", 3, "X Y Z  pick point [m]: plan a pick request (key points generated)"},
    {"--place", 3, "X Y Z  place point [m] (with --pick)"},
    {"--lift", 1, "H  vertical depart height above the pick [m] (with --pick)"},
    {"--lower", 1, "H  vertical approach height above the place [m] (default: --lift)"},
    {"--clearance", 1, "H  transfer height above the higher station [m] (default: --lift)"},
    {"--dwell", 1, "S  dwell at the pick and at the place in the full cycle [s] (default 0)"},
    {"--local", 0, "plan in this process (no services)"},
    {"--algorithm", 1, "NAME  none|iboa|iboa+|boa|hpsoboa|woa|ga|pso (none = the baseline; iboa+ = the variant)"},
    {"--seed", 1, "N  random seed (same seed, same plan)"},
    {"--population", 1, "N  population size"},
    {"--iterations", 1, "N  iterations (generations)"},
    {"--objective", 1, "MODE  weighted|min-time|min-jerk"},
    {"--formulation", 1, "F  shape-scale (default: ratios + offsets, closed-form scale)|paper"},
    {"--max-duration", 1, "S  min-jerk: the cycle-time cap T_max [s]"},
    {"--time-weight", 1, "W  weighted: w_t in [0, 1]"},
    {"--jerk-weight", 1, "W  weighted: w_j in [0, 1]"},
    {"--pareto", 1, "N  the time-jerk Pareto front: N dense-verified non-dominated plans (2..100)"},
    {"--time-limit", 1, "S  stop after S seconds with the best so far (0 = none)"},
    {"--islands", 1, "K  islands of the population (default 1; --local: on this process's threads)"},
    {"--migration-interval", 1, "E  generations between ring migrations (default 5)"},
    {"--max-workers", 1, "W  worker processes the planner may use (default 0: its own threads)"},
    {"--domain", 1, "N  DDS domain of the planner (default $DELTA_DOMAIN or 0)"},
    {"--timeout", 1, "S  longest wait for the planner's reply [s] (default 3600)"},
    {"--security", 1, "DIR  DDS-Security keystore (default $DELTA_SECURITY; none: open DDS)"},
    {"--security-role", 1,
     "ROLE  identity in the keystore (default $DELTA_SECURITY_ROLE or operator)"},
    {"--security-protection", 1, "P  encrypt|sign (default $DELTA_SECURITY_PROTECTION or encrypt)"},
    {"--out", 1, "DIR  write plan.yaml, plan.json, trajectory.csv, baseline.csv, convergence.csv"},
    {"--force", 0, "with --out: replace an existing plan there (default: refuse)"},
    {"--report", 0, "with --out: also draw the figures and DIR/report/report.md (deltactl report)"},
    {"--quiet", 0, "no progress lines on stderr"},
    {"--json", 0, "print one JSON object"},
};

/// Pick-request fields a flag overrides (the pick block keeps its own checks, planning/pick.cpp,
/// outside the range table): a ConfigError on one of them is reported under the flag.
const std::map<std::string, std::string> kPickFieldFlag = {
    {"pick.pick_m", "--pick"},          {"pick.place_m", "--place"},
    {"pick.lift_m", "--lift"},          {"pick.lower_m", "--lower"},
    {"pick.clearance_m", "--clearance"}, {"pick.dwell_pick_s", "--dwell"},
    {"pick.dwell_place_s", "--dwell"},
};

/// An integer flag of the range table, read wide and checked through the table (so its error is
/// the table's, named by the flag) before it is narrowed to int.
int table_integer(const Args& args, const std::string& key, const planning::FieldNaming& naming) {
  const planning::FieldSpec& f = planning::field_spec(key);
  const std::int64_t v = args.integer(f.cli, INT64_MIN / 2, INT64_MAX / 2);
  planning::check_field(f, v, naming);
  return static_cast<int>(v);
}

/// The task of --config with the flags applied, and the plan options, all validated through the
/// range table (an error on a field a flag set names the flag; other fields keep their YAML path).
planning::TaskConfig task_of(const Args& args);

void read_plan_request(const Args& args, planning::TaskConfig& cfg,
                       planning::PlanOptions& options) {
  planning::FieldNaming naming;
  naming.spelling = planning::Spelling::cli;
  for (const planning::FieldSpec& f : planning::request_fields())
    if (f.cli[0] && args.has(f.cli)) naming.flags_given.insert(f.cli);
  cfg = task_of(args);
  if (args.has("--islands"))
    options.islands.islands = table_integer(args, "islands.islands", naming);
  if (args.has("--migration-interval"))
    options.islands.migration_interval = table_integer(args, "islands.migration_interval", naming);
  if (args.has("--max-workers"))
    options.islands.max_workers = table_integer(args, "islands.max_workers", naming);
  if (args.has("--algorithm")) cfg.optimizer.algorithm = args.text("--algorithm");
  if (args.has("--seed")) cfg.optimizer.seed = args.unsigned_integer("--seed");
  if (args.has("--population"))
    cfg.optimizer.population = table_integer(args, "optimizer.population", naming);
  if (args.has("--iterations"))
    cfg.optimizer.iterations = table_integer(args, "optimizer.iterations", naming);
  if (args.has("--objective")) {
    const std::string& m = args.text("--objective");
    if (!planning::parse_objective_mode(m, cfg.objective.mode))
      throw planning::ConfigError("--objective", "'" + m + "'",
                                  planning::field_spec("objective.mode").note);
  }
  if (args.has("--formulation")) {
    const std::string& f = args.text("--formulation");
    if (!planning::parse_formulation(f, cfg.formulation))
      throw planning::ConfigError("--formulation", "'" + f + "'",
                                  planning::field_spec("formulation").note);
  }
  if (args.has("--max-duration")) {
    cfg.objective.max_duration_s = args.number("--max-duration");
    // 0 means "not given" in the task; a flag that says 0 is out of range.
    planning::check_field(planning::field_spec("objective.max_duration_s"),
                          cfg.objective.max_duration_s, naming);
  }
  if (args.has("--time-weight")) cfg.objective.time_weight = args.number("--time-weight");
  if (args.has("--jerk-weight")) cfg.objective.jerk_weight = args.number("--jerk-weight");
  if (args.has("--time-limit")) {
    options.time_limit_s = args.number("--time-limit");
    planning::check_field(planning::field_spec("time_limit_s"), options.time_limit_s, naming);
  }
  try {
    planning::apply_pick(cfg);
    planning::validate(cfg, naming);
  } catch (const planning::ConfigError& e) {
    const auto it = kPickFieldFlag.find(e.field());
    if (it == kPickFieldFlag.end() || !args.has(it->second)) throw;
    throw planning::ConfigError(it->second + " (" + e.field() + ")", e.value(), e.allowed());
  }
  planning::check_island_options(options.islands, cfg.optimizer.population, naming);
}

/// The task of --config FILE, --task NAME or (with --pick alone) the paper's settings; then the
/// pick flags. Exactly one of --config and --task.
planning::TaskConfig task_of(const Args& args) {
  if (args.has("--config") && args.has("--task"))
    throw usage_error("--task: give either --config FILE or --task NAME, not both");
  if (!args.has("--config") && !args.has("--task") && !args.has("--pick"))
    throw usage_error("missing --config FILE (or --task NAME, or --pick X Y Z --place X Y Z --lift H)");
  planning::TaskConfig cfg = args.has("--config") ? planning::load_config(args.text("--config"))
                             : args.has("--task") ? planning::named_task(args.text("--task"))
                                                  : planning::named_task("paper-pick");
  const bool pick_flags = args.has("--pick") || args.has("--place") || args.has("--lift") ||
                          args.has("--lower") || args.has("--clearance");
  if (pick_flags && !cfg.pick.enabled) {
    for (const char* f : {"--pick", "--place", "--lift"})
      if (!args.has(f))
        throw usage_error(std::string(f) + ": missing; a pick request needs --pick X Y Z, --place X Y Z and --lift H");
    cfg.pick = planning::PickRequest{};
    cfg.pick.enabled = true;
    cfg.pick.lower_m = cfg.pick.clearance_m = args.number("--lift");
  }
  if (args.has("--pick")) cfg.pick.pick_m = args.vec3("--pick");
  if (args.has("--place")) cfg.pick.place_m = args.vec3("--place");
  if (args.has("--lift")) cfg.pick.lift_m = args.number("--lift");
  if (args.has("--lower")) cfg.pick.lower_m = args.number("--lower");
  if (args.has("--clearance")) cfg.pick.clearance_m = args.number("--clearance");
  if (args.has("--dwell")) {
    if (!cfg.pick.enabled) throw usage_error("--dwell: a dwell needs a pick request (--pick or a pick: block)");
    cfg.pick.dwell_pick_s = cfg.pick.dwell_place_s = args.number("--dwell");
  }
  return cfg;
}

std::string num(double v, int precision) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

std::string pct(double now, double before) {
  if (!(before > 0)) return "";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << std::showpos << 100.0 * (now / before - 1.0) << "%";
  return os.str();
}

void print_human(const planning::PlanResult& r, const planning::TaskConfig& cfg,
                 const std::string& out_dir) {
  const planning::TrajectoryMetrics& a = r.metrics;
  const planning::TrajectoryMetrics& b = r.baseline.metrics;
  std::cout << "plan: " << planning::to_string(r.status) << " (" << r.algorithm << ", seed " << r.seed << ", "
            << r.objective << ", population " << cfg.optimizer.population << ", "
            << cfg.optimizer.iterations << " iterations)\n";
  auto row = [&](const std::string& name, double base, double ans) {
    std::cout << "  " << std::left << std::setw(26) << name << std::right << std::setw(14)
              << num(base, 7) << std::setw(14) << num(ans, 7) << std::setw(10) << pct(ans, base)
              << "\n";
  };
  std::cout << "  " << std::left << std::setw(26) << "" << std::right << std::setw(14) << "baseline"
            << std::setw(14) << "answer" << std::setw(10) << "change" << "\n";
  row("duration [s]", b.duration_s, a.duration_s);
  row("kappa2 [deg/s^3]", rad2deg(b.jerk_rms_sum), rad2deg(a.jerk_rms_sum));
  row("max |q'| [deg/s]", rad2deg(b.peak_velocity.maxCoeff()), rad2deg(a.peak_velocity.maxCoeff()));
  row("max |q''| [deg/s^2]", rad2deg(b.peak_acceleration.maxCoeff()),
      rad2deg(a.peak_acceleration.maxCoeff()));
  row("max |q'''| [deg/s^3]", rad2deg(b.peak_jerk.maxCoeff()), rad2deg(a.peak_jerk.maxCoeff()));
  std::cout << "  limits: " << num(rad2deg(cfg.limits.velocity_rad_s.maxCoeff()), 7) << " deg/s, "
            << num(rad2deg(cfg.limits.acceleration_rad_s2.maxCoeff()), 7) << " deg/s^2, "
            << num(rad2deg(cfg.limits.jerk_rad_s3.maxCoeff()), 7) << " deg/s^3; dense check "
            << (r.feasible ? "passed" : "FAILED") << "\n";
  if (cfg.pick.enabled) {
    const planning::CycleTime c = planning::cycle_time(a.duration_s, cfg.pick);
    const planning::CycleTime cb = planning::cycle_time(b.duration_s, cfg.pick);
    std::cout << "  cycle (pick -> place -> pick, dwells " << num(cfg.pick.dwell_pick_s, 4) << " + "
              << num(cfg.pick.dwell_place_s, 4) << " s): " << num(c.cycle_time_s, 5) << " s, "
              << num(c.picks_per_min, 5) << " picks/min (baseline " << num(cb.cycle_time_s, 5)
              << " s, " << num(cb.picks_per_min, 5) << " picks/min)\n";
    const std::string path = planning::worst_path_violation(a.path, cfg.pick);
    std::cout << "  path constraints: " << (path.empty() ? "met" : path) << "\n";
  }
  std::cout << "  intervals [s]:";
  for (double h : r.intervals_s) std::cout << " " << num(h, 6);
  std::cout << "\n  evaluations " << r.evaluations << ", wall time " << num(r.wall_time_ms, 4)
            << " ms\n  " << r.message << "\n";
  if (!out_dir.empty())
    std::cout << "  wrote " << out_dir
              << "/{plan.yaml, plan.json, trajectory.csv, baseline.csv, convergence.csv}\n";
}

/// The plan request of the flags, a flag's bad value as a usage error (invalid_argument) and a
/// file's as a config_error.
void read_plan_request_checked(const Args& args, planning::TaskConfig& cfg,
                               planning::PlanOptions& options) {
  try {
    read_plan_request(args, cfg, options);
  } catch (const planning::ConfigError& e) {
    if (e.field().rfind("--", 0) == 0) throw usage_error(e.what());
    throw;
  }
}

/// --pareto N: 0 = one plan, else N in the table's range (as over DDS).
int pareto_count(const Args& args) {
  if (!args.has("--pareto")) return 0;
  planning::FieldNaming pareto_naming;
  pareto_naming.spelling = planning::Spelling::cli;
  pareto_naming.flags_given.insert("--pareto");
  const planning::FieldSpec& f = planning::field_spec("pareto_points");
  const std::int64_t v = args.integer(f.cli, INT64_MIN / 2, INT64_MAX / 2);
  try {
    if (v != 0) planning::check_field(f, v, pareto_naming);
  } catch (const planning::ConfigError& e) {
    throw usage_error(e.what());
  }
  return static_cast<int>(v);
}

/// What a plan command got: the plan and, with --pareto, the front and its chosen point.
struct PlanAnswer {
  planning::PlanResult r;
  std::vector<planning::ParetoPoint> front;
  int chosen = -1;
#ifdef DELTA_DELTACTL_REMOTE
  RemotePlan remote;  // the planner service's answer (DDS mode)
#endif
};

/// --local: plans in this process; the baseline's and the front's failures as CliErrors.
void plan_here(const planning::TaskConfig& cfg, const planning::PlanOptions& options,
               const planning::ProgressFn& progress, int pareto_n, PlanAnswer& a) {
  try {
    if (pareto_n > 0) {
      planning::ParetoResult pr = planning::pareto_front(cfg, pareto_n, options);
      a.r = std::move(pr.plan);
      a.front = std::move(pr.points);
      a.chosen = pr.chosen;
    } else {
      a.r = planning::plan(cfg, options, progress);
    }
  } catch (const planning::ConfigError&) {
    throw;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const planning::TimeLimitExceeded& e) {
    throw CliError("timeout", e.what(), Exit::no_reply);  // as the planner's STATUS_TIMEOUT
  } catch (const planning::BaselineError& e) {
    // compute_baseline: a key point or the path is out of reach, or no time scale meets
    // the limits.
    throw CliError(e.unreachable() ? "unreachable" : "infeasible", e.what(), Exit::failed);
  } catch (const planning::ParetoError& e) {
    throw CliError("infeasible", e.what(), Exit::failed);
  }
}

#ifdef DELTA_DELTACTL_REMOTE
/// The networked mode: plans over the planner service; no reply or a rejection as a CliError.
void plan_remote(const Args& args, const planning::TaskConfig& cfg,
                 const planning::PlanOptions& options, int pareto_n, bool progress_lines,
                 PlanAnswer& a) {
  RemotePlan& remote = a.remote;
  remote = remote_plan(cfg, options, pareto_n, remote_options_of(args, 3600),
                       progress_lines ? ProgressStyle::automatic : ProgressStyle::none, std::cerr);
  if (!remote.replied)
    throw CliError(remote.exit_code == 130 ? "interrupted" : "no_reply", remote.error,
                   static_cast<Exit>(remote.exit_code));
  if (remote.result.key_points_m.empty())  // rejected: nothing was planned
    throw CliError(remote.status, remote.message, static_cast<Exit>(remote.exit_code));
  a.r = remote.result;
  if (cfg.pick.enabled) {
    // The reply's metrics carry the limits; the path constraints' margins (JSON, report)
    // are recomputed here with the same dense check the planner ran.
    const auto path_of = [&](const std::vector<Vec3>& kp, const std::vector<double>& h) {
      return planning::verify_dense(cfg.geometry, planning::build_curve(kp, h), cfg.limits,
                                    cfg.sampling.dense_step_s, cfg.pick)
          .path;
    };
    a.r.metrics.path = path_of(a.r.key_points_m, a.r.intervals_s);
    a.r.baseline.metrics.path = path_of(cfg.key_points, a.r.baseline.intervals_s);
  }
  a.front = remote.pareto;
  a.chosen = remote.pareto_chosen;
}

/// The lines of the networked mode after the plan: client, time limit, verification.
void print_remote(const RemotePlan& remote) {
  std::cout << "  over DDS (planner, client " << remote.client_id << ")"
            << (remote.time_limited ? ", stopped at --time-limit" : "") << "\n  verification: "
            << (remote.verified ? (remote.verification_feasible ? "passed" : "FAILED") +
                                      std::string(" (kinematics service, ") +
                                      std::to_string(remote.verification_samples) + " samples)"
                                : "NOT performed: " + remote.verification_message)
            << "\n";
}
#endif

/// The Pareto front's table (human output).
void print_pareto(const std::vector<planning::ParetoPoint>& front, int chosen) {
  std::cout << "  pareto front (" << front.size() << " points, dense-verified):\n"
            << "    point  duration [s]  kappa2 [deg/s^3]  objective\n";
  for (std::size_t k = 0; k < front.size(); ++k)
    std::cout << "    " << std::setw(5) << k << std::setw(14) << num(front[k].duration_s, 6)
              << std::setw(18) << num(rad2deg(front[k].jerk_rms_sum), 7) << std::setw(11)
              << num(front[k].objective_value, 6)
              << (static_cast<int>(k) == chosen ? "  <- chosen" : "") << "\n";
}

}  // namespace

int cmd_plan(const Words& words) {
  return run_command(
      "plan", "plan a time-jerk optimal trajectory for the task of --config", kPlanFlags, words,
      [](const Args& args, bool json) {
        if (args.has("--report") && !args.has("--out")) throw usage_error("--report needs --out DIR");
        const bool local = args.has("--local");
        if (args.has("--force") && !args.has("--out")) throw usage_error("--force needs --out DIR");
        const std::string out = args.has("--out") ? args.text("--out") : "";
        // Said before planning: a folder that cannot take the plan, or holds one (no --force).
        if (!out.empty())
          planning::check_output({out, planning::plan_dir_entries(), args.has("--force"), "--out"});
        if (!local && !kHasRemote)
          throw usage_error(
              "the networked mode (over the planner service) is not in this build; add --local");
        planning::TaskConfig cfg;
        planning::PlanOptions options;
        read_plan_request_checked(args, cfg, options);
        if (local && options.islands.max_workers > 0)
          throw usage_error(
              "--max-workers: worker processes are the planner service's; drop --local "
              "(with --local the islands run on this process's threads)");
        const bool progress_lines = !json && !args.has("--quiet");
        const planning::ProgressFn progress = [&](const planning::PlanProgress& p) {
          if (progress_lines)
            std::cerr << "  iteration " << p.iteration << "/" << p.iterations << "  best "
                      << num(p.best_objective, 8) << "  evaluations " << p.evaluations << "\n";
          return true;
        };
        const int pareto_n = pareto_count(args);
        PlanAnswer a;
        if (local) {
          plan_here(cfg, options, progress, pareto_n, a);
        } else {
#ifdef DELTA_DELTACTL_REMOTE
          plan_remote(args, cfg, options, pareto_n, progress_lines, a);
#endif
        }
        const planning::PlanResult& r = a.r;
        std::string report_path;
        if (!out.empty()) {  // the folder whole (plan, front, report) or nothing
          planning::OutputFolder folder(out, planning::FolderKind::plan, "--out");
          planning::stage_plan_files(folder, r, cfg);
          if (!a.front.empty()) folder.write("pareto.csv", planning::pareto_csv(a.front, a.chosen));
          if (args.has("--report")) {
            try {
              report::ReportOptions ro;
              ro.named_dir = out;
              report::write_report(folder.staging(), ro);
            } catch (const std::exception& e) {
              throw CliError("report_error", e.what(), Exit::failed);
            }
            report_path = (std::filesystem::path(folder.dir()) / "report" / "report.md").string();
          }
          folder.commit();
        }
        std::string plan_text = json ? planning::plan_json(r, cfg) : std::string();
#ifdef DELTA_DELTACTL_REMOTE
        if (!local && json) plan_text = with_remote_members(plan_text, a.remote);
#endif
        if (json && pareto_n > 0)
          plan_text = plan_text.substr(0, plan_text.rfind('}')) +
                      ",\"pareto\":" + planning::pareto_json(a.front, a.chosen) + "}";
        if (json)
          print_json(plan_text);
        else
          print_human(r, cfg, out);
        if (!json && pareto_n > 0) print_pareto(a.front, a.chosen);
#ifdef DELTA_DELTACTL_REMOTE
        if (!local && !json) print_remote(a.remote);
#endif
        if (!json && !report_path.empty()) std::cout << "  report: " << report_path << "\n";
#ifdef DELTA_DELTACTL_REMOTE
        if (!local) return a.remote.exit_code;
#endif
        return r.status == planning::PlanStatus::ok ? 0 : static_cast<int>(Exit::failed);
      });
}

}  // namespace delta::deltactl
