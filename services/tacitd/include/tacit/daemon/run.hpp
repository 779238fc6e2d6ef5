#pragma once
// The daemon's entry: main.cpp parses the command line, blocks the signals and calls
// run_daemon(), which builds a Daemon (daemon.hpp: set-up, the main loop, signals, sd_notify,
// the statistics file) and runs it.
#include <string>

#include "tacit/daemon/config.hpp"
#include "tacit/daemon/daemon_core.hpp"

namespace tacit {

/// Exit codes of tacitd.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeError = 1;  ///< transport could not start, or a loop failure
inline constexpr int kExitConfigError = 2;   ///< bad command line or config: nothing started

struct RunOptions {
  std::string config_path;  ///< re-read on SIGHUP
  std::string stats_file;   ///< overrides DaemonConfig::stats_file when not empty
};

/// Counters of the process loop.
struct RunCounters {
  std::uint64_t reloads = 0;        ///< SIGHUPs whose new config and profile were applied
  std::uint64_t reload_errors = 0;  ///< SIGHUPs with a bad file: the old settings were kept
  std::uint64_t watchdog_pings = 0;
  std::uint64_t late_ticks = 0;  ///< ticks started more than one period late (skipped ahead)
};

/// Runs the daemon for `config` until SIGTERM or SIGINT. Preconditions: SIGTERM, SIGINT and SIGHUP
/// are blocked in every thread (call block_daemon_signals() first thing in main, before any
/// thread exists), logging is set up. Returns kExitOk after a clean stop, kExitRuntimeError when
/// the transport cannot be created or the loop fails (the error is logged).
int run_daemon(const DaemonConfig& config, const RunOptions& options);

/// Blocks SIGTERM, SIGINT and SIGHUP in the calling thread (threads created later inherit it);
/// they are then read from a signalfd by run_daemon(). Returns false if sigprocmask failed.
bool block_daemon_signals();

}  // namespace tacit
