#include "remote_pick_stream.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>

#include "cli.hpp"

extern char** environ;

namespace delta::deltactl {

namespace fs = std::filesystem;
using stream::Outcome;
using stream::PickRecord;

namespace {

/// The cell's clock: seconds since the Unix epoch, as the belt stamps its objects.
double wall_now() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string num(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

/// delta-belt: `given`, else beside this program (installed) or in the build tree's
/// services/belt/, else the name for PATH.
std::string find_belt(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& p : {self.parent_path() / "delta-belt",
                              self.parent_path().parent_path() / "belt" / "delta-belt"})
      if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "delta-belt";
}

/// The belt process of the stream: started with posix_spawnp, its output into a log file;
/// stopped (SIGTERM, then SIGKILL after 3 s) and reaped when it goes out of scope.
class BeltProcess {
 public:
  BeltProcess(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    // The belt joins a secured system as cell hardware (role simrobot, docs/security.md), not
    // with deltactl's operator identity.
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "DELTA_SECURITY_ROLE=", 20) != 0) env.emplace_back(*e);
    env.emplace_back("DELTA_SECURITY_ROLE=simrobot");
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawnattr_t attr;  // deltactl blocks SIGINT/SIGTERM for its own threads: not the belt's
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    const int rc = posix_spawnp(&pid_, exe.c_str(), &fa, &attr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) {
      pid_ = -1;
      throw CliError("unavailable", "cannot start the belt '" + exe + "': " + std::strerror(rc) +
                                        " (install delta-belt or name it with --belt-exe)",
                     Exit::failed);
    }
  }
  ~BeltProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 150 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (::waitpid(pid_, &status, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
  }
  BeltProcess(const BeltProcess&) = delete;
  BeltProcess& operator=(const BeltProcess&) = delete;
  /// False once it exited (it does after its --count objects).
  bool running() {
    int status = 0;
    if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
    return pid_ > 0;
  }

 private:
  pid_t pid_ = -1;
};

std::string point_arg(const Vec3& p) {
  std::ostringstream os;
  os.precision(9);
  os << p.x() << ',' << p.y() << ',' << p.z();
  return os.str();
}

/// One pick handed to the executor, followed on a thread of its own (joined at the latest when
/// it goes, also when the stream ends with an exception).
struct Execution {
  std::size_t record = 0;
  client::ExecuteOutcome outcome;
  std::thread thread;
  ~Execution() {
    if (thread.joinable()) thread.join();
  }
};

/// The stream's state between objects.
struct StreamState {
  double t0 = 0;       ///< the stream's start on the cell clock [s]
  double free_at = 0;  ///< when the last pick handed over places its object [s]; 0 = none yet
  std::deque<planning::BeltObject> pending;   ///< seen, not planned yet, in order
  std::vector<PickRecord> records;
  std::vector<std::unique_ptr<Execution>> executions;
  std::uint64_t last_id = 0;  ///< highest object id seen
};

void connect_or_throw(Session& s, client::Service service, const char* name, double timeout_s) {
  std::string error;
  if (s.client().connect(service, s.call(timeout_s, timeout_s), &error) != client::CallStatus::ok)
    throw CliError(s.interrupted() ? "interrupted" : "no_reply",
                   std::string("no ") + name + " service: " + error,
                   s.interrupted() ? Exit::interrupted : Exit::no_reply);
}

/// The plan request of the next pick: from the place, at rest, at `start` on the cell clock.
planning::BeltPickRequest pick_request(const PickStreamOptions& o, const planning::BeltObject& obj,
                                       double start) {
  planning::BeltPickRequest r;
  r.pick = o.cfg.pick;
  r.object = obj;
  r.start_m = o.cfg.pick.place_m;
  r.start_time_s = start;
  r.dwell_s = o.dwell_s;
  return r;
}

/// Hands a planned pick to the executor as the next link of the chain.
void hand_over(Session& s, const PickStreamOptions& o, StreamState& st,
               const planning::BeltPickPlan& plan, const std::string& chain) {
  auto e = std::make_unique<Execution>();
  e->record = st.records.size() - 1;
  sim::ExecutionPlan ep;
  ep.geometry = o.cfg.geometry;
  ep.limits = o.cfg.limits;
  ep.belt_pick = plan;
  client::ExecuteSettings settings;
  settings.chain_id = chain;
  settings.residual_s = o.residual_s;
  settings.label = "pick " + std::to_string(plan.object_id);
  const double timeout = std::max(0.0, plan.start_time_s - wall_now()) + plan.duration_s() + 15.0;
  const client::CallOptions call = s.call(timeout, o.discovery_timeout_s);
  Execution* raw = e.get();
  client::Client& c = s.client();
  raw->thread = std::thread([raw, ep, settings, call, &c] { raw->outcome = c.execute(ep, settings, call); });
  st.executions.push_back(std::move(e));
}

/// Plans the oldest pending object and hands it over, or records why not.
void plan_next(Session& s, const PickStreamOptions& o, StreamState& st, const std::string& chain,
               std::ostream* out) {
  const planning::BeltObject obj = st.pending.front();
  st.pending.pop_front();
  const double now = wall_now();
  // Busy robot: the pick follows the previous one at once (chained). Idle robot (no object was
  // waiting when it became free): the executor is in its residual window or at rest; the pick
  // starts after a lead that covers the window, the hand-over and the check.
  const bool chained = st.free_at > now + 2 * o.handoff_s;
  const double start = chained ? st.free_at : now + o.first_lead_s;
  PickRecord& r = st.records.emplace_back();
  r.object_id = obj.id;
  r.seen_s = obj.stamp_s - st.t0;
  planning::TaskConfig cfg = o.cfg;
  if (st.free_at == 0) cfg.optimizer = o.first_optimizer;  // nothing to start from yet
  const client::PickOutcome p =
      s.client().plan_pick(cfg, pick_request(o, obj, start), chain, s.call(2.0, o.discovery_timeout_s));
  r.latency_ms = p.replied ? p.latency_ms : -1;
  r.planner_ms = p.replied ? p.planner_ms : -1;
  r.warm_started = p.replied && p.warm_shapes > 0;
  if (!p.replied) {
    r.outcome = Outcome::failed;
    r.reason = "no plan: " + p.error;
  } else if (p.status != "ok" || !p.plan.feasible) {
    r.outcome = Outcome::missed;
    r.reason = p.status + ": " + p.message;
  } else if (wall_now() > start - o.handoff_s) {
    r.outcome = Outcome::too_late;
    r.reason = "the plan came " + num((wall_now() - start + o.handoff_s) * 1e3) +
               " ms after it had to be handed to the executor";
  } else {
    r.outcome = Outcome::picked;  // until the execution says otherwise
    r.start_s = start - st.t0;
    r.touch_s = r.start_s + p.plan.touch_time_s();
    r.depart_s = r.touch_s + p.plan.dwell_s;
    r.end_s = r.start_s + p.plan.duration_s();
    hand_over(s, o, st, p.plan, chain);
    st.free_at = start + p.plan.duration_s();
  }
  if (out)
    *out << "object " << obj.id << ": " << stream::to_string(r.outcome) << " (plan "
         << num(r.latency_ms, 3) << " ms" << (r.warm_started ? ", warm" : "") << ")"
         << (r.reason.empty() ? "" : ": " + r.reason) << "\n";
}

/// Waits for every execution and turns its final status into the record's outcome.
void collect(StreamState& st) {
  for (auto& e : st.executions) {
    if (e->thread.joinable()) e->thread.join();
    PickRecord& r = st.records[e->record];
    const client::ExecuteOutcome& x = e->outcome;
    r.tracking_samples = static_cast<long>(x.tracking_samples);
    if (x.tracking_samples > 0) {
      r.tracking_p50_m = x.tracking_error_p50_m;
      r.tracking_max_m = x.tracking_error_max_m;
    }
    if (!x.replied || x.state != "done") {
      r.outcome = Outcome::failed;
      r.reason = x.replied ? x.state + " (" + x.status + "): " + x.message : x.error;
    }
  }
}

/// Objects whose ids never arrived (the belt numbers them 1, 2, ...): missed, with the reason.
void account_unseen(StreamState& st) {
  std::map<std::uint64_t, bool> seen;
  for (const PickRecord& r : st.records) seen[r.object_id] = true;
  for (std::uint64_t id = 1; id <= st.last_id; ++id) {
    if (seen.count(id)) continue;
    PickRecord r;
    r.object_id = id;
    r.outcome = Outcome::missed;
    r.reason = "never received from the belt";
    st.records.push_back(r);
  }
  std::sort(st.records.begin(), st.records.end(),
            [](const PickRecord& a, const PickRecord& b) { return a.object_id < b.object_id; });
}

/// Brings the robot to the place, at rest, before the stream (a 1 cm hop up and down there: the
/// executor's approach does the move from wherever the robot is), so that the first pick starts
/// from where every pick ends.
void home(Session& s, const PickStreamOptions& o, std::ostream* out) {
  sim::ExecutionPlan ep;
  ep.geometry = o.cfg.geometry;
  ep.limits = o.cfg.limits;
  const Vec3 place = o.cfg.pick.place_m;
  ep.key_points_m = {place, place + Vec3(0, 0, 0.01), place};
  ep.intervals_s = {0.25, 0.25};
  client::ExecuteSettings settings;
  settings.label = "pick stream: to the place";
  settings.residual_s = 0.2;
  if (out) *out << "moving the robot to the place " << point_arg(place) << "\n";
  const client::ExecuteOutcome r = s.client().execute(ep, settings, s.call(0, o.discovery_timeout_s));
  if (!r.replied || r.state != "done")
    throw CliError(s.interrupted() ? "interrupted" : "failed",
                   "the robot did not reach the place: " + (r.replied ? r.state + ": " + r.message : r.error),
                   s.interrupted() ? Exit::interrupted : Exit::failed);
}

/// Takes the belt's objects and plans and hands over one pick at a time until the belt has
/// reported its `count` objects (or `give_up` passed) and none waits, or a signal came.
void stream_objects(Session& s, const PickStreamOptions& o, StreamState& st,
                    const std::string& belt, long count, double give_up, const std::string& chain,
                    std::ostream* out) {
  while (!s.interrupted()) {
    const double now = wall_now();
    const bool belt_done = st.last_id >= static_cast<std::uint64_t>(count) || now > give_up;
    if (st.pending.empty() && belt_done) break;
    const bool robot_busy = st.free_at > 0 && st.free_at - now > o.plan_ahead_s;
    const double wait = (st.pending.empty() || robot_busy) ? 0.01 : 0.0;
    if (auto obj = s.client().next_belt_object(belt, wait)) {
      st.last_id = std::max(st.last_id, obj->id);
      st.pending.push_back(*obj);
      continue;
    }
    if (!st.pending.empty() && !robot_busy) plan_next(s, o, st, chain, out);
  }
}

}  // namespace

PickStreamResult run_pick_stream(Session& s, const PickStreamOptions& o, std::ostream* out) {
  connect_or_throw(s, client::Service::planner, "planning", o.discovery_timeout_s);
  connect_or_throw(s, client::Service::executor, "executor", o.discovery_timeout_s);
  home(s, o, out);
  const std::string name = "ps" + std::to_string(::getpid());
  const long count = std::max(1L, std::lround(o.rate_hz * o.duration_s));
  const std::string log = (fs::temp_directory_path() / ("deltactl-" + name + "-belt.log")).string();
  StreamState st;
  st.t0 = wall_now();
  BeltProcess belt(find_belt(o.belt_exe),
                   {"--domain", std::to_string(s.client().domain()), "--name", name, "--seed",
                    std::to_string(o.seed), "--speed", num(o.belt_speed_m_s, 9), "--rate",
                    num(o.rate_hz, 9), "--spread", num(o.spread_m, 9), "--entry",
                    point_arg(o.entry_m), "--place", point_arg(o.cfg.pick.place_m), "--count",
                    std::to_string(count)},
                   log);
  try {
    stream_objects(s, o, st, name, count, st.t0 + o.duration_s + 10.0, "pick-stream-" + name, out);
  } catch (...) {
    s.client().stop();  // the robot rests before the picks' threads are joined
    throw;
  }
  PickStreamResult res;
  res.interrupted = s.interrupted();
  if (res.interrupted) s.client().stop();
  collect(st);
  account_unseen(st);
  res.duration_s = o.duration_s;  // the belt's; or to the last place, when that is later
  for (const PickRecord& r : st.records)
    if (r.outcome == Outcome::picked) res.duration_s = std::max(res.duration_s, r.end_s);
  res.records = std::move(st.records);
  return res;
}

}  // namespace delta::deltactl
