#include "tacit/packet_path/packet_path.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tacit {

PacketPathConfig PacketPathConfig::for_agent(const AgentConfig& agent, std::size_t max_payload) {
  PacketPathConfig c;
  c.team = agent.team;
  c.robot = agent.robot;
  c.team_size = agent.team_size;
  c.max_payload = max_payload;
  c.assumed_loss = agent.params.assumed_loss;
  c.silence_s = std::max(kSilenceMinSeconds,
                         kSilenceIntervals * agent.match_duration / std::max(1, agent.team_budget));
  return c;
}

void PacketPathConfig::validate() const {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("PacketPathConfig.") + what);
  };
  require(team_size >= 1 && team_size <= 31, "team_size must be in 1..31");
  require(robot >= 1 && robot <= team_size, "robot must be in 1..team_size");
  require(max_payload >= kEventMinBytes && max_payload <= kEventMaxBytes,
          "max_payload must be in [kEventMinBytes, 128]");
  require(std::isfinite(silence_s) && silence_s > 0.0, "silence_s must be finite and > 0");
  require(std::isfinite(discovery_settle_s) && discovery_settle_s >= 0.0,
          "discovery_settle_s must be finite and >= 0");
  require(std::isfinite(max_lead_s) && max_lead_s >= 0.0, "max_lead_s must be finite and >= 0");
  require(std::isfinite(max_lag_s) && max_lag_s >= 0.0, "max_lag_s must be finite and >= 0");
  require(std::isfinite(assumed_loss) && assumed_loss >= 0.0 && assumed_loss <= 1.0,
          "assumed_loss must be in [0, 1]");
}

namespace {

const PacketPathConfig& validated(const PacketPathConfig& c) {
  c.validate();
  return c;
}

SequenceFilterOptions filter_options(const PacketPathConfig& c) {
  SequenceFilterOptions o;
  o.max_senders = static_cast<std::size_t>(c.team_size);  // only teammates reach the filter
  return o;
}

}  // namespace

PacketPath::PacketPath(const PacketPathConfig& config, Channel& channel, PacketEndpoint& endpoint,
                       TeamBudgetLedger* heard_ledger)
    : config_(validated(config)),
      channel_(channel),
      endpoint_(endpoint),
      heard_ledger_(heard_ledger),
      duplicates_(filter_options(config)),
      next_sequence_(static_cast<std::size_t>(config_.team_size) + 1, 0),
      last_counted_(static_cast<std::size_t>(config_.team_size) + 1, kNever),
      // The prior: as if a whole memory of packets had been expected at the assumed loss.
      lost_(config_.assumed_loss / (1.0 - kLossMemory)),
      expected_(1.0 / (1.0 - kLossMemory)) {}

void PacketPath::note_sequence(const TeamPacket& packet, SequenceDecision decision) {
  std::uint32_t& next = next_sequence_[packet.sender];
  // The packets missed since the last one of this sender (reordered and restarted ones: none).
  // A jump past the duplicate window is a renumbering, not a run of losses: a robot sends about
  // one packet in 7 s, so kSize consecutive losses would be minutes of silence (which the silence
  // rule handles); a forger without a key, numbering its events far ahead, must not drive the
  // team's loss estimate (and with it the commit delay) to its maximum.
  std::uint32_t missed = 0;
  if (decision == SequenceDecision::accept && next != 0 && packet.sequence > next &&
      packet.sequence - next <= SequenceWindow::kSize)
    missed = packet.sequence - next;
  if (decision != SequenceDecision::accept_late) next = packet.sequence + 1;
  const double keep = std::pow(kLossMemory, missed);
  lost_ = lost_ * keep + (1.0 - keep) / (1.0 - kLossMemory);
  expected_ = expected_ * keep + (1.0 - keep) / (1.0 - kLossMemory);
  lost_ *= kLossMemory;
  expected_ = expected_ * kLossMemory + 1.0;
}

void PacketPath::reject(const std::string& cause) {
  ++counters_.rejects[cause];
}

bool PacketPath::accept(ReceivedPacket& p, double now) {
  const TeamPacket& packet = p.packet;
  if (packet.team != config_.team) {
    reject("other_team");
    return false;
  }
  if (packet.sender < 1 || packet.sender > config_.team_size || packet.sender == config_.robot) {
    reject("unexpected_sender");
    return false;
  }
  // The sequence filter and the loss estimate see only packets that decode and lie in the stamp
  // window: a rejected packet that carries a teammate's id must not reset that sender's
  // duplicate window (the next replay would pass as a restart) nor count as sequence gaps.
  DecodeOptions options;
  options.expected_sender = static_cast<RobotId>(packet.sender);
  DecodeResult r = decode_event(packet.payload, options);
  if (!r) {
    // The payload's own sender byte differs from the packet's: not the same cause as a packet
    // from a robot outside the team (unexpected_sender above).
    reject(r.status == DecodeStatus::unexpected_sender ? std::string("sender_mismatch")
                                                       : std::string(to_string(r.status)));
    spdlog::debug("rejected a packet from robot {}: {}", packet.sender, to_string(r.status));
    return false;
  }
  TeamEvent& e = r.event;
  if (e.stamp > now + config_.max_lead_s || e.stamp < now - config_.max_lag_s) {
    reject("stamp_window");
    spdlog::debug("t={:.2f} rejected robot {}'s event stamped {:.2f}: outside the stamp window",
                  now, packet.sender, e.stamp);
    return false;
  }
  const SequenceDecision seq = duplicates_.check(packet, p.receive_stamp_ns);
  if (!is_accepted(seq)) {
    reject("duplicate");
    return false;
  }
  if (seq == SequenceDecision::accept_restart) ++counters_.sender_restarts;
  // A packet whose event is not newer than the sender's newest one heard is a replay (or a
  // reordered copy): without a key it can pass the filter as a "restart", or renumbered as
  // "ahead". It must not move the expected sequence, or the sender's next genuine packet would
  // count the distance as losses. Reordered packets within the window (accept_late) are counted.
  double& counted = last_counted_[packet.sender];
  const bool fresh = e.stamp > counted;
  if (fresh || seq == SequenceDecision::accept_late) note_sequence(packet, seq);
  const std::size_t relays = e.relays.size();
  std::erase_if(e.relays, [&](const SharedRecord& rec) {
    return rec.origin < 1 || rec.origin > config_.team_size || rec.stamp > now + config_.max_lead_s;
  });
  counters_.relay_rejects += relays - e.relays.size();
  ++counters_.events_decoded;
  // For the budget, each genuine event counts once: without a key an old packet replayed is
  // accepted as a restart of its sender, but it is not newer than what was counted.
  if (heard_ledger_ && fresh) {
    heard_ledger_->note_heard();
    ++counters_.budget_heard;
  }
  counted = std::max(counted, e.stamp);
  note_heard(e, now);
  spdlog::debug("t={:.3f} heard robot {}'s event stamped {:.2f}, reasons {:#06x}, role {}", now,
                e.sender, e.stamp, e.reasons, e.role);
  endpoint_.on_event(e);
  return true;
}

void PacketPath::note_heard(const TeamEvent& e, double now) {
  counters_.heard_from.insert(e.sender);
  counters_.last_heard[e.sender] = now;
  if (e.reasons & kReasonHello) {
    hello_due_ = -1.0;  // someone asked already: its answers reach us too
    hello_for_unheard_ = false;
  } else if (last_event_heard_ >= 0 && now - last_event_heard_ >= config_.silence_s &&
             now - last_hello_asked_ >= kSilenceHelloInterval && hello_due_ < 0 &&
             endpoint_.exchanges_hellos()) {
    hello_due_ = now + kSilenceHelloStagger * (config_.robot - 1);
    spdlog::info("t={:.2f} first event after {:.1f} s of radio silence", now,
                 now - last_event_heard_);
  }
  last_event_heard_ = now;
}

void PacketPath::receive(double now) {
  if (first_tick_ < 0) first_tick_ = now;
  inbox_.clear();
  channel_.take(inbox_);
  for (ReceivedPacket& p : inbox_) {
    ++counters_.packets_taken;
    accept(p, now);
  }
  endpoint_.on_receive_loss(receive_loss());
  track_discovery(now);
  check_unheard_teammates(now);
  if (hello_for_unheard_ && unheard_teammates().empty()) {
    hello_due_ = -1.0;  // heard from everyone meanwhile: nothing to ask
    hello_for_unheard_ = false;
  }
  ask_if_due(now);
}

void PacketPath::ask_if_due(double now) {
  if (hello_due_ < 0 || now < hello_due_) return;
  endpoint_.request_team_state();
  last_hello_asked_ = now;
  hello_due_ = -1.0;
  if (hello_for_unheard_) {
    ++counters_.unheard_hellos;
    spdlog::info("t={:.2f} asking the team for its state: a matched teammate was never heard", now);
  } else {
    ++counters_.silence_hellos;
    spdlog::info("t={:.2f} asking the team for its state after a radio silence", now);
  }
  hello_for_unheard_ = false;
}

std::string PacketPath::unheard_teammates() const {
  std::string unheard;
  for (int r = 1; r <= config_.team_size; ++r) {
    if (r == config_.robot || counters_.heard_from.count(r) != 0) continue;
    unheard += (unheard.empty() ? "" : ", ") + std::to_string(r);
  }
  return unheard;
}

void PacketPath::track_discovery(double now) {
  const int expected = config_.team_size - 1;
  const int matched = channel_.matched_peers();
  matched_unknown_ = matched < 0;
  if (matched < 0 || matched < expected) {
    all_matched_since_ = -1.0;  // unknown, or someone is missing
  } else if (all_matched_since_ < 0) {
    all_matched_since_ = now;
  }
}

void PacketPath::check_unheard_teammates(double now) {
  // Unknown matches, or someone is missing (nobody to ask: a robot that is not there cannot
  // answer), or a team of one.
  if (all_matched_since_ < 0 || config_.team_size < 2) return;
  // After the settle time every teammate may still be holding its first event for its own.
  if (now - all_matched_since_ < config_.discovery_settle_s + kUnheardTeammateSeconds ||
      hello_due_ >= 0 || now - last_hello_asked_ < kSilenceHelloInterval ||
      counters_.unheard_hellos >= static_cast<std::uint64_t>(kMaxUnheardHellos) ||
      !endpoint_.exchanges_hellos()) {
    return;
  }
  const std::string unheard = unheard_teammates();
  if (unheard.empty()) return;
  hello_due_ = now + kSilenceHelloStagger * (config_.robot - 1);
  hello_for_unheard_ = true;
  spdlog::info("t={:.2f} all {} teammates matched for {:.1f} s, never heard from robot(s) {}", now,
               config_.team_size - 1, now - all_matched_since_, unheard);
}

void PacketPath::send(const TeamEvent& event, double now) {
  if (first_tick_ < 0) first_tick_ = now;
  if (!team_matched_) {
    // Unknown matches (the backend cannot tell): nothing to wait for.
    team_matched_ =
        matched_unknown_ ||
        (all_matched_since_ >= 0 && now - all_matched_since_ >= config_.discovery_settle_s) ||
        now - first_tick_ >= kDiscoveryGraceSeconds;
    if (!team_matched_) {
      ++counters_.sends_held_for_discovery;
      endpoint_.on_event_sent(event, false, now);  // the agent keeps the reasons and retries
      return;
    }
  }
  std::vector<std::uint8_t> payload;
  try {
    payload = encode_event(event, config_.max_payload);
  } catch (const CodecError& e) {
    ++counters_.encode_errors;
    spdlog::warn("event not sent, the codec refused it: {}", e.what());
    endpoint_.on_event_sent(event, false, now);
    return;
  }
  // What the teammates will decode: the agent models itself from this, not from `event`.
  DecodeResult as_sent = decode_event(payload);
  if (!as_sent) {  // encode_event guarantees the round trip: a codec bug, not bad input
    ++counters_.encode_errors;
    spdlog::error("event not sent, its own payload does not decode: {}", to_string(as_sent.status));
    endpoint_.on_event_sent(event, false, now);
    return;
  }
  const TransportStatus s = channel_.publish(payload);
  if (s == TransportStatus::ok) {
    ++counters_.events_published;
    spdlog::debug("t={:.3f} sent an event stamped {:.2f}, reasons {:#06x}, role {}, {} relays", now,
                  as_sent.event.stamp, as_sent.event.reasons, as_sent.event.role,
                  as_sent.event.relays.size());
  } else {
    ++counters_.publish_refused[to_string(s)];
    spdlog::debug("event not sent: {}", to_string(s));
  }
  endpoint_.on_event_sent(as_sent.event, s == TransportStatus::ok, now);
}

}  // namespace tacit
