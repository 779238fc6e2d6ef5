#pragma once
// `tacit status` and `tacit team-up` (docs/cli.md): the team as its daemons report it on the
// local status topic, and a whole team of daemons plus the live simulator on one host.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/transport/local_types.hpp"

namespace tacit::cli {

struct StatusOptions {
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;
  std::string interface_address = "127.0.0.1";
  bool once = false;       ///< one table after `listen_s`, then exit
  bool json = false;       ///< JSON instead of the table
  double listen_s = 2.0;   ///< how long to collect before the first table
  int count = 0;           ///< live mode: stop after this many tables (0: until SIGINT)
  std::uint16_t team = 0;  ///< 0: every team heard
};

/// The team table from the newest status of each robot: robot, role, target, packets sent,
/// team packets used and budget left, age of the last event heard from each teammate (max),
/// and whether its assignment digest agrees with the majority's. `now_wall_ns` ages the rows.
nlohmann::ordered_json status_json(const std::map<int, local::RobotStatus>& latest,
                                   std::int64_t now_wall_ns);
std::string status_table(const nlohmann::ordered_json& status);

/// Runs `tacit status`. Returns the exit code (0, 1 transport failure, 2 bad arguments).
int run_status(const StatusOptions& options);

struct Fault {
  enum Kind { kill, restart, stop, cont } kind = kill;
  int robot = 1;
  double at = 0.0;  ///< s after the start
};
/// Parses "kill:3@10", "restart:3@14", "stop:2@5", "cont:2@9". Throws std::invalid_argument.
Fault parse_fault(const std::string& spec);

struct TeamUpOptions {
  int robots = 5;
  std::string transport = "cyclonedds";  ///< cyclonedds | fastdds | mixed | spl-udp
  double duration = 60.0;                ///< s of wall time
  std::string shaper = "spl";            ///< profile name in deploy/shaper or a path
  std::string mode = "tacit";
  std::uint32_t domain = 0;
  int budget = -1;  ///< team packets for the run; -1: the SPL rate, 1200 per 1200 s, pro rata
  std::uint64_t seed = 1;
  std::string bin_dir;   ///< where tacitd and tacit-sim-live are; empty: next to this program
  std::string keep_dir;  ///< keep configs, logs and results here; empty: a temp dir, removed
  std::string log_level = "info";  ///< of every daemon (debug: every event sent and heard)
  /// AgentParams file (services/agent_params) every daemon loads; empty: the defaults. Checked
  /// before anything starts and copied into the run directory.
  std::string agent_params;
  bool json = false;
  std::vector<Fault> faults;
  /// tacit-sim-live plays the GameController (control data, the team message count) and the
  /// daemons read it.
  bool game_controller = false;
  std::uint16_t team_port = 0;          ///< spl-udp: 0 = 10000 + team (team-up's team is 1)
  std::uint16_t gc_port = 3838;         ///< control data
  std::uint16_t gc_return_port = 3939;  ///< return data
};

/// Runs `tacit team-up`. Returns 0 when the run completed, every daemon not killed by a fault
/// exited 0 on SIGTERM and the team stayed within its budget; 1 otherwise; 2 bad arguments.
int run_team_up(const TeamUpOptions& options);

}  // namespace tacit::cli
