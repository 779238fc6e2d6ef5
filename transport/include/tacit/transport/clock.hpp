#pragma once
// Injected time source. Everything that needs "now" takes a Clock&, so tests and the lockstep
// simulator drive time by hand (ManualClock) while daemons use the monotonic clock.
#include <atomic>
#include <cstdint>

namespace tacit {

/// Nanoseconds on some monotonic time line (the origin is the clock's own).
using TimeNs = std::int64_t;

class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time in nanoseconds. Never decreases. Thread-safe.
  virtual TimeNs now_ns() const = 0;
};

/// CLOCK_MONOTONIC via std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  TimeNs now_ns() const override;
};

/// Wall time: CLOCK_REALTIME in nanoseconds since the Unix epoch, made non-decreasing (a step
/// back of the system clock, e.g. by NTP, holds the reading until real time catches up). Unlike
/// SteadyClock it keeps increasing across a reboot; the authenticated channel's replay counter
/// uses it (docs/reliability.md, "Authenticated team packets"). Thread-safe.
class SystemClock final : public Clock {
 public:
  TimeNs now_ns() const override;

 private:
  mutable std::atomic<TimeNs> last_{0};
};

/// A clock that only moves when told to. Thread-safe.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(TimeNs start = 0) : now_(start) {}
  TimeNs now_ns() const override { return now_.load(std::memory_order_acquire); }
  /// Moves time forward by `delta` (>= 0; negative values are ignored).
  void advance(TimeNs delta) {
    if (delta > 0) now_.fetch_add(delta, std::memory_order_acq_rel);
  }
  /// Sets the time; a value earlier than now is ignored (time never goes back).
  void set(TimeNs t) {
    TimeNs cur = now_.load();
    while (t > cur && !now_.compare_exchange_weak(cur, t)) {
    }
  }

 private:
  std::atomic<TimeNs> now_;
};

}  // namespace tacit
