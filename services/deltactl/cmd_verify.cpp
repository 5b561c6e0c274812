// deltactl verify: checks a plan (plan.yaml, or a plan directory) densely against the limits, or
// a trajectory CSV sample by sample (limits, and joints consistent with the IK of the points).

#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "planning/admission.hpp"
#include "remote_cli.hpp"
#include "commands.hpp"
#include "planning/json.hpp"
#include "planning/plan_io.hpp"

namespace delta::deltactl {

namespace {

const std::vector<FlagSpec> kVerifyFlags = with_remote_flags(
    {
        {"--trajectory", 1, "FILE  plan.yaml, a plan directory, or a trajectory CSV"},
        {"--config", 1, "FILE  task YAML: geometry and limits (required for a CSV; default for a plan: its task)"},
        {"--step", 1, "S  dense spacing for a plan [s] (default: the task's sampling.dense_step_s)"},
        {"--json", 0, "print one JSON object"},
    },
    "kinematics (a plan only)");

/// Joints of a CSV row must match the IK of its point within this [rad].
constexpr double kIkTolerance_rad = 1e-6;

bool is_yaml(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(7);
  os << v;
  return os.str();
}

Vec3 clean_deg(const Vec3& rad) {
  return Vec3(planning::clean_rad2deg(rad[0]), planning::clean_rad2deg(rad[1]),
              planning::clean_rad2deg(rad[2]));
}

}  // namespace

int cmd_verify(const Words& words) {
  return run_command(
      "verify", "check a plan or a trajectory CSV against the joint limits", kVerifyFlags, words,
      [](const Args& args, bool json) {
        args.require("--trajectory");
        std::string path = args.text("--trajectory");
        if (std::filesystem::is_directory(path)) path = (std::filesystem::path(path) / "plan.yaml").string();
        if (!std::filesystem::exists(path)) throw planning::IoError("cannot read '" + path + "'");

        planning::TrajectoryMetrics m;
        planning::JointLimits limits;
        std::string source, problem;
        int samples = 0;
        double step = 0, ik_error = 0;
        if (is_yaml(path)) {
          source = "plan";
          const planning::PlanFile pf = planning::load_plan_file(path);
          const planning::TaskConfig cfg =
              args.has("--config") ? planning::load_config(args.text("--config")) : pf.task;
          limits = cfg.limits;
          step = args.has("--step") ? args.number("--step") : cfg.sampling.dense_step_s;
          if (!(step >= planning::admission::kMinDenseStepS && step <= 1e-4))
            throw usage_error("--step: got " + args.text("--step") + "; allowed: a number in [" +
                              planning::format_double(planning::admission::kMinDenseStepS) +
                              ", 0.0001] [s] (admission limit)");
          for (std::size_t i = 0; i < pf.key_points_m.size(); ++i) {
            const IkResult ik = inverse_kinematics(cfg.geometry, pf.key_points_m[i]);
            if (!ik.ok())
              throw CliError("unreachable", "plan.key_points_m[" + std::to_string(i) + "]: " + ik.message,
                             Exit::failed);
          }
          const QuinticNurbs curve = planning::build_curve(pf.key_points_m, pf.intervals_s);
          if (args.has("--remote")) {
#ifdef DELTA_DELTACTL_REMOTE
            const RemoteKinematics r = remote_verify(cfg.geometry, limits, pf.key_points_m, pf.intervals_s,
                                                     step, remote_options_of(args, 60));
            if (!r.replied) throw CliError("no_reply", r.error, Exit::no_reply);
            if (r.exit_code == static_cast<int>(Exit::invalid)) throw CliError(r.status, r.message, Exit::invalid);
            m = r.metrics;
            samples = static_cast<int>(r.samples);
            source = "plan (verified by the kinematics service)";
#else
            throw remote_not_built("verify --remote");
#endif
          } else {
            m = planning::verify_dense(cfg.geometry, curve, limits, step);
            samples = planning::dense_sample_count(curve.duration(), step);
          }
        } else {
          source = "csv";
          if (args.has("--remote"))
            throw usage_error("--remote verifies a plan (plan.yaml or its directory), not a CSV");
          if (!args.has("--config"))
            throw usage_error("missing --config (a CSV carries no geometry or limits)");
          const planning::TaskConfig cfg = planning::load_config(args.text("--config"));
          limits = cfg.limits;
          const auto rows = planning::read_trajectory_csv(path);
          const planning::SampleCheck c = planning::check_trajectory_samples(rows, cfg.geometry, limits);
          m = c.metrics;
          samples = c.rows;
          step = c.max_step_s;
          ik_error = c.max_ik_error_rad;
          if (ik_error > kIkTolerance_rad)
            problem = "joint angles differ from the IK of the points by up to " + num(ik_error) + " rad";
        }
        const std::string worst = planning::worst_violation(m, limits);
        const bool feasible = m.violation <= 0 && problem.empty();
        const std::string status = feasible ? "ok" : (problem.empty() ? "limits_violated" : "inconsistent");
        std::string message = feasible ? "meets every limit (" + std::to_string(samples) + " samples, spacing " +
                                             num(step) + " s)"
                                       : (problem.empty() ? worst : problem + (worst.empty() ? "" : "; " + worst));
        if (json) {
          planning::JsonWriter w;
          w.begin_object()
              .member("status", status)
              .member("message", message)
              .member("source", source)
              .member("file", path)
              .member("feasible", feasible)
              .member("samples", samples)
              .member("step_s", step)
              .member("duration_s", m.duration_s)
              .member("jerk_rms_sum_deg_s3", rad2deg(m.jerk_rms_sum))
              .member("max_velocity_deg_s", rad2deg(m.peak_velocity.maxCoeff()))
              .member("max_acceleration_deg_s2", rad2deg(m.peak_acceleration.maxCoeff()))
              .member("max_jerk_deg_s3", rad2deg(m.peak_jerk.maxCoeff()))
              .member("peak_velocity_deg_s", Vec3(m.peak_velocity * (180.0 / kPi)))
              .member("peak_acceleration_deg_s2", Vec3(m.peak_acceleration * (180.0 / kPi)))
              .member("peak_jerk_deg_s3", Vec3(m.peak_jerk * (180.0 / kPi)))
              .member("violation", m.violation)
              .member("reachable", m.reachable);
          if (source == "csv") w.member("max_ik_error_rad", ik_error);
          w.key("limits")
              .begin_object()
              .member("velocity_deg_s", clean_deg(limits.velocity_rad_s))
              .member("acceleration_deg_s2", clean_deg(limits.acceleration_rad_s2))
              .member("jerk_deg_s3", clean_deg(limits.jerk_rad_s3))
              .end_object()
              .end_object();
          print_json(w.str());
        } else {
          std::cout << "verify: " << status << " (" << source << " " << path << ")\n"
                    << "  duration " << num(m.duration_s) << " s, kappa2 " << num(rad2deg(m.jerk_rms_sum))
                    << " deg/s^3\n"
                    << "  peaks |q'| " << fixed(m.peak_velocity * (180.0 / kPi), 3) << " deg/s (limit "
                    << fixed(limits.velocity_rad_s * (180.0 / kPi), 1) << ")\n"
                    << "        |q''| " << fixed(m.peak_acceleration * (180.0 / kPi), 3) << " deg/s^2 (limit "
                    << fixed(limits.acceleration_rad_s2 * (180.0 / kPi), 1) << ")\n"
                    << "        |q'''| " << fixed(m.peak_jerk * (180.0 / kPi), 3) << " deg/s^3 (limit "
                    << fixed(limits.jerk_rad_s3 * (180.0 / kPi), 1) << ")\n"
                    << "  " << message << "\n";
        }
        return feasible ? 0 : static_cast<int>(Exit::failed);
      });
}

}  // namespace delta::deltactl
