#pragma once
// A trivial MatchAgent for tests of the match runner: a fixed role per robot, dead reckoning
// from the initial pose with odometry (reset by external poses), the last ball it saw, and an
// event every `send_every` ticks. All agents compute the same assignment (role_of).
#include <functional>
#include <memory>

#include "tacit/soccer/match.hpp"

namespace tacit::soccer::test {

class FixedRoleAgent final : public MatchAgent {
 public:
  FixedRoleAgent(const AgentSetup& setup, std::function<RoleId(RobotId)> role_of, int send_every)
      : setup_(setup), role_of_(std::move(role_of)), send_every_(send_every) {
    belief_.pose = setup.initial_pose;
  }

  void on_event(const TeamEvent& event, double) override {
    ++received;
    last_sender = event.sender;
  }

  const AgentDecision& tick(double now, const PerceptionFrame& frame, GameState,
                            int team_packets_used) override {
    packets_used_seen = team_packets_used;
    Pose2& p = belief_.pose;
    p.position += Vec2{frame.odometry.dx, frame.odometry.dy}.rotated(p.heading);
    p.heading = normalize_angle(p.heading + frame.odometry.dtheta);
    if (frame.external_pose) p = frame.external_pose->pose;
    if (!frame.balls.empty()) {
      belief_.ball_valid = true;
      belief_.ball = p.to_field(frame.balls.front().relative);
    }
    decision_.role = role_of_(setup_.robot);
    decision_.target = {-1.0, 0.5 * setup_.robot - 2.0};
    decision_.team_roles.clear();
    for (RobotId r = 1; r <= setup_.team_size; ++r)
      decision_.team_roles.emplace_back(r, role_of_(r));
    decision_.event_to_send.reset();
    if (send_every_ > 0 && ticks_ % send_every_ == 0) {
      TeamEvent e;
      e.sender = setup_.robot;
      e.stamp = now;
      e.pose = p;
      e.role = decision_.role;
      decision_.event_to_send = e;
    }
    ++ticks_;
    return decision_;
  }

  void on_event_sent(const TeamEvent&, bool ok, double) override {
    if (ok) {
      ++accepted;
    } else {
      ++refused;
    }
  }

  AgentBelief belief() const override { return belief_; }

  int received = 0;
  int accepted = 0;
  int refused = 0;
  RobotId last_sender = 0;
  int packets_used_seen = 0;

 private:
  AgentSetup setup_;
  std::function<RoleId(RobotId)> role_of_;
  int send_every_;
  long ticks_ = 0;
  AgentBelief belief_;
  AgentDecision decision_;
};

/// Factory of FixedRoleAgents; `made` (if given) collects raw pointers for inspection (valid
/// while the match runs, i.e. inside an observer).
inline AgentFactory fixed_role_factory(std::function<RoleId(RobotId)> role_of, int send_every) {
  return [role_of, send_every](const AgentSetup& setup, std::uint64_t) {
    return std::unique_ptr<MatchAgent>(new FixedRoleAgent(setup, role_of, send_every));
  };
}

/// Roles goalie, striker, defender1, ... by robot number (distinct for 7 robots).
inline RoleId distinct_role(RobotId r) {
  return static_cast<RoleId>(r - 1);
}

}  // namespace tacit::soccer::test
