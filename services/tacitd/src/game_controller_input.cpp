#include "tacit/daemon/game_controller_input.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <variant>

#include "tacit/transport/udp_socket.hpp"

namespace tacit {

GameState to_game_state(GcState state) {
  switch (state) {
    case GcState::initial:
    case GcState::standby:
      return GameState::initial;
    case GcState::ready:
      return GameState::ready;
    case GcState::set:
      return GameState::set;
    case GcState::playing:
      return GameState::playing;
    case GcState::finished:
      return GameState::finished;
  }
  return GameState::initial;
}

GameState effective_game_state(const std::optional<GameControllerView>& gc,
                               std::optional<GameState> perception) {
  if (gc) return gc->state;
  return perception.value_or(GameState::playing);
}

std::optional<GameControllerView> view_for(const GcControlData& data, std::uint8_t team,
                                           int robot) {
  const GcTeamInfo* info = data.team(team);
  if (info == nullptr) return std::nullopt;
  GameControllerView v;
  v.gc_state = data.state;
  v.state = to_game_state(data.state);
  v.game_phase = data.game_phase;
  v.message_budget = info->message_budget;
  if (robot >= 1 && robot <= static_cast<int>(kGcMaxPlayers))
    v.penalized = info->players[static_cast<std::size_t>(robot - 1)].penalty != kGcPenaltyNone;
  v.packet_number = data.packet_number;
  v.secs_remaining = data.secs_remaining;
  return v;
}

GameControllerInput::GameControllerInput(const GameControllerConfig& config, std::uint8_t team,
                                         int robot)
    : config_(config), team_(team), robot_(robot) {
  const std::string where =
      "GameController socket " + config.address + ":" + std::to_string(config.port);
  in_addr address{};
  if (inet_pton(AF_INET, config.address.c_str(), &address) != 1)
    throw std::runtime_error(where + ": not an IPv4 address");
  UdpSocketOptions options;
  options.reuse_address = true;  // the teammates on this host and the GameController share it
  options.reuse_port = true;
  options.broadcast = true;
  fd_ = bound_udp_socket(address.s_addr, config.port, options, where);
  local_port_ = bound_udp_port(fd_);
  if (!config.return_address.empty()) {
    in_addr ra{};
    if (inet_pton(AF_INET, config.return_address.c_str(), &ra) == 1) gc_addr_ = ra.s_addr;
  }
}

GameControllerInput::~GameControllerInput() {
  if (fd_ >= 0) ::close(fd_);
}

void GameControllerInput::poll(double steady) {
  // One byte more than the structure: a longer datagram is then seen as too long, not cut.
  std::array<std::uint8_t, kGcDataBytes + 1> buf{};
  int n = 0;
  for (; n < config_.max_packets_per_tick; ++n) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t got = ::recvfrom(fd_, buf.data(), buf.size(), MSG_TRUNC,
                                   reinterpret_cast<sockaddr*>(&from), &len);
    if (got < 0) break;  // EAGAIN: drained (other errors: try again next tick)
    handle(buf.data(), static_cast<std::size_t>(got), from.sin_addr.s_addr, steady);
  }
  if (n == config_.max_packets_per_tick) ++capped_polls_;
  last_poll_ = steady;
  const bool now_live = live(steady);
  if (was_live_ && !now_live) ++losses_;
  was_live_ = now_live;
}

void GameControllerInput::handle(const std::uint8_t* data, std::size_t size,
                                 std::uint32_t from_addr, double steady) {
  // MSG_TRUNC: `size` is the datagram's real length, possibly more than the buffer.
  const std::size_t kept = std::min(size, kGcDataBytes + 1);
  const auto parsed = parse_gc_control_data(std::span<const std::uint8_t>(data, kept));
  if (const auto* status = std::get_if<GcParseStatus>(&parsed)) {
    ++rejects_["gc." + std::string(to_string(*status))];
    return;
  }
  const auto v = view_for(std::get<GcControlData>(parsed), team_, robot_);
  if (!v) {
    ++rejects_["gc.other_team"];
    return;
  }
  latest_ = v;
  last_valid_ = steady;
  ++accepted_;
  if (config_.return_address.empty()) gc_addr_ = from_addr;
}

bool GameControllerInput::live(double steady) const {
  return latest_.has_value() && steady - last_valid_ <= config_.timeout;
}

std::optional<GameControllerView> GameControllerInput::view(double steady) const {
  if (!live(steady)) return std::nullopt;
  return latest_;
}

GameControllerLink GameControllerInput::status(double steady) const {
  if (live(steady)) return GameControllerLink::live;
  return latest_ ? GameControllerLink::lost : GameControllerLink::waiting;
}

bool GameControllerInput::maybe_send_return(double steady, const GcReturnData& data) {
  if (gc_addr_ == 0) return false;
  if (steady - last_return_ < 1.0 / config_.return_rate) return false;
  last_return_ = steady;
  const std::vector<std::uint8_t> bytes = serialize_gc_return_data(data);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(config_.return_port);
  to.sin_addr.s_addr = gc_addr_;
  const ssize_t sent = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                                reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (sent != static_cast<ssize_t>(bytes.size())) {
    ++rejects_["gc.return_send_failed"];
    return false;
  }
  ++returns_sent_;
  return true;
}

std::map<std::string, std::uint64_t> GameControllerInput::rejects() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& [k, n] : rejects_)
    if (n > 0) out[k] = n;
  return out;
}

}  // namespace tacit
