#include "tacit/core/game_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tacit {
namespace {

std::uint16_t get_u16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}

void put_u16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v & 0xff);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}

float get_f32(std::span<const std::uint8_t> b, std::size_t at) {
  const std::uint32_t u =
      static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
      (static_cast<std::uint32_t>(b[at + 2]) << 16) | (static_cast<std::uint32_t>(b[at + 3]) << 24);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void put_f32(std::vector<std::uint8_t>& b, std::size_t at, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(u >> (8 * i));
}

bool header_is(std::span<const std::uint8_t> b, const std::array<char, 4>& h) {
  return std::equal(h.begin(), h.end(), b.begin(),
                    [](char c, std::uint8_t x) { return static_cast<std::uint8_t>(c) == x; });
}

void put_header(std::vector<std::uint8_t>& b, const std::array<char, 4>& h) {
  for (std::size_t i = 0; i < h.size(); ++i) b[i] = static_cast<std::uint8_t>(h[i]);
}

}  // namespace

const GcTeamInfo* GcControlData::team(std::uint8_t team_number) const {
  for (const GcTeamInfo& t : teams)
    if (t.team_number == team_number) return &t;
  return nullptr;
}

std::string_view to_string(GcParseStatus status) {
  switch (status) {
    case GcParseStatus::bad_length:
      return "bad_length";
    case GcParseStatus::bad_header:
      return "bad_header";
    case GcParseStatus::bad_version:
      return "bad_version";
    case GcParseStatus::bad_value:
      return "bad_value";
  }
  return "unknown";
}

std::variant<GcControlData, GcParseStatus> parse_gc_control_data(std::span<const std::uint8_t> b) {
  namespace o = gc_offset;
  if (b.size() != kGcDataBytes) return GcParseStatus::bad_length;
  if (!header_is(b, kGcDataHeader)) return GcParseStatus::bad_header;
  if (b[o::version] != kGcDataVersion) return GcParseStatus::bad_version;
  if (b[o::state] > static_cast<std::uint8_t>(GcState::standby) ||
      b[o::game_phase] > static_cast<std::uint8_t>(GcGamePhase::timeout))
    return GcParseStatus::bad_value;
  GcControlData d;
  d.packet_number = b[o::packet_number];
  d.players_per_team = b[o::players_per_team];
  d.competition_phase = b[o::competition_phase];
  d.competition_type = b[o::competition_type];
  d.game_phase = static_cast<GcGamePhase>(b[o::game_phase]);
  d.state = static_cast<GcState>(b[o::state]);
  d.set_play = b[o::set_play];
  d.first_half = b[o::first_half] != 0;
  d.kicking_team = b[o::kicking_team];
  d.secs_remaining = static_cast<std::int16_t>(get_u16(b, o::secs_remaining));
  d.secondary_time = static_cast<std::int16_t>(get_u16(b, o::secondary_time));
  for (std::size_t t = 0; t < 2; ++t) {
    const std::size_t base = o::teams + t * o::team_size;
    GcTeamInfo& ti = d.teams[t];
    ti.team_number = b[base + o::team_number];
    ti.field_player_colour = b[base + o::field_player_colour];
    ti.goalkeeper_colour = b[base + o::goalkeeper_colour];
    ti.goalkeeper = b[base + o::goalkeeper];
    ti.score = b[base + o::score];
    ti.penalty_shot = b[base + o::penalty_shot];
    ti.single_shots = get_u16(b, base + o::single_shots);
    ti.message_budget = get_u16(b, base + o::message_budget);
    for (std::size_t p = 0; p < kGcMaxPlayers; ++p) {
      ti.players[p].penalty = b[base + o::players + 2 * p];
      ti.players[p].secs_till_unpenalised = b[base + o::players + 2 * p + 1];
    }
  }
  return d;
}

std::vector<std::uint8_t> serialize_gc_control_data(const GcControlData& d) {
  namespace o = gc_offset;
  std::vector<std::uint8_t> b(kGcDataBytes, 0);
  put_header(b, kGcDataHeader);
  b[o::version] = kGcDataVersion;
  b[o::packet_number] = d.packet_number;
  b[o::players_per_team] = d.players_per_team;
  b[o::competition_phase] = d.competition_phase;
  b[o::competition_type] = d.competition_type;
  b[o::game_phase] = static_cast<std::uint8_t>(d.game_phase);
  b[o::state] = static_cast<std::uint8_t>(d.state);
  b[o::set_play] = d.set_play;
  b[o::first_half] = d.first_half ? 1 : 0;
  b[o::kicking_team] = d.kicking_team;
  put_u16(b, o::secs_remaining, static_cast<std::uint16_t>(d.secs_remaining));
  put_u16(b, o::secondary_time, static_cast<std::uint16_t>(d.secondary_time));
  for (std::size_t t = 0; t < 2; ++t) {
    const std::size_t base = o::teams + t * o::team_size;
    const GcTeamInfo& ti = d.teams[t];
    b[base + o::team_number] = ti.team_number;
    b[base + o::field_player_colour] = ti.field_player_colour;
    b[base + o::goalkeeper_colour] = ti.goalkeeper_colour;
    b[base + o::goalkeeper] = ti.goalkeeper;
    b[base + o::score] = ti.score;
    b[base + o::penalty_shot] = ti.penalty_shot;
    put_u16(b, base + o::single_shots, ti.single_shots);
    put_u16(b, base + o::message_budget, ti.message_budget);
    for (std::size_t p = 0; p < kGcMaxPlayers; ++p) {
      b[base + o::players + 2 * p] = ti.players[p].penalty;
      b[base + o::players + 2 * p + 1] = ti.players[p].secs_till_unpenalised;
    }
  }
  return b;
}

std::variant<GcReturnData, GcParseStatus> parse_gc_return_data(std::span<const std::uint8_t> b) {
  namespace o = gc_return_offset;
  if (b.size() != kGcReturnBytes) return GcParseStatus::bad_length;
  if (!header_is(b, kGcReturnHeader)) return GcParseStatus::bad_header;
  if (b[o::version] != kGcReturnVersion) return GcParseStatus::bad_version;
  GcReturnData r;
  r.player_num = b[o::player_num];
  r.team_num = b[o::team_num];
  if (r.player_num < 1 || r.player_num > kGcMaxPlayers || b[o::fallen] > 1)
    return GcParseStatus::bad_value;
  r.fallen = b[o::fallen] == 1;
  for (std::size_t i = 0; i < 3; ++i) r.pose[i] = get_f32(b, o::pose + 4 * i);
  r.ball_age = get_f32(b, o::ball_age);
  for (std::size_t i = 0; i < 2; ++i) r.ball[i] = get_f32(b, o::ball + 4 * i);
  const bool nan =
      std::any_of(r.pose.begin(), r.pose.end(), [](float f) { return std::isnan(f); }) ||
      std::isnan(r.ball_age) ||
      std::any_of(r.ball.begin(), r.ball.end(), [](float f) { return std::isnan(f); });
  if (nan) return GcParseStatus::bad_value;
  return r;
}

std::vector<std::uint8_t> serialize_gc_return_data(const GcReturnData& r) {
  namespace o = gc_return_offset;
  std::vector<std::uint8_t> b(kGcReturnBytes, 0);
  put_header(b, kGcReturnHeader);
  b[o::version] = kGcReturnVersion;
  b[o::player_num] = r.player_num;
  b[o::team_num] = r.team_num;
  b[o::fallen] = r.fallen ? 1 : 0;
  for (std::size_t i = 0; i < 3; ++i) put_f32(b, o::pose + 4 * i, r.pose[i]);
  put_f32(b, o::ball_age, r.ball_age);
  for (std::size_t i = 0; i < 2; ++i) put_f32(b, o::ball + 4 * i, r.ball[i]);
  return b;
}

void GcTeamMessageCounter::on_message(GcState state, GcGamePhase phase, std::size_t size) {
  ++heard;
  const bool counts = phase != GcGamePhase::penalty_shoot &&
                      (state == GcState::standby || state == GcState::ready ||
                       state == GcState::set || state == GcState::playing);
  if (!counts) return;
  ++counted;
  const bool too_long = size > kTeamMessageMaxBytes;
  if (too_long) ++oversize;
  if (budget == 0) ++over_budget;
  if (budget == 0 || too_long) illegal = true;
  if (budget > 0) --budget;
}

void GcTeamMessageCounter::add_extra_minute(std::uint16_t messages_per_extra_minute) {
  if (!illegal) budget = static_cast<std::uint16_t>(budget + messages_per_extra_minute);
}

}  // namespace tacit
