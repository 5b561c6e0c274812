// Island model over DDS with real processes (issue 5): planner + kinematics + delta-worker
// processes on loopback, each test on its own DDS domain. Every plan is compared bit for bit with
// planning::plan run in this test process (in-process islands): the result must depend only on
// the request and K, whatever the workers do.

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>

#include "dds/bounded.hpp"
#include "dds/island_convert.hpp"
#include "IslandPubSubTypes.h"
#include "planning/planner.hpp"
#include "system_fixture.hpp"

namespace delta::testing {
namespace {

constexpr auto kCall = 300s;  // generous: the machine may be busy; tests check behaviour, not time

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// The latest WorkerStatus of every worker, seen from the test process.
class WorkerWatch {
 public:
  explicit WorkerWatch(dds::Participant& p)
      : reader_(p, dds::topics::kWorkerStatus, dds::profiles::kWorkerStatus, dds::ReaderOptions{},
                [this](dds::Received<idl::WorkerStatus>&& r) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  latest_[dds::str(r.data.worker_id())] = r.data;
                  cv_.notify_all();
                }) {}
  /// Waits until every id has published a status; false on timeout.
  bool wait_seen(const std::vector<std::string>& ids, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      for (const auto& id : ids)
        if (!latest_.count(id)) return false;
      return true;
    });
  }
  /// Waits until `id` reports at least n tasks done (mid-plan, whatever the timing); false on
  /// timeout.
  bool wait_tasks_done(const std::string& id, std::uint64_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      auto it = latest_.find(id);
      return it != latest_.end() && it->second.tasks_done() >= n;
    });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, idl::WorkerStatus> latest_;
  dds::Reader<idl::WorkerStatusPubSubType> reader_;
};

class IslandTest : public SystemTest {
 protected:
  Process& start_worker(const std::string& id, std::vector<std::string> args = {}) {
    args.insert(args.begin(), {"--id", id});
    return start(DELTA_WORKER_EXE, args);
  }
  /// Planner with short island deadlines and a long first-epoch wait for workers.
  void start_services(std::vector<std::string> planner_args = {}) {
    start_kinematics();
    planner_args.insert(planner_args.end(), {"--worker-wait", "20"});
    start_planner(planner_args);
  }
  /// The paper's task, big enough to kill a worker in the middle of it.
  static planning::TaskConfig task(int population, int iterations, std::uint64_t seed) {
    planning::TaskConfig cfg = small_task(seed);
    cfg.optimizer.population = population;
    cfg.optimizer.iterations = iterations;
    return cfg;
  }
  static idl::PlanRequest request(const planning::TaskConfig& cfg, int K, int E, int W) {
    idl::PlanRequest req = plan_request(cfg);
    req.islands().islands(K);
    req.islands().migration_interval(E);
    req.islands().max_workers(W);
    return req;
  }
  /// planning::plan in this process with the same islands (the reference).
  static planning::PlanResult local_plan(const planning::TaskConfig& cfg, int K, int E) {
    planning::PlanOptions o;
    o.algorithm.population = cfg.optimizer.population;
    o.islands = {K, E, 0};
    return planning::plan(cfg, o);
  }
  static void expect_same_plan(const idl::PlanReply& rep, const planning::PlanResult& ref,
                               const std::string& what) {
    EXPECT_EQ(rep.header().status(), idl::STATUS_OK) << what << ": " << rep.header().message();
    ASSERT_EQ(rep.decision().size(), static_cast<std::size_t>(ref.decision.size())) << what;
    for (std::size_t i = 0; i < rep.decision().size(); ++i)
      EXPECT_TRUE(same_bits(rep.decision()[i], ref.decision[static_cast<Eigen::Index>(i)]))
          << what << ": decision[" << i << "] " << rep.decision()[i] << " vs "
          << ref.decision[static_cast<Eigen::Index>(i)];
    EXPECT_TRUE(same_bits(rep.objective_value(), ref.objective_value)) << what;
    EXPECT_EQ(rep.evaluations(), ref.evaluations) << what;
    ASSERT_EQ(rep.log().size(), ref.log.size()) << what;
    for (std::size_t i = 0; i < ref.log.size(); ++i) {
      EXPECT_TRUE(same_bits(rep.log()[i].best(), ref.log[i].best)) << what << ": log row " << i;
      EXPECT_TRUE(same_bits(rep.log()[i].mean(), ref.log[i].mean)) << what << ": log row " << i;
    }
    EXPECT_EQ(rep.islands(), ref.islands) << what;
  }
  static std::string faults_text(const idl::PlanReply& rep) {
    std::string s;
    for (const auto& f : rep.faults())
      s += dds::str(f.worker_id()) + " island " + std::to_string(f.island()) + " epoch " +
           std::to_string(f.epoch()) + ": " + dds::str(f.kind()) + " (" + dds::str(f.detail()) + ") -> " + dds::str(f.action()) +
           "\n";
    return s;
  }
  /// Faults of one worker (and every fault of the reply shown in the test log).
  static std::vector<idl::IslandFault> faults_of(const idl::PlanReply& rep,
                                                 const std::string& worker) {
    std::cerr << "faults reported (" << rep.workers_used() << " workers used):\n"
              << faults_text(rep);
    std::vector<idl::IslandFault> out;
    for (const auto& f : rep.faults())
      if (f.worker_id() == worker) out.push_back(f);
    return out;
  }
  /// Every fault was handled: its island was re-run somewhere.
  static void expect_all_handled(const idl::PlanReply& rep) {
    for (const auto& f : rep.faults())
      EXPECT_TRUE(dds::str(f.action()).rfind("reassigned to ", 0) == 0 || dds::str(f.action()) == "ran in-process")
          << faults_text(rep);
  }
};

TEST_F(IslandTest, BitIdenticalOnOneTwoAndFourWorkersAndInProcess) {
  start_services();
  const std::vector<std::string> ids = {"w1", "w2", "w3", "w4"};
  for (const auto& id : ids) start_worker(id);
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen(ids, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(24, 12, 5);
  const planning::PlanResult ref = local_plan(cfg, 4, 3);
  ASSERT_EQ(std::string(to_string(ref.status)), "ok") << ref.message;
  EXPECT_EQ(ref.islands, 4);
  // W = 4 first: its first epoch waits until the planner has all four workers ready (the watch
  // above only says that this process has seen them), so that in the plans after it no worker
  // becomes ready half-way and takes an epoch's islands from the one a W = 1 plan started with.
  for (int W : {4, 0, 1, 2}) {
    idl::PlanRequest req = request(cfg, 4, 3, W);
    auto r = client.call(req, kCall);
    ASSERT_TRUE(r.ok()) << r.error.message;
    const std::string what = "W = " + std::to_string(W);
    expect_same_plan(*r.reply, ref, what);
    EXPECT_TRUE(r.reply->verification().feasible()) << r.reply->verification().message();
    if (W == 0) {
      EXPECT_EQ(r.reply->workers_used(), 0);
      EXPECT_EQ(r.reply->faults().size(), 0u);
    } else if (r.reply->faults().empty()) {  // a fault (a busy machine) may recruit a replacement
      EXPECT_EQ(r.reply->workers_used(), W) << what;
    } else {
      EXPECT_GE(r.reply->workers_used(), 1) << what << "\n" << faults_text(*r.reply);
      expect_all_handled(*r.reply);
    }
    EXPECT_NE(dds::str(r.reply->header().message()).find("4 islands"), std::string::npos)
        << r.reply->header().message();
  }
  // K matters: a different K gives a different (equally deterministic) plan.
  idl::PlanRequest req2 = request(cfg, 2, 3, 2);
  auto r2 = client.call(req2, kCall);
  ASSERT_TRUE(r2.ok()) << r2.error.message;
  expect_same_plan(*r2.reply, local_plan(cfg, 2, 3), "K = 2");
}

TEST_F(IslandTest, TwoPlansAtOnceShareTheWorkers) {
  start_services();
  start_worker("a");
  start_worker("b");
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "b"}, 60s));
  PlanClient& c1 = plan_client();
  PlanClient& c2 = plan_client();
  ASSERT_TRUE(c1.wait_for_service(60s));
  ASSERT_TRUE(c2.wait_for_service(60s));
  const planning::TaskConfig t1 = task(32, 40, 41), t2 = task(24, 40, 42);
  idl::PlanRequest r1 = request(t1, 4, 2, 2), r2 = request(t2, 3, 3, 2);
  ASSERT_FALSE(c1.send(r1));
  ASSERT_FALSE(c2.send(r2));
  auto a1 = c1.wait(r1.header().request_id(), kCall);
  auto a2 = c2.wait(r2.header().request_id(), kCall);
  ASSERT_TRUE(a1.ok()) << a1.error.message;
  ASSERT_TRUE(a2.ok()) << a2.error.message;
  expect_same_plan(*a1.reply, local_plan(t1, 4, 2), "plan 1");
  expect_same_plan(*a2.reply, local_plan(t2, 3, 3), "plan 2");
  EXPECT_GE(a1.reply->workers_used() + a2.reply->workers_used(), 2);
}

TEST_F(IslandTest, WorkerKilledMidPlanGivesTheSamePlanAndAFault) {
  start_services();
  start_worker("a");
  start_worker("b");
  Process& victim = *procs_.back();  // "b"
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "b"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(40, 120, 21);
  idl::PlanRequest req = request(cfg, 4, 1, 2);
  ASSERT_FALSE(client.send(req));
  ASSERT_TRUE(watch.wait_tasks_done("b", 10, 120s)) << "worker b never did 10 tasks";
  victim.kill_now();  // SIGKILL in the middle of an epoch
  auto r = client.wait(req.header().request_id(), kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_same_plan(*r.reply, local_plan(cfg, 4, 1), "after SIGKILL");
  const auto fb = faults_of(*r.reply, "b");
  ASSERT_FALSE(fb.empty()) << faults_text(*r.reply);
  EXPECT_EQ(fb.front().kind(), "liveliness_lost") << faults_text(*r.reply);
  EXPECT_GE(fb.front().epoch(), 2);  // 10 tasks done, at most 4 per epoch
  expect_all_handled(*r.reply);
  EXPECT_GE(r.reply->workers_used(), 1);
}

TEST_F(IslandTest, StoppedWorkerIsDetectedAndItsIslandReassigned) {
  start_services();
  start_worker("a");
  start_worker("b");
  Process& victim = *procs_.back();
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "b"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(40, 120, 22);
  idl::PlanRequest req = request(cfg, 4, 1, 2);
  ASSERT_FALSE(client.send(req));
  ASSERT_TRUE(watch.wait_tasks_done("b", 10, 120s));
  ::kill(victim.pid(), SIGSTOP);  // hung: alive as a process, silent on DDS
  auto r = client.wait(req.header().request_id(), kCall);
  ::kill(victim.pid(), SIGCONT);
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_same_plan(*r.reply, local_plan(cfg, 4, 1), "after SIGSTOP");
  const auto fb = faults_of(*r.reply, "b");
  ASSERT_FALSE(fb.empty()) << faults_text(*r.reply);
  // Its liveliness lease (1 s) runs out before any task deadline.
  EXPECT_TRUE(fb.front().kind() == "liveliness_lost" || fb.front().kind() == "deadline")
      << faults_text(*r.reply);
  expect_all_handled(*r.reply);
}

TEST_F(IslandTest, HungComputationIsCaughtByTheTaskDeadline) {
  start_services({"--task-timeout", "2", "--deadline-factor", "5"});
  start_worker("a");
  start_worker("stuck", {"--inject-hang", "3"});  // keeps asserting liveliness, never answers
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "stuck"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(24, 10, 23);
  idl::PlanRequest req = request(cfg, 4, 2, 2);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_same_plan(*r.reply, local_plan(cfg, 4, 2), "hung worker");
  const auto fs = faults_of(*r.reply, "stuck");
  ASSERT_EQ(fs.size(), 1u) << faults_text(*r.reply);  // excluded after its first fault
  EXPECT_EQ(fs.front().kind(), "deadline") << faults_text(*r.reply);
  EXPECT_NE(dds::str(fs.front().detail()).find("no result within"), std::string::npos);
  EXPECT_EQ(fs.front().action(), "reassigned to a") << faults_text(*r.reply);
}

TEST_F(IslandTest, NanIslandIsRejectedAndReassigned) {
  start_services();
  start_worker("a");
  start_worker("nan", {"--inject-nan", "2"});
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "nan"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(24, 10, 24);
  idl::PlanRequest req = request(cfg, 4, 2, 2);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_same_plan(*r.reply, local_plan(cfg, 4, 2), "NaN worker");
  const auto fs = faults_of(*r.reply, "nan");
  ASSERT_EQ(fs.size(), 1u) << faults_text(*r.reply);
  EXPECT_EQ(fs.front().kind(), "nan");
  EXPECT_EQ(fs.front().detail(), "summary.migrant.x[0,0] = nan");  // the worker kept the island: its summary came back
  EXPECT_EQ(fs.front().action(), "reassigned to a");
  EXPECT_EQ(r.reply->workers_used(), 2);  // its first island was fine
  // The planner quarantines it: the next plan does not even try it.
  const planning::TaskConfig cfg2 = task(24, 10, 27);
  idl::PlanRequest req2 = request(cfg2, 4, 2, 2);
  auto r2 = client.call(req2, kCall);
  ASSERT_TRUE(r2.ok()) << r2.error.message;
  expect_same_plan(*r2.reply, local_plan(cfg2, 4, 2), "after the quarantine");
  EXPECT_TRUE(faults_of(*r2.reply, "nan").empty()) << faults_text(*r2.reply);
  EXPECT_EQ(r2.reply->workers_used(), 1);
}

TEST_F(IslandTest, MalformedIslandIsRejectedAndReassigned) {
  start_services();
  start_worker("bad", {"--inject-malformed", "1"});
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"bad"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(12, 6, 25);
  idl::PlanRequest req = request(cfg, 3, 2, 1);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_same_plan(*r.reply, local_plan(cfg, 3, 2), "malformed worker");
  const auto fs = faults_of(*r.reply, "bad");
  ASSERT_EQ(fs.size(), 1u) << faults_text(*r.reply);
  EXPECT_EQ(fs.front().kind(), "malformed");
  EXPECT_NE(dds::str(fs.front().detail()).find("summary.migrant.fitness"), std::string::npos) << dds::str(fs.front().detail());
  EXPECT_EQ(fs.front().action(), "ran in-process");  // no other worker
  EXPECT_EQ(r.reply->workers_used(), 0);
}

TEST_F(IslandTest, AllWorkersGoneThePlanCompletesInProcess) {
  start_services();
  start_worker("a");
  Process& a = *procs_.back();
  start_worker("b");
  Process& b = *procs_.back();
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "b"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));

  const planning::TaskConfig cfg = task(40, 120, 26);
  idl::PlanRequest req = request(cfg, 4, 1, 2);
  ASSERT_FALSE(client.send(req));
  ASSERT_TRUE(watch.wait_tasks_done("a", 8, 120s));
  a.kill_now();
  b.kill_now();
  auto r = client.wait(req.header().request_id(), kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  expect_same_plan(*r.reply, local_plan(cfg, 4, 1), "no workers left");
  bool in_process = false;
  for (const auto& f : r.reply->faults()) in_process = in_process || f.action() == "ran in-process";
  EXPECT_TRUE(in_process) << faults_text(*r.reply);
  EXPECT_FALSE(faults_of(*r.reply, "a").empty()) << faults_text(*r.reply);
  expect_all_handled(*r.reply);
}

TEST_F(IslandTest, TimeLimitStopsAnIslandPlanOnWorkers) {
  start_services();
  start_worker("a");
  start_worker("b");
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"a", "b"}, 60s));
  PlanClient& client = plan_client();
  ASSERT_TRUE(client.wait_for_service(60s));
  const planning::TaskConfig cfg = task(40, 100000, 28);  // far more than 1 s of work
  idl::PlanRequest req = request(cfg, 4, 5, 2);
  req.time_limit_s(1.0);
  auto r = client.call(req, kCall);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_TRUE(r.reply->time_limited()) << r.reply->header().message();
  EXPECT_TRUE(r.reply->feasible()) << r.reply->header().message();
  ASSERT_FALSE(r.reply->log().empty());
  EXPECT_LT(r.reply->log().back().iteration(), 100000);
  EXPECT_GE(r.reply->workers_used(), 1);
  EXPECT_TRUE(r.reply->faults().empty())
      << faults_text(*r.reply);  // abandoned islands are no faults
}

/// One worker ("solo") driven directly by the test: its task writer and result reader, and the
/// island tasks of the paper's task, 12 members in 3 islands, 8 generations, from a real start.
class DirectWorker {
 public:
  DirectWorker(dds::Participant& p, planning::TaskConfig task)
      : cfg(std::move(task)),
        base(planning::compute_baseline(cfg)),
        problem(cfg, base),
        tasks_(p, dds::topics::kIslandTask, dds::profiles::kRequest),
        results_(p, dds::topics::kIslandResult, dds::profiles::kReply) {
    algorithm.population = cfg.optimizer.population;
    opt = optim::make_optimizer(cfg.optimizer.algorithm, algorithm);
    optim::Rng rng(cfg.optimizer.seed);
    islands = optim::split_population(opt->initialize(problem, rng), optim::island_sizes(12, 3));
  }
  bool matched() { return tasks_.wait_for_readers(1, 60s) && results_.wait_for_writers(1, 60s); }
  /// Island `island` at epoch `epoch`, `gens` generations, from islands[island].
  optim::IslandTask island_task(int island, int epoch, int gens) const {
    optim::IslandTask t;
    t.island = island;
    t.epoch = epoch;
    t.generations = gens;
    t.total_iterations = 8;
    t.seed = cfg.optimizer.seed;
    t.state = islands[static_cast<std::size_t>(island)];
    return t;
  }
  idl::IslandTask message(const optim::IslandTask& t, bool resident = false) const {
    return dds::to_idl_task("it/1", "solo", dds::to_idl(cfg, algorithm), base, t, resident);
  }
  /// Writes a task and waits for its result (nullopt: none within `wait`).
  std::optional<idl::IslandResult> ask(idl::IslandTask msg, std::chrono::seconds wait = 60s) {
    msg.header().client_id("it-direct");
    msg.header().request_id(++next_id_);
    EXPECT_TRUE(tasks_.write(msg));
    const auto deadline = dds::Clock::now() + wait;
    while (dds::Clock::now() < deadline) {
      auto r = results_.take(500ms);
      if (r && r->data.header().request().request_id() == next_id_) return r->data;
    }
    return std::nullopt;
  }

  planning::TaskConfig cfg;
  optim::AlgorithmOptions algorithm;
  planning::Baseline base;
  planning::TrajectoryProblem problem;
  std::unique_ptr<optim::Optimizer> opt;
  std::vector<optim::PopulationState> islands;

 private:
  dds::Writer<idl::IslandTaskPubSubType> tasks_;
  dds::Reader<idl::IslandResultPubSubType> results_;
  std::uint64_t next_id_ = 0;
};

void expect_same_state(const optim::PopulationState& got, const optim::PopulationState& want,
                       const std::string& what) {
  ASSERT_EQ(got.x.size(), want.x.size()) << what;
  for (Eigen::Index i = 0; i < got.x.size(); ++i)
    EXPECT_TRUE(same_bits(got.x.data()[i], want.x.data()[i])) << what << " x " << i;
  EXPECT_TRUE(same_bits(got.best.objective, want.best.objective)) << what;
  EXPECT_EQ(got.iteration, want.iteration) << what;
  EXPECT_EQ(got.evaluations, want.evaluations) << what;
}

TEST_F(IslandTest, WorkerAnswersATaskAndRejectsMalformedOnesNamingTheField) {
  start_worker("solo");
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"solo"}, 60s));
  DirectWorker w(participant(), task(12, 8, 31));
  ASSERT_TRUE(w.matched());
  const planning::TaskConfig& cfg = w.cfg;
  // A valid task: island 1 of 3, epoch 2, from a real start state.
  const optim::IslandTask t = w.island_task(1, 2, 3);
  const optim::IslandOutcome expected = optim::evolve_island(*w.opt, w.problem, t);
  auto ask = [&](idl::IslandTask msg, std::chrono::seconds wait = 60s) { return w.ask(std::move(msg), wait); };
  (void)cfg;
  const idl::IslandTask good = w.message(t);
  auto ok = ask(good);
  ASSERT_TRUE(ok.has_value());
  ASSERT_EQ(ok->header().status(), idl::STATUS_OK) << ok->header().message();
  EXPECT_EQ(ok->worker_id(), "solo");
  EXPECT_EQ(ok->island(), 1u);
  EXPECT_EQ(ok->epoch(), 2u);
  const optim::IslandOutcome got = dds::outcome_from_idl(*ok, t);
  EXPECT_TRUE(optim::check_outcome(t, got).ok()) << optim::check_outcome(t, got).detail;
  ASSERT_EQ(got.state.x.size(), expected.state.x.size());
  for (Eigen::Index i = 0; i < got.state.x.size(); ++i)
    EXPECT_TRUE(same_bits(got.state.x.data()[i], expected.state.x.data()[i])) << i;
  EXPECT_TRUE(same_bits(got.state.best.objective, expected.state.best.objective));
  EXPECT_EQ(got.log.size(), 3u);

  // Tasks addressed to someone else are not answered; malformed ones get an error naming the field.
  struct Case {
    const char* name;
    std::function<void(idl::IslandTask&)> edit;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"generations", [](idl::IslandTask& m) { m.generations(0); }, "generations: got 0"},
      {"budget", [](idl::IslandTask& m) { m.total_iterations(9); }, "total_iterations: got 9"},
      {"plan id", [](idl::IslandTask& m) { m.plan_id(""); }, "plan_id: got ''"},
      {"nan member", [](idl::IslandTask& m) { m.state().x().data()[4] = std::nan(""); },
       "state.x[4,0]: got nan"},
      {"outside the box", [](idl::IslandTask& m) { m.state().x().data()[0] = 1e3; },
       "state.x[0,0]: got 1000"},
      {"shape", [](idl::IslandTask& m) { m.state().x().rows(2); }, "state.x.data: got"},
      {"fitness", [](idl::IslandTask& m) { m.state().fitness().pop_back(); }, "state.fitness: got"},
      {"baseline", [](idl::IslandTask& m) { m.baseline_intervals_s().pop_back(); },
       "baseline_intervals_s: got 4 intervals"},
      {"algorithm", [](idl::IslandTask& m) { m.task().optimizer().algorithm("none"); },
       "task.optimizer.algorithm: got 'none'"},
      {"task field", [](idl::IslandTask& m) { m.task().limits().jerk_rad_s3().y(-1); },
       "task.limits.jerk_rad_s3.y: got -1"},
      {"past the budget", [](idl::IslandTask& m) { m.state().iteration(7); },
       "state.iteration: got 7"},
  };
  for (const Case& c : cases) {
    idl::IslandTask bad = good;
    c.edit(bad);
    auto r = ask(bad);
    ASSERT_TRUE(r.has_value()) << c.name;
    EXPECT_EQ(r->header().status(), idl::STATUS_INVALID_ARGUMENT) << c.name;
    EXPECT_NE(dds::str(r->header().message()).find(c.field), std::string::npos)
        << c.name << ": " << r->header().message();
  }
  idl::IslandTask other = good;
  other.worker_id("someone-else");
  EXPECT_FALSE(ask(other, 2s).has_value());  // nobody answers a task addressed to another worker
  // ... and the worker still serves.
  auto again = ask(good);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->header().status(), idl::STATUS_OK);
}

TEST_F(IslandTest, WorkerKeepsTheIslandBetweenEpochsAndReplaysWhatItLacks) {
  start_worker("solo");
  WorkerWatch watch(participant());
  ASSERT_TRUE(watch.wait_seen({"solo"}, 60s));
  DirectWorker w(participant(), task(12, 8, 31));
  ASSERT_TRUE(w.matched());

  // Epoch 2 of island 1, whole, answered with a summary only: the worker keeps the state.
  optim::IslandTask e2 = w.island_task(1, 2, 3);
  e2.need_state = false;
  const optim::IslandOutcome after2 = optim::evolve_island(*w.opt, w.problem, e2);
  auto r2 = w.ask(w.message(e2));
  ASSERT_TRUE(r2.has_value());
  ASSERT_EQ(r2->header().status(), idl::STATUS_OK) << r2->header().message();
  EXPECT_FALSE(r2->has_state());
  const optim::IslandOutcome s2 = dds::outcome_from_idl(*r2, e2);
  EXPECT_TRUE(optim::check_outcome(e2, s2).ok()) << optim::check_outcome(e2, s2).detail;
  EXPECT_EQ(s2.summary.iteration, after2.state.iteration);
  EXPECT_TRUE(same_bits(s2.summary.best.objective, after2.state.best.objective));
  expect_same_state(s2.summary.migrant, after2.summary.migrant, "migrant");
  EXPECT_TRUE(optim::spot_check(w.problem, s2, 0).empty());

  // Epoch 3, resident, with an immigrant from island 0, whole state back: as evolve_island from
  // the state after epoch 2.
  optim::IslandTask e3 = w.island_task(1, 3, 2);
  e3.state = after2.state;
  e3.immigrant = optim::member_of(w.islands[0], 0);
  const optim::IslandOutcome after3 = optim::evolve_island(*w.opt, w.problem, e3);
  auto r3 = w.ask(w.message(e3, true));
  ASSERT_TRUE(r3.has_value());
  ASSERT_EQ(r3->header().status(), idl::STATUS_OK) << r3->header().message();
  ASSERT_TRUE(r3->has_state());
  expect_same_state(dds::outcome_from_idl(*r3, e3).state, after3.state, "resident epoch 3");

  // The same from the coordinator's own copy: epoch 2 replayed, then the immigrant and epoch 3.
  optim::IslandTask replayed = w.island_task(1, 3, 2);
  replayed.replay = {{2, 3, std::nullopt}};
  replayed.immigrant = e3.immigrant;
  auto rr = w.ask(w.message(replayed));
  ASSERT_TRUE(rr.has_value());
  ASSERT_EQ(rr->header().status(), idl::STATUS_OK) << rr->header().message();
  expect_same_state(dds::outcome_from_idl(*rr, e3).state, after3.state, "replayed epoch 3");

  // A resident task the worker cannot continue: not an error of the task, a request to send it
  // whole (the worker now holds island 1 before epoch 4, and nothing of island 2).
  auto stale = w.ask(w.message(e3, true));
  ASSERT_TRUE(stale.has_value());
  EXPECT_EQ(stale->header().status(), idl::STATUS_UNAVAILABLE);
  EXPECT_NE(dds::str(stale->header().message()).find("before epoch 4"), std::string::npos)
      << stale->header().message();
  auto none = w.ask(w.message(w.island_task(2, 3, 2), true));
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->header().status(), idl::STATUS_UNAVAILABLE);
  EXPECT_NE(dds::str(none->header().message()).find("none of this island"), std::string::npos)
      << none->header().message();

  // Malformed replays and immigrants name their field.
  struct Case {
    const char* name;
    std::function<void(idl::IslandTask&)> edit;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"replay after the epoch", [](idl::IslandTask& m) { m.replay()[0].epoch(3); },
       "replay[0].epoch: got 3"},
      {"replay generations", [](idl::IslandTask& m) { m.replay()[0].generations(0); },
       "replay[0].generations: got 0"},
      {"immigrant of two", [&](idl::IslandTask& m) { m.immigrant()[0] = dds::to_idl(w.islands[0]); },
       "immigrant[0].x.cols: got 4"},
      {"immigrant outside the box", [](idl::IslandTask& m) { m.immigrant()[0].x().data()[0] = 1e3; },
       "immigrant[0].x[0,0]: got 1000"},
      {"replay past the budget", [](idl::IslandTask& m) { m.replay()[0].generations(7); },
       "after the replay"},
  };
  for (const Case& c : cases) {
    idl::IslandTask bad = w.message(replayed);
    c.edit(bad);
    auto r = w.ask(bad);
    ASSERT_TRUE(r.has_value()) << c.name;
    EXPECT_EQ(r->header().status(), idl::STATUS_INVALID_ARGUMENT) << c.name;
    EXPECT_NE(dds::str(r->header().message()).find(c.field), std::string::npos)
        << c.name << ": " << r->header().message();
  }
}

}  // namespace
}  // namespace delta::testing
