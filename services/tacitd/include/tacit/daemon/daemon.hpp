#pragma once
// The daemon process: one robot's transport, local topics, perception source, DaemonCore and the
// main loop on the monotonic clock (ticks, the watchdog, the status once a second, signals).
// run_daemon() (run.hpp) builds one and runs it.
//
// The members are declared in the order they are built; C++ destroys them in the reverse order,
// which is the teardown order: the core (it holds the channel, the source and the sink) before
// the sink and the source, those before the local topics, the local topics before the transport
// they were opened on (ShapedLink).
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "tacit/daemon/config.hpp"
#include "tacit/daemon/daemon_core.hpp"
#include "tacit/daemon/game_controller_input.hpp"
#include "tacit/daemon/io.hpp"
#include "tacit/daemon/local_io.hpp"
#include "tacit/daemon/notify.hpp"
#include "tacit/daemon/run.hpp"
#include "tacit/daemon/shaped_link.hpp"
#include "tacit/transport/clock.hpp"

namespace tacit {

class SignalFd;
class DeserializeFailureLog;

/// A part of the daemon could not be built; what() names it ("cannot open the local topics: ...").
class DaemonStartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Daemon {
 public:
  using Clock = std::chrono::steady_clock;

  /// Builds the signalfd, the transport with its shaper (ShapedLink), the local topics, the
  /// perception source, the output sink and the DaemonCore, and resumes the own packet count
  /// from the state file. Preconditions as run_daemon's. Throws DaemonStartError.
  Daemon(const DaemonConfig& config, const RunOptions& options);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// Tells systemd it is ready and runs the loop until SIGTERM or SIGINT (kExitOk) or a failed
  /// tick (kExitRuntimeError); then closes the channels and writes the statistics file.
  int run();

  /// One tick at `now`: polls the perception source, advances the match clock (the source's
  /// clock reference when it has one, never backwards), steps the core unless it waits for
  /// perception, rewrites the state file when the own count moved. Returns false when the step
  /// threw (logged as critical).
  bool tick(Clock::time_point now);

  /// Publishes the status (local topic and sd_notify), logs deserialization failures
  /// (rate-limited) and rewrites the statistics file every kStatsRewriteSeconds calls.
  void publish_status(Clock::time_point now);

  /// SIGHUP: re-reads the config file; applies the shaper profile and the log level, keeps the
  /// rest (identity, transport and mode need a restart). A bad file keeps the old settings.
  void reload();

  double match_time() const { return match_time_; }
  const RunCounters& counters() const { return run_; }

 private:
  /// Reads the pending signals; returns false once SIGTERM or SIGINT arrived.
  bool handle_signals();
  /// Sleeps until the next tick, watchdog ping or status is due, or a signal arrives. Returns
  /// false when ppoll failed (logged as critical).
  bool wait();
  void log_started() const;
  void write_stats_file() const;
  /// Polls the GameController link and hands its view to the core; logs live/lost changes.
  std::optional<GameControllerView> poll_game_controller(double steady);
  /// The return data (RoboCupGameControlReturnData) of this tick, sent at the configured rate.
  void send_game_controller_return(double steady);

  DaemonConfig config_;
  RunOptions options_;
  std::string stats_file_;
  std::string shaper_path_;
  Notifier notifier_;
  std::unique_ptr<SignalFd> signals_;
  SteadyClock clock_;
  std::unique_ptr<ShapedLink> link_;
  std::unique_ptr<LocalChannel> local_;
  std::unique_ptr<PerceptionSource> source_;
  std::unique_ptr<GameControllerInput> gc_;  ///< null unless game_controller.enabled
  std::unique_ptr<LocalOutputSink> sink_;
  std::unique_ptr<DaemonCore> core_;
  std::unique_ptr<DeserializeFailureLog> team_deserialize_;
  std::unique_ptr<DeserializeFailureLog> local_deserialize_;

  RunCounters run_;
  Clock::time_point start_;
  Clock::duration period_{};
  Clock::duration watchdog_period_{};  ///< zero: systemd asked for no watchdog
  Clock::time_point next_tick_;
  Clock::time_point next_watchdog_;
  Clock::time_point next_status_;
  std::uint64_t status_count_ = 0;
  std::uint64_t saved_sends_ = 0;
  double match_time_ = 0.0;
  bool waiting_logged_ = false;
  GameControllerLink gc_status_ = GameControllerLink::waiting;  ///< at the last tick (change log)
};

}  // namespace tacit
