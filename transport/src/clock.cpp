#include "tacit/transport/clock.hpp"

#include <chrono>

namespace tacit {

TimeNs SteadyClock::now_ns() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

TimeNs SystemClock::now_ns() const {
  const TimeNs t = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  TimeNs cur = last_.load(std::memory_order_acquire);
  while (t > cur && !last_.compare_exchange_weak(cur, t, std::memory_order_acq_rel)) {
  }
  return t > cur ? t : cur;
}

}  // namespace tacit
