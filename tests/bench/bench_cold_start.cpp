// Cold start of a client (printed figures, never a test): starts the real delta-kinematics and
// delta-planner, then spawns the example client (examples/client, delta::client) N times, one
// after the other, and times each from just before posix_spawn to the moment its first reply is
// reported on its stdout (the "cold start:" line, written right after the first reply). It also
// prints the client's own figures (from its /proc start time, 10 ms ticks): participant ready,
// first reply. Usage: bench_cold_start [--runs N] [--domain D] [--profile NAME] [--plan]
// [--verbose]
//   --profile NAME  the client's participant profile (DELTA_DDS_PROFILE), default the client's own
//   --plan          the client also plans the paper's task (10 x 5) after its IK (exit time)
//   --verbose       one line per run
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

extern char** environ;

namespace delta::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Run {
  bool ok = false;
  double first_reply_ms = 0;  ///< spawn -> "cold start:" line
  double exit_ms = 0;         ///< spawn -> exit
  double reported_ms = 0;     ///< the client's own figure (process start -> first reply)
  double participant_ms = 0;  ///< the client's own figure (process start -> participant ready)
  double found_ms = 0;        ///< the client's own figure (process start -> service found)
  double cpu_ms = 0;          ///< the client's CPU time, user + system, whole run
  std::string output;
};

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Spawns the example client with its stdout on a pipe and times it.
Run run_client(const std::vector<std::string>& args, const std::vector<std::string>& env_extra) {
  Run r;
  int fds[2];
  if (pipe(fds) != 0) return r;
  std::vector<std::string> argv_s{DELTA_CLIENT_EXAMPLE_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv = testing::c_strings(argv_s);
  std::vector<std::string> env_s = testing::environment_with(env_extra);
  std::vector<char*> envp = testing::c_strings(env_s);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  pid_t pid = -1;
  const auto t0 = Clock::now();
  const int rc = posix_spawn(&pid, argv_s[0].c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    return r;
  }
  char buf[4096];
  bool seen = false;
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) break;
    r.output.append(buf, static_cast<std::size_t>(n));
    if (!seen && r.output.find("cold start:") != std::string::npos) {
      r.first_reply_ms = ms_since(t0);
      seen = true;
    }
  }
  close(fds[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.cpu_ms = 1e3 * (static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                    1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec));
  r.exit_ms = ms_since(t0);
  std::smatch m;
  const std::regex re(
      "cold start: ([0-9.]+) ms .*participant ready after ([0-9.]+) ms, kinematics service found "
      "after ([0-9.]+) ms");
  r.ok =
      seen && WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::regex_search(r.output, m, re);
  if (r.ok) {
    r.reported_ms = std::stod(m[1]);
    r.participant_ms = std::stod(m[2]);
    r.found_ms = std::stod(m[3]);
  }
  return r;
}

void row(const char* name, std::vector<double> v) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  const double p50 = v[v.size() / 2];
  const double p90 = v[std::min(v.size() - 1, v.size() * 9 / 10)];
  std::printf("| %-58s | %4zu | %8.1f | %8.1f | %8.1f | %8.1f |\n", name, v.size(), v.front(), p50,
              p90, v.back());
}

std::string arg_text(int argc, char** argv, const std::string& name, const std::string& def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return def;
}

bool has_flag(int argc, char** argv, const std::string& name) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] == name) return true;
  return false;
}

int run(int argc, char** argv) {
  const int runs = std::atoi(arg_text(argc, argv, "--runs", "20").c_str());
  const int domain =
      std::atoi(arg_text(argc, argv, "--domain", std::to_string(1 + getpid() % 200)).c_str());
  const std::string profile = arg_text(argc, argv, "--profile", "");
  const bool plan = has_flag(argc, argv, "--plan");
  const bool verbose = has_flag(argc, argv, "--verbose");
  if (runs < 1 || runs > 10000 || domain < 0 || domain > 232) {
    std::fprintf(stderr, "bench_cold_start: --runs in [1, 10000], --domain in [0, 232]\n");
    return 2;
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("delta-bench-cold-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::string> dom = {"--domain", std::to_string(domain)};
  testing::Process kin(DELTA_KINEMATICS_EXE, dom, (dir / "kinematics.log").string());
  testing::Process planner(DELTA_PLANNER_EXE, dom, (dir / "planner.log").string());

  std::vector<std::string> args = dom;
  if (plan) {
    for (const char* a : {"--config", DELTA_SOURCE_DIR "/deploy/config/paper.yaml", "--population",
                          "10", "--iterations", "5"})
      args.emplace_back(a);
  }
  std::vector<std::string> env;
  if (!profile.empty()) env.push_back("DELTA_DDS_PROFILE=" + profile);

  // Warm-up: until one client is answered (the services are up), not counted.
  bool up = false;
  for (int i = 0; i < 30 && !up; ++i) up = run_client(args, env).ok;
  if (!up) {
    std::fprintf(stderr, "bench_cold_start: no client was answered (logs in %s)\n", dir.c_str());
    return 1;
  }
  std::vector<double> first, reported, participant, found, exits, cpu;
  int failed = 0;
  for (int i = 0; i < runs; ++i) {
    const Run r = run_client(args, env);
    if (!r.ok) {
      ++failed;
      std::fprintf(stderr, "run %d failed:\n%s\n", i, r.output.c_str());
      continue;
    }
    first.push_back(r.first_reply_ms);
    reported.push_back(r.reported_ms);
    participant.push_back(r.participant_ms);
    found.push_back(r.found_ms);
    if (verbose)
      std::printf("run %d: first reply %.1f ms (reported %.1f; participant %.1f, found %.1f)\n", i,
                  r.first_reply_ms, r.reported_ms, r.participant_ms, r.found_ms);
    exits.push_back(r.exit_ms);
    cpu.push_back(r.cpu_ms);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::printf(
      "cold start of delta-client-example, %d runs (%d failed), DDS domain %d, profile %s%s\n\n",
      runs, failed, domain, profile.empty() ? "(client default)" : profile.c_str(),
      plan ? ", IK then a 10 x 5 plan" : ", one IK");
  std::printf("| %-58s | %4s | %8s | %8s | %8s | %8s |\n", "measurement [ms]", "n", "min", "p50",
              "p90", "max");
  std::printf("|%s|------|----------|----------|----------|----------|\n",
              std::string(60, '-').c_str());
  row("spawn -> first reply (the client's 'cold start' line)", first);
  row("process start -> first reply, as the client reports it", reported);
  row("process start -> participant created, as reported", participant);
  row("process start -> kinematics service found, as reported", found);
  row(plan ? "spawn -> exit (IK and plan done)" : "spawn -> exit", exits);
  row("client CPU time, user + system, whole run", cpu);
  kin.stop(std::chrono::milliseconds(3000));
  planner.stop(std::chrono::milliseconds(3000));
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return failed == 0 ? 0 : 1;
}

}  // namespace
}  // namespace delta::bench

int main(int argc, char** argv) {
  return delta::bench::run(argc, argv);
}
