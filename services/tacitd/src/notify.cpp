#include "tacit/daemon/notify.hpp"

#include <systemd/sd-daemon.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

namespace tacit {

Notifier::Notifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  active_ = socket != nullptr && socket[0] != '\0';
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
    watchdog_period_ = std::chrono::microseconds(static_cast<std::int64_t>(usec / 2));
}

bool Notifier::send(const std::string& message) const {
  if (!active_) return false;
  return sd_notify(0, message.c_str()) > 0;
}

bool Notifier::ready() const {
  return send("READY=1");
}
bool Notifier::watchdog() const {
  return send("WATCHDOG=1");
}
bool Notifier::stopping() const {
  return send("STOPPING=1");
}
bool Notifier::reloading() const {
  return send("RELOADING=1");
}
bool Notifier::reloaded() const {
  return send("READY=1");
}

bool Notifier::status(const std::string& text) const {
  std::string t = text;
  std::replace(t.begin(), t.end(), '\n', ' ');
  return send("STATUS=" + t);
}

}  // namespace tacit
