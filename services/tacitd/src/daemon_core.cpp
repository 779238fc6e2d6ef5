#include "tacit/daemon/daemon_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

namespace tacit {

DaemonCore::DaemonCore(const AgentConfig& agent_config, std::uint64_t seed, Channel& channel,
                       const BudgetView& budget, PerceptionSource& source, OutputSink& sink)
    : agent_(agent_config, seed),
      channel_(channel),
      budget_(budget),
      source_(source),
      sink_(sink),
      team_(agent_config.team) {}

void DaemonCore::receive() {
  inbox_.clear();
  channel_.take(inbox_);
  for (const ReceivedPacket& p : inbox_) {
    ++counters_.packets_taken;
    if (p.packet.team != team_) {
      ++counters_.packets_other_team;
      continue;
    }
    DecodeOptions options;
    options.expected_sender = static_cast<RobotId>(p.packet.sender);
    const DecodeResult r = decode_event(p.packet.payload, options);
    if (!r) {
      ++counters_.decode_rejects[std::string(to_string(r.status))];
      spdlog::debug("rejected a packet from robot {}: {}", p.packet.sender, to_string(r.status));
      continue;
    }
    ++counters_.events_decoded;
    counters_.heard_from.insert(r.event.sender);
    agent_.on_event(r.event);
  }
}

void DaemonCore::send(const TeamEvent& event, double now) {
  std::vector<std::uint8_t> payload;
  try {
    payload = encode_event(event);
  } catch (const CodecError& e) {
    ++counters_.encode_errors;
    spdlog::warn("event not sent, the codec refused it: {}", e.what());
    agent_.on_event_sent(event, false, now);
    return;
  }
  const TransportStatus s = channel_.publish(payload);
  if (s == TransportStatus::ok) {
    ++counters_.events_published;
  } else {
    ++counters_.publish_refused[to_string(s)];
    spdlog::debug("event not sent: {}", to_string(s));
  }
  agent_.on_event_sent(event, s == TransportStatus::ok, now);
}

AgentOutput DaemonCore::step(double now, GameState game_state) {
  ++counters_.ticks;
  receive();
  std::optional<PerceptionFrame> frame = source_.latest(now);
  if (!frame) frame.emplace();
  frame->time = now;
  const std::uint64_t used = budget_.used();
  const int team_used = static_cast<int>(
      std::min<std::uint64_t>(used, static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
  AgentOutput out = agent_.tick(now, *frame, game_state, team_used);
  role_ = out.role;
  sink_.publish_role({now, agent_.config().robot, out.role, out.target});
  if (out.event_to_send) send(*out.event_to_send, now);
  return out;
}

DaemonStatus DaemonCore::status(double now) const {
  DaemonStatus s;
  s.match_time = now;
  s.role = role_;
  s.budget_used = budget_.used();
  s.budget_remaining = budget_.remaining();
  s.events_sent = counters_.events_published;
  s.events_received = counters_.events_decoded;
  s.matched_peers = channel_.matched_peers();
  return s;
}

}  // namespace tacit
