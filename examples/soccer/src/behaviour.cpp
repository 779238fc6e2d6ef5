#include "tacit/soccer/behaviour.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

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
  const double to_goal = (f.opponent_goal() - in.believed_ball).angle();
  const std::optional<Role> role = role_from_id(in.role);
  if (!role) {
    if (face_ball) out.walk = walk_to(pose, pose.position, face_ball, params);
    return out;
  }
  switch (*role) {
    case Role::striker:
      if (in.ball_valid) return approach_and_kick(pose, in.believed_ball, to_goal, params);
      out.walk = walk_to(pose, in.target, std::nullopt, params);  // search where the agent says
      return out;
    case Role::goalie: {
      if (in.ball_valid && in_own_penalty_area(in.believed_ball, f)) {
        return approach_and_kick(pose, in.believed_ball, to_goal, params);
      }
      const Vec2 box{
          std::clamp(in.target.x, -f.half_length() + 0.1, -f.half_length() + f.penalty_area_length),
          std::clamp(in.target.y, -f.penalty_area_width / 2.0, f.penalty_area_width / 2.0)};
      out.walk = walk_to(pose, box, face_ball, params);
      return out;
    }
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
