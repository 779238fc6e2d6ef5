#include "tacit/daemon/daemon.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>

#include "daemon_stats.hpp"
#include "deserialize_failure_log.hpp"
#include "signal_fd.hpp"
#include "tacit/daemon/agent_config.hpp"
#include "tacit/daemon/domain_ports.hpp"
#include "tacit/daemon/logging.hpp"
#include "tacit/transport/team_key.hpp"

namespace tacit {
namespace {

/// While running, the statistics file is rewritten every this many status periods (1 s each).
constexpr std::uint64_t kStatsRewriteSeconds = 10;

std::string profile_name(const DaemonConfig& config) {
  return config.shaper_profile_path.empty() ? "<built-in SPL defaults>"
                                            : config.shaper_profile_path;
}

/// Runs `build`, turning any exception into a DaemonStartError prefixed by `what`.
template <typename Build>
auto build_or_throw(const char* what, Build&& build) {
  try {
    return build();
  } catch (const std::exception& e) {
    throw DaemonStartError(std::string(what) + ": " + e.what());
  }
}

std::unique_ptr<LocalChannel> open_local_topics(const DaemonConfig& config, ShapedLink& link) {
  // The local, unshaped topics on the same participant: perception in, role and status out.
  LocalChannelConfig lc;
  lc.publish = kLocalRole | kLocalStatus;
  if (config.perception == "dds") {
    lc.subscribe = kLocalPerception;
    lc.perception_robot = static_cast<std::uint16_t>(config.robot);
    lc.history_depth = 32;  // one unkeyed topic for the whole team (docs/topics.md)
  }
  return link.transport().open_local(lc);
}

}  // namespace

Daemon::Daemon(const DaemonConfig& config, const RunOptions& options)
    : config_(config),
      options_(options),
      stats_file_(options.stats_file.empty() ? config.stats_file : options.stats_file),
      shaper_path_(profile_name(config)) {
  signals_ = build_or_throw("cannot start", [] { return std::make_unique<SignalFd>(); });
  link_ = build_or_throw("cannot start", [&] {
    return std::make_unique<ShapedLink>(config_, TransportContext{&clock_, nullptr});
  });
  local_ = build_or_throw("cannot open the local topics",
                          [&] { return open_local_topics(config_, *link_); });
  if (config_.perception == "dds")
    source_ = std::make_unique<LocalPerceptionSource>(*local_, static_cast<RobotId>(config_.robot));
  else
    source_ = std::make_unique<StaticPoseSource>(config_.initial_pose);
  if (config_.game_controller.enabled)
    gc_ = build_or_throw("cannot open the GameController socket", [&] {
      return std::make_unique<GameControllerInput>(
          config_.game_controller, static_cast<std::uint8_t>(config_.team), config_.robot);
    });
  sink_ =
      std::make_unique<LocalOutputSink>(*local_, config_.team, std::string(to_string(config_.mode)),
                                        link_->transport().backend_name());
  core_ = build_or_throw("cannot start the agent", [&] {
    auto core = std::make_unique<DaemonCore>(to_agent_config(config_), config_.effective_seed(),
                                             link_->channel(), *link_, *source_, *sink_,
                                             link_->max_payload(), &link_->ledger());
    core->set_discovery_settle(kDiscoverySettleSeconds);  // DDS: matches are not symmetric
    return core;
  });
  team_deserialize_ = std::make_unique<DeserializeFailureLog>("team topic " + config_.topic);
  local_deserialize_ =
      std::make_unique<DeserializeFailureLog>(std::string("local topic ") + kLocalPerceptionTopic);
  if (!config_.state_file.empty()) {
    const int earlier = read_sent_state(config_.state_file, config_.match_duration);
    if (earlier > 0) {
      core_->resume_own_sends(earlier);
      spdlog::info("resumed from {}: {} team packets sent earlier in this match",
                   config_.state_file, earlier);
    }
  }
  saved_sends_ = core_->own_sends_in_match();
}

Daemon::~Daemon() = default;

void Daemon::log_started() const {
  if (config_.agent_params) spdlog::info("agent params from {}", config_.agent_params_path);
  if (config_.team_key)
    spdlog::info("team packets are authenticated (key {} fingerprint {})", config_.team_key_file,
                 team_key_fingerprint(*config_.team_key));
  spdlog::info(
      "started: team {} robot {}/{} transport {} domain {} interface {} mode {} at {} Hz, "
      "shaper {}, perception {}",
      config_.team, config_.robot, config_.team_size, config_.transport, config_.domain,
      config_.interface_address, to_string(config_.mode), config_.tick_rate, shaper_path_,
      config_.perception == "dds" ? "from topic tacit_local_perception" : "static (initial_pose)");
  if (const auto ephemeral = read_ephemeral_port_range()) {
    const PortRange ports = rtps_domain_ports(config_.domain);
    if (overlaps(ports, *ephemeral))
      spdlog::warn(
          "domain {} uses UDP ports {}..{}, inside this host's ephemeral range {}..{}: another "
          "program's socket can take one and receive this team's discovery traffic; a domain of "
          "at most 100 avoids that",
          config_.domain, ports.first, ports.last, ephemeral->first, ephemeral->last);
  }
}

int Daemon::run() {
  log_started();
  notifier_.ready();
  if (notifier_.watchdog_period())
    spdlog::info("watchdog: ping every {} ms", notifier_.watchdog_period()->count() / 1000);
  start_ = Clock::now();
  period_ = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / config_.tick_rate));
  // Zero when systemd asks for no watchdog. (A plain duration: GCC 12 at -O1 under TSan warns
  // of a maybe-uninitialized std::optional<duration> here.)
  watchdog_period_ = notifier_.watchdog_period() ? Clock::duration(*notifier_.watchdog_period())
                                                 : Clock::duration::zero();
  next_tick_ = next_watchdog_ = next_status_ = start_;

  int exit_code = kExitOk;
  for (bool running = true; running;) {
    auto now = Clock::now();
    if (now >= next_tick_) {
      if (!tick(now)) {
        exit_code = kExitRuntimeError;
        break;
      }
      next_tick_ += period_;
      if (next_tick_ + period_ < now) {
        ++run_.late_ticks;
        next_tick_ = now + period_;
      }
    }
    now = Clock::now();
    if (watchdog_period_ > Clock::duration::zero() && now >= next_watchdog_) {
      if (notifier_.watchdog()) ++run_.watchdog_pings;
      next_watchdog_ = now + watchdog_period_;
    }
    if (now >= next_status_) publish_status(now);
    if (!wait()) {
      exit_code = kExitRuntimeError;
      break;
    }
    running = handle_signals();
  }

  notifier_.stopping();
  link_->close();
  local_->close();
  team_deserialize_->update(link_->channel().counters().deserialize_failed, Clock::now());
  local_deserialize_->update(local_->counters().deserialize_failed, Clock::now());
  spdlog::info("stopped at t={:.2f}: {} ticks, sent {}, heard {} from {} robots, role {}",
               match_time_, core_->ticks(), core_->counters().events_published,
               core_->counters().events_decoded, core_->counters().heard_from.size(),
               role_name(core_->role()));
  if (!stats_file_.empty() &&
      !write_json_file(stats_file_, stats_json(config_, *core_, *link_, run_, match_time_,
                                               shaper_path_, gc_.get())))
    spdlog::error("cannot write the statistics file {}", stats_file_);
  return exit_code;
}

bool Daemon::tick(Clock::time_point now) {
  const double steady = std::chrono::duration<double>(now - start_).count();
  source_->poll(steady);
  // Match time: from the perception input's clock when it has one (shared by the team), else
  // from our own start; never backwards.
  const std::optional<MatchClockReference> ref = source_->clock_reference();
  const bool waiting = source_->needs_input() && !ref;
  if (ref)
    match_time_ = std::max(match_time_, ref->match_time + (steady - ref->steady_seconds));
  else if (!source_->needs_input())
    match_time_ = steady;
  if (waiting && !waiting_logged_ && steady > 2.0) {
    spdlog::warn("no perception on tacit_local_perception for robot {} yet: waiting",
                 config_.robot);
    waiting_logged_ = true;
  }
  // The GameController, while live, wins over the game state relayed with perception.
  const std::optional<GameControllerView> gc = poll_game_controller(steady);
  const GameState state = effective_game_state(gc, source_->game_state());
  try {
    if (!waiting) core_->step(match_time_, state, source_->team_packets_used());
    if (gc_) send_game_controller_return(steady);
  } catch (const std::exception& e) {
    spdlog::critical("tick failed: {}", e.what());
    return false;
  }
  if (!config_.state_file.empty() && core_->own_sends_in_match() != saved_sends_) {
    saved_sends_ = core_->own_sends_in_match();
    if (!write_json_file(config_.state_file, {{"sent", saved_sends_}, {"wall_s", wall_seconds()}}))
      spdlog::warn("cannot write the state file {}", config_.state_file);
  }
  return true;
}

std::optional<GameControllerView> Daemon::poll_game_controller(double steady) {
  if (!gc_) return std::nullopt;
  gc_->poll(steady);
  std::optional<GameControllerView> view = gc_->view(steady);
  core_->set_game_controller(view);
  const GameControllerLink status = gc_->status(steady);
  if (status != gc_status_) {
    if (status == GameControllerLink::live)
      spdlog::info(
          "GameController live (control data version {}): its game state, penalties "
          "and message budget are used",
          kGcDataVersion);
    else
      spdlog::warn(
          "GameController lost: no valid control data for {} s; game state from "
          "perception, budget from the daemon's own count",
          config_.game_controller.timeout);
    gc_status_ = status;
  }
  return view;
}

void Daemon::send_game_controller_return(double steady) {
  const LocalModel& lm = core_->agent().local_model();
  GcReturnData r;
  r.player_num = static_cast<std::uint8_t>(config_.robot);
  r.team_num = static_cast<std::uint8_t>(config_.team);
  r.fallen = lm.self.fallen;
  // Field frame in m → mm; tacit's +x points at the goal the team attacks, as the header's.
  r.pose = {static_cast<float>(lm.self.pose.position.x * 1000.0),
            static_cast<float>(lm.self.pose.position.y * 1000.0),
            static_cast<float>(lm.self.pose.heading)};
  if (lm.ball.valid && lm.ball.last_seen > kNever) {
    const double dx = lm.ball.position.x - lm.self.pose.position.x;
    const double dy = lm.ball.position.y - lm.self.pose.position.y;
    const double c = std::cos(lm.self.pose.heading), sn = std::sin(lm.self.pose.heading);
    r.ball = {static_cast<float>((c * dx + sn * dy) * 1000.0),
              static_cast<float>((-sn * dx + c * dy) * 1000.0)};
    r.ball_age = static_cast<float>(std::max(0.0, match_time_ - lm.ball.last_seen));
  }
  gc_->maybe_send_return(steady, r);
}

void Daemon::publish_status(Clock::time_point now) {
  DaemonStatus s = core_->status(match_time_);
  if (gc_) {
    const double steady = std::chrono::duration<double>(now - start_).count();
    s.game_controller = gc_->status(steady);
    for (const auto& [cause, n] : gc_->rejects()) s.rejects[cause] += n;
  }
  for (const auto& [name, n] : link_->auth_counters())
    if (name.rfind("rejected_", 0) == 0 && n > 0) s.rejects["packet.auth_" + name.substr(9)] += n;
  s.waiting_for_input = source_->needs_input() && !source_->clock_reference();
  team_deserialize_->update(link_->channel().counters().deserialize_failed, now);
  local_deserialize_->update(local_->counters().deserialize_failed, now);
  sink_->publish_status(s);
  notifier_.status(status_line(s));
  next_status_ = now + std::chrono::seconds(1);
  // The statistics file is rewritten while running too, so a monitor (or the memory soak) can
  // follow the counters; the final one is written on exit.
  if (!stats_file_.empty() && ++status_count_ % kStatsRewriteSeconds == 0) write_stats_file();
}

void Daemon::write_stats_file() const {
  if (!write_json_file(stats_file_, stats_json(config_, *core_, *link_, run_, match_time_,
                                               shaper_path_, gc_.get())))
    spdlog::warn("cannot write the statistics file {}", stats_file_);
}

bool Daemon::wait() {
  auto wake = next_tick_;
  if (watchdog_period_ > Clock::duration::zero() && next_watchdog_ < wake) wake = next_watchdog_;
  if (next_status_ < wake) wake = next_status_;
  const auto ns = std::max<std::int64_t>(
      0, std::chrono::duration_cast<std::chrono::nanoseconds>(wake - Clock::now()).count());
  timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  pollfd pfd{signals_->fd(), POLLIN, 0};
  if (ppoll(&pfd, 1, &ts, nullptr) < 0 && errno != EINTR) {
    spdlog::critical("ppoll failed: {}", std::strerror(errno));
    return false;
  }
  return true;
}

bool Daemon::handle_signals() {
  bool running = true;
  for (int sig = signals_->next(); sig != 0; sig = signals_->next()) {
    if (sig == SIGTERM || sig == SIGINT) {
      spdlog::info("{}: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      running = false;
    } else if (sig == SIGHUP) {
      reload();
    }
  }
  return running;
}

void Daemon::reload() {
  notifier_.reloading();
  try {
    const DaemonConfig fresh = load_daemon_config(options_.config_path);
    link_->set_profile(*fresh.shaper_profile);
    // The reload line shows under the more verbose of the old and the new level.
    if (spdlog::level::from_str(fresh.log_level) < spdlog::default_logger()->level())
      set_daemon_log_level(fresh.log_level);
    shaper_path_ = profile_name(fresh);
    ++run_.reloads;
    spdlog::info("SIGHUP: reloaded shaper profile {} and log level {} (reload {})", shaper_path_,
                 fresh.log_level, run_.reloads);
    set_daemon_log_level(fresh.log_level);
    if (fresh.robot != config_.robot || fresh.team != config_.team ||
        fresh.transport != config_.transport || fresh.domain != config_.domain ||
        fresh.mode != config_.mode)
      spdlog::warn(
          "SIGHUP: identity, transport and mode changes need a restart; kept the running ones");
  } catch (const std::exception& e) {
    ++run_.reload_errors;
    spdlog::error("SIGHUP: reload failed, keeping the old settings ({} errors): {}",
                  run_.reload_errors, e.what());
  }
  notifier_.reloaded();
}

}  // namespace tacit
