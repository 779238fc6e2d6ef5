#pragma once
// One tick of the per-robot daemon, without any process concern (no signals, no sleeping, no
// sd_notify): received team packets → decode → TeamAgent::on_event; perception → tick → role
// output; event to send → encode → shaped channel → on_event_sent. The executable (main.cpp)
// drives it on a monotonic clock; tests drive it with an inproc bus and a manual clock.
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tacit/core/codec.hpp"
#include "tacit/core/team_agent.hpp"
#include "tacit/daemon/budget_view.hpp"
#include "tacit/daemon/io.hpp"
#include "tacit/transport/channel.hpp"
#include "tacit/transport/sequence_window.hpp"

namespace tacit {

/// Cumulative counters of the daemon (the agent keeps its own, see TeamAgent::counters()).
struct DaemonCounters {
  std::uint64_t ticks = 0;
  std::uint64_t packets_taken = 0;
  std::uint64_t packets_other_team = 0;  ///< packets of another team on the topic: ignored
  std::uint64_t events_decoded = 0;      ///< handed to TeamAgent::on_event
  std::map<std::string, std::uint64_t> decode_rejects;   ///< by to_string(DecodeStatus)
  std::uint64_t encode_errors = 0;                       ///< encode_event threw (event not sent)
  std::uint64_t events_published = 0;                    ///< publish returned ok
  std::map<std::string, std::uint64_t> publish_refused;  ///< by to_string(TransportStatus)
  std::set<int> heard_from;                              ///< robot ids of decoded events
  std::map<int, double> last_heard;            ///< robot id → match time of its last event
  std::uint64_t sends_held_for_discovery = 0;  ///< events kept back until the team was matched
  std::uint64_t silence_hellos = 0;            ///< team-state requests after a radio silence
  std::uint64_t unheard_hellos = 0;     ///< team-state requests for a matched, never-heard teammate
  std::uint64_t packets_duplicate = 0;  ///< rejected by the sequence window (duplicate/replay)
  std::uint64_t sender_restarts = 0;    ///< a sender's sequence started again (accepted)
};

/// How long a starting daemon keeps its events back while DDS discovery has not matched every
/// teammate yet (its first event, the hello, would reach nobody): until matched_peers() >=
/// team_size − 1 or this many seconds after the first tick, whichever comes first.
inline constexpr double kDiscoveryGraceSeconds = 3.0;

/// ... and, in the daemon executable (DaemonCore::set_discovery_settle), until every teammate has
/// been matched for this long: our matches say that we can hear each teammate and that its
/// reader is known to our writer, not that its reader has matched our writer yet. Across vendors
/// that came about a second later (Fast DDS matched all within 70 ms, a Cyclone robot matched
/// its writer only after ~1 s), and what was sent meanwhile was lost. DaemonCore's default is 0
/// (the inproc bus of the tests matches both ways at once).
inline constexpr double kDiscoverySettleSeconds = 1.5;

/// Radio silence: no teammate event for max(kSilenceMinSeconds, kSilenceIntervals × the team's
/// mean interval between packets, match_duration / team_budget) — 8 s at the SPL rate — means the
/// radio was probably out (a blackout, a stopped process). On the next event heard the daemon
/// asks the team for its state (TeamAgent::request_team_state), at most once per
/// kSilenceHelloInterval; robot r waits 0.3·(r−1) s first and does not ask if someone else's
/// hello arrives meanwhile (one hello is answered by everyone: one round, not N).
inline constexpr double kSilenceMinSeconds = 3.0;
inline constexpr double kSilenceIntervals = 8.0;
inline constexpr double kSilenceHelloInterval = 30.0;
inline constexpr double kSilenceHelloStagger = 0.3;

/// Discovery is not symmetric: a teammate's writer can match our reader (it counts us, passes
/// its discovery hold and sends) before our reader has matched its writer, and what it sends
/// meanwhile never reaches us — across vendors that lasts up to about a second. An event-based
/// teammate may then stay silent for the rest of the match (nothing new to say), and we plan
/// with a team that lacks it. So: once every teammate has been matched for the discovery settle
/// time plus this long (each may hold its first event for the settle time too), a teammate
/// never heard from makes the daemon ask the team for its state (the same hello, stagger and
/// suppression as after a radio silence), at most kMaxUnheardHellos times per run and at most
/// once per kSilenceHelloInterval.
inline constexpr double kUnheardTeammateSeconds = 2.0;
inline constexpr int kMaxUnheardHellos = 3;

class DaemonCore {
 public:
  /// `channel`, `budget`, `source` and `sink` are not owned and must outlive the core. `team` is
  /// the own team number (packets of other teams are ignored). Throws std::invalid_argument if the
  /// agent config is invalid.
  /// `max_payload`: the largest encoded event the channel takes (128; 112 when authenticated).
  DaemonCore(const AgentConfig& agent_config, std::uint64_t seed, Channel& channel,
             const BudgetView& budget, PerceptionSource& source, OutputSink& sink,
             std::size_t max_payload = kEventMaxBytes);

  /// One tick at match time `now` (s, non-decreasing) in `game_state`. The team's packet count
  /// given to the agent is the larger of the budget view's and `reported_team_packets` (the
  /// GameController's, when the perception input relays it). Never throws for bad network input
  /// (it is counted); returns the agent's output.
  AgentOutput step(double now, GameState game_state = GameState::playing,
                   std::optional<int> reported_team_packets = std::nullopt);

  /// A restarted daemon resumes the count of team packets it sent earlier in this match.
  void resume_own_sends(int sent) {
    agent_.resume_own_sends(sent);
    resumed_sends_ = static_cast<std::uint64_t>(std::max(0, sent));
  }
  /// Team packets this robot sent in the match: resumed + published by this process.
  std::uint64_t own_sends_in_match() const { return resumed_sends_ + counters_.events_published; }

  /// Hold the first events until every teammate has been matched for `seconds` (see
  /// kDiscoverySettleSeconds; the discovery grace still ends the hold). Negative counts as 0.
  void set_discovery_settle(double seconds) { discovery_settle_ = std::max(0.0, seconds); }

  /// Status for sd_notify / the status sink.
  DaemonStatus status(double now) const;

  const DaemonCounters& counters() const { return counters_; }
  const TeamAgent& agent() const { return agent_; }
  RoleId role() const { return role_; }

 private:
  void receive();
  void send(const TeamEvent& event, double now);
  /// Schedules a hello when a matched teammate has never been heard (kUnheardTeammateSeconds).
  void check_unheard_teammates(double now);
  /// Updates all_matched_since_ from the channel's matched_peers().
  void track_discovery(double now);
  /// The teammates (robot numbers, comma-separated) never heard from; empty if none.
  std::string unheard_teammates() const;

  TeamAgent agent_;
  Channel& channel_;
  const BudgetView& budget_;
  PerceptionSource& source_;
  OutputSink& sink_;
  std::uint16_t team_;
  DaemonCounters counters_;
  std::vector<ReceivedPacket> inbox_;
  std::size_t max_payload_;
  SequenceFilter duplicates_;  ///< per-sender duplicate / replay window on the sequence
  RoleId role_ = kNoRole;
  bool fallen_ = false;     ///< as the last perception frame reported
  bool penalized_ = false;  ///< as the last perception frame reported
  double last_now_ = 0.0;
  std::uint64_t resumed_sends_ = 0;
  double first_tick_ = -1.0;
  double last_event_heard_ = -1.0;
  double last_hello_asked_ = -1e9;  ///< when this daemon last asked (silence or unheard)
  double silence_seconds_ = kSilenceMinSeconds;
  double hello_due_ = -1.0;          ///< when to ask the team for its state, or < 0
  bool hello_for_unheard_ = false;   ///< the hello due is for a never-heard teammate
  double all_matched_since_ = -1.0;  ///< since when matched_peers() >= team_size − 1, or < 0
  double discovery_settle_ = 0.0;    ///< s, see set_discovery_settle
  bool matched_unknown_ = false;     ///< matched_peers() < 0: the backend cannot tell
  bool team_matched_ = false;
  Vec2 target_;
  std::vector<std::pair<RobotId, RoleId>> team_roles_;
};

}  // namespace tacit
