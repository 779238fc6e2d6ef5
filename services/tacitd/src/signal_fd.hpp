#pragma once
// The daemon's signals (SIGTERM, SIGINT, SIGHUP), read from a signalfd in the main loop.
#include <signal.h>

namespace tacit {

/// SIGTERM, SIGINT and SIGHUP.
sigset_t daemon_signals();

/// Owns a non-blocking signalfd for daemon_signals(). The signals must be blocked in every
/// thread (block_daemon_signals(), run.hpp) or they are delivered the default way instead.
class SignalFd {
 public:
  /// Throws std::runtime_error naming errno when signalfd() fails.
  SignalFd();
  ~SignalFd();
  SignalFd(const SignalFd&) = delete;
  SignalFd& operator=(const SignalFd&) = delete;
  int fd() const { return fd_; }
  /// The next pending signal number, 0 if none.
  int next();

 private:
  int fd_ = -1;
};

}  // namespace tacit
