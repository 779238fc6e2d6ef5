#pragma once
// Behaviour of one of our robots: turns the role and target its coordination agent assigned
// itself into a walk / kick command, using only the robot's *beliefs* (its pose estimate and
// its ball estimate). The world then executes the command on the true robot, so a kick only
// connects if the robot is truly at the ball.
//
//  ready            walk to the kick-off spot (the robot knows it from the rules), face +x;
//  set / other      stand;
//  playing:
//   striker         approach the believed ball and kick towards the opponents' goal centre;
//   goalie          stay in the own penalty area: walk to the agent's target clamped into the
//                   box, facing the ball; if the believed ball is inside the box, clear it
//                   (approach and kick towards the opponents' goal);
//   other roles     walk to the target, facing the believed ball; a target within
//                   ball_clearance of the believed ball is pushed out to that distance
//                   (nobody but the striker stands on the ball);
//   no role         stand, turning towards the believed ball.
#include <optional>

#include "tacit/core/pose2.hpp"
#include "tacit/core/world_types.hpp"
#include "tacit/soccer/sim_params.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit::soccer {

struct BehaviourInput {
  RoleId role = kNoRole;  ///< the role the agent assigned itself (tacit::Role as RoleId)
  Vec2 target;            ///< its target (field frame)
  Pose2 believed_pose;
  bool ball_valid = false;
  Vec2 believed_ball;
  GameState game_state = GameState::playing;
  Pose2 kickoff_pose;  ///< this robot's kick-off spot for the current kick-off
};

/// The command for one tick. Non-finite inputs give a standing command (zero walk, no kick).
RobotCommand own_behaviour(const BehaviourInput& in, const SimParams& params);

/// `target` moved out to `clearance` from `ball` if it is closer (away from the ball along
/// ball -> target, or towards the own goal if they coincide).
Vec2 keep_clear_of_ball(Vec2 target, Vec2 ball, double clearance, const FieldDimensions& field);

}  // namespace tacit::soccer
