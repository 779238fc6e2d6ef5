#pragma once
// The daemon's GameController link: RoboCupGameControlData in on UDP (port 3838, the field's
// broadcast), RoboCupGameControlReturnData out (port 3939). The socket is non-blocking and is
// drained once per tick, at most max_packets_per_tick datagrams: a flood of packets costs each
// tick a bounded amount of work, the rest waits in (or is dropped by) the kernel's buffer.
// Every refused datagram is counted by cause: gc.bad_length, gc.bad_header, gc.bad_version,
// gc.bad_value (core/codec game_controller.hpp), gc.other_team (neither side is our team).
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "tacit/core/game_controller.hpp"
#include "tacit/core/world_types.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/daemon/io.hpp"

namespace tacit {

/// What the daemon takes from the newest valid control data.
struct GameControllerView {
  GameState state = GameState::initial;
  GcState gc_state = GcState::initial;
  GcGamePhase game_phase = GcGamePhase::normal;
  int message_budget = 0;  ///< our team's remaining messages
  bool penalized = false;  ///< our player's penalty is not PENALTY_NONE
  std::uint8_t packet_number = 0;
  std::int16_t secs_remaining = 0;
};

/// The GameController's state mapped to tacit's: standby (robots stand, before ready) counts
/// as initial; the other five are the same.
GameState to_game_state(GcState state);

/// The game state a tick runs in: the GameController's while its view is live, else the one
/// relayed with perception, else playing (a daemon without either plays).
GameState effective_game_state(const std::optional<GameControllerView>& gc,
                               std::optional<GameState> perception);

/// The view of `data` for team `team`, player `robot`; null when neither side is `team`.
std::optional<GameControllerView> view_for(const GcControlData& data, std::uint8_t team, int robot);

class GameControllerInput {
 public:
  /// Binds the control data socket (SO_REUSEADDR + SO_REUSEPORT, so the robots of a team on one
  /// host share the port; SO_BROADCAST for the return data). Throws std::runtime_error naming
  /// the address and the errno when the socket cannot be made.
  GameControllerInput(const GameControllerConfig& config, std::uint8_t team, int robot);
  ~GameControllerInput();
  GameControllerInput(const GameControllerInput&) = delete;
  GameControllerInput& operator=(const GameControllerInput&) = delete;

  /// Reads what arrived (at most max_packets_per_tick datagrams); `steady` = the process's
  /// monotonic clock in s.
  void poll(double steady);
  /// Valid control data arrived within the timeout.
  bool live(double steady) const;
  /// The newest valid control data, while live; std::nullopt otherwise.
  std::optional<GameControllerView> view(double steady) const;
  /// live, lost (had control data, none within the timeout) or waiting (never had any).
  GameControllerLink status(double steady) const;
  /// status() at the time of the last poll.
  GameControllerLink last_status() const { return status(last_poll_); }

  /// Sends `data` to the GameController when one is known and return_rate allows (sends
  /// nothing before the first control data unless return_address is set). Returns whether it
  /// sent.
  bool maybe_send_return(double steady, const GcReturnData& data);

  /// Refused datagrams by cause ("gc.<cause>"), non-zero only.
  std::map<std::string, std::uint64_t> rejects() const;
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t returns_sent() const { return returns_sent_; }
  std::uint64_t capped_polls() const { return capped_polls_; }
  /// Times the link went from live to lost.
  std::uint64_t losses() const { return losses_; }
  /// The local port the socket is bound to (the configured one, or the kernel's for port 0).
  std::uint16_t local_port() const { return local_port_; }

 private:
  void handle(const std::uint8_t* data, std::size_t size, std::uint32_t from_addr, double steady);

  GameControllerConfig config_;
  std::uint8_t team_;
  int robot_;
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  std::optional<GameControllerView> latest_;
  double last_valid_ = -1e9;
  double last_poll_ = 0.0;
  bool was_live_ = false;
  std::uint32_t gc_addr_ = 0;  ///< network byte order; 0 unknown
  double last_return_ = -1e9;
  std::uint64_t accepted_ = 0;
  std::uint64_t returns_sent_ = 0;
  std::uint64_t capped_polls_ = 0;
  std::uint64_t losses_ = 0;
  std::map<std::string, std::uint64_t> rejects_;
};

}  // namespace tacit
