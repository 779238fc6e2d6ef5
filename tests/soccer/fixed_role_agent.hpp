#pragma once
// A trivial MatchAgent for tests of the match runner: a fixed role per robot, dead reckoning
// from the initial pose with odometry (reset by external poses), the last ball it saw, and an
// event every `send_every` ticks, sent and received through its own packet path (the code every
// robot of the simulator and every tacitd runs). All agents compute the same assignment
// (role_of).
#include <functional>
#include <memory>

#include "tacit/packet_path/packet_path.hpp"
#include "tacit/soccer/match.hpp"

namespace tacit::soccer::test {

class FixedRoleAgent final : public MatchAgent, private PacketEndpoint {
 public:
  FixedRoleAgent(const AgentConfig& config, Channel& channel,
                 std::function<RoleId(RobotId)> role_of, int send_every)
      : config_(config),
        role_of_(std::move(role_of)),
        send_every_(send_every),
        path_(PacketPathConfig::for_agent(config, kEventMaxBytes), channel, *this) {
    belief_.pose = config.initial_pose;
  }

  void receive(double now) override { path_.receive(now); }

  const AgentOutput& tick(double now, const PerceptionFrame& frame, GameState,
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
    output_.role = role_of_(config_.robot);
    output_.target = {-1.0, 0.5 * config_.robot - 2.0};
    output_.team_roles.clear();
    for (RobotId r = 1; r <= config_.team_size; ++r)
      output_.team_roles.emplace_back(r, role_of_(r));
    output_.event_to_send.reset();
    if (send_every_ > 0 && ticks_ % send_every_ == 0) {
      TeamEvent e;
      e.sender = config_.robot;
      e.stamp = now;
      e.pose = p;
      e.role = output_.role;
      output_.event_to_send = e;
    }
    ++ticks_;
    return output_;
  }

  void send(double now) override {
    if (output_.event_to_send) path_.send(*output_.event_to_send, now);
  }

  AgentBelief belief() const override { return belief_; }
  const PacketPathCounters* packet_counters() const override { return &path_.counters(); }

  int received = 0;
  int accepted = 0;
  int refused = 0;
  RobotId last_sender = 0;
  int packets_used_seen = 0;

 private:
  // PacketEndpoint
  void on_event(const TeamEvent& event) override {
    ++received;
    last_sender = event.sender;
  }
  void on_event_sent(const TeamEvent&, bool ok, double) override {
    if (ok) {
      ++accepted;
    } else {
      ++refused;
    }
  }
  void request_team_state() override {}
  bool exchanges_hellos() const override { return false; }

  AgentConfig config_;
  std::function<RoleId(RobotId)> role_of_;
  int send_every_;
  long ticks_ = 0;
  AgentBelief belief_;
  AgentOutput output_;
  PacketPath path_;
};

/// Factory of FixedRoleAgents.
inline AgentFactory fixed_role_factory(std::function<RoleId(RobotId)> role_of, int send_every) {
  return [role_of, send_every](const AgentConfig& config, std::uint64_t, Channel& channel) {
    return std::unique_ptr<MatchAgent>(new FixedRoleAgent(config, channel, role_of, send_every));
  };
}

/// Roles goalie, striker, defender1, ... by robot number (distinct for 7 robots).
inline RoleId distinct_role(RobotId r) {
  return static_cast<RoleId>(r - 1);
}

}  // namespace tacit::soccer::test
