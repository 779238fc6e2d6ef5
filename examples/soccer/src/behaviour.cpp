#include "tacit/soccer/behaviour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tacit/core/roles.hpp"
#include "tacit/soccer/walk_controller.hpp"

namespace tacit::soccer {
namespace {

bool finite_input(const BehaviourInput& in) {
  return is_finite(in.target) && is_finite(in.believed_pose.position) &&
         std::isfinite(in.believed_pose.heading) && is_finite(in.believed_ball) &&
         is_finite(in.kickoff_pose.position) && std::isfinite(in.kickoff_pose.heading);
}

bool in_own_penalty_area(Vec2 p, const FieldDimensions& f) {
  return p.x <= -f.half_length() + f.penalty_area_length &&
         std::abs(p.y) <= f.penalty_area_width / 2.0 && p.x >= -f.half_length() - 0.2;
}

/// True if no believed obstacle centre is within `clearance` of the segment from -> to (the
/// robot itself is never among its own tracks).
bool line_open(Vec2 from, Vec2 to, std::span<const ObstacleBelief> obstacles, double clearance) {
  for (const ObstacleBelief& o : obstacles) {
    if (distance_to_segment(o.position, from, to) < clearance) return false;
  }
  return true;
}

/// Smallest distance from a believed obstacle to the segment (infinity without obstacles).
double line_margin(Vec2 from, Vec2 to, std::span<const ObstacleBelief> obstacles) {
  double m = std::numeric_limits<double>::infinity();
  for (const ObstacleBelief& o : obstacles)
    m = std::min(m, distance_to_segment(o.position, from, to));
  return m;
}

/// The goalie: clear a ball in the box, intercept a ball rolling at the goal, else stand
/// between ball and goal centre.
RobotCommand goalie_skill(const BehaviourInput& in, const SimParams& params,
                          std::optional<double> face_ball) {
  const FieldDimensions& f = params.field;
  const SkillParams& sk = params.skills;
  const Pose2& pose = in.believed_pose;
  const double to_goal = (f.opponent_goal() - in.believed_ball).angle();
  RobotCommand out;
  if (in.ball_valid && in_own_penalty_area(in.believed_ball, f)) {
    return approach_and_kick(pose, in.believed_ball, to_goal, params);
  }
  const Vec2 goal = f.own_goal();
  Vec2 target = goal + Vec2{sk.goalie_depth, 0.0};
  if (in.ball_valid) {
    target = goal + (in.believed_ball - goal).normalized() * sk.goalie_depth;
    const Vec2 v = in.believed_ball_velocity;
    const double line_x = goal.x + sk.goalie_depth;
    if (v.x < -0.05 && in.believed_ball.x > line_x) {
      const double t = (line_x - in.believed_ball.x) / v.x;
      const double y = in.believed_ball.y + v.y * t;
      if (t <= sk.goalie_intercept_horizon && std::abs(y) <= f.goal_width / 2.0 + 0.3) {
        target = {line_x, y};  // the save: get in the way of the ball
      }
    }
  }
  target.x = std::clamp(target.x, -f.half_length() + 0.1, -f.half_length() + f.goal_area_length);
  target.y = std::clamp(target.y, -f.goal_area_width / 2.0, f.goal_area_width / 2.0);
  out.walk = walk_to(pose, target, face_ball, params);
  return out;
}

}  // namespace

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squared_norm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * t);
}

BallPlay choose_ball_play(const BehaviourInput& in, const SimParams& params) {
  const FieldDimensions& f = params.field;
  const SkillParams& sk = params.skills;
  const Vec2 ball = in.believed_ball;
  const Vec2 goal = f.opponent_goal();
  const double to_goal = (goal - ball).angle();
  BallPlay play;
  play.direction = to_goal;
  // Shot: the most open of three aims.
  const double post = f.goal_width / 2.0 - sk.aim_inset;
  if (distance(ball, goal) <= sk.shot_range) {
    double best = -1.0;
    for (const double y : {0.0, post, -post}) {
      const Vec2 aim{goal.x, y};
      const double m = line_margin(ball, aim, in.obstacles);
      if (m >= sk.line_clearance && m > best) {
        best = m;
        play = {BallPlay::Kind::shot, (aim - ball).angle(), sk.shot_speed};
      }
    }
    if (best >= 0.0) return play;
  }
  // Pass: the field teammate nearest the goal among those reachable over an open line.
  double best_goal = distance(ball, goal) - sk.pass_gain;
  for (const AgentState& t : in.team) {
    if (t.robot == in.number || t.robot == 1 || !t.active) continue;
    const Vec2 p = t.pose.position;
    const double d = distance(ball, p);
    if (d < sk.pass_min || d > sk.pass_max) continue;
    const double dg = distance(p, goal);
    if (dg >= best_goal || !line_open(ball, p, in.obstacles, sk.line_clearance)) continue;
    best_goal = dg;
    const double v = std::sqrt(sk.pass_arrival_speed * sk.pass_arrival_speed +
                               2.0 * params.ball.deceleration * d);
    play = {BallPlay::Kind::pass, (p - ball).angle(), v};
  }
  if (play.kind == BallPlay::Kind::pass) return play;
  // Dribble past the nearest obstacle in front of the ball.
  const ObstacleBelief* nearest = nullptr;
  double nd = sk.dribble_pressure;
  const Vec2 dir = Vec2::from_polar(1.0, to_goal);
  for (const ObstacleBelief& o : in.obstacles) {
    const double d = distance(o.position, ball);
    if (d < nd && (o.position - ball).dot(dir) > 0.0) nd = d, nearest = &o;
  }
  if (nearest) {
    const double side = dir.cross(nearest->position - ball) > 0.0 ? -1.0 : 1.0;  // away from it
    return {BallPlay::Kind::dribble, normalize_angle(to_goal + side * sk.dribble_angle), 0.0};
  }
  if (distance(ball, goal) <= sk.shot_range) return {BallPlay::Kind::dribble, to_goal, 0.0};
  return {BallPlay::Kind::long_kick, to_goal, 0.0};
}

Vec2 keep_clear_of_ball(Vec2 target, Vec2 ball, double clearance, const FieldDimensions& field) {
  const Vec2 d = target - ball;
  const double n = d.norm();
  if (n >= clearance) return target;
  const Vec2 dir = n > 1e-6 ? d / n : (field.own_goal() - ball).normalized();
  return ball + (dir.squared_norm() > 0.0 ? dir : Vec2{-1.0, 0.0}) * clearance;
}

RobotCommand own_behaviour(const BehaviourInput& in, const SimParams& params) {
  RobotCommand out;
  if (!finite_input(in)) return out;
  const FieldDimensions& f = params.field;
  const Pose2& pose = in.believed_pose;
  if (in.game_state == GameState::ready) {
    out.walk = walk_to(pose, in.kickoff_pose.position, in.kickoff_pose.heading, params);
    return out;
  }
  if (in.game_state != GameState::playing) return out;

  const std::optional<double> face_ball =
      in.ball_valid ? std::optional<double>((in.believed_ball - pose.position).angle())
                    : std::nullopt;
  const std::optional<Role> role = role_from_id(in.role);
  if (!role) {
    if (face_ball) out.walk = walk_to(pose, pose.position, face_ball, params);
    return out;
  }
  switch (*role) {
    case Role::striker: {
      if (!in.ball_valid) {
        out.walk = walk_to(pose, in.target, std::nullopt, params);  // search where the agent says
        return out;
      }
      const BallPlay play = choose_ball_play(in, params);
      if (play.kind == BallPlay::Kind::dribble) {
        return approach_and_dribble(pose, in.believed_ball, play.direction, params);
      }
      out = approach_and_kick(pose, in.believed_ball, play.direction, params);
      out.kick_speed = play.speed;
      return out;
    }
    case Role::goalie:
      return goalie_skill(in, params, face_ball);
    default: {
      const Vec2 t = in.ball_valid ? keep_clear_of_ball(in.target, in.believed_ball,
                                                        params.behaviour.ball_clearance, f)
                                   : in.target;
      out.walk = walk_to(pose, t, face_ball, params);
      return out;
    }
  }
}

}  // namespace tacit::soccer
