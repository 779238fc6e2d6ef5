#pragma once
// Private: what every LocalChannel backend shares (no vendor headers here).
//
//  - validate_local_config(): set-up checks, TransportError naming the bad field.
//  - local_bounds_status(): the IDL bounds of local_types.hpp, checked before anything is sent.
//  - LocalInbox: the three bounded per-topic inboxes, the perception robot filter and the
//    receive counters; push() is called from vendor threads (or the inproc bus), take()/wait()
//    from the application. Thread-safe.
//  - LocalChannelBase: a LocalChannel whose publish() does the common checks in the contract's
//    order (closed, not opened for that topic, bounds) and counts, then calls the backend's
//    write(); take()/wait()/counters() come from the inbox. A backend implements write(),
//    shutdown() (stop the vendor entities; called once, by close(), without our lock) and
//    backend_name().
//
// Counting: LocalCounters::received counts samples kept in an inbox; samples of another robot
// on a filtered perception reader count in perception_other_robot only; samples beyond
// inbox_capacity count in inbox_overflow only. A channel never receives its own writes. Samples
// the vendor could not deserialize never reach the inbox: the DDS backends count them in
// deserialize_failed_counter() (LocalCounters::deserialize_failed; inproc: never).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>

#include "tacit/transport/local_channel.hpp"

namespace tacit::detail {

/// Throws TransportError starting with `backend` if: publish or subscribe has bits outside the
/// three LocalTopic values, history_depth is outside 1..10000, inbox_capacity is 0, or
/// perception_robot is set without subscribing to kLocalPerception.
void validate_local_config(const LocalChannelConfig& config, const char* backend);

/// ok when every sequence and string of the sample is within its bound (local_types.hpp) and no
/// string contains a NUL character; payload_too_large for a bound exceeded; invalid_argument for
/// an embedded NUL (DDS strings are C strings: it would be cut there).
TransportStatus local_bounds_status(const local::PerceptionInput& s);
TransportStatus local_bounds_status(const local::RoleOutput& s);
TransportStatus local_bounds_status(const local::RobotStatus& s);

class LocalInbox {
 public:
  explicit LocalInbox(const LocalChannelConfig& config)
      : subscribe_(config.subscribe),
        perception_robot_(config.perception_robot),
        capacity_(config.inbox_capacity) {}

  /// True if the topic bit is subscribed (samples of other topics are never pushed).
  bool subscribed(LocalTopic t) const { return (subscribe_ & t) != 0; }

  /// Files one sample. Ignored (not counted) after close() or if the topic is not subscribed.
  void push(local::PerceptionInput&& s) {
    if (subscribed(kLocalPerception) && perception_robot_ && s.robot != *perception_robot_) {
      std::lock_guard lock(mutex_);
      if (!closed_) ++other_robot_;
      return;
    }
    push_to(perception_, kLocalPerception, std::move(s));
  }
  void push(local::RoleOutput&& s) { push_to(roles_, kLocalRole, std::move(s)); }
  void push(local::RobotStatus&& s) { push_to(status_, kLocalStatus, std::move(s)); }

  std::size_t take(std::vector<local::PerceptionInput>& out, std::size_t max) {
    return take_from(perception_, out, max);
  }
  std::size_t take(std::vector<local::RoleOutput>& out, std::size_t max) {
    return take_from(roles_, out, max);
  }
  std::size_t take(std::vector<local::RobotStatus>& out, std::size_t max) {
    return take_from(status_, out, max);
  }

  /// Blocks until a sample is waiting in any inbox, the inbox is closed or `timeout` passes;
  /// returns whether one is waiting.
  bool wait(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return closed_ || any_waiting(); });
    return any_waiting();
  }

  /// Stops accepting samples and wakes every waiter; samples already queued can still be taken.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  /// Copies received, perception_other_robot and inbox_overflow into `c`.
  void fill_counters(LocalCounters& c) const {
    std::lock_guard lock(mutex_);
    c.received = received_;
    c.perception_other_robot = other_robot_;
    c.inbox_overflow = overflow_;
  }

 private:
  bool any_waiting() const { return !perception_.empty() || !roles_.empty() || !status_.empty(); }

  template <class T>
  void push_to(std::deque<T>& q, LocalTopic topic, T&& s) {
    if (!subscribed(topic)) return;
    {
      std::lock_guard lock(mutex_);
      if (closed_) return;
      if (q.size() >= capacity_) {
        ++overflow_;
        return;
      }
      ++received_;
      q.push_back(std::move(s));
    }
    cv_.notify_all();
  }

  template <class T>
  std::size_t take_from(std::deque<T>& q, std::vector<T>& out, std::size_t max) {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    while (n < max && !q.empty()) {
      out.push_back(std::move(q.front()));
      q.pop_front();
      ++n;
    }
    return n;
  }

  const std::uint8_t subscribe_;
  const std::optional<std::uint16_t> perception_robot_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool closed_ = false;
  std::deque<local::PerceptionInput> perception_;
  std::deque<local::RoleOutput> roles_;
  std::deque<local::RobotStatus> status_;
  std::uint64_t received_ = 0;
  std::uint64_t other_robot_ = 0;
  std::uint64_t overflow_ = 0;
};

class LocalChannelBase : public LocalChannel {
 public:
  explicit LocalChannelBase(const LocalChannelConfig& config) : config_(config), inbox_(config) {}

  TransportStatus publish(const local::PerceptionInput& s) override {
    return publish_checked(kLocalPerception, s);
  }
  TransportStatus publish(const local::RoleOutput& s) override {
    return publish_checked(kLocalRole, s);
  }
  TransportStatus publish(const local::RobotStatus& s) override {
    return publish_checked(kLocalStatus, s);
  }

  std::size_t take(std::vector<local::PerceptionInput>& out, std::size_t max) override {
    return inbox_.take(out, max);
  }
  std::size_t take(std::vector<local::RoleOutput>& out, std::size_t max) override {
    return inbox_.take(out, max);
  }
  std::size_t take(std::vector<local::RobotStatus>& out, std::size_t max) override {
    return inbox_.take(out, max);
  }

  bool wait(std::chrono::nanoseconds timeout) override { return inbox_.wait(timeout); }

  void close() override {
    {
      std::lock_guard lock(mutex_);
      if (closed_) return;
      closed_ = true;
    }
    inbox_.close();
    shutdown();
  }

  LocalCounters counters() const override {
    LocalCounters c;
    {
      std::lock_guard lock(mutex_);
      c.published = published_;
      c.publish_failed = publish_failed_;
    }
    inbox_.fill_counters(c);
    c.deserialize_failed = deserialize_failed_.load(std::memory_order_relaxed);
    return c;
  }

 protected:
  /// Hands a checked sample to the vendor; called with the channel's lock held, only for topics
  /// in config().publish. Returns ok or backend_error.
  virtual TransportStatus write(const local::PerceptionInput& s) = 0;
  virtual TransportStatus write(const local::RoleOutput& s) = 0;
  virtual TransportStatus write(const local::RobotStatus& s) = 0;
  /// Deletes the vendor entities / detaches from the bus. Called once, from close(); derived
  /// destructors must call close() themselves (the base cannot call a pure virtual).
  virtual void shutdown() = 0;

  const LocalChannelConfig& config() const { return config_; }
  LocalInbox& inbox() { return inbox_; }
  /// LocalCounters::deserialize_failed: incremented by the vendor backend (from any thread) for
  /// every sample of a subscribed topic its vendor could not deserialize.
  std::atomic<std::uint64_t>& deserialize_failed_counter() { return deserialize_failed_; }

 private:
  template <class T>
  TransportStatus publish_checked(LocalTopic topic, const T& s) {
    std::lock_guard lock(mutex_);
    TransportStatus status = TransportStatus::ok;
    if (closed_) {
      status = TransportStatus::closed;
    } else if ((config_.publish & topic) == 0) {
      status = TransportStatus::invalid_argument;
    } else {
      status = local_bounds_status(s);
      if (status == TransportStatus::ok) status = write(s);
    }
    if (status == TransportStatus::ok) {
      ++published_;
    } else {
      ++publish_failed_;
    }
    return status;
  }

  const LocalChannelConfig config_;
  LocalInbox inbox_;
  mutable std::mutex mutex_;  // closed_, the counters, the vendor writers
  bool closed_ = false;
  std::uint64_t published_ = 0;
  std::uint64_t publish_failed_ = 0;
  std::atomic<std::uint64_t> deserialize_failed_{0};
};

}  // namespace tacit::detail
