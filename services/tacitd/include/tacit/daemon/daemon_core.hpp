#pragma once
// One tick of the per-robot daemon, without any process concern (no signals, no sleeping, no
// sd_notify): the packet path receives (team filter, sequence filter, decode, stamp window →
// TeamAgent::on_event), perception → TeamAgent::tick → role output, then the packet path sends
// the event the agent wants to send (encode → channel → on_event_sent). The executable (run.cpp)
// drives it on a monotonic clock; tests drive it with an inproc bus and a manual clock.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "tacit/core/team_agent.hpp"
#include "tacit/daemon/budget_view.hpp"
#include "tacit/daemon/game_controller_input.hpp"
#include "tacit/daemon/io.hpp"
#include "tacit/netem/budget_ledger.hpp"
#include "tacit/packet_path/packet_path.hpp"
#include "tacit/transport/channel.hpp"

namespace tacit {

class DaemonCore {
 public:
  /// `channel`, `budget`, `source` and `sink` are not owned and must outlive the core. The team
  /// number is agent_config.team (packets of other teams are ignored). `heard_ledger`: where the
  /// packet path counts valid teammate packets for the budget view (ShapedLink::ledger()), or
  /// null. Throws std::invalid_argument if the agent config is invalid.
  /// `max_payload`: the largest encoded event the channel takes (128; 112 when authenticated).
  DaemonCore(const AgentConfig& agent_config, std::uint64_t seed, Channel& channel,
             const BudgetView& budget, PerceptionSource& source, OutputSink& sink,
             std::size_t max_payload = kEventMaxBytes, TeamBudgetLedger* heard_ledger = nullptr);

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
  std::uint64_t own_sends_in_match() const {
    return resumed_sends_ + path_.counters().events_published;
  }

  /// Hold the first events until every teammate has been matched for `seconds` (tacitd:
  /// kDiscoverySettleSeconds; the default 0 fits the inproc bus, which matches both ways at
  /// once; the discovery grace still ends the hold). Negative counts as 0.
  void set_discovery_settle(double seconds) { path_.set_discovery_settle(seconds); }

  /// The GameController's view for the following steps (std::nullopt: none, or lost). While
  /// set, our player's penalty counts as penalised whatever perception says, and the team's
  /// messageBudget bounds the agent's sends (TeamAgent::set_reported_budget).
  void set_game_controller(const std::optional<GameControllerView>& view);

  /// Status for sd_notify / the status sink.
  DaemonStatus status(double now) const;

  std::uint64_t ticks() const { return ticks_; }
  const PacketPathCounters& counters() const { return path_.counters(); }
  const PacketPath& path() const { return path_; }
  const TeamAgent& agent() const { return agent_; }
  RoleId role() const { return role_; }

 private:
  TeamAgent agent_;
  AgentEndpoint endpoint_;
  PacketPath path_;
  Channel& channel_;
  const BudgetView& budget_;
  PerceptionSource& source_;
  OutputSink& sink_;
  std::uint64_t ticks_ = 0;
  RoleId role_ = kNoRole;
  bool fallen_ = false;     ///< as the last perception frame reported
  bool penalized_ = false;  ///< as the last perception frame reported
  std::uint64_t resumed_sends_ = 0;
  std::optional<GameControllerView> gc_;
  Vec2 target_;
  std::vector<std::pair<RobotId, RoleId>> team_roles_;
};

}  // namespace tacit
