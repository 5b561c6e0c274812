// Island-model benchmarks with the real processes on loopback (printed figures, never a test):
//   1. a large plan (population 200, 200 iterations, K islands, migration every E generations)
//      over DDS with 1 and with 2 worker processes, and in-process (planning::plan on min(K,
//      cores) threads and on 1 thread, optim::minimize_islands on 1 thread); the speedup of 2
//      workers over 1 and over the same plan in-process on 1 thread;
//   2. the time per migration epoch of each (the planner's plan time / epochs), and the
//      coordination cost per epoch, measured with a population so small that computing is ~0;
//   3. the paper's task (deploy/config/paper.yaml) end to end over DDS (request to verified reply)
//      with 2 workers, against the planner's own threads (W = 0) and planning::plan in-process.
// Every configuration must give the same plan (checked and printed).
// Usage: bench_islands [--repeats N] [--islands K (2)] [--interval E (20)] [--population P]
//                      [--iterations I] [--domain D] [--planner-spin-us US] [--worker-spin-us US]
// The spins are passed to delta-planner and delta-worker as --spin-us (their default, 2000 us,
// when absent).
// DELTA_BENCH_KEEP_LOGS=1 keeps the services' logs.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dds/bounded.hpp"
#include "dds/convert.hpp"
#include "dds/request_reply.hpp"
#include "IslandPubSubTypes.h"
#include "optim/islands.hpp"
#include "planning/config.hpp"
#include "planning/planner.hpp"
#include "planning/problem.hpp"
#include "PlanPubSubTypes.h"
#include "process.hpp"

namespace delta::bench {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using PlanClient = dds::Client<idl::PlanRequestPubSubType, idl::PlanReplyPubSubType>;

double s_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

long arg_long(int argc, char** argv, const std::string& name, long def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atol(argv[i + 1]);
  return def;
}

/// CPU time of a process so far [s]: the sum of its threads' run time
/// (/proc/<pid>/task/*/schedstat, nanoseconds); -1 if unreadable.
double cpu_seconds(pid_t pid) {
  double ns = 0;
  std::error_code ec;
  const std::filesystem::path dir = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    std::ifstream in(e.path() / "schedstat");
    double run = 0;
    if (in >> run) ns += run;
  }
  return ec ? -1 : ns * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Waits until the given workers have published a status (seen from this process).
bool wait_workers(dds::Participant& p, const std::vector<std::string>& ids,
                  std::chrono::seconds timeout) {
  std::mutex m;
  std::condition_variable cv;
  std::map<std::string, bool> seen;
  dds::Reader<idl::WorkerStatusPubSubType> r(p, dds::topics::kWorkerStatus,
                                             dds::profiles::kWorkerStatus, dds::ReaderOptions{},
                                             [&](dds::Received<idl::WorkerStatus>&& s) {
                                               std::lock_guard<std::mutex> lock(m);
                                               seen[dds::str(s.data.worker_id())] = true;
                                               cv.notify_all();
                                             });
  std::unique_lock<std::mutex> lock(m);
  return cv.wait_for(lock, timeout, [&] {
    for (const auto& id : ids)
      if (!seen.count(id)) return false;
    return true;
  });
}

struct Run {
  double end_to_end_s = 0;    ///< client: request written to reply received
  std::vector<double> cpu_s;  ///< CPU time of each watched process during the run [s]
  double plan_s = 0;          ///< planner: plan() wall time (reply's wall_time_ms)
  int workers_used = 0;
  std::size_t faults = 0;
  std::vector<double> decision;
  double objective = 0;
};

std::vector<pid_t> g_watch;  // processes whose CPU time a remote run records (workers, planner)

Run remote(PlanClient& client, const planning::TaskConfig& cfg, int K, int E, int W) {
  idl::PlanRequest req;
  optim::AlgorithmOptions a;
  a.population = cfg.optimizer.population;
  req.task(dds::to_idl(cfg, a));
  req.islands().islands(K);
  req.islands().migration_interval(E);
  req.islands().max_workers(W);
  req.time_limit_s(0);
  std::vector<double> cpu0;
  for (pid_t p : g_watch) cpu0.push_back(cpu_seconds(p));
  const Clock::time_point t0 = Clock::now();
  auto r = client.call(req, 3600s);
  Run run;
  run.end_to_end_s = s_since(t0);
  for (std::size_t i = 0; i < g_watch.size(); ++i)
    run.cpu_s.push_back(cpu_seconds(g_watch[i]) - cpu0[i]);
  if (!r.ok()) {
    std::cerr << "bench_islands: " << r.error.message << "\n";
    std::exit(1);
  }
  if (r.reply->header().status() != idl::STATUS_OK)
    std::cerr << "bench_islands: reply " << dds::status_name(r.reply->header().status()) << ": "
              << r.reply->header().message() << "\n";
  run.plan_s = r.reply->wall_time_ms() / 1e3;
  run.workers_used = r.reply->workers_used();
  run.faults = r.reply->faults().size();
  run.decision = r.reply->decision();
  run.objective = r.reply->objective_value();
  return run;
}

/// planning::plan in this process, the islands on min(K, cores) threads, or on `threads` threads.
Run local(const planning::TaskConfig& cfg, int K, int E, int threads = 0) {
  planning::PlanOptions o;
  o.algorithm.population = cfg.optimizer.population;
  o.islands = {K, E, 0};
  if (threads > 0)
    o.island_runner = [threads](const planning::TaskConfig&, const optim::AlgorithmOptions&,
                                const planning::Baseline&) {
      return std::make_unique<optim::ThreadIslandRunner>(threads);
    };
  const double cpu0 = cpu_seconds(getpid());
  const Clock::time_point t0 = Clock::now();
  const planning::PlanResult r = planning::plan(cfg, o);
  Run run;
  run.end_to_end_s = s_since(t0);
  run.cpu_s.push_back(cpu_seconds(getpid()) - cpu0);  // this process (its DDS threads included)
  run.plan_s = r.wall_time_ms / 1e3;
  run.decision.assign(r.decision.data(), r.decision.data() + r.decision.size());
  run.objective = r.objective_value;
  return run;
}

/// The optimizer part alone (no dense verification), islands on `threads` threads.
double engine_only(const planning::TaskConfig& cfg, int K, int E, int threads,
                   std::vector<double>* best_x) {
  const planning::Baseline base = planning::compute_baseline(cfg);
  const planning::TrajectoryProblem problem(cfg, base);
  optim::AlgorithmOptions a;
  a.population = cfg.optimizer.population;
  const auto opt = optim::make_optimizer(cfg.optimizer.algorithm, a);
  optim::IslandOptions io;
  io.settings = {K, E};
  io.threads = threads;
  const Clock::time_point t0 = Clock::now();
  const optim::IslandRunResult r =
      optim::minimize_islands(*opt, problem, {cfg.optimizer.iterations, 0}, cfg.optimizer.seed, io);
  const double s = s_since(t0);
  if (best_x)
    best_x->assign(r.result.best_x.data(), r.result.best_x.data() + r.result.best_x.size());
  return s;
}

void row(const std::string& name, const std::vector<Run>& runs, int epochs, double ref_s,
         bool show_speedup) {
  std::vector<double> e2e, plan;
  int used = 0;
  std::size_t faults = 0;
  for (const Run& r : runs) {
    e2e.push_back(r.end_to_end_s);
    plan.push_back(r.plan_s);
    used = std::max(used, r.workers_used);
    faults += r.faults;
  }
  const double p = median(plan);
  std::printf("| %-44s | %9.3f | %9.3f | %9.2f | %7s | %6d | %6zu |\n", name.c_str(), median(e2e),
              p, 1e3 * p / epochs,
              show_speedup ? (std::to_string(ref_s / p).substr(0, 4) + "x").c_str() : "", used,
              faults);
}

void header(const std::string& title) {
  std::printf("\n%s\n\n", title.c_str());
  std::printf("| %-44s | %9s | %9s | %9s | %7s | %6s | %6s |\n", "configuration", "e2e [s]",
              "plan [s]", "ms/epoch", "speedup", "wkrs", "faults");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|\n", std::string(46, '-').c_str(),
              std::string(11, '-').c_str(), std::string(11, '-').c_str(),
              std::string(11, '-').c_str(), std::string(9, '-').c_str(),
              std::string(8, '-').c_str(), std::string(8, '-').c_str());
}

bool same(const std::vector<std::vector<double>>& ds) {
  for (const auto& d : ds)
    if (d != ds.front()) return false;
  return true;
}

}  // namespace

int run(int argc, char** argv) {
  const int repeats = static_cast<int>(arg_long(argc, argv, "--repeats", 3));
  const int K = static_cast<int>(arg_long(argc, argv, "--islands", 2));
  const int E = static_cast<int>(arg_long(argc, argv, "--interval", 20));
  const int pop = static_cast<int>(arg_long(argc, argv, "--population", 200));
  const int iters = static_cast<int>(arg_long(argc, argv, "--iterations", 200));
  const int domain = static_cast<int>(arg_long(argc, argv, "--domain", 1 + getpid() % 200));
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("delta-bench-islands-" + std::to_string(getpid())))
          .string();
  std::filesystem::create_directories(dir);
  std::printf("bench_islands: %d cores, load average %s, DDS domain %d, logs in %s\n",
              static_cast<int>(std::thread::hardware_concurrency()), load_average().c_str(), domain,
              dir.c_str());

  using testing::Process;
  const std::string d = std::to_string(domain);
  const long planner_spin = arg_long(argc, argv, "--planner-spin-us", 2000);
  const long worker_spin = arg_long(argc, argv, "--worker-spin-us", 2000);
  auto with_spin = [](std::vector<std::string> a, long us) {
    a.insert(a.end(), {"--spin-us", std::to_string(us)});
    return a;
  };
  std::printf("spin before sleeping: planner %ld us, workers %ld us\n", planner_spin, worker_spin);
  Process kin(DELTA_KINEMATICS_EXE, {"--domain", d}, dir + "/kinematics.log");
  Process planner(DELTA_PLANNER_EXE,
                  with_spin({"--domain", d, "--worker-wait", "30"}, planner_spin),
                  dir + "/planner.log");
  Process w1(DELTA_WORKER_EXE, with_spin({"--domain", d, "--id", "bench-w1"}, worker_spin),
             dir + "/worker-1.log");
  Process w2(DELTA_WORKER_EXE, with_spin({"--domain", d, "--id", "bench-w2"}, worker_spin),
             dir + "/worker-2.log");
  g_watch = {w1.pid(), w2.pid(), planner.pid()};
  dds::Participant participant({domain, "bench-islands", ""});
  PlanClient client(participant, "planner", dds::topics::kPlanRequest, dds::topics::kPlanReply);
  if (!client.wait_for_service(60s) || !wait_workers(participant, {"bench-w1", "bench-w2"}, 60s)) {
    std::cerr << "bench_islands: the planner or the workers did not come up (logs in " << dir
              << ")\n";
    return 1;
  }

  planning::TaskConfig big =
      planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  big.optimizer.population = pop;
  big.optimizer.iterations = iters;
  const int epochs = (iters + E - 1) / E;
  remote(client, big, K, E, 2);  // warm-up (discovery of every endpoint, first-task deadlines)

  // 1 + 2. The large plan.
  std::vector<Run> one, two, inproc, inproc1;
  // The in-process runs start only when the services have stopped spinning after their last task.
  const auto quiet = std::chrono::microseconds(2 * std::max(planner_spin, worker_spin)) +
                     std::chrono::milliseconds(10);
  for (int i = 0; i < repeats; ++i) {
    one.push_back(remote(client, big, K, E, 1));
    two.push_back(remote(client, big, K, E, 2));
    std::this_thread::sleep_for(quiet);
    inproc.push_back(local(big, K, E));
    inproc1.push_back(local(big, K, E, 1));
  }
  std::vector<double> engine1;
  std::vector<double> engine_best;
  for (int i = 0; i < repeats; ++i) engine1.push_back(engine_only(big, K, E, 1, &engine_best));
  const double ref = median([&] {
    std::vector<double> v;
    for (const Run& r : one) v.push_back(r.plan_s);
    return v;
  }());
  char title[256];
  std::snprintf(
      title, sizeof title,
      "Large plan: population %d, %d iterations, K = %d islands, E = %d (%d epochs), median of %d",
      pop, iters, K, E, epochs, repeats);
  header(title);
  row("DDS, 1 worker", one, epochs, ref, true);
  row("DDS, 2 workers", two, epochs, ref, true);
  row("in-process planning::plan, " +
          std::to_string(std::min(K, static_cast<int>(std::thread::hardware_concurrency()))) +
          " threads",
      inproc, epochs, ref, true);
  row("in-process planning::plan, 1 thread", inproc1, epochs, ref, true);
  std::printf("| %-44s | %9s | %9.3f | %9.2f | %7s | %6s | %6s |\n",
              "in-process optimizer only, 1 thread", "", median(engine1),
              1e3 * median(engine1) / epochs, "", "", "");
  // The same plan (baseline, islands, dense verification) in this process on one thread, against
  // 2 workers, in this run.
  const auto plan_median = [](const std::vector<Run>& runs) {
    std::vector<double> v;
    for (const Run& r : runs) v.push_back(r.plan_s);
    return median(v);
  };
  std::printf(
      "\n2 workers against the same plan in-process on 1 thread: %.3f / %.3f = %.2fx "
      "(against the optimizer alone: %.2fx)\n",
      plan_median(inproc1), plan_median(two), plan_median(inproc1) / plan_median(two),
      median(engine1) / plan_median(two));
  // CPU time (independent of how busy the machine is): on an idle machine the 2-worker plan takes
  // about the planner's CPU plus the busier worker's, the 1-worker plan the planner's plus all.
  auto cpu_median = [](const std::vector<Run>& runs, std::size_t i) {
    std::vector<double> v;
    for (const Run& r : runs) v.push_back(r.cpu_s.at(i));
    return median(v);
  };
  const double one_w = cpu_median(one, 0) + cpu_median(one, 1), one_p = cpu_median(one, 2);
  const double two_a = cpu_median(two, 0), two_b = cpu_median(two, 1), two_p = cpu_median(two, 2);
  std::printf(
      "\nCPU time, median [s]: 1 worker: workers %.3f, planner %.3f; 2 workers: %.3f + %.3f, "
      "planner %.3f\n",
      one_w, one_p, two_a, two_b, two_p);
  std::printf(
      "CPU-bound estimate of the speedup on 2 idle cores: (%.3f + %.3f) / (%.3f + %.3f) = %.2fx\n",
      one_w, one_p, std::max(two_a, two_b), two_p,
      (one_w + one_p) / (std::max(two_a, two_b) + two_p));
  const double one_thread = cpu_median(inproc1, 0);
  std::printf(
      "CPU-bound estimate against the same plan in-process on 1 thread (CPU %.3f s): %.3f / "
      "(%.3f + %.3f) = %.2fx\n",
      one_thread, one_thread, std::max(two_a, two_b), two_p,
      one_thread / (std::max(two_a, two_b) + two_p));
  std::vector<std::vector<double>> ds;
  for (const auto* v : {&one, &two, &inproc, &inproc1})
    for (const Run& r : *v) ds.push_back(r.decision);
  std::printf("\nsame plan in every configuration: %s (objective %.17g)\n", same(ds) ? "yes" : "NO",
              one.front().objective);

  // 2b. Coordination cost per epoch: a population so small that computing is ~0.
  planning::TaskConfig tiny = big;
  tiny.optimizer.population = 8;
  tiny.optimizer.iterations = 100;
  std::vector<Run> t2, tl;
  for (int i = 0; i < repeats; ++i) {
    t2.push_back(remote(client, tiny, 2, 1, 2));
    std::this_thread::sleep_for(quiet);
    tl.push_back(local(tiny, 2, 1));
  }
  header("Coordination cost: population 8, 100 iterations, K = 2, E = 1 (100 epochs)");
  row("DDS, 2 workers", t2, 100, 0, false);
  row("in-process", tl, 100, 0, false);
  std::printf("\nDDS round trip + checks per epoch: %.2f ms\n", 1e3 *
                                                                    (median([&] {
                                                                       std::vector<double> v;
                                                                       for (auto& r : t2)
                                                                         v.push_back(r.plan_s);
                                                                       return v;
                                                                     }()) -
                                                                     median([&] {
                                                                       std::vector<double> v;
                                                                       for (auto& r : tl)
                                                                         v.push_back(r.plan_s);
                                                                       return v;
                                                                     }())) /
                                                                    100);

  // 3. The paper's task end to end.
  const planning::TaskConfig paper =
      planning::load_config(std::string(DELTA_SOURCE_DIR) + "/deploy/config/paper.yaml");
  std::vector<Run> p2, p0, pl, p1k;
  for (int i = 0; i < repeats; ++i) {
    p2.push_back(remote(client, paper, 2, 5, 2));
    p0.push_back(remote(client, paper, 2, 5, 0));
    std::this_thread::sleep_for(quiet);
    pl.push_back(local(paper, 2, 5));
    p1k.push_back(local(paper, 1, 5));
  }
  std::snprintf(title, sizeof title,
                "The paper's task end to end (population %d, %d iterations, K = 2, E = 5)",
                paper.optimizer.population, paper.optimizer.iterations);
  header(title);
  const int pe = (paper.optimizer.iterations + 4) / 5;
  row("DDS, 2 workers (request to verified reply)", p2, pe, 0, false);
  row("DDS, planner's own threads (W = 0)", p0, pe, 0, false);
  row("in-process planning::plan (no DDS)", pl, pe, 0, false);
  row("in-process, K = 1 (one population)", p1k, pe, 0, false);
  std::vector<std::vector<double>> pd;
  for (const auto* v : {&p2, &p0, &pl})
    for (const Run& r : *v) pd.push_back(r.decision);
  std::printf("\nsame plan over DDS with workers, without, and in-process: %s\n",
              same(pd) ? "yes" : "NO");
  std::printf("load average after: %s\n", load_average().c_str());
  w1.stop();
  w2.stop();
  planner.stop();
  kin.stop();
  std::error_code ec;
  if (!std::getenv("DELTA_BENCH_KEEP_LOGS")) std::filesystem::remove_all(dir, ec);
  return 0;
}

}  // namespace delta::bench

int main(int argc, char** argv) {
  return delta::bench::run(argc, argv);
}
