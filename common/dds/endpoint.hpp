#pragma once
// Typed DataWriter / DataReader owners. Listeners only count matches and move samples into a
// bounded queue (or a caller-supplied sink), and hand match / liveliness / deadline events to an
// optional callback; all work happens on the caller's threads.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "dds/participant.hpp"

namespace delta::dds {

using Clock = std::chrono::steady_clock;
using Millis = std::chrono::milliseconds;

/// The 12-byte GUID prefix of a remote endpoint's participant (the first bytes of its handle).
using PeerId = std::array<unsigned char, 12>;
inline PeerId peer_of(const fdds::InstanceHandle_t& handle) {
  PeerId p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = handle.value[i];
  return p;
}

/// Counts matched remote endpoints and lets callers wait for a count (shared by writer and reader).
/// It also keeps which participants the matched endpoints belong to and whether each one is alive
/// (the liveliness a reader sees), so a client can tell a server from a passive reader.
class MatchCounter {
 public:
  void set(int current) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count_ = current;
      ++changes_;
    }
    cv_.notify_all();
  }
  /// A remote endpoint matched (change > 0) or unmatched (change < 0).
  void update(int current, const fdds::InstanceHandle_t& handle, int change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count_ = current;
      ++changes_;
      const std::array<unsigned char, 16> key = key_of(handle);
      if (change > 0) {
        // A writer another reader of this process already saw alive is asserted for this one
        // too: Fast DDS reports a remote writer's liveliness per participant, so a reader that
        // matches it after its first assertion gets no "alive" change of its own.
        endpoints_[key] = Endpoint{true, alive_writers().seen(key), Clock::now()};
      } else if (change < 0) {
        endpoints_.erase(key);
      }
    }
    cv_.notify_all();
  }
  /// Liveliness of a matched remote writer changed.
  void set_alive(const fdds::InstanceHandle_t& handle, bool alive) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = endpoints_.find(key_of(handle));
      if (it != endpoints_.end()) {
        it->second.alive = alive;
        if (alive) it->second.asserted = true;
      }
      alive_writers().mark(key_of(handle), alive);
      ++changes_;
    }
    cv_.notify_all();
  }
  /// Participants with at least one matched endpoint that is alive. With `first_assertion` > 0
  /// (a reader's matches with a finite liveliness lease), a writer matched that long ago whose
  /// liveliness was never asserted counts as not alive: Fast DDS 2.9.1 starts watching a remote
  /// writer's lease only at its first assertion (LivelinessManager::add_writer leaves it
  /// NOT_ASSERTED), so a server that dies right after the match would otherwise be seen only at
  /// the participant lease.
  std::set<PeerId> alive_peers(Millis first_assertion = Millis(0)) const {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<PeerId> out;
    for (const auto& [key, e] : endpoints_) {
      if (!e.alive) continue;
      if (first_assertion.count() > 0 && !e.asserted && now - e.matched_at > first_assertion)
        continue;
      PeerId p{};
      std::copy(key.begin(), key.begin() + 12, p.begin());
      out.insert(p);
    }
    return out;
  }
  int count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  /// Waits until at least `n` endpoints are matched; false on timeout.
  bool wait_at_least(int n, Millis timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_ >= n; });
  }
  /// Waits until something changes after `seen` (a value of changes()), at most timeout.
  void wait_change(long seen, Millis timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return changes_ != seen; });
  }
  long changes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return changes_;
  }

 private:
  static std::array<unsigned char, 16> key_of(const fdds::InstanceHandle_t& h) {
    std::array<unsigned char, 16> k{};
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = h.value[i];
    return k;
  }
  /// Remote writers whose liveliness some reader of this process saw asserted (and not lost since).
  class AliveWriters {
   public:
    void mark(const std::array<unsigned char, 16>& key, bool alive) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (alive) {
        keys_.insert(key);
      } else {
        keys_.erase(key);
      }
    }
    bool seen(const std::array<unsigned char, 16>& key) const {
      std::lock_guard<std::mutex> lock(mutex_);
      return keys_.count(key) > 0;
    }

   private:
    mutable std::mutex mutex_;
    std::set<std::array<unsigned char, 16>> keys_;
  };
  static AliveWriters& alive_writers() {
    static AliveWriters w;
    return w;
  }
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  int count_ = 0;
  long changes_ = 0;
  struct Endpoint {
    bool alive = true;      ///< not reported as having lost its liveliness
    bool asserted = false;  ///< its liveliness was reported alive at least once
    Clock::time_point matched_at;
  };
  std::map<std::array<unsigned char, 16>, Endpoint> endpoints_;  ///< matched endpoint -> state
};

/// An entity's identity (a GUID / instance handle) as plain bytes, so that code outside common/dds
/// can keep and compare them without Fast DDS types.
struct Handle {
  std::array<std::uint8_t, 16> bytes{};
  /// The participant part (the GUID prefix): the same for every endpoint of one process.
  Handle participant() const {
    Handle h;
    std::copy(bytes.begin(), bytes.begin() + 12, h.bytes.begin());
    return h;
  }
  bool operator==(const Handle& o) const { return bytes == o.bytes; }
  bool operator!=(const Handle& o) const { return bytes != o.bytes; }
  bool operator<(const Handle& o) const { return bytes < o.bytes; }
};
inline Handle handle_of(const fdds::InstanceHandle_t& h) {
  Handle r;
  for (std::size_t i = 0; i < r.bytes.size(); ++i) r.bytes[i] = h.value[i];
  return r;
}

/// A remote endpoint matched (change > 0) or unmatched (change < 0).
struct MatchEvent {
  Handle remote;  ///< the remote reader (for a writer) or writer (for a reader)
  int change = 0;
};
using MatchFn = std::function<void(const MatchEvent&)>;

/// Typed writer. PubSubType is a fastddsgen `...PubSubType` class. `on_match` (optional) is told
/// of every match change, on the listener thread (it must only record and return).
template <class PubSubType>
class Writer {
 public:
  using Type = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic_name, const std::string& profile,
         MatchFn on_match = {})
      : participant_(participant), topic_name_(topic_name) {
    listener_.on_match = std::move(on_match);
    fdds::Topic* topic = participant.topic<PubSubType>(topic_name);
    const fdds::DataWriterQos qos = participant.writer_qos(profile);
    // Every writer gets a listener: a missed deadline always calls the writer's own listener
    // (Fast DDS notes in docs/dds.md, bug #3423).
    writer_ =
        participant.publisher()->create_datawriter(topic, qos, &listener_, fdds::StatusMask::all());
    if (!writer_) {
      throw std::runtime_error("DDS: cannot create writer on " + topic_name + " with profile " +
                               profile);
    }
  }
  ~Writer() {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample; false if Fast DDS refused it (e.g. the history is full).
  bool write(const Type& sample) {
    return writer_->write(const_cast<Type*>(&sample));  // the DDS API takes void*
  }
  /// Number of matched readers.
  int matched() const { return listener_.matches.count(); }
  /// Matched readers and the participants they belong to.
  const MatchCounter& matches() const { return listener_.matches; }
  /// Waits until at least n readers are matched; false on timeout.
  bool wait_for_readers(int n, Millis timeout) const {
    return listener_.matches.wait_at_least(n, timeout);
  }
  /// Asserts liveliness (MANUAL_BY_TOPIC / MANUAL_BY_PARTICIPANT writers).
  bool assert_liveliness() { return writer_->assert_liveliness() == ReturnCode_t::RETCODE_OK; }
  /// Waits until every matched reliable reader acknowledged what was written; false on timeout.
  bool wait_for_acknowledgments(Millis timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(ns / 1000000000),
               static_cast<std::uint32_t>(ns % 1000000000))) == ReturnCode_t::RETCODE_OK;
  }
  /// Number of offered deadlines this writer missed.
  long deadlines_missed() const { return listener_.deadlines_missed.load(); }
  const std::string& topic_name() const { return topic_name_; }
  fdds::DataWriter* get() const { return writer_; }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  struct Listener : fdds::DataWriterListener {
    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
      matches.update(s.current_count, s.last_subscription_handle, s.current_count_change);
      if (on_match) on_match({handle_of(s.last_subscription_handle), s.current_count_change});
    }
    void on_offered_deadline_missed(fdds::DataWriter*,
                                    const fdds::OfferedDeadlineMissedStatus&) override {
      ++deadlines_missed;
    }
    MatchCounter matches;
    std::atomic<long> deadlines_missed{0};
    MatchFn on_match;
  };

  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  fdds::DataWriter* writer_ = nullptr;
};

/// A received sample with its SampleInfo. `info.valid_data` is false for instance-state changes
/// (only delivered when the reader was built with include_invalid = true).
template <class T>
struct Received {
  T data;
  fdds::SampleInfo info;
  bool valid() const { return info.valid_data; }
  /// The writer that sent it.
  Handle writer() const { return handle_of(info.publication_handle); }
  /// Its instance (keyed topics).
  Handle instance() const { return handle_of(info.instance_handle); }
};

/// Who wrote a sample: the writer's participant (GUID prefix), the writer's GUID and the
/// participant's name from discovery. The drives bind to one writer by it.
struct WriterIdentity {
  std::string participant_prefix;  ///< GUID prefix of the writer's participant
  std::string writer;              ///< the writer's full GUID, as text
  std::string participant_name;    ///< "" if the participant is not (or no longer) known
  bool same_writer(const WriterIdentity& o) const { return writer == o.writer; }
};

/// The identity of the writer of a received sample.
inline WriterIdentity writer_identity(const Participant& p, const fdds::SampleInfo& info) {
  WriterIdentity id;
  const auto& guid = info.sample_identity.writer_guid();
  id.participant_prefix = guid_prefix_text(guid.guidPrefix);
  std::ostringstream os;
  os << guid;
  id.writer = os.str();
  id.participant_name = p.participant_name(id.participant_prefix);
  return id;
}

/// Liveliness, deadline and match events seen by a reader.
struct ReaderEvent {
  enum class Kind {
    liveliness_lost,
    liveliness_regained,
    deadline_missed,
    writer_matched,
    writer_unmatched
  };
  Kind kind;
  Handle handle;   ///< writer handle (liveliness, match) or instance handle (deadline)
  int change = 0;  ///< writer_matched / writer_unmatched: the change of the match count
};
using ReaderEventFn = std::function<void(const ReaderEvent&)>;

struct ReaderOptions {
  std::size_t max_queue = 4096;   ///< oldest samples are dropped beyond this (counted)
  bool include_invalid = false;   ///< also queue samples with valid_data == false
  /// Told of every liveliness / deadline / match event, on the listener thread (it must only
  /// record and return).
  ReaderEventFn on_event;
};

/// Typed reader. By default samples go to a bounded queue read with take(); with a sink, the
/// listener hands every sample to the sink instead (the sink must only store it and return).
template <class PubSubType>
class Reader {
 public:
  using Type = typename PubSubType::type;
  using Sink = std::function<void(Received<Type>&&)>;

  Reader(Participant& participant, const std::string& topic_name, const std::string& profile,
         ReaderOptions options = {}, Sink sink = {})
      : participant_(participant),
        topic_name_(topic_name),
        options_(options),
        sink_(std::move(sink)) {
    listener_.owner = this;
    fdds::Topic* topic = participant.topic<PubSubType>(topic_name);
    const fdds::DataReaderQos qos = participant.reader_qos(profile);
    reader_ = participant.subscriber()->create_datareader(topic, qos, &listener_,
                                                          fdds::StatusMask::all());
    if (!reader_) {
      throw std::runtime_error("DDS: cannot create reader on " + topic_name + " with profile " +
                               profile);
    }
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the oldest queued sample, waiting up to timeout.
  std::optional<Received<Type>> take(Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || interrupted_; }))
      return std::nullopt;
    if (queue_.empty()) return std::nullopt;
    Received<Type> r = std::move(queue_.front());
    queue_.pop_front();
    return r;
  }
  /// Wakes every thread blocked in take() (for shutdown).
  void interrupt() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      interrupted_ = true;
    }
    cv_.notify_all();
  }
  /// Number of matched writers.
  int matched() const { return listener_.matches.count(); }
  /// Matched writers, the participants they belong to and their liveliness.
  const MatchCounter& matches() const { return listener_.matches; }
  /// Waits until at least n writers are matched; false on timeout.
  bool wait_for_writers(int n, Millis timeout) const {
    return listener_.matches.wait_at_least(n, timeout);
  }
  /// Samples dropped because the queue was full.
  long dropped() const { return dropped_.load(); }
  /// Samples dropped because their payload could not be decoded.
  long malformed() const { return malformed_.load(); }
  const std::string& topic_name() const { return topic_name_; }
  fdds::DataReader* get() const { return reader_; }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

  void push(Received<Type>&& r) {
    if (sink_) {
      sink_(std::move(r));
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() >= options_.max_queue) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(r));
    }
    cv_.notify_all();
  }
  void push_event(const ReaderEvent& e) {
    if (options_.on_event) options_.on_event(e);
  }

  struct Listener : fdds::DataReaderListener {
    void on_data_available(fdds::DataReader* reader) override {
      Received<Type> r;
      detail::g_deserialize_failed = false;
      while (reader->take_next_sample(&r.data, &r.info) == ReturnCode_t::RETCODE_OK) {
        if (detail::g_deserialize_failed) {
          ++owner->malformed_;  // undecodable payload (SafePubSubType): dropped
        } else if (r.info.valid_data || owner->options_.include_invalid) {
          owner->push(std::move(r));
        }
        detail::g_deserialize_failed = false;
        r = Received<Type>();
      }
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      matches.update(s.current_count, s.last_publication_handle, s.current_count_change);
      owner->push_event({s.current_count_change > 0 ? ReaderEvent::Kind::writer_matched
                                                    : ReaderEvent::Kind::writer_unmatched,
                         handle_of(s.last_publication_handle), s.current_count_change});
    }
    void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
      if (s.not_alive_count_change > 0) matches.set_alive(s.last_publication_handle, false);
      if (s.alive_count_change > 0) matches.set_alive(s.last_publication_handle, true);
      // A writer that stops being alive, or leaves while alive, is lost.
      if (s.not_alive_count_change > 0 || s.alive_count_change < 0) {
        owner->push_event(
            {ReaderEvent::Kind::liveliness_lost, handle_of(s.last_publication_handle)});
      } else if (s.alive_count_change > 0) {
        owner->push_event(
            {ReaderEvent::Kind::liveliness_regained, handle_of(s.last_publication_handle)});
      }
    }
    void on_requested_deadline_missed(fdds::DataReader*,
                                      const fdds::RequestedDeadlineMissedStatus& s) override {
      owner->push_event({ReaderEvent::Kind::deadline_missed, handle_of(s.last_instance_handle)});
    }
    MatchCounter matches;
    Reader* owner = nullptr;
  };

  Participant& participant_;
  std::string topic_name_;
  ReaderOptions options_;
  Sink sink_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Received<Type>> queue_;
  bool interrupted_ = false;
  std::atomic<long> dropped_{0};
  std::atomic<long> malformed_{0};
  Listener listener_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace delta::dds
