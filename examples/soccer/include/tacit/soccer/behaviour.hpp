#pragma once
// Behaviour of one of our robots: turns the role and target its coordination agent assigned
// itself into a walk / kick command, using only the robot's *beliefs* (its pose estimate and
// its ball estimate). The world then executes the command on the true robot, so a kick only
// connects if the robot is truly at the ball.
//
//  ready            walk to the kick-off spot (the robot knows it from the rules), face +x;
//  set / other      stand;
//  playing:
//   striker         ball skills (skills.*, docs/simulator.md "Skills"), on the believed ball,
//                   the robot's own obstacle tracks and the team of its world model:
//                   - shot: within shot_range of the opponents' goal, kick at the most open of
//                     three aims (goal centre, aim_inset inside each post) at shot_speed if a
//                     line to it is open (no obstacle within line_clearance);
//                   - else pass: to the field teammate that is pass_min..pass_max away over an
//                     open line and brings the ball at least pass_gain nearer the goal (the one
//                     nearest the goal), at the speed that leaves pass_arrival_speed there;
//                   - else dribble past the nearest obstacle: one within dribble_pressure of the
//                     ball and in front of it (towards the goal) is passed dribble_angle to the
//                     side away from it, pushing the ball;
//                   - else near the goal (no open line) dribble towards the goal centre, far from
//                     it kick towards the goal centre (the long kick, KickParams::speed_mean);
//   goalie          stand goalie_depth from the own goal centre towards the ball, inside the
//                   goal area; a ball rolling towards the goal that will cross that line within
//                   goalie_intercept_horizon s is intercepted where it crosses (the save); a
//                   ball believed inside the own penalty area is cleared (approach and long
//                   kick towards the opponents' goal);
//   other roles     walk to the target, facing the believed ball; a target within
//                   ball_clearance of the believed ball is pushed out to that distance
//                   (nobody but the striker stands on the ball);
//   no role         stand, turning towards the believed ball.
// Everything is in the team frame (own goal at -x). No parameter depends on the mode.
#include <optional>
#include <span>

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
  Vec2 believed_ball_velocity;
  std::span<const ObstacleBelief> obstacles;  ///< own obstacle tracks (team frame)
  std::span<const AgentState> team;           ///< the team of the world model, self included
  int number = 0;                             ///< own player number (1 = goalie)
  GameState game_state = GameState::playing;
  Pose2 kickoff_pose;  ///< this robot's kick-off spot for the current kick-off
};

/// Where the striker plays the ball (shot, pass, dribble or long kick) and how.
struct BallPlay {
  enum class Kind { shot, pass, dribble, long_kick } kind = Kind::long_kick;
  double direction = 0.0;  ///< team frame (rad)
  double speed = 0.0;      ///< m/s of a kick (0: KickParams::speed_mean)
};

/// The striker's choice for the believed ball (the file comment's order).
BallPlay choose_ball_play(const BehaviourInput& in, const SimParams& params);

/// Distance from `p` to the segment a-b.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);

/// The command for one tick. Non-finite inputs give a standing command (zero walk, no kick).
RobotCommand own_behaviour(const BehaviourInput& in, const SimParams& params);

/// `target` moved out to `clearance` from `ball` if it is closer (away from the ball along
/// ball -> target, or towards the own goal if they coincide).
Vec2 keep_clear_of_ball(Vec2 target, Vec2 ball, double clearance, const FieldDimensions& field);

}  // namespace tacit::soccer
