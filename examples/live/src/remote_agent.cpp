#include "remote_agent.hpp"

#include <algorithm>
#include <cmath>

namespace tacit::live {

TeamBoard::TeamBoard(LocalChannel& channel, int team_size)
    : channel_(channel), robots_(static_cast<std::size_t>(team_size)) {}

void TeamBoard::poll(double steady) {
  roles_.clear();
  statuses_.clear();
  channel_.take(roles_);
  channel_.take(statuses_);
  const int n = team_size();
  for (local::RoleOutput& r : roles_) {
    if (r.robot < 1 || r.robot > n) {
      ++foreign_;
      continue;
    }
    Robot& robot = robots_[r.robot - 1U];
    robot.role = std::move(r);
    robot.role_received = steady;
    ++robot.roles_received;
  }
  for (local::RobotStatus& s : statuses_) {
    if (s.robot < 1 || s.robot > n) {
      ++foreign_;
      continue;
    }
    Robot& robot = robots_[s.robot - 1U];
    // A restarted daemon counts from zero again: keep what its earlier life sent.
    if (robot.status && s.packets_sent < robot.status->packets_sent)
      robot.packets_earlier += robot.status->packets_sent;
    robot.status = std::move(s);
  }
}

bool TeamBoard::alive(int number, double steady, double timeout) const {
  const Robot& r = robot(number);
  return r.role.has_value() && steady - r.role_received < timeout;
}

std::uint64_t TeamBoard::team_packets() const {
  std::uint64_t sum = 0;
  for (const Robot& r : robots_) sum += r.packets_earlier + (r.status ? r.status->packets_sent : 0);
  return sum;
}

local::PerceptionInput to_perception_input(const PerceptionFrame& f, int robot, GameState state,
                                           int team_packets_used) {
  local::PerceptionInput p;
  p.robot = static_cast<std::uint16_t>(robot);
  p.match_time = f.time;
  p.odom_dx = static_cast<float>(f.odometry.dx);
  p.odom_dy = static_cast<float>(f.odometry.dy);
  p.odom_dtheta = static_cast<float>(f.odometry.dtheta);
  for (const BallObservation& b : f.balls) {
    if (p.balls.size() == local::kMaxBalls) break;
    p.balls.push_back({static_cast<float>(b.relative.x), static_cast<float>(b.relative.y)});
  }
  for (const ObstacleObservation& o : f.obstacles) {
    if (p.obstacles.size() == local::kMaxObstacles) break;
    local::ObstacleSeen s;
    s.x = static_cast<float>(o.relative.x);
    s.y = static_cast<float>(o.relative.y);
    s.kind = static_cast<std::uint8_t>(o.kind);
    s.has_facing = o.facing.has_value();
    s.facing = static_cast<float>(o.facing.value_or(0.0));
    p.obstacles.push_back(s);
  }
  for (const LandmarkObservation& l : f.landmarks) {
    if (p.landmarks.size() == local::kMaxLandmarks) break;
    p.landmarks.push_back({static_cast<std::int16_t>(l.id), static_cast<float>(l.range),
                           static_cast<float>(l.bearing)});
  }
  if (f.field_of_view) {
    p.has_field_of_view = true;
    p.fov_centre = static_cast<float>(f.field_of_view->centre);
    p.fov_half_angle = static_cast<float>(f.field_of_view->half_angle);
    p.fov_min_range = static_cast<float>(f.field_of_view->min_range);
    p.fov_max_range = static_cast<float>(f.field_of_view->max_range);
  }
  if (f.external_pose) {
    p.has_external_pose = true;
    p.pose_x = static_cast<float>(f.external_pose->pose.position.x);
    p.pose_y = static_cast<float>(f.external_pose->pose.position.y);
    p.pose_theta = static_cast<float>(f.external_pose->pose.heading);
    p.pose_confidence = static_cast<float>(f.external_pose->confidence);
  }
  p.fallen = f.fallen;
  p.penalized = f.penalized;
  p.game_state = static_cast<std::uint8_t>(state);
  p.team_packets_used = team_packets_used;
  return p;
}

namespace {

LocalModelParams local_params(const AgentConfig& config) {
  LocalModelParams p;
  p.field = config.params.local.field;
  return p;
}

/// The robot body's own belief (its framework's localisation, Ψ of core on the same frames) so
/// the simulated behaviour can walk and kick; the daemon runs its own Ψ for coordination.
class RemoteAgent final : public soccer::MatchAgent {
 public:
  RemoteAgent(const AgentConfig& config, std::uint64_t seed, const LiveLink& link)
      : number_(config.robot),
        link_(link),
        rng_(seed),
        estimator_(config.robot, local_params(config), config.initial_pose, rng_) {}

  const AgentOutput& tick(double now, const PerceptionFrame& frame, GameState state, int) override {
    estimator_.update(frame, rng_);
    const double steady = (*link_.steady)();
    link_.board->poll(steady);
    const int used =
        static_cast<int>(std::min<std::uint64_t>(link_.board->team_packets(), 1u << 30));
    PerceptionFrame stamped = frame;
    stamped.time = now;
    if (link_.perception_out->publish(to_perception_input(stamped, number_, state, used)) !=
        TransportStatus::ok)
      ++publish_failures_;
    decision_ = {};
    decision_.target = estimator_.model().self.pose.position;
    if (link_.board->alive(number_, steady, link_.role_timeout)) {
      const local::RoleOutput& r = *link_.board->robot(number_).role;
      decision_.role = r.role;
      decision_.target = {r.target_x, r.target_y};
      for (const local::TeamMemberRole& m : r.team)
        decision_.team_roles.emplace_back(static_cast<RobotId>(m.robot), m.role);
    }
    return decision_;
  }

  soccer::AgentBelief belief() const override {
    const LocalModel& lm = estimator_.model();
    soccer::AgentBelief b;
    b.pose = lm.self.pose;
    b.ball_valid = lm.ball.valid;
    b.ball = lm.ball.position;
    return b;
  }

 private:
  int number_;
  LiveLink link_;
  Rng rng_;
  LocalModelEstimator estimator_;
  AgentOutput decision_;
  std::uint64_t publish_failures_ = 0;
};

}  // namespace

soccer::AgentFactory remote_agent_factory(const LiveLink& link) {
  // The robot's team channel is unused here: its daemon talks to the team over DDS.
  return [link](const AgentConfig& config, std::uint64_t seed, Channel&) {
    return std::make_unique<RemoteAgent>(config, seed, link);
  };
}

}  // namespace tacit::live
