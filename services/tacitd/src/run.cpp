#include "tacit/daemon/run.hpp"

#include <poll.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "tacit/daemon/agent_config.hpp"
#include "tacit/daemon/domain_ports.hpp"
#include "tacit/daemon/local_io.hpp"
#include "tacit/daemon/logging.hpp"
#include "tacit/daemon/memory_usage.hpp"
#include "tacit/daemon/notify.hpp"
#include "tacit/daemon/shaped_link.hpp"
#include "tacit/transport/team_key.hpp"

namespace tacit {
namespace {

sigset_t daemon_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  return set;
}

/// Owns a signalfd for the daemon's signals.
class SignalFd {
 public:
  SignalFd() {
    const sigset_t set = daemon_signals();
    fd_ = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error(std::string("signalfd: ") + std::strerror(errno));
  }
  ~SignalFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  SignalFd(const SignalFd&) = delete;
  SignalFd& operator=(const SignalFd&) = delete;
  int fd() const { return fd_; }
  /// Next pending signal number, 0 if none.
  int next() {
    signalfd_siginfo info{};
    const ssize_t n = ::read(fd_, &info, sizeof info);
    return n == static_cast<ssize_t>(sizeof info) ? static_cast<int>(info.ssi_signo) : 0;
  }

 private:
  int fd_ = -1;
};

/// While running, the statistics file is rewritten every this many status periods (1 s each).
constexpr std::uint64_t kStatsRewriteSeconds = 10;

/// At most one log line per channel in this period about samples that did not deserialize.
constexpr std::chrono::seconds kDeserializeLogPeriod{10};

/// Logs, rate-limited, that the vendor dropped samples of a topic because they did not
/// deserialize as tacit's type (a writer of a wider type of the same name, or malformed data).
/// The transport only counts them (ChannelCounters / LocalCounters::deserialize_failed; it does
/// not log, and the Cyclone backend keeps Cyclone's own line per sample off stderr); the status
/// and the statistics file carry the count as packet.deserialize_failed and
/// perception.deserialize_failed.
class DeserializeFailureLog {
 public:
  /// `topic`: how the line names it, e.g. "team topic tacit_team".
  explicit DeserializeFailureLog(std::string topic) : topic_(std::move(topic)) {}

  /// `total`: the channel's count now. Logs the samples since the last line, with the total, if
  /// there are any and no line was logged in the last kDeserializeLogPeriod.
  void update(std::uint64_t total, std::chrono::steady_clock::time_point now) {
    if (total <= logged_) return;
    if (last_ && now - *last_ < kDeserializeLogPeriod) return;
    spdlog::warn(
        "{} samples of the {} did not deserialize ({} so far): dropped by the DDS vendor (a "
        "writer with a wider type of the same name, or malformed data)",
        total - logged_, topic_, total);
    logged_ = total;
    last_ = now;
  }

 private:
  std::string topic_;
  std::uint64_t logged_ = 0;
  std::optional<std::chrono::steady_clock::time_point> last_;
};

std::string status_line(const DaemonStatus& s) {
  return "role " + role_name(s.role) + ", budget left " + std::to_string(s.budget_remaining) +
         ", sent " + std::to_string(s.events_sent) + ", heard " +
         std::to_string(s.events_received) + ", peers " + std::to_string(s.matched_peers);
}

nlohmann::json stats_json(const DaemonConfig& config, const DaemonCore& core,
                          const ShapedLink& link, const RunCounters& run, double now,
                          const std::string& shaper_path) {
  const PacketPathCounters& c = core.counters();
  const AgentCounters& a = core.agent().counters();
  const TeamTableCounters& t = core.agent().table().counters();
  nlohmann::json j;
  j["team"] = config.team;
  j["robot"] = config.robot;
  j["transport"] = config.transport;
  j["domain"] = config.domain;
  j["mode"] = std::string(to_string(config.mode));
  j["match_time"] = now;
  j["role"] = role_name(core.role());
  j["ticks"] = core.ticks();
  j["packets_taken"] = c.packets_taken;
  j["packet_rejects"] = c.rejects;
  j["relay_rejects"] = c.relay_rejects;
  j["events_decoded"] = c.events_decoded;
  j["budget_heard"] = c.budget_heard;
  j["encode_errors"] = c.encode_errors;
  j["events_published"] = c.events_published;
  j["publish_refused"] = c.publish_refused;
  j["heard_from"] = std::vector<int>(c.heard_from.begin(), c.heard_from.end());
  j["agent"] = {{"events_received", a.events_received},
                {"events_applied", a.events_applied},
                {"events_stale", a.events_stale},
                {"events_invalid", a.events_invalid},
                {"sends_wanted", a.sends_wanted},
                {"sends_held_by_budget", a.sends_held_by_budget},
                {"sends_accepted", a.sends_accepted},
                {"sends_refused", a.sends_refused},
                {"coordination_errors", a.coordination_errors}};
  j["table"] = {{"direct_applied", t.direct_applied}, {"direct_stale", t.direct_stale},
                {"direct_same", t.direct_same},       {"relays_applied", t.relays_applied},
                {"relays_same", t.relays_same},       {"relays_stale", t.relays_stale},
                {"relays_invalid", t.relays_invalid}};
  nlohmann::json shaper;
  for (const auto& [name, value] : link.shaper_counters()) shaper[name] = value;
  j["shaper"] = shaper;
  nlohmann::json auth = nlohmann::json::object();
  for (const auto& [name, value] : link.auth_counters()) auth[name] = value;
  j["auth"] = auth;
  j["sender_restarts"] = c.sender_restarts;
  j["shaper_profile"] = shaper_path;
  j["budget_used"] = link.used();
  j["budget_remaining"] = link.remaining();
  j["reloads"] = run.reloads;
  j["reload_errors"] = run.reload_errors;
  j["watchdog_pings"] = run.watchdog_pings;
  j["late_ticks"] = run.late_ticks;
  const DaemonStatus status = core.status(now);
  j["rejects"] = status.rejects;
  j["sends_held_for_discovery"] = c.sends_held_for_discovery;
  j["sends_in_match"] = core.own_sends_in_match();
  j["silence_hellos"] = c.silence_hellos;
  j["unheard_hellos"] = c.unheard_hellos;
  nlohmann::json team = nlohmann::json::array();
  for (const auto& [robot, role] : status.team_roles)
    team.push_back({{"robot", robot}, {"role", role_name(role)}});
  j["team_roles"] = team;
  const MemoryUsage m = read_memory_usage();
  j["memory"] = {{"rss_kb", m.rss_kb},
                 {"peak_rss_kb", m.peak_rss_kb},
                 {"heap_in_use_bytes", m.heap_in_use_bytes},
                 {"heap_free_bytes", m.heap_free_bytes}};
  return j;
}

std::int64_t wall_seconds() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// The packets sent earlier in this match, from the state file (0 when there is none, it is
/// unreadable, or older than the match could last).
int read_sent_state(const std::string& path, double match_duration) {
  std::ifstream in(path);
  if (!in) return 0;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const std::int64_t age = wall_seconds() - j.at("wall_s").get<std::int64_t>();
    if (age < 0 || static_cast<double>(age) > match_duration + 60.0) return 0;
    return std::max(0, j.at("sent").get<int>());
  } catch (const std::exception& e) {
    spdlog::warn("state file {} unusable, counting from 0: {}", path, e.what());
    return 0;
  }
}

/// Writes `j` to `path` atomically (temporary file + rename). Returns false on failure.
bool write_stats(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << j.dump(2) << "\n";
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

}  // namespace

bool block_daemon_signals() {
  const sigset_t set = daemon_signals();
  return sigprocmask(SIG_BLOCK, &set, nullptr) == 0;
}

int run_daemon(const DaemonConfig& config, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const std::string stats_file =
      options.stats_file.empty() ? config.stats_file : options.stats_file;
  const Notifier notifier;
  std::unique_ptr<SignalFd> signals;
  SteadyClock clock;
  std::unique_ptr<ShapedLink> link;
  try {
    signals = std::make_unique<SignalFd>();
    link = std::make_unique<ShapedLink>(config, TransportContext{&clock, nullptr});
  } catch (const std::exception& e) {
    spdlog::error("cannot start: {}", e.what());
    return kExitRuntimeError;
  }

  // The local, unshaped topics on the same participant: perception in, role and status out.
  std::unique_ptr<LocalChannel> local;
  std::unique_ptr<PerceptionSource> source;
  std::unique_ptr<LocalOutputSink> sink;
  const bool dds_perception = config.perception == "dds";
  try {
    LocalChannelConfig lc;
    lc.publish = kLocalRole | kLocalStatus;
    if (dds_perception) {
      lc.subscribe = kLocalPerception;
      lc.perception_robot = static_cast<std::uint16_t>(config.robot);
      lc.history_depth = 32;  // one unkeyed topic for the whole team (docs/topics.md)
    }
    local = link->transport().open_local(lc);
  } catch (const std::exception& e) {
    spdlog::error("cannot open the local topics: {}", e.what());
    return kExitRuntimeError;
  }
  if (dds_perception)
    source = std::make_unique<LocalPerceptionSource>(*local, static_cast<RobotId>(config.robot));
  else
    source = std::make_unique<StaticPoseSource>(config.initial_pose);
  sink = std::make_unique<LocalOutputSink>(*local, config.team, std::string(to_string(config.mode)),
                                           link->transport().backend_name());
  std::unique_ptr<DaemonCore> core;
  try {
    core = std::make_unique<DaemonCore>(to_agent_config(config), config.effective_seed(),
                                        link->channel(), *link, *source, *sink, link->max_payload(),
                                        &link->ledger());
    core->set_discovery_settle(kDiscoverySettleSeconds);  // DDS: matches are not symmetric
  } catch (const std::exception& e) {
    spdlog::error("cannot start the agent: {}", e.what());
    return kExitRuntimeError;
  }

  if (!config.state_file.empty()) {
    const int earlier = read_sent_state(config.state_file, config.match_duration);
    if (earlier > 0) {
      core->resume_own_sends(earlier);
      spdlog::info("resumed from {}: {} team packets sent earlier in this match", config.state_file,
                   earlier);
    }
  }
  std::uint64_t saved_sends = core->own_sends_in_match();

  std::string shaper_path =
      config.shaper_profile_path.empty() ? "<built-in SPL defaults>" : config.shaper_profile_path;
  if (config.team_key)
    spdlog::info("team packets are authenticated (key {} fingerprint {})", config.team_key_file,
                 team_key_fingerprint(*config.team_key));
  spdlog::info(
      "started: team {} robot {}/{} transport {} domain {} interface {} mode {} at {} Hz, "
      "shaper {}, perception {}",
      config.team, config.robot, config.team_size, config.transport, config.domain,
      config.interface_address, to_string(config.mode), config.tick_rate, shaper_path,
      dds_perception ? "from topic tacit_local_perception" : "static (initial_pose)");
  if (const auto ephemeral = read_ephemeral_port_range()) {
    const PortRange ports = rtps_domain_ports(config.domain);
    if (overlaps(ports, *ephemeral))
      spdlog::warn(
          "domain {} uses UDP ports {}..{}, inside this host's ephemeral range {}..{}: another "
          "program's socket can take one and receive this team's discovery traffic; a domain of "
          "at most 100 avoids that",
          config.domain, ports.first, ports.last, ephemeral->first, ephemeral->last);
  }
  notifier.ready();
  if (notifier.watchdog_period())
    spdlog::info("watchdog: ping every {} ms", notifier.watchdog_period()->count() / 1000);

  RunCounters run;
  DeserializeFailureLog team_deserialize("team topic " + config.topic);
  DeserializeFailureLog local_deserialize(std::string("local topic ") + kLocalPerceptionTopic);
  const auto start = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / config.tick_rate));
  // Zero when systemd asks for no watchdog. (A plain duration: GCC 12 at -O1 under TSan warns
  // of a maybe-uninitialized std::optional<duration> here.)
  const Clock::duration wd_period = notifier.watchdog_period()
                                        ? Clock::duration(*notifier.watchdog_period())
                                        : Clock::duration::zero();
  const bool watchdog_on = wd_period > Clock::duration::zero();
  auto next_tick = start;
  auto next_watchdog = start;
  auto next_status = start;
  std::uint64_t status_count = 0;
  double match_time = 0.0;
  bool waiting_logged = false;
  int exit_code = kExitOk;
  bool running = true;

  while (running) {
    auto now = Clock::now();
    if (now >= next_tick) {
      const double steady = std::chrono::duration<double>(now - start).count();
      source->poll(steady);
      // Match time: from the perception input's clock when it has one (shared by the team),
      // else from our own start; never backwards.
      const std::optional<MatchClockReference> ref = source->clock_reference();
      const bool waiting = source->needs_input() && !ref;
      if (ref)
        match_time = std::max(match_time, ref->match_time + (steady - ref->steady_seconds));
      else if (!source->needs_input())
        match_time = steady;
      if (waiting && !waiting_logged && steady > 2.0) {
        spdlog::warn("no perception on tacit_local_perception for robot {} yet: waiting",
                     config.robot);
        waiting_logged = true;
      }
      try {
        if (!waiting)
          core->step(match_time, source->game_state().value_or(GameState::playing),
                     source->team_packets_used());
      } catch (const std::exception& e) {
        spdlog::critical("tick failed: {}", e.what());
        exit_code = kExitRuntimeError;
        break;
      }
      if (!config.state_file.empty() && core->own_sends_in_match() != saved_sends) {
        saved_sends = core->own_sends_in_match();
        if (!write_stats(config.state_file, {{"sent", saved_sends}, {"wall_s", wall_seconds()}}))
          spdlog::warn("cannot write the state file {}", config.state_file);
      }
      next_tick += period;
      if (next_tick + period < now) {
        ++run.late_ticks;
        next_tick = now + period;
      }
    }
    now = Clock::now();
    if (watchdog_on && now >= next_watchdog) {
      if (notifier.watchdog()) ++run.watchdog_pings;
      next_watchdog = now + wd_period;
    }
    if (now >= next_status) {
      DaemonStatus s = core->status(match_time);
      for (const auto& [name, n] : link->auth_counters())
        if (name.rfind("rejected_", 0) == 0 && n > 0)
          s.rejects["packet.auth_" + name.substr(9)] += n;
      s.waiting_for_input = source->needs_input() && !source->clock_reference();
      team_deserialize.update(link->channel().counters().deserialize_failed, now);
      local_deserialize.update(local->counters().deserialize_failed, now);
      sink->publish_status(s);
      notifier.status(status_line(s));
      next_status = now + std::chrono::seconds(1);
      // The statistics file is rewritten while running too, so a monitor (or the memory soak)
      // can follow the counters; the final one is written on exit.
      if (!stats_file.empty() && ++status_count % kStatsRewriteSeconds == 0 &&
          !write_stats(stats_file, stats_json(config, *core, *link, run, match_time, shaper_path)))
        spdlog::warn("cannot write the statistics file {}", stats_file);
    }
    auto wake = next_tick;
    if (watchdog_on && next_watchdog < wake) wake = next_watchdog;
    if (next_status < wake) wake = next_status;
    const auto wait = wake - Clock::now();
    const auto ns = std::max<std::int64_t>(
        0, std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count());
    timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    pollfd pfd{signals->fd(), POLLIN, 0};
    const int rc = ppoll(&pfd, 1, &ts, nullptr);
    if (rc < 0 && errno != EINTR) {
      spdlog::critical("ppoll failed: {}", std::strerror(errno));
      exit_code = kExitRuntimeError;
      break;
    }
    if (rc <= 0) continue;
    for (int sig = signals->next(); sig != 0; sig = signals->next()) {
      if (sig == SIGTERM || sig == SIGINT) {
        spdlog::info("{}: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
        running = false;
      } else if (sig == SIGHUP) {
        notifier.reloading();
        try {
          const DaemonConfig fresh = load_daemon_config(options.config_path);
          link->set_profile(*fresh.shaper_profile);
          // The reload line shows under the more verbose of the old and the new level.
          if (spdlog::level::from_str(fresh.log_level) < spdlog::default_logger()->level())
            set_daemon_log_level(fresh.log_level);
          shaper_path = fresh.shaper_profile_path.empty() ? "<built-in SPL defaults>"
                                                          : fresh.shaper_profile_path;
          ++run.reloads;
          spdlog::info("SIGHUP: reloaded shaper profile {} and log level {} (reload {})",
                       shaper_path, fresh.log_level, run.reloads);
          set_daemon_log_level(fresh.log_level);
          if (fresh.robot != config.robot || fresh.team != config.team ||
              fresh.transport != config.transport || fresh.domain != config.domain ||
              fresh.mode != config.mode)
            spdlog::warn(
                "SIGHUP: identity, transport and mode changes need a restart; kept "
                "the running ones");
        } catch (const std::exception& e) {
          ++run.reload_errors;
          spdlog::error("SIGHUP: reload failed, keeping the old settings ({} errors): {}",
                        run.reload_errors, e.what());
        }
        notifier.reloaded();
      }
    }
  }

  notifier.stopping();
  link->close();
  local->close();
  team_deserialize.update(link->channel().counters().deserialize_failed, Clock::now());
  local_deserialize.update(local->counters().deserialize_failed, Clock::now());
  spdlog::info("stopped at t={:.2f}: {} ticks, sent {}, heard {} from {} robots, role {}",
               match_time, core->ticks(), core->counters().events_published,
               core->counters().events_decoded, core->counters().heard_from.size(),
               role_name(core->role()));
  if (!stats_file.empty()) {
    if (!write_stats(stats_file, stats_json(config, *core, *link, run, match_time, shaper_path)))
      spdlog::error("cannot write the statistics file {}", stats_file);
  }
  core.reset();
  sink.reset();
  source.reset();
  if (local) local->close();
  local.reset();  // before the transport it was opened on
  link.reset();
  return exit_code;
}

}  // namespace tacit
