#include "tacit/soccer/shot_outcomes.hpp"

#include <limits>

namespace tacit::soccer {

void ShotTracker::after_step(const SoccerWorld& world, std::span<const RoleId> own_roles) {
  const std::span<const RobotBody> opponents = world.robots(Side::opponent);
  if (shots_seen_.size() != opponents.size()) shots_seen_.assign(opponents.size(), 0);
  for (const WorldEvent& e : world.events()) {
    if (e.kind == WorldEventKind::goal && e.side == Side::opponent && pending_) {
      ++counts_.goal;
      pending_ = false;
    } else if (e.kind == WorldEventKind::ball_out && pending_) {
      ++counts_.out;
      pending_ = false;
    } else if (e.kind == WorldEventKind::kick && e.side == Side::opponent) {
      if (pending_) {
        ++counts_.played_by_opponent;
        pending_ = false;
      }
      const auto i = static_cast<std::size_t>(e.number - 1);
      if (i < opponents.size() && opponents[i].shots > shots_seen_[i]) {
        pending_ = true;
        ++counts_.shots;
      }
    }
  }
  for (std::size_t i = 0; i < opponents.size(); ++i) shots_seen_[i] = opponents[i].shots;
  if (!pending_) return;
  const BallState& ball = world.ball();
  if (ball.last_touch == Side::own) {
    const std::span<const RobotBody> own = world.robots(Side::own);
    double nearest = std::numeric_limits<double>::infinity();
    std::size_t who = own.size();
    for (std::size_t i = 0; i < own.size(); ++i) {
      if (!own[i].on_field()) continue;
      const double d = distance(own[i].pose.position, ball.position);
      if (d < nearest) nearest = d, who = i;
    }
    const std::optional<Role> role =
        who < own_roles.size() ? role_from_id(own_roles[who]) : std::nullopt;
    ++counts_.stopped_by[role ? static_cast<std::size_t>(*role) : kRoleCount];
    pending_ = false;
  } else if (world.game_state() != GameState::playing) {
    ++counts_.interrupted;
    pending_ = false;
  } else if (ball.velocity.norm() < kDeadBallSpeed) {
    ++counts_.rolled_dead;
    pending_ = false;
  }
}

ShotOutcomes ShotTracker::outcomes() const {
  ShotOutcomes o = counts_;
  o.pending = pending_ ? 1 : 0;
  return o;
}

}  // namespace tacit::soccer
