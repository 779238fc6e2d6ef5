#pragma once
// The packet path of one robot: everything between its TeamAgent and its team Channel. tacitd
// (DaemonCore) and the simulator (run_match) run this same code, so the experiment measures the
// packet path that runs on robots.
//
// receive(now), once per tick before the agent's tick:
//   every packet the channel delivered, in arrival order, is checked in this order and each
//   reject counted by cause (PacketPathCounters::rejects, status topic "packet.<cause>"):
//     other_team         the packet's team is not ours;
//     unexpected_sender  the packet's sender is not a teammate (1..team_size, not us);
//     <decode status>    the codec refused the payload (truncated, bad_version, ...);
//     sender_mismatch    the payload's sender byte is not the packet's sender;
//     stamp_window       the event's stamp is implausible for our match clock: more than
//                        max_lead_s ahead of now, or more than max_lag_s behind it;
//     duplicate          the per-sender sequence filter saw it (network duplicate or replay;
//                        the table holds team_size senders, so it cannot fill). The filter and
//                        the receive-loss estimate see only packets that passed the checks
//                        above: garbage carrying a teammate's id moves neither;
//   a valid event counts for the budget (the optional ledger: the team's packets as this robot
//   knows them — valid packets of its own robots only, after the MAC when there is a key, each
//   once: an event not newer than the sender's newest counted one, a replay, is not), its
//   relays of records whose stamp is more than max_lead_s ahead, or whose origin is not a
//   robot of the team, are removed (relay_rejects), and the endpoint gets it (on_event);
//   then the hellos: after a radio silence, or when a matched teammate was never heard, the
//   endpoint is asked to request the team's state (one robot asks, everybody answers).
// send(event, now), once per tick after the agent's tick, for AgentOutput::event_to_send:
//   discovery hold (until every teammate is matched, or a grace time); encode at max_payload;
//   decode of the own payload (what the teammates will decode: the agent builds its model of
//   itself from that); publish; endpoint.on_event_sent(as sent, accepted, now).
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tacit/core/codec.hpp"
#include "tacit/core/team_agent.hpp"
#include "tacit/netem/budget_ledger.hpp"
#include "tacit/transport/channel.hpp"
#include "tacit/transport/sequence_window.hpp"

namespace tacit {

/// How long a starting robot keeps its events back while discovery has not matched every
/// teammate yet (its first event, the hello, would reach nobody): until matched_peers() >=
/// team_size − 1 (for the settle time, see PacketPathConfig::discovery_settle_s) or this many
/// seconds after the first tick, whichever comes first.
inline constexpr double kDiscoveryGraceSeconds = 3.0;

/// DDS discovery is not symmetric: our matches say that we can hear each teammate and that its
/// reader is known to our writer, not that its reader has matched our writer yet. Across vendors
/// that came about a second later (Fast DDS matched all within 70 ms, a Cyclone robot matched its
/// writer only after ~1 s), and what was sent meanwhile was lost. tacitd holds its first events
/// until every teammate has been matched this long; the inproc bus matches both ways at once (0).
inline constexpr double kDiscoverySettleSeconds = 1.5;

/// Radio silence: no teammate event for max(kSilenceMinSeconds, kSilenceIntervals × the team's
/// mean interval between packets, match_duration / team_budget) — 8 s at the SPL rate — means the
/// radio was probably out (a blackout, a stopped process). On the next event heard the robot asks
/// the team for its state, at most once per kSilenceHelloInterval; robot r waits 0.3·(r−1) s
/// first and does not ask if someone else's hello arrives meanwhile (one hello is answered by
/// everyone: one round, not N).
inline constexpr double kSilenceMinSeconds = 3.0;
inline constexpr double kSilenceIntervals = 8.0;
inline constexpr double kSilenceHelloInterval = 30.0;
inline constexpr double kSilenceHelloStagger = 0.3;

/// A teammate's writer can match our reader (it counts us, passes its discovery hold and sends)
/// before our reader has matched its writer, and what it sends meanwhile never reaches us. An
/// event-based teammate may then stay silent for long. So: once every teammate has been matched
/// for the discovery settle time plus this long, a teammate never heard from makes the robot ask
/// the team for its state (the same hello, stagger and suppression as after a radio silence), at
/// most kMaxUnheardHellos times per run and at most once per kSilenceHelloInterval.
inline constexpr double kUnheardTeammateSeconds = 2.0;
inline constexpr int kMaxUnheardHellos = 3;

/// What the packet path hands events to: a TeamAgent (AgentEndpoint) or a test double.
class PacketEndpoint {
 public:
  virtual ~PacketEndpoint() = default;
  /// A teammate's event that passed every check.
  virtual void on_event(const TeamEvent& event) = 0;
  /// What happened to the event of send(): `as_sent` is what the teammates decode.
  virtual void on_event_sent(const TeamEvent& as_sent, bool accepted, double now) = 0;
  /// The robot may have missed events: its next event asks the team for its state.
  virtual void request_team_state() = 0;
  /// Whether request_team_state() has an effect (event-based modes).
  virtual bool exchanges_hellos() const = 0;
  /// The path's estimate of the fraction of teammates' packets this robot lost lately
  /// (PacketPath::receive_loss), after every receive(). Default: ignored.
  virtual void on_receive_loss(double loss) { (void)loss; }
};

/// The endpoint of a TeamAgent (not owned; must outlive the endpoint).
class AgentEndpoint final : public PacketEndpoint {
 public:
  explicit AgentEndpoint(TeamAgent& agent) : agent_(agent) {}
  void on_event(const TeamEvent& event) override { agent_.on_event(event); }
  void on_event_sent(const TeamEvent& as_sent, bool accepted, double now) override {
    agent_.on_event_sent(as_sent, accepted, now);
  }
  void request_team_state() override { agent_.request_team_state(); }
  bool exchanges_hellos() const override { return agent_.exchanges_hellos(); }
  void on_receive_loss(double loss) override { agent_.set_receive_loss(loss); }

 private:
  TeamAgent& agent_;
};

struct PacketPathConfig {
  std::uint16_t team = 0;  ///< own team number: packets of other teams are ignored
  RobotId robot = 1;       ///< own player number, 1..team_size
  int team_size = 7;       ///< teammates are 1..team_size (at most 31: the codec's ids)
  /// Largest encoded event the channel takes (128; 112 when authenticated).
  std::size_t max_payload = kEventMaxBytes;
  /// s of no teammate event that count as a radio silence (see kSilenceIntervals).
  double silence_s = 8.0;
  /// s every teammate must have been matched before the first send (kDiscoverySettleSeconds).
  double discovery_settle_s = 0.0;
  double max_lead_s = 2.0;  ///< an event or relay stamped further ahead of now is rejected
  double max_lag_s = 30.0;  ///< a (direct) event stamped further behind now is rejected
  /// In [0, 1]: receive_loss()'s prior, what it reports before it has measured the channel
  /// (AgentParams::assumed_loss).
  double assumed_loss = 0.0;
  /// The settings for `agent` (team, robot, team size, the silence time from its budget).
  static PacketPathConfig for_agent(const AgentConfig& agent, std::size_t max_payload);
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Counters of one packet path. Monotonic.
struct PacketPathCounters {
  std::uint64_t packets_taken = 0;   ///< everything the channel delivered
  std::uint64_t events_decoded = 0;  ///< passed every check, handed to the endpoint
  std::uint64_t budget_heard = 0;    ///< of which counted for the budget (with a ledger)
  std::map<std::string, std::uint64_t> rejects;  ///< by cause (file comment)
  std::uint64_t relay_rejects = 0;               ///< relays removed from accepted events
  std::uint64_t sender_restarts = 0;             ///< a sender's sequence started again (accepted)
  std::uint64_t encode_errors = 0;               ///< the codec refused an own event (not sent)
  std::uint64_t events_published = 0;
  std::map<std::string, std::uint64_t> publish_refused;  ///< by to_string(TransportStatus)
  std::uint64_t sends_held_for_discovery = 0;  ///< events kept back until the team was matched
  std::uint64_t silence_hellos = 0;            ///< team-state requests after a radio silence
  std::uint64_t unheard_hellos = 0;  ///< team-state requests for a matched, never-heard teammate
  std::set<int> heard_from;          ///< robot ids of accepted events
  std::map<int, double> last_heard;  ///< robot id → match time of its last accepted event
};

class PacketPath {
 public:
  /// `channel` and `endpoint` are not owned and must outlive the path. `heard_ledger`, if given,
  /// counts every accepted teammate event (the daemon's view of the team budget: its shaper
  /// counts the own sends in the same ledger); the simulator's shared GameController ledger
  /// counts sends only and is not given here. Throws std::invalid_argument on a bad config.
  PacketPath(const PacketPathConfig& config, Channel& channel, PacketEndpoint& endpoint,
             TeamBudgetLedger* heard_ledger = nullptr);

  /// Takes and checks what the channel delivered, hands the events to the endpoint, then does
  /// the discovery and hello bookkeeping for `now` (match s, non-decreasing).
  void receive(double now);
  /// Sends `event` (discovery hold, encode, publish) and tells the endpoint the outcome.
  void send(const TeamEvent& event, double now);

  /// See PacketPathConfig::discovery_settle_s (negative counts as 0).
  void set_discovery_settle(double seconds) {
    config_.discovery_settle_s = seconds > 0.0 ? seconds : 0.0;
  }

  const PacketPathCounters& counters() const { return counters_; }
  const PacketPathConfig& config() const { return config_; }
  /// The teammates (robot numbers, comma-separated) never heard from; empty if none.
  std::string unheard_teammates() const;
  /// The fraction of the teammates' packets this robot lost lately: the gaps in each sender's
  /// sequence numbers, exponentially forgotten with kLossMemory per packet expected (about the
  /// last 35 packets), starting from PacketPathConfig::assumed_loss as if a whole memory of
  /// packets had been expected at that loss (its weight halves in about 23 packets). A sender's
  /// restart is not counted as a loss, nor a jump of more than SequenceWindow::kSize numbers (a
  /// renumbering, e.g. a forger without a key).
  double receive_loss() const { return lost_ / expected_; }
  static constexpr double kLossMemory = 0.97;

 private:
  /// One packet's checks (file comment); true if it reached the endpoint.
  bool accept(ReceivedPacket& packet, double now);
  void reject(const std::string& cause);
  /// The hello bookkeeping of an accepted event.
  void note_heard(const TeamEvent& event, double now);
  /// The loss estimate's bookkeeping of an accepted packet.
  void note_sequence(const TeamPacket& packet, SequenceDecision decision);
  /// Updates all_matched_since_ from the channel's matched_peers().
  void track_discovery(double now);
  /// Schedules a hello when a matched teammate has never been heard (kUnheardTeammateSeconds).
  void check_unheard_teammates(double now);
  void ask_if_due(double now);

  PacketPathConfig config_;
  Channel& channel_;
  PacketEndpoint& endpoint_;
  TeamBudgetLedger* heard_ledger_;
  SequenceFilter duplicates_;
  PacketPathCounters counters_;
  std::vector<ReceivedPacket> inbox_;
  std::vector<std::uint32_t> next_sequence_;  ///< per robot: the sequence expected next, 0 unknown
  std::vector<double> last_counted_;  ///< per robot: stamp of the newest event counted for budget
  double lost_ = 0.0;                 ///< packets lost, forgotten geometrically (receive_loss)
  double expected_ = 0.0;             ///< packets expected, forgotten geometrically
  double first_tick_ = -1.0;
  double last_event_heard_ = -1.0;
  double last_hello_asked_ = -1e9;   ///< when this robot last asked (silence or unheard)
  double hello_due_ = -1.0;          ///< when to ask the team for its state, or < 0
  bool hello_for_unheard_ = false;   ///< the hello due is for a never-heard teammate
  double all_matched_since_ = -1.0;  ///< since when matched_peers() >= team_size − 1, or < 0
  bool matched_unknown_ = false;     ///< matched_peers() < 0: the backend cannot tell
  bool team_matched_ = false;
};

}  // namespace tacit
