#pragma once
// The RoboCup SPL GameController's two UDP structures as bytes: RoboCupGameControlData (the
// referee's broadcast on port 3838) and RoboCupGameControlReturnData (a robot's status to the
// GameController on port 3939). Layouts as in RoboCup-SPL/GameController3,
// game_controller_msgs/headers/RoboCupGameControlData.h (commit 36353e4 of March 2026):
// control data version 18 (header "RGme", 118 bytes), return data version 4 (header "RGrt",
// 32 bytes); both little-endian, no padding (every field is naturally aligned in the header's
// struct). Pure functions: no I/O. parse_* never throws and never reads outside the span; it
// answers the message or a GcParseStatus saying why the bytes were refused.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

namespace tacit {

inline constexpr std::uint16_t kGcDataPort = 3838;            ///< GAMECONTROLLER_DATA_PORT
inline constexpr std::uint16_t kGcReturnPort = 3939;          ///< GAMECONTROLLER_RETURN_PORT
inline constexpr std::uint16_t kTeamMessagePortBase = 10000;  ///< + team number
inline constexpr std::size_t kTeamMessageMaxBytes = 128;      ///< TEAM_MESSAGE_MAX_SIZE

inline constexpr std::array<char, 4> kGcDataHeader{'R', 'G', 'm', 'e'};
inline constexpr std::uint8_t kGcDataVersion = 18;
inline constexpr std::array<char, 4> kGcReturnHeader{'R', 'G', 'r', 't'};
inline constexpr std::uint8_t kGcReturnVersion = 4;
inline constexpr std::size_t kGcMaxPlayers = 20;  ///< MAX_NUM_PLAYERS

/// Byte offsets of RoboCupGameControlData (version 18).
namespace gc_offset {
inline constexpr std::size_t header = 0;
inline constexpr std::size_t version = 4;
inline constexpr std::size_t packet_number = 5;
inline constexpr std::size_t players_per_team = 6;
inline constexpr std::size_t competition_phase = 7;
inline constexpr std::size_t competition_type = 8;
inline constexpr std::size_t game_phase = 9;
inline constexpr std::size_t state = 10;
inline constexpr std::size_t set_play = 11;
inline constexpr std::size_t first_half = 12;
inline constexpr std::size_t kicking_team = 13;
inline constexpr std::size_t secs_remaining = 14;  ///< int16
inline constexpr std::size_t secondary_time = 16;  ///< int16
inline constexpr std::size_t teams = 18;           ///< TeamInfo[2]
inline constexpr std::size_t team_size = 50;       ///< bytes of one TeamInfo
// Within a TeamInfo:
inline constexpr std::size_t team_number = 0;
inline constexpr std::size_t field_player_colour = 1;
inline constexpr std::size_t goalkeeper_colour = 2;
inline constexpr std::size_t goalkeeper = 3;
inline constexpr std::size_t score = 4;
inline constexpr std::size_t penalty_shot = 5;
inline constexpr std::size_t single_shots = 6;    ///< uint16
inline constexpr std::size_t message_budget = 8;  ///< uint16
inline constexpr std::size_t players = 10;        ///< RobotInfo[20], 2 bytes each
}  // namespace gc_offset
inline constexpr std::size_t kGcDataBytes = gc_offset::teams + 2 * gc_offset::team_size;  // 118

/// Byte offsets of RoboCupGameControlReturnData (version 4).
namespace gc_return_offset {
inline constexpr std::size_t header = 0;
inline constexpr std::size_t version = 4;
inline constexpr std::size_t player_num = 5;
inline constexpr std::size_t team_num = 6;
inline constexpr std::size_t fallen = 7;
inline constexpr std::size_t pose = 8;       ///< float[3]: x, y (mm), theta (rad)
inline constexpr std::size_t ball_age = 20;  ///< float, s; −1 never seen
inline constexpr std::size_t ball = 24;      ///< float[2]: x, y (mm, relative to the robot)
}  // namespace gc_return_offset
inline constexpr std::size_t kGcReturnBytes = 32;

/// The header's STATE_* values.
enum class GcState : std::uint8_t {
  initial = 0,
  ready = 1,
  set = 2,
  playing = 3,
  finished = 4,
  standby = 5
};
/// The header's GAME_PHASE_* values.
enum class GcGamePhase : std::uint8_t { normal = 0, penalty_shoot = 1, overtime = 2, timeout = 3 };
inline constexpr std::uint8_t kGcKickingTeamNone = 255;
inline constexpr std::uint8_t kGcPenaltyNone = 0;

struct GcRobotInfo {
  std::uint8_t penalty = kGcPenaltyNone;  ///< PENALTY_* (0 none)
  std::uint8_t secs_till_unpenalised = 0;
};

struct GcTeamInfo {
  std::uint8_t team_number = 0;
  std::uint8_t field_player_colour = 0;
  std::uint8_t goalkeeper_colour = 0;
  std::uint8_t goalkeeper = 0;
  std::uint8_t score = 0;
  std::uint8_t penalty_shot = 0;
  std::uint16_t single_shots = 0;
  std::uint16_t message_budget = 0;  ///< team messages the team may still send in the game
  std::array<GcRobotInfo, kGcMaxPlayers> players{};
};

struct GcControlData {
  std::uint8_t packet_number = 0;
  std::uint8_t players_per_team = 0;
  std::uint8_t competition_phase = 0;
  std::uint8_t competition_type = 0;
  GcGamePhase game_phase = GcGamePhase::normal;
  GcState state = GcState::initial;
  std::uint8_t set_play = 0;
  bool first_half = true;
  std::uint8_t kicking_team = kGcKickingTeamNone;
  std::int16_t secs_remaining = 0;
  std::int16_t secondary_time = 0;
  std::array<GcTeamInfo, 2> teams{};

  /// The TeamInfo of `team`, or null if neither side is that team.
  const GcTeamInfo* team(std::uint8_t team_number) const;
};

/// Why parse_gc_control_data refused a packet. The daemon counts them as "gc.<name>".
enum class GcParseStatus : std::uint8_t {
  bad_length,   ///< not exactly kGcDataBytes (kGcReturnBytes) bytes
  bad_header,   ///< not "RGme" ("RGrt")
  bad_version,  ///< another protocol version (e.g. 15 of older GameControllers)
  bad_value,    ///< a field outside its range (state, game phase, player number, NaN, ...)
};

/// "bad_length", "bad_header", "bad_version", "bad_value".
std::string_view to_string(GcParseStatus status);

/// Checks in this order: length, header, version, values (state 0..5, game phase 0..3).
std::variant<GcControlData, GcParseStatus> parse_gc_control_data(
    std::span<const std::uint8_t> bytes);
/// The kGcDataBytes bytes of `data` (header and version filled in).
std::vector<std::uint8_t> serialize_gc_control_data(const GcControlData& data);

struct GcReturnData {
  std::uint8_t player_num = 0;  ///< 1..20
  std::uint8_t team_num = 0;
  bool fallen = false;
  std::array<float, 3> pose{};  ///< x, y (mm, field centre, +x towards the goal we attack), rad
  float ball_age = -1.0f;       ///< s since the robot last saw the ball, −1 never
  std::array<float, 2> ball{};  ///< mm, relative to the robot
};

/// The GameController's own checks (game_controller_msgs/src/status_message.rs): length,
/// header, version, then player 1..20, fallen 0/1, no NaN.
std::variant<GcReturnData, GcParseStatus> parse_gc_return_data(std::span<const std::uint8_t> bytes);
std::vector<std::uint8_t> serialize_gc_return_data(const GcReturnData& data);

/// How the GameController counts a team's messages (GameController3,
/// game_controller_core/src/actions/team_message.rs and add_extra_time.rs): a datagram on the
/// team port counts only in standby, ready, set and playing, and not in a penalty shoot-out;
/// one that is longer than 128 bytes, or arrives when the budget is 0, is illegal (the team's
/// score is set to 0 and later goals do not count); the budget is lowered by 1 down to 0.
struct GcTeamMessageCounter {
  std::uint16_t budget = 1200;    ///< messageBudget (the champions cup's messagesPerTeam)
  std::uint64_t heard = 0;        ///< datagrams received on the team port
  std::uint64_t counted = 0;      ///< ... counted against the budget
  std::uint64_t oversize = 0;     ///< counted ones over 128 bytes
  std::uint64_t over_budget = 0;  ///< counted ones that arrived at budget 0
  bool illegal = false;           ///< the team communicated illegally

  /// One datagram of `size` bytes (its real length) in `state` / `phase`.
  void on_message(GcState state, GcGamePhase phase, std::size_t size);
  /// An extra minute of play: + messages_per_extra_minute, unless the team was illegal.
  void add_extra_minute(std::uint16_t messages_per_extra_minute = 60);
};

}  // namespace tacit
