#pragma once
// tacitd's robot configuration (one YAML file per robot, docs/tacitd.md lists every key).
// Loading is a pure function: text in, DaemonConfig out, or a ConfigError naming the file, the
// line, the key and the reason. Nothing is started while a config is being loaded.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <cstddef>
#include <memory>
#include "tacit/core/coordination_mode.hpp"
#include "tacit/core/pose2.hpp"

#include "tacit/core/roles.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit {

struct ShaperProfile;  // tacit/netem/profile.hpp (held by pointer: a config is cheap to copy)
struct AgentParams;    // tacit/core/team_agent.hpp (held by pointer, as the shaper profile)
struct TeamKey;        // tacit/transport/team_key.hpp

/// A config that cannot be used. what() = "<origin>:<line>:<column>: <key>: <reason>" (line and
/// column 1-based; 0 when no position applies, e.g. a file that cannot be opened).
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string origin, int line, int column, std::string key, std::string reason);
  const std::string& origin() const { return origin_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string origin_;
  int line_;
  int column_;
  std::string key_;
  std::string reason_;
};

/// spdlog's level names accepted by `log_level` (trace debug info warn error critical off).
const std::vector<std::string>& known_log_levels();

/// Transport backends a daemon may use: those of known_transport_backends() but inproc (it
/// cannot cross processes): the DDS ones and spl-udp.
std::vector<std::string> daemon_transport_backends();

/// The GameController input (docs/tacitd.md, "On an SPL field"): the key `game_controller`.
struct GameControllerConfig {
  bool enabled = false;
  /// Address the control data socket binds (0.0.0.0: the field's broadcast on any interface).
  std::string address = "0.0.0.0";
  std::uint16_t port = 3838;  ///< GAMECONTROLLER_DATA_PORT
  /// Where the return data goes; empty: the sender of the newest control data.
  std::string return_address;
  std::uint16_t return_port = 3939;  ///< GAMECONTROLLER_RETURN_PORT
  double return_rate = 1.0;          ///< Hz, [0.5, 2] (GameController3 README)
  double timeout = 2.0;              ///< s without valid control data: "lost", back to perception
  int max_packets_per_tick = 32;     ///< read at most this many datagrams per tick (a flood)
};

/// The spl-udp team transport (key `spl_udp`).
struct SplUdpConfig {
  /// Destination of team messages: the field network's broadcast (10.0.255.255 on an SPL field
  /// 10.0.<team>.x/16), or 127.255.255.255 for a team on one host.
  std::string broadcast_address = "127.255.255.255";
  std::uint16_t port = 0;  ///< 0: 10000 + team (the SPL rule); tests choose their own
  /// DDS backend of the local topics (perception in, role and status out): cyclonedds, fastdds.
  std::string local_transport = "cyclonedds";
};

struct DaemonConfig {
  std::string origin;      ///< where it was read from (file path or given name)
  std::uint16_t team = 0;  ///< team number, 0..255
  int robot = 1;           ///< player number, 1..team_size
  int team_size = 7;       ///< 1..20
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;                     ///< DDS domain id, 0..232
  std::string interface_address = "127.0.0.1";  ///< IPv4 address DDS is confined to
  std::string topic = "tacit_team";
  /// Shaper profile file as resolved (relative paths are taken from the config's folder); empty:
  /// the built-in SPL defaults (ShaperProfile{}).
  std::string shaper_profile_path;
  /// Loaded and validated from shaper_profile_path; never null after parsing (the built-in
  /// defaults when no path is given).
  std::shared_ptr<const ShaperProfile> shaper_profile;
  CoordinationMode mode = CoordinationMode::event_elvd;
  /// Agent parameters file (agent_params_yaml.hpp) as resolved (relative paths are taken from
  /// the config's folder); empty: the default AgentParams.
  std::string agent_params_path;
  /// Loaded and validated from agent_params_path at parse time; null: the default AgentParams.
  std::shared_ptr<const AgentParams> agent_params;
  /// Field-role priority order of the attack context (a permutation of the six field roles);
  /// empty: the coordinator's default.
  std::vector<Role> roles;
  double tick_rate = 30.0;         ///< Hz, (0, 1000]
  std::string log_level = "info";  ///< one of known_log_levels()
  double match_duration = 1200.0;  ///< s, (0, 1e6]
  int team_budget = 1200;          ///< packets per team per match, 1..1000000
  Pose2 initial_pose;              ///< field frame (m, rad)
  /// Where perception comes from: "dds" (the local topic tacit_local_perception, docs/topics.md;
  /// the agent waits for the first sample) or "static" (a robot standing at initial_pose).
  std::string perception = "dds";
  std::optional<std::uint64_t> seed;  ///< agent + shaper seed; default derived from team/robot
  std::string stats_file;             ///< JSON statistics written on exit; empty: none
  /// Small JSON file with the packets this robot sent in the current match, rewritten after each
  /// send, read at start: a daemon restarted mid-match (crash, kill -9) keeps within its share
  /// of the budget. Empty: none (a restarted daemon then counts from 0). Relative to the config.
  std::string state_file;
  /// Team key file (64 hex digits, mode 0600 or 0400, owned by the daemon's user): every team
  /// packet is then signed and checked (docs/reliability.md). Empty: no authentication.
  std::string team_key_file;
  /// Loaded from team_key_file at parse time (null without one).
  std::shared_ptr<const TeamKey> team_key;
  GameControllerConfig game_controller;
  SplUdpConfig spl_udp;

  /// The seed actually used: `seed` or 1000·team + robot.
  std::uint64_t effective_seed() const;
};

/// Parses a config from YAML text. `origin` names the source in errors (and is the base folder
/// for a relative shaper_profile: its parent directory; "" or a name without '/' = current dir).
/// Every key is checked: unknown keys, wrong types, out-of-range values, an unknown transport
/// (the message lists the known ones), a missing required key (team, robot, transport), an
/// unreadable or invalid shaper profile and an unreadable or invalid agent params file (the
/// message holds the AgentParamsError, which names that file and its key) throw ConfigError.
/// Returns a fully validated config (to_agent_config() of it does not throw).
DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& origin);

/// Largest config file load_daemon_config reads (the repository's are about 1 KiB).
inline constexpr std::size_t kMaxDaemonConfigBytes = 1 << 20;

/// Reads `path` and parses it; ConfigError with line 0 if the file cannot be opened or read, is
/// not a regular file (a directory, /dev/zero, a FIFO) or is larger than kMaxDaemonConfigBytes.
DaemonConfig load_daemon_config(const std::string& path);

/// Throws std::invalid_argument if the TeamAgent would refuse this config (AgentConfig::validate
/// of to_agent_config(), agent_config.hpp).
void check_agent_config(const DaemonConfig& config);
/// The DDS settings (backend, domain, interface; loopback-safe defaults otherwise).
TransportConfig to_transport_config(const DaemonConfig& config);

}  // namespace tacit
