#include "tacit/daemon/daemon_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

namespace tacit {

DaemonCore::DaemonCore(const AgentConfig& agent_config, std::uint64_t seed, Channel& channel,
                       const BudgetView& budget, PerceptionSource& source, OutputSink& sink,
                       std::size_t max_payload)
    : agent_(agent_config, seed),
      channel_(channel),
      budget_(budget),
      source_(source),
      sink_(sink),
      team_(agent_config.team),
      max_payload_(max_payload),
      silence_seconds_(
          std::max(kSilenceMinSeconds, kSilenceIntervals * agent_config.match_duration /
                                           std::max(1, agent_config.team_budget))) {}

void DaemonCore::receive() {
  inbox_.clear();
  channel_.take(inbox_);
  for (const ReceivedPacket& p : inbox_) {
    ++counters_.packets_taken;
    if (p.packet.team != team_) {
      ++counters_.packets_other_team;
      continue;
    }
    const SequenceDecision seq = duplicates_.check(p.packet, p.receive_stamp_ns);
    if (!is_accepted(seq)) {
      ++counters_.packets_duplicate;
      continue;
    }
    if (seq == SequenceDecision::accept_restart) ++counters_.sender_restarts;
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
    counters_.last_heard[r.event.sender] = last_now_;
    if (r.event.reasons & kReasonHello) {
      hello_due_ = -1.0;  // someone asked already: its answers reach us too
      hello_for_unheard_ = false;
    } else if (last_event_heard_ >= 0 && last_now_ - last_event_heard_ >= silence_seconds_ &&
               last_now_ - last_hello_asked_ >= kSilenceHelloInterval && hello_due_ < 0) {
      hello_due_ = last_now_ + kSilenceHelloStagger * (agent_.config().robot - 1);
      spdlog::info("t={:.2f} first event after {:.1f} s of radio silence", last_now_,
                   last_now_ - last_event_heard_);
    }
    last_event_heard_ = last_now_;
    spdlog::debug("t={:.3f} heard robot {}'s event stamped {:.2f}, reasons {:#06x}, role {}",
                  last_now_, r.event.sender, r.event.stamp, r.event.reasons, r.event.role);
    agent_.on_event(r.event);
  }
}

std::string DaemonCore::unheard_teammates() const {
  std::string unheard;
  for (int r = 1; r <= agent_.config().team_size; ++r) {
    if (r == agent_.config().robot || counters_.heard_from.count(r) != 0) continue;
    unheard += (unheard.empty() ? "" : ", ") + std::to_string(r);
  }
  return unheard;
}

void DaemonCore::track_discovery(double now) {
  const int expected = agent_.config().team_size - 1;
  const int matched = channel_.matched_peers();
  matched_unknown_ = matched < 0;
  if (matched < 0 || matched < expected) {
    all_matched_since_ = -1.0;  // unknown, or someone is missing
  } else if (all_matched_since_ < 0) {
    all_matched_since_ = now;
  }
}

void DaemonCore::check_unheard_teammates(double now) {
  // Unknown matches, or someone is missing (nobody to ask: a robot that is not there cannot
  // answer), or a team of one.
  if (all_matched_since_ < 0 || agent_.config().team_size < 2) return;
  const int expected = agent_.config().team_size - 1;
  // After the settle time every teammate may still be holding its first event for its own.
  if (now - all_matched_since_ < discovery_settle_ + kUnheardTeammateSeconds || hello_due_ >= 0 ||
      now - last_hello_asked_ < kSilenceHelloInterval ||
      counters_.unheard_hellos >= static_cast<std::uint64_t>(kMaxUnheardHellos) ||
      !agent_.exchanges_hellos()) {
    return;
  }
  const std::string unheard = unheard_teammates();
  if (unheard.empty()) return;
  hello_due_ = now + kSilenceHelloStagger * (agent_.config().robot - 1);
  hello_for_unheard_ = true;
  spdlog::info("t={:.2f} all {} teammates matched for {:.1f} s, never heard from robot(s) {}", now,
               expected, now - all_matched_since_, unheard);
}

void DaemonCore::send(const TeamEvent& event, double now) {
  if (!team_matched_) {
    // Unknown matches (the backend cannot tell): nothing to wait for.
    team_matched_ = matched_unknown_ ||
                    (all_matched_since_ >= 0 && now - all_matched_since_ >= discovery_settle_) ||
                    now - first_tick_ >= kDiscoveryGraceSeconds;
    if (!team_matched_) {
      ++counters_.sends_held_for_discovery;
      agent_.on_event_sent(event, false, now);  // the agent keeps the reasons and retries
      return;
    }
  }
  std::vector<std::uint8_t> payload;
  try {
    payload = encode_event(event, max_payload_);
  } catch (const CodecError& e) {
    ++counters_.encode_errors;
    spdlog::warn("event not sent, the codec refused it: {}", e.what());
    agent_.on_event_sent(event, false, now);
    return;
  }
  // What the teammates will decode: the agent models itself from this, not from `event`.
  const DecodeResult as_sent = decode_event(payload);
  if (!as_sent) {  // encode_event guarantees the round trip: a codec bug, not bad input
    ++counters_.encode_errors;
    spdlog::error("event not sent, its own payload does not decode: {}", to_string(as_sent.status));
    agent_.on_event_sent(event, false, now);
    return;
  }
  const TransportStatus s = channel_.publish(payload);
  if (s == TransportStatus::ok) {
    ++counters_.events_published;
    spdlog::debug("t={:.3f} sent an event stamped {:.2f}, reasons {:#06x}, role {}", now,
                  as_sent.event.stamp, as_sent.event.reasons, as_sent.event.role);
  } else {
    ++counters_.publish_refused[to_string(s)];
    spdlog::debug("event not sent: {}", to_string(s));
  }
  agent_.on_event_sent(as_sent.event, s == TransportStatus::ok, now);
}

AgentOutput DaemonCore::step(double now, GameState game_state,
                             std::optional<int> reported_team_packets) {
  ++counters_.ticks;
  last_now_ = now;
  if (first_tick_ < 0) first_tick_ = now;
  receive();
  track_discovery(now);
  check_unheard_teammates(now);
  if (hello_for_unheard_ && unheard_teammates().empty()) {
    hello_due_ = -1.0;  // heard from everyone meanwhile: nothing to ask
    hello_for_unheard_ = false;
  }
  if (hello_due_ >= 0 && now >= hello_due_) {
    agent_.request_team_state();
    last_hello_asked_ = now;
    hello_due_ = -1.0;
    if (hello_for_unheard_) {
      ++counters_.unheard_hellos;
      spdlog::info("t={:.2f} asking the team for its state: a matched teammate was never heard",
                   now);
    } else {
      ++counters_.silence_hellos;
      spdlog::info("t={:.2f} asking the team for its state after a radio silence", now);
    }
    hello_for_unheard_ = false;
  }
  std::optional<PerceptionFrame> frame = source_.latest(now);
  if (frame) {
    fallen_ = frame->fallen;
    penalized_ = frame->penalized;
  } else {
    // No new perception this tick: no observations, but the body is as last reported. (An
    // empty frame saying "not fallen" would make Ψ flicker between fallen and up whenever the
    // perception rate and the tick rate beat, and every flicker is a reason to send an event.)
    frame.emplace();
    frame->fallen = fallen_;
    frame->penalized = penalized_;
  }
  frame->time = now;
  const std::uint64_t used = budget_.used();
  int team_used = static_cast<int>(
      std::min<std::uint64_t>(used, static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
  if (reported_team_packets) team_used = std::max(team_used, *reported_team_packets);
  AgentOutput out = agent_.tick(now, *frame, game_state, team_used);
  role_ = out.role;
  target_ = out.target;
  team_roles_ = out.team_roles;
  sink_.publish_role({now, agent_.config().robot, out.role, out.target, out.team_roles});
  if (out.event_to_send) send(*out.event_to_send, now);
  return out;
}

DaemonStatus DaemonCore::status(double now) const {
  DaemonStatus s;
  s.match_time = now;
  s.robot = agent_.config().robot;
  s.role = role_;
  s.body = penalized_ ? BodyState::penalized : fallen_ ? BodyState::fallen : BodyState::active;
  s.target = target_;
  s.budget_used = budget_.used();
  s.budget_remaining = budget_.remaining();
  s.events_sent = counters_.events_published;
  s.events_received = counters_.events_decoded;
  s.events_applied = agent_.counters().events_applied;
  s.matched_peers = channel_.matched_peers();
  for (RobotId j = 1; j <= agent_.config().team_size; ++j) {
    if (j == agent_.config().robot) continue;
    const auto it = counters_.last_heard.find(j);
    s.teammates.push_back({j, it == counters_.last_heard.end() ? -1.0 : now - it->second});
  }
  s.team_roles = team_roles_;
  auto add = [&s](const std::string& cause, std::uint64_t n) {
    if (n > 0) s.rejects[cause] += n;
  };
  for (const auto& [status, n] : counters_.decode_rejects) add("packet." + status, n);
  add("packet.other_team", counters_.packets_other_team);
  add("packet.duplicate", counters_.packets_duplicate);
  add("packet.invalid_event", agent_.counters().events_invalid);
  add("packet.stale_event", agent_.counters().events_stale);
  const PerceptionRejects& pr = agent_.perception_rejects();
  add("perception.frame", pr.frames);
  add("perception.odometry", pr.odometry);
  add("perception.ball", pr.balls);
  add("perception.obstacle", pr.obstacles);
  add("perception.landmark", pr.landmarks);
  add("perception.external_pose", pr.external_poses);
  for (const auto& [cause, n] : source_.rejects()) add(cause, n);
  return s;
}

}  // namespace tacit
