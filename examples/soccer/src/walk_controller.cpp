#include "tacit/soccer/walk_controller.hpp"

#include <algorithm>
#include <cmath>

namespace tacit::soccer {

WalkCommand walk_to(const Pose2& pose, Vec2 target, std::optional<double> final_heading,
                    const SimParams& params) {
  const BehaviourParams& b = params.behaviour;
  const Vec2 local = pose.to_local(target);
  const double d = local.norm();
  WalkCommand c;
  const double heading_error = final_heading ? normalize_angle(*final_heading - pose.heading) : 0.0;
  if (d <= b.arrive_tolerance) {
    if (std::abs(heading_error) > b.heading_tolerance) c.turn = b.turn_gain * heading_error;
    return c;
  }
  const double speed = std::max(0.03, params.walk.forward_max * std::min(1.0, d / b.slow_radius));
  const Vec2 dir = local / d;
  if (d > b.omni_radius || !final_heading) {
    const double bearing = local.angle();
    double scale = 1.0;
    if (d > b.omni_radius) {
      c.turn = b.turn_gain * bearing;
      if (std::abs(bearing) > b.turn_in_place_angle) scale = 0.2;
    }
    c.forward = dir.x * speed * scale;
    c.left = dir.y * speed * scale;
    return c;
  }
  c.forward = dir.x * speed;
  c.left = dir.y * speed;
  c.turn = b.turn_gain * heading_error;
  return c;
}

Pose2 kick_spot(Vec2 ball, double direction, const SimParams& params) {
  const double back =
      params.walk.robot_radius + params.ball.radius + params.behaviour.kick_spot_gap;
  return {ball - Vec2::from_polar(back, direction), normalize_angle(direction)};
}

RobotCommand approach_and_kick(const Pose2& pose, Vec2 ball, double direction,
                               const SimParams& params) {
  const BehaviourParams& b = params.behaviour;
  const Pose2 spot = kick_spot(ball, direction, params);
  const Vec2 dir = Vec2::from_polar(1.0, direction);
  const Vec2 rel = pose.position - ball;
  const double contact = params.walk.robot_radius + params.ball.radius;
  RobotCommand out;
  const double along = rel.dot(dir);  // < 0: behind the ball (the side to kick from)
  if (along > -0.5 * contact && rel.norm() < 1.0) {
    // On the wrong side: go around, on the side the robot already is.
    const double side = dir.cross(rel) >= 0.0 ? 1.0 : -1.0;
    const Vec2 perp{-dir.y * side, dir.x * side};
    const Vec2 waypoint = ball - dir * (contact + b.approach_detour) + perp * b.approach_detour;
    out.walk = walk_to(pose, waypoint, direction, params);
    return out;
  }
  out.walk = walk_to(pose, spot.position, spot.heading, params);
  if (distance(pose.position, spot.position) <= b.kick_distance_tolerance &&
      std::abs(normalize_angle(pose.heading - spot.heading)) <= b.kick_angle_tolerance) {
    out.kick = true;
    out.kick_direction = spot.heading;
  }
  return out;
}

namespace {
/// m from the kick spot within which a robot behind the ball keeps pushing it (the ball rolls a
/// little ahead after every touch).
constexpr double kDribbleReach = 0.3;
}  // namespace

RobotCommand approach_and_dribble(const Pose2& pose, Vec2 ball, double direction,
                                  const SimParams& params) {
  RobotCommand out = approach_and_kick(pose, ball, direction, params);
  const Pose2 spot = kick_spot(ball, direction, params);
  // Behind the ball and roughly facing the direction: push through it (wider tolerances than a
  // kick: the push does not need the foot placed).
  const double along = (ball - pose.position).dot(Vec2::from_polar(1.0, direction));
  if (out.kick || (distance(pose.position, spot.position) <= kDribbleReach && along > 0.0 &&
                   std::abs(normalize_angle(pose.heading - direction)) <=
                       2.0 * params.behaviour.kick_angle_tolerance)) {
    out.kick = false;
    out.walk = {};
    const double bearing = normalize_angle(direction - pose.heading);
    out.walk.forward = params.skills.dribble_speed * std::cos(bearing);
    out.walk.left = params.skills.dribble_speed * std::sin(bearing);
    out.walk.turn = params.behaviour.turn_gain * bearing;
  }
  return out;
}

}  // namespace tacit::soccer
