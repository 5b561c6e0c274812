// delta-client-example: a program that uses delta::client (client/client.hpp) against a running
// system. It asks the kinematics service for the IK of the task's key points, then (with
// --config) has the planner plan the task, and prints how long it took from its own process
// start to the first reply ("cold start").
//
//   delta-client-example [--domain N] [--config FILE [--population N] [--iterations N]
//                        [--cancel-after S]] [--timeout S]
//
// --cancel-after S cancels the plan from a second thread after S seconds (CancelToken): the
// planner stops and the best plan so far comes back. Exit codes: 0 ok, 1 a reply with an error
// status, 2 bad arguments, 3 no reply, 130 cancelled.

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/client.hpp"
#include "planning/config.hpp"
#include "planning/fields.hpp"

namespace {

using delta::Vec3;
namespace client = delta::client;
namespace planning = delta::planning;

/// Seconds since boot at which this process started, from /proc/self/stat (clock ticks, so
/// 10 ms resolution); nullopt if unreadable.
std::optional<double> process_start_s() {
  std::ifstream in("/proc/self/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 2));
  std::string f;
  for (int i = 3; i <= 22 && fields >> f; ++i) {
    if (i == 22) return std::stod(f) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  return std::nullopt;
}

double boot_time_s() {
  timespec ts{};
  clock_gettime(CLOCK_BOOTTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Args {
  int domain = -1;
  std::string config;
  std::optional<int> population, iterations;
  double timeout_s = 60;
  std::optional<double> cancel_after_s;
};

constexpr const char* kUsage =
    "usage: delta-client-example [--domain N] [--config FILE [--population N] [--iterations N] "
    "[--cancel-after S]] [--timeout S]\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "delta-client-example: " << message << "\n" << kUsage;
  std::exit(2);
}

long long integer_of(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size())
    usage_error(flag + ": got '" + text + "'; allowed: an integer");
  return v;
}

double seconds_of(const std::string& flag, const std::string& text, double lo, double hi) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !(v > lo && v <= hi))
    usage_error(flag + ": got '" + text + "'; allowed: a number in (" + std::to_string(lo) + ", " +
                std::to_string(hi) + "] [s]");
  return v;
}

/// A flag of the request range table (planning/fields.hpp), checked and named as deltactl does.
int table_integer(const std::string& key, const std::string& text) {
  const planning::FieldSpec& f = planning::field_spec(key);
  planning::FieldNaming naming;
  naming.spelling = planning::Spelling::cli;
  naming.flags_given.insert(f.cli);
  const long long v = integer_of(f.cli, text);
  try {
    planning::check_field(f, static_cast<std::int64_t>(v), naming);
  } catch (const planning::ConfigError& e) {
    usage_error(e.what());
  }
  return static_cast<int>(v);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) usage_error(flag + ": needs a value");
    const std::string value = argv[++i];
    if (flag == "--domain") {
      const long long d = integer_of(flag, value);
      if (d < 0 || d > 232)
        usage_error("--domain: got " + value + "; allowed: an integer in [0, 232]");
      a.domain = static_cast<int>(d);
    } else if (flag == "--config") {
      a.config = value;
    } else if (flag == "--population") {
      a.population = table_integer("optimizer.population", value);
    } else if (flag == "--iterations") {
      a.iterations = table_integer("optimizer.iterations", value);
    } else if (flag == "--timeout") {
      a.timeout_s = seconds_of(flag, value, 0, 86400);
    } else if (flag == "--cancel-after") {
      a.cancel_after_s = seconds_of(flag, value, 0, 86400);
    } else {
      usage_error(flag + ": unknown flag");
    }
  }
  if (a.config.empty() && (a.population || a.iterations || a.cancel_after_s))
    usage_error("--population, --iterations and --cancel-after need --config FILE");
  return a;
}

std::string ms_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f ms", s * 1e3);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  const double started_s = process_start_s().value_or(boot_time_s());
  const Args args = parse(argc, argv);
  planning::TaskConfig cfg;
  std::vector<Vec3> points = {Vec3(-0.02, 0.30, -1.25)};
  delta::DeltaGeometry geometry = delta::DeltaGeometry::paper_default();
  if (!args.config.empty()) {
    try {
      cfg = planning::load_config(args.config);
      if (args.population) cfg.optimizer.population = *args.population;
      if (args.iterations) cfg.optimizer.iterations = *args.iterations;
      planning::validate(cfg);
    } catch (const std::exception& e) {
      usage_error(e.what());
    }
    geometry = cfg.geometry;
    points = cfg.key_points;
  }

  try {
    client::ClientOptions co;
    co.domain = args.domain;
    co.label = "example";
    co.participant_name = "delta-client-example";
    client::Client c(co);  // the participant, for every call below
    const double participant_s = boot_time_s();

    client::CallOptions call;
    call.timeout_s = args.timeout_s;
    call.discovery_timeout_s = std::min(call.discovery_timeout_s, args.timeout_s);
    std::string why;
    if (c.connect(client::Service::kinematics, call, &why) != client::CallStatus::ok) {
      std::cerr << "ik: " << why << "\n";
      return 3;
    }
    const double found_s = boot_time_s();
    const client::KinematicsOutcome ik = c.ik(geometry, points, call);
    const double first_reply_s = boot_time_s();
    if (!ik.replied) {
      std::cerr << "ik: " << ik.error << "\n";
      return ik.exit_code;
    }
    std::cout << "client: DDS domain " << c.domain() << "\n";
    std::cout << "cold start: " << ms_text(first_reply_s - started_s)
              << " from process start to the first reply (participant ready after "
              << ms_text(participant_s - started_s) << ", kinematics service found after "
              << ms_text(found_s - started_s) << "; process start in 10 ms ticks)\n";
    std::cout << "ik: " << ik.status;
    for (std::size_t i = 0; i < ik.points.size(); ++i) {
      const Vec3 deg = ik.points[i].value * (180.0 / M_PI);
      std::cout << (i ? ", " : " ") << "[" << deg.x() << ", " << deg.y() << ", " << deg.z() << "]";
    }
    std::cout << " deg" << std::endl;
    if (ik.exit_code != 0) return ik.exit_code;
    if (args.config.empty()) return 0;

    planning::PlanOptions options;
    options.algorithm.population = cfg.optimizer.population;
    client::CallOptions plan_call = call;
    std::thread canceller;
    if (args.cancel_after_s) {
      // Any thread may cancel: here a timer thread, holding a copy of the call's token.
      canceller = std::thread([token = plan_call.cancel, s = *args.cancel_after_s] {
        std::this_thread::sleep_for(std::chrono::duration<double>(s));
        token.cancel();
      });
    }
    int last_iteration = -1;
    const client::PlanOutcome plan =
        c.plan(cfg, options, 0, plan_call,
               [&](const client::PlanProgress& p) { last_iteration = p.iteration; });
    if (canceller.joinable()) canceller.join();
    if (!plan.replied) {
      std::cerr << "plan: " << client::call_status_name(plan.call) << ": " << plan.error << "\n";
      return plan.exit_code;
    }
    std::cout << "plan: " << plan.status
              << (plan.call == client::CallStatus::cancelled ? " (cancelled)" : "") << ", duration "
              << plan.result.metrics.duration_s << " s, objective " << plan.result.objective_value
              << ", " << plan.result.log.size() << " iterations"
              << (last_iteration >= 0
                      ? " (progress seen up to " + std::to_string(last_iteration) + ")"
                      : "")
              << ", verification "
              << (plan.verified ? (plan.verification_feasible ? "passed" : "FAILED")
                                : "not performed")
              << "\n";
    return plan.exit_code;
  } catch (const std::exception& e) {
    std::cerr << "delta-client-example: " << e.what() << "\n";
    return 3;
  }
}
