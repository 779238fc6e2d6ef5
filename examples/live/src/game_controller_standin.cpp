#include "game_controller_standin.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <stdexcept>
#include <string>
#include <variant>

#include "tacit/transport/udp_socket.hpp"

namespace tacit::live {
namespace {

int bound_socket(std::uint16_t port, bool broadcast, const char* what) {
  UdpSocketOptions options;
  options.reuse_address = true;
  options.broadcast = broadcast;
  return bound_udp_socket(htonl(INADDR_ANY), port, options,
                          std::string(what) + " port " + std::to_string(port));
}

GcState to_gc_state(GameState s) {
  switch (s) {
    case GameState::initial:
      return GcState::initial;
    case GameState::ready:
      return GcState::ready;
    case GameState::set:
      return GcState::set;
    case GameState::playing:
      return GcState::playing;
    case GameState::finished:
      return GcState::finished;
  }
  return GcState::initial;
}

}  // namespace

GameControllerStandIn::GameControllerStandIn(const StandInConfig& config) : config_(config) {
  counter_.budget = config.budget;
  const std::uint16_t team_port =
      config.team_port != 0 ? config.team_port
                            : static_cast<std::uint16_t>(kTeamMessagePortBase + config.team);
  tx_ = bound_socket(0, true, "GameController control data");
  team_rx_ = bound_socket(team_port, false, "GameController team messages");
  return_rx_ = bound_socket(config.return_port, false, "GameController return data");
}

GameControllerStandIn::~GameControllerStandIn() {
  for (int fd : {tx_, team_rx_, return_rx_})
    if (fd >= 0) ::close(fd);
}

void GameControllerStandIn::tick(double steady, const StandInGame& game) {
  drain_team();
  drain_returns();
  if (steady - last_sent_ >= 0.5) {  // GameController3: SEND_INTERVAL 500 ms
    last_sent_ = steady;
    state_ = to_gc_state(game.state);
    send_control(game);
  }
}

void GameControllerStandIn::drain_team() {
  // As GameController3: one byte more than allowed, so that a longer message is seen as such
  // (MSG_TRUNC also gives the real length).
  std::array<std::uint8_t, kTeamMessageMaxBytes + 1> buf{};
  for (int i = 0; i < 1024; ++i) {
    const ssize_t n = ::recv(team_rx_, buf.data(), buf.size(), MSG_TRUNC);
    if (n < 0) break;
    counter_.on_message(state_, GcGamePhase::normal, static_cast<std::size_t>(n));
  }
}

void GameControllerStandIn::drain_returns() {
  std::array<std::uint8_t, kGcReturnBytes + 1> buf{};
  for (int i = 0; i < 1024; ++i) {
    const ssize_t n = ::recv(return_rx_, buf.data(), buf.size(), MSG_TRUNC);
    if (n < 0) break;
    const std::size_t kept = std::min(static_cast<std::size_t>(n), buf.size());
    const auto r = parse_gc_return_data(std::span<const std::uint8_t>(buf.data(), kept));
    if (const auto* s = std::get_if<GcParseStatus>(&r)) {
      ++returns_refused_[std::string(to_string(*s))];
      continue;
    }
    const GcReturnData& d = std::get<GcReturnData>(r);
    if (d.team_num != config_.team) {
      ++returns_refused_["other_team"];
      continue;
    }
    ++returns_valid_;
    ++returns_by_player_[d.player_num];
  }
}

void GameControllerStandIn::send_control(const StandInGame& game) {
  GcControlData d;
  d.packet_number = packet_number_++;
  d.players_per_team = config_.players_per_team;
  d.state = state_;
  d.first_half = game.first_half;
  d.kicking_team = kGcKickingTeamNone;
  d.secs_remaining = static_cast<std::int16_t>(game.secs_remaining);
  d.teams[0].team_number = config_.team;
  d.teams[0].message_budget = counter_.budget;
  d.teams[0].goalkeeper = 1;
  for (std::size_t i = 0; i < game.penalized.size() && i < kGcMaxPlayers; ++i)
    d.teams[0].players[i].penalty = game.penalized[i] ? 15 : kGcPenaltyNone;  // PENALTY_MANUAL
  d.teams[1].team_number = config_.opponent_team;
  d.teams[1].message_budget = config_.budget;
  const std::vector<std::uint8_t> bytes = serialize_gc_control_data(d);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(config_.data_port);
  inet_pton(AF_INET, config_.data_address.c_str(), &to.sin_addr);
  if (::sendto(tx_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to),
               sizeof to) == static_cast<ssize_t>(bytes.size()))
    ++control_sent_;
  else
    ++control_send_failed_;
}

nlohmann::json GameControllerStandIn::summary() const {
  nlohmann::json by_player = nlohmann::json::object();
  for (const auto& [p, n] : returns_by_player_) by_player[std::to_string(p)] = n;
  return {{"control_data_sent", control_sent_},
          {"control_data_send_failed", control_send_failed_},
          {"team_messages_heard", counter_.heard},
          {"team_messages_counted", counter_.counted},
          {"oversize", counter_.oversize},
          {"over_budget", counter_.over_budget},
          {"illegal_communication", counter_.illegal},
          {"budget_start", config_.budget},
          {"budget_left", counter_.budget},
          {"returns_valid", returns_valid_},
          {"returns_by_player", by_player},
          {"returns_refused", returns_refused_}};
}

}  // namespace tacit::live
