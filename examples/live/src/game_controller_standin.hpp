#pragma once
// A GameController stand-in inside tacit-sim-live (`--game-controller`): plays the referee's
// GameController for the own team on this host, as GameController3 does on a field —
//   sends RoboCupGameControlData (version 18) twice a second to the data address (broadcast)
//   and port, its state, half, time and penalties from the simulated game;
//   listens on the team port (10000 + team, SO_REUSEADDR as GameController3 on Linux) and counts
//   every team message as the GameController does (GcTeamMessageCounter: by state, size and
//   budget), lowering the team's messageBudget in the packets it sends;
//   receives RoboCupGameControlReturnData on the return port and counts valid and refused ones.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tacit/core/game_controller.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit::live {

struct StandInConfig {
  std::uint8_t team = 1;
  std::uint8_t opponent_team = 2;
  std::uint8_t players_per_team = 7;
  std::string data_address = "127.255.255.255";  ///< where control data goes (broadcast)
  std::uint16_t data_port = kGcDataPort;
  std::uint16_t team_port = 0;  ///< 0: 10000 + team
  std::uint16_t return_port = kGcReturnPort;
  std::uint16_t budget = 1200;  ///< messageBudget at the start
};

/// What the simulated game says for one control data packet.
struct StandInGame {
  GameState state = GameState::initial;
  bool first_half = true;
  int secs_remaining = 0;
  std::vector<bool> penalized;  ///< own players 1..N
};

class GameControllerStandIn {
 public:
  /// Opens the three sockets; throws std::runtime_error naming the port and errno.
  explicit GameControllerStandIn(const StandInConfig& config);
  ~GameControllerStandIn();
  GameControllerStandIn(const GameControllerStandIn&) = delete;
  GameControllerStandIn& operator=(const GameControllerStandIn&) = delete;

  /// Drains the team and return ports (counting in the state of the last packet sent), and
  /// sends control data when 0.5 s have passed since the last (`steady`: monotonic s).
  void tick(double steady, const StandInGame& game);
  /// The counts for the summary ("game_controller").
  nlohmann::json summary() const;
  const GcTeamMessageCounter& counter() const { return counter_; }

 private:
  void drain_team();
  void drain_returns();
  void send_control(const StandInGame& game);

  StandInConfig config_;
  int tx_ = -1;
  int team_rx_ = -1;
  int return_rx_ = -1;
  GcTeamMessageCounter counter_;
  GcState state_ = GcState::initial;
  double last_sent_ = -1e9;
  std::uint8_t packet_number_ = 0;
  std::uint64_t control_sent_ = 0;
  std::uint64_t control_send_failed_ = 0;
  std::uint64_t returns_valid_ = 0;
  std::map<std::string, std::uint64_t> returns_refused_;
  std::map<int, std::uint64_t> returns_by_player_;
};

}  // namespace tacit::live
