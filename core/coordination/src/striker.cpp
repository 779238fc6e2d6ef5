#include "tacit/core/striker.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tacit {

void StrikerParams::validate() const {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("StrikerParams.") + what);
  };
  require(std::isfinite(walk_speed) && walk_speed > 0.0, "walk_speed must be finite and > 0");
  require(std::isfinite(turn_speed) && turn_speed > 0.0, "turn_speed must be finite and > 0");
  require(std::isfinite(behind) && behind >= 0.0, "behind must be finite and >= 0");
  require(std::isfinite(stay_bonus) && stay_bonus >= 0.0, "stay_bonus must be finite and >= 0");
  require(std::isfinite(no_ball_penalty) && no_ball_penalty >= 0.0,
          "no_ball_penalty must be finite and >= 0");
  require(std::isfinite(event_margin) && event_margin >= 0.0,
          "event_margin must be finite and >= 0");
}

double time_to_ball(const StrikerCandidate& c, Vec2 opponent_goal, const StrikerParams& p) {
  const Vec2 to_goal = opponent_goal - c.ball;
  const double n = to_goal.norm();
  const Vec2 kick_pose = n > 1e-9 ? c.ball - to_goal * (p.behind / n) : c.ball;
  const Vec2 to_ball = c.ball - c.pose.position;
  const double turn = to_ball.squared_norm() > 1e-12
                          ? std::abs(normalize_angle(to_ball.angle() - c.pose.heading))
                          : 0.0;
  double t = distance(kick_pose, c.pose.position) / p.walk_speed + turn / p.turn_speed;
  if (!c.sees_ball) t += p.no_ball_penalty;
  if (c.holds_striker && c.sees_ball) t -= p.stay_bonus;
  return t - c.bonus;
}

std::optional<RobotId> choose_striker(std::span<const StrikerCandidate> candidates,
                                      Vec2 opponent_goal, const StrikerParams& params) {
  params.validate();
  std::optional<RobotId> best;
  double best_t = 0.0;
  for (const StrikerCandidate& c : candidates) {
    if (!is_finite(c.pose.position) || !std::isfinite(c.pose.heading) || !is_finite(c.ball) ||
        !std::isfinite(c.bonus))
      continue;
    const double t = time_to_ball(c, opponent_goal, params);
    if (!best || t < best_t || (t == best_t && c.robot < *best)) {
      best = c.robot;
      best_t = t;
    }
  }
  return best;
}

}  // namespace tacit
