#include "tacit/daemon/daemon_core.hpp"

#include <algorithm>
#include <limits>

namespace tacit {

DaemonCore::DaemonCore(const AgentConfig& agent_config, std::uint64_t seed, Channel& channel,
                       const BudgetView& budget, PerceptionSource& source, OutputSink& sink,
                       std::size_t max_payload, TeamBudgetLedger* heard_ledger)
    : agent_(agent_config, seed),
      endpoint_(agent_),
      path_(PacketPathConfig::for_agent(agent_config, max_payload), channel, endpoint_,
            heard_ledger),
      channel_(channel),
      budget_(budget),
      source_(source),
      sink_(sink) {}

AgentOutput DaemonCore::step(double now, GameState game_state,
                             std::optional<int> reported_team_packets) {
  ++ticks_;
  path_.receive(now);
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
  if (gc_ && gc_->penalized) frame->penalized = true;
  const std::uint64_t used = budget_.used();
  int team_used = static_cast<int>(
      std::min<std::uint64_t>(used, static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
  if (reported_team_packets) team_used = std::max(team_used, *reported_team_packets);
  AgentOutput out = agent_.tick(now, *frame, game_state, team_used);
  role_ = out.role;
  target_ = out.target;
  team_roles_ = out.team_roles;
  sink_.publish_role({now, agent_.config().robot, out.role, out.target, out.team_roles});
  if (out.event_to_send) path_.send(*out.event_to_send, now);
  return out;
}

void DaemonCore::set_game_controller(const std::optional<GameControllerView>& view) {
  gc_ = view;
  if (view)
    agent_.set_reported_budget(view->message_budget);
  else
    agent_.clear_reported_budget();
}

DaemonStatus DaemonCore::status(double now) const {
  const PacketPathCounters& c = path_.counters();
  DaemonStatus s;
  s.match_time = now;
  s.robot = agent_.config().robot;
  s.role = role_;
  const bool penalized = penalized_ || (gc_ && gc_->penalized);
  s.body = penalized ? BodyState::penalized : fallen_ ? BodyState::fallen : BodyState::active;
  s.target = target_;
  s.budget_used = budget_.used();
  s.budget_remaining = budget_.remaining();
  if (const auto left = agent_.budget().reported_remaining()) {
    s.budget_remaining = static_cast<std::uint64_t>(std::max(0, *left));
    s.gc_message_budget = gc_ ? gc_->message_budget : -1;
  }
  s.events_sent = c.events_published;
  s.events_received = c.events_decoded;
  s.events_applied = agent_.counters().events_applied;
  s.matched_peers = channel_.matched_peers();
  for (RobotId j = 1; j <= agent_.config().team_size; ++j) {
    if (j == agent_.config().robot) continue;
    const auto it = c.last_heard.find(j);
    s.teammates.push_back({j, it == c.last_heard.end() ? -1.0 : now - it->second});
  }
  s.team_roles = team_roles_;
  auto add = [&s](const std::string& cause, std::uint64_t n) {
    if (n > 0) s.rejects[cause] += n;
  };
  for (const auto& [cause, n] : c.rejects) add("packet." + cause, n);
  // Samples of the team topic the vendor dropped because they did not deserialize (a writer of a
  // wider type of the same name, or malformed data): they never reach the packet path.
  add("packet.deserialize_failed", channel_.counters().deserialize_failed);
  add("packet.relay", c.relay_rejects);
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
