// The GameController structures (core/codec game_controller.hpp) against the header itself:
// GameController3's RoboCupGameControlData.h, copied into third_party/, compiled here, so every
// size and offset is checked by the compiler's layout of the real structs.
#include <bit>
#include <cstddef>
#include <cstring>
#include <vector>

#include <catch2/catch.hpp>

#include "tacit/core/game_controller.hpp"
#include "third_party/RoboCupGameControlData.h"

using namespace tacit;

static_assert(std::endian::native == std::endian::little, "the byte checks below assume LE");

TEST_CASE("gc control data: sizes, offsets and constants match the header") {
  STATIC_REQUIRE(sizeof(RoboCupGameControlData) == kGcDataBytes);
  STATIC_REQUIRE(kGcDataBytes == 118);
  STATIC_REQUIRE(sizeof(TeamInfo) == gc_offset::team_size);
  STATIC_REQUIRE(sizeof(RobotInfo) == 2);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, header) == gc_offset::header);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, version) == gc_offset::version);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, packetNumber) == gc_offset::packet_number);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, playersPerTeam) == gc_offset::players_per_team);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, competitionPhase) ==
                 gc_offset::competition_phase);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, competitionType) == gc_offset::competition_type);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, gamePhase) == gc_offset::game_phase);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, state) == gc_offset::state);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, setPlay) == gc_offset::set_play);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, firstHalf) == gc_offset::first_half);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, kickingTeam) == gc_offset::kicking_team);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, secsRemaining) == gc_offset::secs_remaining);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, secondaryTime) == gc_offset::secondary_time);
  STATIC_REQUIRE(offsetof(RoboCupGameControlData, teams) == gc_offset::teams);
  STATIC_REQUIRE(offsetof(TeamInfo, teamNumber) == gc_offset::team_number);
  STATIC_REQUIRE(offsetof(TeamInfo, fieldPlayerColour) == gc_offset::field_player_colour);
  STATIC_REQUIRE(offsetof(TeamInfo, goalkeeperColour) == gc_offset::goalkeeper_colour);
  STATIC_REQUIRE(offsetof(TeamInfo, goalkeeper) == gc_offset::goalkeeper);
  STATIC_REQUIRE(offsetof(TeamInfo, score) == gc_offset::score);
  STATIC_REQUIRE(offsetof(TeamInfo, penaltyShot) == gc_offset::penalty_shot);
  STATIC_REQUIRE(offsetof(TeamInfo, singleShots) == gc_offset::single_shots);
  STATIC_REQUIRE(offsetof(TeamInfo, messageBudget) == gc_offset::message_budget);
  STATIC_REQUIRE(offsetof(TeamInfo, players) == gc_offset::players);
  STATIC_REQUIRE(GAMECONTROLLER_STRUCT_VERSION == kGcDataVersion);
  STATIC_REQUIRE(GAMECONTROLLER_DATA_PORT == kGcDataPort);
  STATIC_REQUIRE(GAMECONTROLLER_RETURN_PORT == kGcReturnPort);
  STATIC_REQUIRE(MAX_NUM_PLAYERS == kGcMaxPlayers);
  STATIC_REQUIRE(STATE_STANDBY == static_cast<int>(GcState::standby));
  STATIC_REQUIRE(STATE_PLAYING == static_cast<int>(GcState::playing));
  STATIC_REQUIRE(GAME_PHASE_OVERTIME == static_cast<int>(GcGamePhase::overtime));
  STATIC_REQUIRE(KICKING_TEAM_NONE == kGcKickingTeamNone);
  CHECK(std::memcmp(GAMECONTROLLER_STRUCT_HEADER, kGcDataHeader.data(), 4) == 0);
}

TEST_CASE("gc return data: sizes, offsets and constants match the header") {
  STATIC_REQUIRE(sizeof(RoboCupGameControlReturnData) == kGcReturnBytes);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, version) == gc_return_offset::version);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, playerNum) == gc_return_offset::player_num);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, teamNum) == gc_return_offset::team_num);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, fallen) == gc_return_offset::fallen);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, pose) == gc_return_offset::pose);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, ballAge) == gc_return_offset::ball_age);
  STATIC_REQUIRE(offsetof(RoboCupGameControlReturnData, ball) == gc_return_offset::ball);
  STATIC_REQUIRE(GAMECONTROLLER_RETURN_STRUCT_VERSION == kGcReturnVersion);
  CHECK(std::memcmp(GAMECONTROLLER_RETURN_STRUCT_HEADER, kGcReturnHeader.data(), 4) == 0);
}

TEST_CASE("gc control data: bytes equal the header's struct, both ways") {
  RoboCupGameControlData c{};
  std::memcpy(c.header, GAMECONTROLLER_STRUCT_HEADER, 4);
  c.version = GAMECONTROLLER_STRUCT_VERSION;
  c.packetNumber = 201;
  c.playersPerTeam = 7;
  c.competitionPhase = COMPETITION_PHASE_PLAYOFF;
  c.gamePhase = GAME_PHASE_OVERTIME;
  c.state = STATE_PLAYING;
  c.setPlay = SET_PLAY_CORNER_KICK;
  c.firstHalf = 0;
  c.kickingTeam = 33;
  c.secsRemaining = -12;
  c.secondaryTime = 300;
  c.teams[0].teamNumber = 33;
  c.teams[0].messageBudget = 1137;
  c.teams[0].singleShots = 0x0102;
  c.teams[0].score = 2;
  c.teams[0].players[2].penalty = PENALTY_SPL_REQUEST_FOR_PICKUP;
  c.teams[0].players[2].secsTillUnpenalised = 41;
  c.teams[1].teamNumber = 5;
  c.teams[1].messageBudget = 60000;
  c.teams[1].players[19].penalty = PENALTY_SUBSTITUTE;
  std::vector<std::uint8_t> raw(sizeof c);
  std::memcpy(raw.data(), &c, sizeof c);

  const auto parsed = parse_gc_control_data(raw);
  REQUIRE(std::holds_alternative<GcControlData>(parsed));
  const GcControlData& d = std::get<GcControlData>(parsed);
  CHECK(d.packet_number == 201);
  CHECK(d.players_per_team == 7);
  CHECK(d.game_phase == GcGamePhase::overtime);
  CHECK(d.state == GcState::playing);
  CHECK(d.set_play == SET_PLAY_CORNER_KICK);
  CHECK_FALSE(d.first_half);
  CHECK(d.kicking_team == 33);
  CHECK(d.secs_remaining == -12);
  CHECK(d.secondary_time == 300);
  REQUIRE(d.team(33) != nullptr);
  CHECK(d.team(33)->message_budget == 1137);
  CHECK(d.team(33)->single_shots == 0x0102);
  CHECK(d.team(33)->players[2].penalty == PENALTY_SPL_REQUEST_FOR_PICKUP);
  CHECK(d.team(33)->players[2].secs_till_unpenalised == 41);
  CHECK(d.team(5)->message_budget == 60000);
  CHECK(d.team(5)->players[19].penalty == PENALTY_SUBSTITUTE);
  CHECK(d.team(6) == nullptr);
  // Serialize gives back the very bytes of the struct; the budget is little-endian on the wire.
  CHECK(serialize_gc_control_data(d) == raw);
  CHECK(raw[gc_offset::teams + gc_offset::message_budget] == (1137 & 0xff));
  CHECK(raw[gc_offset::teams + gc_offset::message_budget + 1] == (1137 >> 8));
  CHECK(raw[0] == 'R');
  CHECK(raw[3] == 'e');
}

TEST_CASE("gc return data: bytes equal the header's struct, both ways") {
  RoboCupGameControlReturnData c;  // the header's constructor: header, version, fallen 255
  c.playerNum = 3;
  c.teamNum = 33;
  c.fallen = 1;
  c.pose[0] = -1250.5f;
  c.pose[1] = 800.0f;
  c.pose[2] = 1.5f;
  c.ballAge = 0.25f;
  c.ball[0] = 420.0f;
  c.ball[1] = -35.0f;
  std::vector<std::uint8_t> raw(sizeof c);
  std::memcpy(raw.data(), &c, sizeof c);
  GcReturnData r;
  r.player_num = 3;
  r.team_num = 33;
  r.fallen = true;
  r.pose = {-1250.5f, 800.0f, 1.5f};
  r.ball_age = 0.25f;
  r.ball = {420.0f, -35.0f};
  CHECK(serialize_gc_return_data(r) == raw);
  const auto parsed = parse_gc_return_data(raw);
  REQUIRE(std::holds_alternative<GcReturnData>(parsed));
  CHECK(std::get<GcReturnData>(parsed).pose[0] == -1250.5f);
  CHECK(std::get<GcReturnData>(parsed).ball[1] == -35.0f);
  // The header's default constructor says fallen = 255: the GameController refuses that.
  RoboCupGameControlReturnData unset;
  unset.playerNum = 1;
  std::vector<std::uint8_t> bad(sizeof unset);
  std::memcpy(bad.data(), &unset, sizeof unset);
  CHECK(std::get<GcParseStatus>(parse_gc_return_data(bad)) == GcParseStatus::bad_value);
}

TEST_CASE("gc control data: short, long, foreign and bad packets are refused by cause") {
  GcControlData d;
  d.teams[0].team_number = 33;
  const std::vector<std::uint8_t> good = serialize_gc_control_data(d);
  REQUIRE(std::holds_alternative<GcControlData>(parse_gc_control_data(good)));
  auto status = [](const std::vector<std::uint8_t>& b) {
    const auto p = parse_gc_control_data(b);
    return std::holds_alternative<GcParseStatus>(p) ? std::get<GcParseStatus>(p)
                                                    : static_cast<GcParseStatus>(255);
  };
  CHECK(status({}) == GcParseStatus::bad_length);
  CHECK(status(std::vector<std::uint8_t>(good.begin(), good.end() - 1)) ==
        GcParseStatus::bad_length);
  auto longer = good;
  longer.push_back(0);
  CHECK(status(longer) == GcParseStatus::bad_length);
  auto header = good;
  header[3] = 't';
  CHECK(status(header) == GcParseStatus::bad_header);
  auto v15 = good;
  v15[gc_offset::version] = 15;  // the older GameController's version
  CHECK(status(v15) == GcParseStatus::bad_version);
  auto state = good;
  state[gc_offset::state] = 6;
  CHECK(status(state) == GcParseStatus::bad_value);
  auto phase = good;
  phase[gc_offset::game_phase] = 4;
  CHECK(status(phase) == GcParseStatus::bad_value);
  CHECK(to_string(GcParseStatus::bad_version) == "bad_version");
  // Every byte value at every offset: never a crash, either a message or a cause.
  for (std::size_t at = 0; at < good.size(); ++at) {
    for (int v = 0; v < 256; v += 17) {
      auto b = good;
      b[at] = static_cast<std::uint8_t>(v);
      (void)parse_gc_control_data(b);
    }
  }
}

TEST_CASE("gc team message count: as GameController3 counts, by state, size and budget") {
  GcTeamMessageCounter c;
  c.budget = 2;
  c.on_message(GcState::initial, GcGamePhase::normal, 50);  // not counted in initial
  c.on_message(GcState::finished, GcGamePhase::normal, 50);
  c.on_message(GcState::playing, GcGamePhase::penalty_shoot, 50);  // nor in a shoot-out
  CHECK(c.heard == 3);
  CHECK(c.counted == 0);
  CHECK(c.budget == 2);
  c.on_message(GcState::standby, GcGamePhase::normal, 128);
  CHECK(c.budget == 1);
  CHECK_FALSE(c.illegal);
  c.on_message(GcState::playing, GcGamePhase::overtime, 129);  // too long: illegal, counted
  CHECK(c.oversize == 1);
  CHECK(c.illegal);
  CHECK(c.budget == 0);
  c.on_message(GcState::ready, GcGamePhase::normal, 10);  // at 0: illegal, stays 0
  CHECK(c.over_budget == 1);
  CHECK(c.budget == 0);
  CHECK(c.counted == 3);
  c.add_extra_minute();  // an illegal team gets no extension
  CHECK(c.budget == 0);
  GcTeamMessageCounter d;
  d.add_extra_minute();
  CHECK(d.budget == 1260);
}
