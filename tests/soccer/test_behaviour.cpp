// Behaviour of our robots and the shared walk controller.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tacit/core/roles.hpp"
#include "tacit/soccer/behaviour.hpp"
#include "tacit/soccer/walk_controller.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

constexpr double kPi = 3.141592653589793;

/// Closes the loop on the true world with perfect beliefs for `ticks` ticks.
void drive(SoccerWorld& w, RoleId role, Vec2 target, int ticks) {
  std::vector<RobotCommand> own(static_cast<std::size_t>(w.params().own_players));
  std::vector<RobotCommand> opp(static_cast<std::size_t>(w.params().opponent_players));
  for (int i = 0; i < ticks; ++i) {
    const RobotBody& r = w.robot(Side::own, 1);
    BehaviourInput in;
    in.role = role;
    in.target = target;
    in.believed_pose = r.pose;
    in.ball_valid = true;
    in.believed_ball = w.ball().position;
    in.game_state = w.game_state();
    in.kickoff_pose = w.kickoff_pose(Side::own, 1);
    own[0] = own_behaviour(in, w.params());
    w.step(own, opp);
  }
}

SimParams solo() {
  SimParams p;
  p.own_players = 1;
  p.opponent_players = 0;
  p.fall.rate_per_min = 0.0;
  p.penalty.enabled = false;
  return p;
}

}  // namespace

TEST_CASE("walk_to reaches a target and its final heading / then stands") {
  SimParams p = solo();
  SoccerWorld w(p, 1);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-3.0, -2.0}, kPi});
  std::vector<RobotCommand> own(1), opp;
  const Vec2 target{-1.0, 1.0};
  for (int i = 0; i < 30 * 40; ++i) {
    own[0].walk = walk_to(w.robot(Side::own, 1).pose, target, 0.5, p);
    w.step(own, opp);
  }
  const Pose2 pose = w.robot(Side::own, 1).pose;
  REQUIRE(distance(pose.position, target) <= p.behaviour.arrive_tolerance + 1e-6);
  REQUIRE(std::abs(normalize_angle(pose.heading - 0.5)) <= p.behaviour.heading_tolerance + 1e-6);
  const WalkCommand stand = walk_to(pose, pose.position, pose.heading, p);
  REQUIRE(stand.forward == 0.0);
  REQUIRE(stand.left == 0.0);
  REQUIRE(stand.turn == 0.0);
}

TEST_CASE("the striker walks around the ball / kicks it towards the opponents' goal") {
  SimParams p = solo();
  p.kick.direction_stddev = 0.0;
  SoccerWorld w(p, 2);
  w.start_playing();
  // Robot on the wrong side of the ball (between ball and the goal it attacks).
  w.place_robot(Side::own, 1, {{1.5, 0.3}, kPi});
  w.set_ball({1.0, 0.0}, {});
  const RoleId striker = to_role_id(Role::striker);
  int ticks = 0;
  while (w.robot(Side::own, 1).kicks_connected == 0 && ticks < 30 * 60) {
    drive(w, striker, {}, 1);
    ++ticks;
  }
  REQUIRE(w.robot(Side::own, 1).kicks_connected >= 1);
  REQUIRE(w.ball().velocity.x > 0.5);
  // Aimed at the goal centre (4.5, 0) from where the ball was kicked.
  const double aim = (p.field.opponent_goal() - w.ball().position).angle();
  REQUIRE(std::abs(normalize_angle(w.ball().velocity.angle() - aim)) < 0.3);
}

TEST_CASE("a striker whose belief is wrong kicks the air") {
  SimParams p = solo();
  SoccerWorld w(p, 3);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-1.0, 0.0}, 0.0});
  w.set_ball({-0.5, 0.0}, {});
  std::vector<RobotCommand> own(1), opp;
  for (int i = 0; i < 30 * 20; ++i) {
    const RobotBody& r = w.robot(Side::own, 1);
    BehaviourInput in;
    in.role = to_role_id(Role::striker);
    in.believed_pose = r.pose;
    in.ball_valid = true;
    in.believed_ball = w.ball().position + Vec2{0.0, 0.6};  // believes it 0.6 m to the left
    in.game_state = GameState::playing;
    own[0] = own_behaviour(in, p);
    w.step(own, opp);
  }
  REQUIRE(w.robot(Side::own, 1).kicks >= 1);
  REQUIRE(w.robot(Side::own, 1).kicks_connected == 0);
}

TEST_CASE("the goalie stays in its penalty area") {
  SimParams p = solo();
  SoccerWorld w(p, 4);
  w.start_playing();
  w.set_ball({1.0, 2.0}, {});
  drive(w, to_role_id(Role::goalie), {0.0, 2.5}, 30 * 40);  // a target far outside the box
  const Vec2 pos = w.robot(Side::own, 1).pose.position;
  const FieldDimensions& f = p.field;
  REQUIRE(pos.x <= -f.half_length() + f.penalty_area_length + 0.06);
  REQUIRE(std::abs(pos.y) <= f.penalty_area_width / 2.0 + 0.06);
}

TEST_CASE("other roles keep clear of the ball and face it") {
  SimParams p = solo();
  SoccerWorld w(p, 5);
  w.start_playing();
  w.set_ball({0.0, 0.0}, {});
  w.place_robot(Side::own, 1, {{1.5, 1.0}, 0.0});
  drive(w, to_role_id(Role::jolly), {0.1, 0.0}, 30 * 40);  // target on the ball
  const Pose2 pose = w.robot(Side::own, 1).pose;
  REQUIRE(distance(pose.position, w.ball().position) ==
          Approx(p.behaviour.ball_clearance).margin(0.07));
  REQUIRE(std::abs(normalize_angle((w.ball().position - pose.position).angle() - pose.heading)) <
          0.15);
  REQUIRE(w.ball().position == Vec2{});  // never touched
  const Vec2 moved = keep_clear_of_ball({0.1, 0.0}, {}, 0.5, p.field);
  REQUIRE(moved.x == Approx(0.5));
  REQUIRE(moved.y == Approx(0.0));
  REQUIRE(keep_clear_of_ball({2.0, 0.0}, {}, 0.5, p.field) == Vec2{2.0, 0.0});
}

TEST_CASE("ready walks to the kick-off spot / set stands / bad input stands") {
  SimParams p = solo();
  BehaviourInput in;
  in.role = to_role_id(Role::striker);
  in.believed_pose = {{-2.0, 1.0}, 0.0};
  in.kickoff_pose = {{-4.2, 0.0}, 0.0};
  in.game_state = GameState::ready;
  const RobotCommand ready = own_behaviour(in, p);
  REQUIRE((ready.walk.forward != 0.0 || ready.walk.turn != 0.0));
  REQUIRE_FALSE(ready.kick);
  in.game_state = GameState::set;
  const RobotCommand set = own_behaviour(in, p);
  REQUIRE(set.walk.forward == 0.0);
  REQUIRE(set.walk.turn == 0.0);
  in.game_state = GameState::playing;
  in.believed_pose.position.x = std::nan("");
  const RobotCommand bad = own_behaviour(in, p);
  REQUIRE(bad.walk.forward == 0.0);
  REQUIRE_FALSE(bad.kick);
}
