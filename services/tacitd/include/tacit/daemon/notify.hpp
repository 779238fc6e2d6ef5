#pragma once
// systemd's notify protocol (sd_notify(3)) for Type=notify units: READY=1, WATCHDOG=1, STATUS=,
// STOPPING=1, RELOADING=1. Without NOTIFY_SOCKET every call is a no-op, so the daemon runs the
// same in the foreground.
#include <chrono>
#include <optional>
#include <string>

namespace tacit {

class Notifier {
 public:
  /// Reads NOTIFY_SOCKET and the watchdog settings (sd_watchdog_enabled: WATCHDOG_USEC, and
  /// WATCHDOG_PID when set must be this process). Never throws.
  Notifier();
  /// Whether NOTIFY_SOCKET is set.
  bool active() const { return active_; }
  /// Half the watchdog timeout (the ping period), or std::nullopt when no watchdog is asked for.
  std::optional<std::chrono::microseconds> watchdog_period() const { return watchdog_period_; }
  /// Each returns whether the message was sent (false: no socket, or sd_notify failed).
  bool ready() const;
  bool watchdog() const;
  bool stopping() const;
  bool reloading() const;
  /// READY=1 after a reload.
  bool reloaded() const;
  /// STATUS=<text> (newlines replaced by spaces).
  bool status(const std::string& text) const;

 private:
  bool send(const std::string& message) const;
  bool active_ = false;
  std::optional<std::chrono::microseconds> watchdog_period_;
};

}  // namespace tacit
