#pragma once
// Request/reply over two topics with an explicit header in the payload (Fast DDS notes in
// docs/dds.md): every request carries RequestHeader {client_id, request_id}; every reply carries
// ReplyHeader echoing it with a status and a message. Clients keep only replies with their own
// client_id; servers answer a repeated (client_id, request_id) with the same reply (reply cache),
// serve clients round-robin on a worker pool (none starves) and turn every exception into an error
// reply.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dds/bounded.hpp"
#include "dds/endpoint.hpp"
#include "dds/identity.hpp"
#include "dds/shutdown.hpp"
#include "dds/status.hpp"
#include "dds/topics.hpp"

namespace delta::dds {

/// Why a call produced no reply.
struct CallError {
  enum class Kind {
    none,          ///< no error
    no_service,    ///< no server matched the request/reply topics in time
    timeout,       ///< matched, but no reply in time
    service_lost,  ///< the server disappeared (unmatched or liveliness lost) while the request was
                   ///< pending
    send_failed,   ///< Fast DDS refused the write
    interrupted,   ///< SIGINT/SIGTERM (ClientOptions::interrupt) while waiting
  };
  Kind kind = Kind::none;
  std::string message;  ///< names the service, the topic and the request id
  explicit operator bool() const { return kind != Kind::none; }
};

/// A reply or the reason there is none.
template <class Rep>
struct CallResult {
  std::optional<Rep> reply;
  CallError error;
  bool ok() const { return reply.has_value(); }
};

/// Seconds with one decimal, for messages.
inline std::string seconds_text(Millis d) {
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << static_cast<double>(d.count()) / 1000.0 << " s";
  return os.str();
}

struct ClientOptions {
  std::string request_profile = profiles::kRequest;     ///< data_writer profile of requests
  std::string reply_profile = profiles::kServiceReply;  ///< data_reader profile of replies
  Millis discovery_timeout{5000};                       ///< call(): longest wait for the service
  Millis poll{50};  ///< how often a wait checks for service loss
  /// Rewrite a pending request (same id) when no reply came for this long; 0 = never. Safe:
  /// servers answer a repeated (client_id, request_id) from their reply cache.
  Millis retry_after{0};
  /// Set by SIGINT/SIGTERM: a wait then ends with CallError::Kind::interrupted (nullptr = none).
  const ShutdownSignal* interrupt = nullptr;
  /// With a value > 0, a server whose reply writer has not been reported alive this long after
  /// the match counts as gone (0 = no such check, the default: Fast DDS does not always report a
  /// first "alive" change to a reader, and a live server was dropped; a server that dies before
  /// its first assertion is then seen at the participant lease, docs/dds.md "Presence").
  Millis liveliness_lease{0};
};

/// Options of a client on a hot path (e.g. topics::kKinematicsHotRequest / kKinematicsHotReply):
/// best effort both ways, the request rewritten (same id) every `retry` until a reply comes, no
/// liveliness (presence is the match; a dead server is seen at the participant lease).
inline ClientOptions hot_path_options(Millis retry = Millis(50)) {
  ClientOptions o;
  o.request_profile = profiles::kRequestHot;
  o.reply_profile = profiles::kReplyHot;
  o.retry_after = retry;
  o.liveliness_lease = Millis(0);
  return o;
}

/// Typed client. Thread-safe: several threads may send and wait at once.
///
/// Presence: a server is a participant that has both a matched reader of our requests and a
/// matched, alive writer of replies (servers' reply writers have MANUAL_BY_TOPIC liveliness with a
/// 1.5 s lease, asserted by the server). A passive reader of the request topic is therefore never
/// taken for the server. send() writes only once a server is present and remembers which one;
/// wait() ends with service_lost as soon as that server's reply writer unmatches or loses its
/// liveliness.
template <class ReqPubSub, class RepPubSub>
class Client {
 public:
  using Request = typename ReqPubSub::type;
  using Reply = typename RepPubSub::type;

  /// service: a human name for messages ("planner"); label: the readable start of the client id
  /// (the id itself is bound_client_id(participant, label), identity.hpp).
  Client(Participant& participant, std::string service, const std::string& request_topic,
         const std::string& reply_topic, ClientOptions options = {}, std::string label = {})
      : service_(std::move(service)),
        client_id_(bound_client_id(participant, label.empty() ? std::string("client") : label)),
        options_(std::move(options)),
        domain_(participant.domain()),
        writer_(participant, request_topic, options_.request_profile),
        reader_(participant, reply_topic, options_.reply_profile, ReaderOptions{},
                [this](Received<Reply>&& r) { on_reply(std::move(r)); }) {}

  const std::string& client_id() const { return client_id_; }
  const std::string& service() const { return service_; }
  /// A fresh request id (1, 2, ...).
  std::uint64_t next_request_id() { return ++last_request_id_; }

  /// Participants that serve this client now (see the class comment).
  std::set<PeerId> servers() const {
    const std::set<PeerId> readers = writer_.matches().alive_peers();
    const std::set<PeerId> writers = reader_.matches().alive_peers(options_.liveliness_lease);
    std::set<PeerId> out;
    for (const PeerId& p : writers) {
      if (readers.count(p)) out.insert(p);
    }
    return out;
  }
  /// True once a server is present.
  bool service_matched() const { return !servers().empty(); }
  /// Waits (bounded) until a server is present.
  bool wait_for_service(Millis timeout) const {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      const long seen_w = writer_.matches().changes();
      const long seen_r = reader_.matches().changes();
      if (service_matched()) return true;
      const auto now = Clock::now();
      if (now >= deadline) return false;
      if (options_.interrupt && options_.interrupt->requested()) return false;
      const Millis step =
          std::min(Millis(20), std::chrono::duration_cast<Millis>(deadline - now) + Millis(1));
      if (writer_.matches().changes() == seen_w) reader_.matches().wait_change(seen_r, step);
    }
  }

  /// Fills the header (client_id; a fresh request_id unless one is set) and writes the request to
  /// the present server (no_service if there is none).
  CallError send(Request& request) {
    dds::assign_id(request.header().client_id(), client_id_, "header.client_id");
    if (request.header().request_id() == 0) request.header().request_id(next_request_id());
    const std::uint64_t id = request.header().request_id();
    const std::set<PeerId> present = servers();
    if (present.empty()) {
      return {CallError::Kind::no_service, "no " + service_ + " service present for request " +
                                               std::to_string(id) + " (nothing serves " +
                                               writer_.topic_name() + " / " + reader_.topic_name() +
                                               " on DDS domain " + std::to_string(domain_) + ")"};
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Pending& p = expected_[id];
      p.server = *present.begin();
      p.sent = Clock::now();
      if (options_.retry_after.count() > 0) p.request = request;
    }
    if (!writer_.write(request)) {
      return {CallError::Kind::send_failed, service_ + " service: could not send request " +
                                                std::to_string(id) + " on " + writer_.topic_name()};
    }
    return {};
  }

  /// Waits for the next reply to request_id (a status stream gives several, in order).
  CallResult<Reply> wait(std::uint64_t request_id, Millis timeout) {
    const auto deadline = Clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      auto it = expected_.find(request_id);
      if (it != expected_.end() && !it->second.replies.empty()) {
        CallResult<Reply> r;
        r.reply = std::move(it->second.replies.front());
        it->second.replies.pop_front();
        it->second.answered = true;
        return r;
      }
      const auto now = Clock::now();
      if (options_.interrupt && options_.interrupt->requested()) {
        return {std::nullopt,
                {CallError::Kind::interrupted, "interrupted while waiting for the " + service_ +
                                                   " service's reply to request " +
                                                   std::to_string(request_id)}};
      }
      if (it != expected_.end()) {
        lock.unlock();
        const bool present = servers().count(it->second.server) > 0;
        lock.lock();
        it = expected_.find(request_id);
        if (!present && it != expected_.end() && it->second.replies.empty()) {
          return {std::nullopt,
                  {CallError::Kind::service_lost,
                   service_ + " service went away while request " + std::to_string(request_id) +
                       " was pending (its reply writer on " + reader_.topic_name() +
                       " unmatched or lost its liveliness: process stopped, killed or cut off)"}};
        }
        if (it != expected_.end() && it->second.request && !it->second.answered &&
            now - it->second.sent >= options_.retry_after) {
          it->second.sent = now;
          ++retries_;
          const Request again = *it->second.request;
          lock.unlock();
          writer_.write(again);
          lock.lock();
          continue;
        }
      }
      if (now >= deadline) {
        return {std::nullopt,
                {CallError::Kind::timeout,
                 service_ + " service did not answer request " + std::to_string(request_id) +
                     " within " + seconds_text(timeout) + " (no reply on " + reader_.topic_name() +
                     ", domain " + std::to_string(domain_) + ")"}};
      }
      Millis step = options_.poll;
      if (options_.retry_after.count() > 0) step = std::min(step, options_.retry_after);
      cv_.wait_until(lock, std::min(deadline, now + step));
    }
  }

  /// Stops expecting replies to request_id (frees what was stored for it).
  void forget(std::uint64_t request_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    expected_.erase(request_id);
  }

  /// wait_for_service (at most min(timeout, discovery_timeout)), send, wait for the reply.
  CallResult<Reply> call(Request& request, Millis timeout) {
    const auto start = Clock::now();
    const Millis discovery = std::min(timeout, options_.discovery_timeout);
    if (!wait_for_service(discovery)) {
      if (options_.interrupt && options_.interrupt->requested()) {
        return {std::nullopt,
                {CallError::Kind::interrupted,
                 "interrupted while looking for the " + service_ + " service"}};
      }
      return {std::nullopt,
              {CallError::Kind::no_service,
               "no " + service_ + " service found within " + seconds_text(discovery) +
                   " (nothing matched " + writer_.topic_name() + " / " + reader_.topic_name() +
                   " on DDS domain " + std::to_string(domain_) + "; is it running?)"}};
    }
    if (CallError e = send(request)) return {std::nullopt, e};
    const auto left = std::chrono::duration_cast<Millis>(timeout - (Clock::now() - start));
    CallResult<Reply> r = wait(request.header().request_id(), std::max(left, Millis(1)));
    forget(request.header().request_id());
    return r;
  }

  /// Requests rewritten because no reply came within retry_after.
  long retries() const { return retries_.load(); }
  /// Replies received that were not expected (late repeats, other requests): dropped.
  long duplicates() const { return duplicates_.load(); }

  Writer<ReqPubSub>& writer() { return writer_; }
  Reader<RepPubSub>& reader() { return reader_; }

 private:
  struct Pending {
    PeerId server{};                 ///< the server the request went to
    Clock::time_point sent;          ///< last write (for retry_after)
    std::optional<Request> request;  ///< kept for retries
    std::deque<Reply> replies;       ///< received, not yet taken
    bool answered = false;           ///< a reply was taken (no more retries)
  };

  // Listener thread: keep only our own replies to requests we still expect.
  void on_reply(Received<Reply>&& r) {
    if (r.data.header().request().client_id() != client_id_) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = expected_.find(r.data.header().request().request_id());
      if (it == expected_.end()) {
        ++duplicates_;
        return;
      }
      it->second.replies.push_back(std::move(r.data));
      it->second.request.reset();  // answered: nothing to retry
    }
    cv_.notify_all();
  }

  std::string service_;
  std::string client_id_;
  ClientOptions options_;
  int domain_;
  std::atomic<std::uint64_t> last_request_id_{0};
  std::atomic<long> retries_{0};
  std::atomic<long> duplicates_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::uint64_t, Pending> expected_;
  Writer<ReqPubSub> writer_;
  Reader<RepPubSub> reader_;
};

/// What a handler learns about the request it serves.
struct RequestContext {
  std::string client_id;
  std::uint64_t request_id = 0;
  std::shared_ptr<const std::atomic<bool>> cancel;  ///< set by Server::cancel()
  bool cancelled() const { return cancel && cancel->load(); }
};

struct ServerOptions {
  int threads = 1;                                      ///< worker threads serving requests
  /// Lanes by cost: lane i has its own queue and lane_threads[i] threads, and the server's
  /// `lane_of` puts each request in one (so cheap requests never wait behind heavy ones). Empty:
  /// one lane of `threads` threads.
  std::vector<int> lane_threads;
  std::size_t cache_size = 256;                         ///< replies kept for repeated request ids
  /// ... and their serialized bytes at most (the oldest go first; the newest is always kept): a
  /// plan's reply with a long log is megabytes, and the cache must not grow the service's memory
  /// without bound.
  std::size_t cache_bytes = std::size_t{8} << 20;
  std::string request_profile = profiles::kRequest;     ///< data_reader profile of requests
  std::string reply_profile = profiles::kServiceReply;  ///< data_writer profile of replies
  /// Liveliness assertion period of the reply writer (its profile's MANUAL_BY_TOPIC lease is 1.5
  /// s); 0 = none (a reply profile without MANUAL_BY_TOPIC liveliness, e.g. a hot path).
  Millis liveliness_period{200};
  /// Cancel the queued and running requests of a client whose participant no longer has a matched
  /// request writer (it exited, crashed or was cut off), checked every liveliness_period: a plan
  /// nobody waits for must not hold a worker for its whole budget. Off for services whose work
  /// must finish anyway (an execution brings the robot to the end of its path).
  bool cancel_orphans = false;
};

/// Typed server. The handler runs on the worker threads (or, for requests `inline_if` accepts, in
/// the receive callback: no thread hand-off on the latency path); it returns the reply with its
/// status and message set (the server echoes the request header into it).
///
/// Exactly once: a (client_id, request_id) is computed at most once. A repeat of an answered
/// request gets the cached reply; a repeat of a queued or running one is dropped (its reply will
/// come). A request whose client id is malformed is answered STATUS_INVALID_ARGUMENT; one whose
/// id is bound to another participant (client_id_problem) is dropped unanswered (an answer would
/// reach the client that owns the id). Neither reaches the handler nor the cache.
template <class ReqPubSub, class RepPubSub>
class Server {
 public:
  using Request = typename ReqPubSub::type;
  using Reply = typename RepPubSub::type;
  using Handler = std::function<Reply(const Request&, const RequestContext&)>;
  using InlineIf = std::function<bool(const Request&)>;
  /// The lane of a request (an index into ServerOptions::lane_threads; out of range: the last).
  using LaneOf = std::function<std::size_t(const Request&)>;

  Server(Participant& participant, std::string service, const std::string& request_topic,
         const std::string& reply_topic, Handler handler, ServerOptions options = {},
         InlineIf inline_if = {}, LaneOf lane_of = {})
      : service_(std::move(service)),
        handler_(std::move(handler)),
        inline_if_(std::move(inline_if)),
        lane_of_(std::move(lane_of)),
        options_(std::move(options)),
        lanes_(make_lanes(options_)),
        writer_(participant, reply_topic, options_.reply_profile),
        reader_(participant, request_topic, options_.request_profile, ReaderOptions{},
                [this](Received<Request>&& r) { on_request(std::move(r)); }) {
    for (std::size_t l = 0; l < lanes_.size(); ++l)
      for (int i = 0; i < lanes_[l]->threads; ++i)
        threads_.emplace_back([this, l] { serve(*lanes_[l]); });
    if (options_.liveliness_period.count() > 0)
      alive_thread_ = std::thread([this] { assert_liveliness(); });
  }
  ~Server() { stop(); }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Stops taking requests, signals cancel to running handlers and joins the workers.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
      for (auto& [key, flag] : cancel_flags_) flag->store(true);
    }
    for (auto& lane : lanes_) lane->cv.notify_all();
    alive_cv_.notify_all();
    for (auto& t : threads_) {
      if (t.joinable()) t.join();
    }
    if (alive_thread_.joinable()) alive_thread_.join();
  }

  /// Cancels a queued or running request; false if unknown or already answered.
  bool cancel(const std::string& client_id, std::uint64_t request_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cancel_flags_.find({client_id, request_id});
    if (it == cancel_flags_.end()) return false;
    it->second->store(true);
    return true;
  }

  /// Writes an extra reply outside the handler (e.g. a status stream); the header must be set.
  /// Never called under the server's lock.
  bool publish(const Reply& reply) { return writer_.write(reply); }

  long served() const { return served_.load(); }      ///< replies computed
  long repeats() const { return repeats_.load(); }    ///< repeated requests (cache or in flight)
  long rejected() const { return rejected_.load(); }  ///< requests with an unbound client id
  long orphans() const { return orphans_.load(); }    ///< cancelled: their client went away
  std::size_t queued() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& lane : lanes_) n += lane->queued;
    return n;
  }
  Writer<RepPubSub>& writer() { return writer_; }
  const std::string& service() const { return service_; }

 private:
  using Key = std::pair<std::string, std::uint64_t>;
  struct Item {
    Request request;
    std::string problem;  ///< client_id_problem(): non-empty = reject
  };
  /// One queue per lane, per client inside it (round-robin between clients), and its threads.
  struct Lane {
    int threads = 1;
    std::map<std::string, std::deque<Item>> per_client;
    std::deque<std::string> round_robin;
    std::size_t queued = 0;
    std::condition_variable cv;
  };
  static std::vector<std::unique_ptr<Lane>> make_lanes(const ServerOptions& o) {
    std::vector<int> n = o.lane_threads;
    if (n.empty()) n.push_back(o.threads);
    std::vector<std::unique_ptr<Lane>> lanes;
    for (int t : n) {
      lanes.push_back(std::make_unique<Lane>());
      lanes.back()->threads = std::max(1, t);
    }
    return lanes;
  }

  // Listener thread: serve inline if allowed, else queue in its lane (per client, for round-robin
  // service).
  void on_request(Received<Request>&& r) {
    std::string problem = id_problem(r.data.header().client_id(), "header.client_id");
    if (problem.empty())
      problem = client_id_problem(dds::str(r.data.header().client_id()), sender_of(r.info));
    Item item{std::move(r.data), std::move(problem)};
    if (inline_if_ && item.problem.empty() && inline_if_(item.request)) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stopping_) return;
      }
      handle(item);
      return;
    }
    std::size_t l = 0;
    if (lane_of_ && item.problem.empty() && lanes_.size() > 1)
      l = std::min(lane_of_(item.request), lanes_.size() - 1);
    Lane& lane = *lanes_[l];
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      const std::string& client = dds::str(item.request.header().client_id());
      auto& q = lane.per_client[client];
      if (q.empty()) lane.round_robin.push_back(client);
      const Key key{client, item.request.header().request_id()};
      q.push_back(std::move(item));
      ++lane.queued;
      if (!cancel_flags_.count(key))
        cancel_flags_[key] = std::make_shared<std::atomic<bool>>(false);
    }
    lane.cv.notify_one();
  }

  void serve(Lane& lane) {
    for (;;) {
      Item item;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        lane.cv.wait(lock, [&] { return stopping_ || lane.queued > 0; });
        if (stopping_) return;
        const std::string client = lane.round_robin.front();
        lane.round_robin.pop_front();
        auto& q = lane.per_client[client];
        item = std::move(q.front());
        q.pop_front();
        --lane.queued;
        if (!q.empty()) {
          lane.round_robin.push_back(client);
        } else {
          lane.per_client.erase(client);
        }
      }
      handle(item);
    }
  }

  // Asserts every liveliness_period, and at once when a new reader matches the reply writer (a
  // client starts watching the lease only at the first assertion it receives).
  void assert_liveliness() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      const long seen = writer_.matches().changes();
      if (options_.cancel_orphans) cancel_orphans();
      lock.unlock();
      writer_.assert_liveliness();
      const auto next = Clock::now() + options_.liveliness_period;
      while (Clock::now() < next && writer_.matches().changes() == seen) {
        writer_.matches().wait_change(seen, std::min(Millis(50), options_.liveliness_period));
        std::lock_guard<std::mutex> check(mutex_);
        if (stopping_) return;
      }
      lock.lock();
    }
  }

  // Under the lock: sets the cancel flag of every request whose client's participant has had no
  // matched request writer for 0.5 s (its id names the participant: identity.hpp; the grace
  // covers a sample that arrives just before its writer's match is reported).
  void cancel_orphans() {
    if (cancel_flags_.empty()) {
      orphan_since_.clear();
      return;
    }
    std::set<std::string> present;
    for (const PeerId& p : reader_.matches().alive_peers()) present.insert(peer_hex(p));
    const auto now = Clock::now();
    std::map<Key, Clock::time_point> still;
    for (auto& [key, flag] : cancel_flags_) {
      const std::string& id = key.first;
      const auto last = id.rfind('#');
      const auto mid =
          last == std::string::npos || last == 0 ? std::string::npos : id.rfind('#', last - 1);
      if (mid == std::string::npos || present.count(id.substr(mid + 1, last - mid - 1))) continue;
      const auto it = orphan_since_.find(key);
      const auto since = it == orphan_since_.end() ? now : it->second;
      if (now - since >= Millis(500)) {
        if (!flag->exchange(true)) ++orphans_;
      } else {
        still[key] = since;
      }
    }
    orphan_since_ = std::move(still);
  }

  void handle(const Item& item) {
    const Request& req = item.request;
    const Key key{req.header().client_id(), req.header().request_id()};
    if (!item.problem.empty()) {
      ++rejected_;
      std::lock_guard<std::mutex> lock(mutex_);
      cancel_flags_.erase(key);
    }
    if (!item.problem.empty() && item.problem.find("bound to participant") != std::string::npos) {
      return;  // another participant's id: answering would address that client; drop it
    }
    if (!item.problem.empty()) {
      Reply rep;
      rep.header().status(idl::STATUS_INVALID_ARGUMENT);
      dds::assign_text(rep.header().message(), "header.client_id = '" + key.first + "': " + item.problem);
      rep.header().request(req.header());
      publish(rep);
      return;
    }
    std::shared_ptr<std::atomic<bool>> flag;
    std::optional<Reply> cached;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (auto c = cache_index_.find(key); c != cache_index_.end()) {
        ++repeats_;
        cached = c->second->reply;
      } else if (in_flight_.count(
                     key)) {  // a duplicate of a request being served: its reply will come
        ++repeats_;
        return;
      } else {
        in_flight_.insert(key);
        auto f = cancel_flags_.find(key);
        flag = f != cancel_flags_.end() ? f->second : std::make_shared<std::atomic<bool>>(false);
        cancel_flags_[key] = flag;
      }
    }
    if (cached) {
      publish(*cached);  // outside the lock
      return;
    }
    Reply rep = compute(req, RequestContext{key.first, key.second, flag});
    rep.header().request(req.header());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      in_flight_.erase(key);
      cancel_flags_.erase(key);
      // The generated type's own size function: constructing a RepPubSub would compute the
      // type's maximum size, a loop over every sequence bound, on every reply.
      const std::size_t bytes = Reply::getCdrSerializedSize(rep) + 4;  // + encapsulation
      cache_.push_front(CacheEntry{key, rep, bytes});
      cache_index_[key] = cache_.begin();
      cache_bytes_ += bytes;
      while (cache_.size() > 1 &&
             (cache_.size() > options_.cache_size || cache_bytes_ > options_.cache_bytes)) {
        cache_bytes_ -= cache_.back().bytes;
        cache_index_.erase(cache_.back().key);
        cache_.pop_back();
      }
    }
    ++served_;
    publish(rep);
  }

  Reply compute(const Request& req, const RequestContext& ctx) {
    Reply rep;
    if (dds::str(req.header().client_id()).empty() || req.header().request_id() == 0) {
      rep.header().status(idl::STATUS_INVALID_ARGUMENT);
      dds::assign_text(rep.header().message(), dds::str(req.header().client_id()).empty()
                               ? "header.client_id = '': must not be empty"
                               : "header.request_id = 0: must be >= 1");
      return rep;
    }
    try {
      rep = handler_(req, ctx);
    } catch (const std::exception& e) {
      rep = Reply();
      rep.header().status(idl::STATUS_INTERNAL_ERROR);
      dds::assign_text(rep.header().message(), service_ + ": " + e.what());
    } catch (...) {
      rep = Reply();
      rep.header().status(idl::STATUS_INTERNAL_ERROR);
      dds::assign_text(rep.header().message(), service_ + ": unknown exception");
    }
    return rep;
  }

  std::string service_;
  Handler handler_;
  InlineIf inline_if_;
  LaneOf lane_of_;
  ServerOptions options_;
  std::vector<std::unique_ptr<Lane>> lanes_;
  mutable std::mutex mutex_;
  std::condition_variable alive_cv_;
  bool stopping_ = false;
  std::map<Key, std::shared_ptr<std::atomic<bool>>> cancel_flags_;
  std::set<Key> in_flight_;
  std::map<Key, Clock::time_point> orphan_since_;  ///< requests whose client is not matched
  struct CacheEntry {
    Key key;
    Reply reply;
    std::size_t bytes = 0;  ///< serialized size
  };
  std::list<CacheEntry> cache_;  ///< newest first
  std::map<Key, typename std::list<CacheEntry>::iterator> cache_index_;
  std::size_t cache_bytes_ = 0;  ///< sum of the entries' bytes
  std::atomic<long> served_{0};
  std::atomic<long> repeats_{0};
  std::atomic<long> rejected_{0};
  std::atomic<long> orphans_{0};
  std::vector<std::thread> threads_;
  std::thread alive_thread_;
  Writer<RepPubSub> writer_;
  Reader<ReqPubSub> reader_;
};

}  // namespace delta::dds
