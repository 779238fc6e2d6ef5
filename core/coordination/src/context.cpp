#include "tacit/core/context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tacit {

std::string_view to_string(Context context) {
  switch (context) {
    case Context::attack:
      return "attack";
    case Context::defend:
      return "defend";
    case Context::ball_lost:
      return "ball_lost";
  }
  return "invalid";
}

const ContextProfile& ContextProfiles::of(Context context) const {
  switch (context) {
    case Context::defend:
      return defend;
    case Context::ball_lost:
      return ball_lost;
    case Context::attack:
      break;
  }
  return attack;
}

void validate(const ContextParams& p) {
  if (!std::isfinite(p.min_ball_confidence) || !std::isfinite(p.defend_x) ||
      !std::isfinite(p.contest_x) || !std::isfinite(p.possession_margin) ||
      !std::isfinite(p.min_obstacle_confidence)) {
    throw std::invalid_argument("ContextParams: every threshold must be finite");
  }
  if (p.possession_margin < 0.0) {
    throw std::invalid_argument("ContextParams: possession_margin must be >= 0");
  }
  if (p.min_ball_confidence < 0.0 || p.min_obstacle_confidence < 0.0) {
    throw std::invalid_argument("ContextParams: confidence thresholds must be >= 0");
  }
}

void validate(const ContextProfile& profile) {
  std::array<int, kRoleCount> seen{};
  for (Role r : profile.field_priority) {
    const int id = static_cast<int>(r);
    if (id <= 0 || id >= static_cast<int>(kRoleCount)) {
      throw std::invalid_argument(
          "ContextProfile: field_priority may only hold the six field roles (not the goalie)");
    }
    if (seen[static_cast<std::size_t>(id)]++) {
      throw std::invalid_argument("ContextProfile: role '" + std::string(to_string(r)) +
                                  "' appears twice in field_priority");
    }
  }
  const UtilityWeights& w = profile.weights;
  for (double x : {w.distance, w.heading, w.persistence}) {
    if (!std::isfinite(x) || x < 0.0) {
      throw std::invalid_argument("ContextProfile: weights must be finite and >= 0");
    }
  }
}

Context select_context(const DistributedWorldModel& dwm, const ContextParams& p) {
  const BallBelief& ball = dwm.ball;
  if (!ball.valid || !(ball.confidence >= p.min_ball_confidence) || !is_finite(ball.position)) {
    return Context::ball_lost;
  }
  if (ball.position.x < p.defend_x) return Context::defend;

  constexpr double kInf = std::numeric_limits<double>::infinity();
  double ours = kInf;
  for (const AgentState& a : dwm.team) {
    if (!a.active || a.fallen || a.penalized || !is_finite(a.pose.position)) continue;
    ours = std::min(ours, distance(a.pose.position, ball.position));
  }
  double theirs = kInf;
  for (const ObstacleBelief& o : dwm.obstacles) {
    if (o.kind == ObstacleKind::teammate || !(o.confidence >= p.min_obstacle_confidence) ||
        !is_finite(o.position)) {
      continue;
    }
    theirs = std::min(theirs, distance(o.position, ball.position));
  }
  const bool we_are_nearer = ours <= theirs + p.possession_margin;
  if (!we_are_nearer && ball.position.x < p.contest_x) return Context::defend;
  return Context::attack;
}

}  // namespace tacit
