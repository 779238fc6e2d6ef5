// Ball skills of our robots (behaviour.hpp "striker", "goalie"; docs/simulator.md "Skills"):
// the choice of shot, pass, dribble or long kick, the goalie's save position, and the world's
// requested kick speed.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tacit/core/roles.hpp"
#include "tacit/soccer/behaviour.hpp"
#include "tacit/soccer/world.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

BehaviourInput striker_at(Vec2 ball) {
  BehaviourInput in;
  in.role = to_role_id(Role::striker);
  in.ball_valid = true;
  in.believed_ball = ball;
  in.believed_pose = {ball - Vec2{0.3, 0.0}, 0.0};
  in.number = 5;
  return in;
}

ObstacleBelief obstacle(Vec2 p) {
  ObstacleBelief o;
  o.position = p;
  return o;
}

AgentState mate(int robot, Vec2 p) {
  AgentState s;
  s.robot = robot;
  s.pose = {p, 0.0};
  return s;
}

}  // namespace

TEST_CASE("the striker shoots at the most open aim when a line to the goal is open") {
  const SimParams p;
  BehaviourInput in = striker_at({2.5, 0.0});  // 2 m from the goal centre
  BallPlay play = choose_ball_play(in, p);
  REQUIRE(play.kind == BallPlay::Kind::shot);
  REQUIRE(play.speed == p.skills.shot_speed);
  REQUIRE(play.direction == Approx(0.0).margin(1e-12));
  // A keeper on the centre line: the shot goes to a post aim, away from it.
  const std::vector<ObstacleBelief> keeper = {obstacle({4.2, 0.1})};
  in.obstacles = keeper;
  play = choose_ball_play(in, p);
  REQUIRE(play.kind == BallPlay::Kind::shot);
  REQUIRE(play.direction < 0.0);  // towards the post at -y
}

TEST_CASE("no open line: pass to a teammate nearer the goal, else dribble past the nearest") {
  const SimParams p;
  BehaviourInput in = striker_at({-1.0, 0.0});  // 5.5 m out: no shot
  const std::vector<ObstacleBelief> wall = {obstacle({-0.3, 0.0})};
  in.obstacles = wall;
  const std::vector<AgentState> team = {mate(1, {-4.2, 0.0}), mate(3, {1.0, 1.5}),
                                        mate(5, in.believed_pose.position)};
  in.team = team;
  BallPlay play = choose_ball_play(in, p);
  REQUIRE(play.kind == BallPlay::Kind::pass);
  REQUIRE(play.direction == Approx(std::atan2(1.5, 2.0)));
  const double d = std::hypot(2.0, 1.5);
  REQUIRE(play.speed == Approx(std::sqrt(0.25 + 2.0 * p.ball.deceleration * d)));
  // Nobody to pass to: dribble past the obstacle in front; one 0.2 m to the left of the line
  // makes the striker go right.
  in.team = {};
  const std::vector<ObstacleBelief> left = {obstacle({-0.4, 0.2})};
  in.obstacles = left;
  play = choose_ball_play(in, p);
  REQUIRE(play.kind == BallPlay::Kind::dribble);
  REQUIRE(play.direction == Approx(-p.skills.dribble_angle));
  // Nothing near: the long kick towards the goal centre.
  in.obstacles = {};
  play = choose_ball_play(in, p);
  REQUIRE(play.kind == BallPlay::Kind::long_kick);
  REQUIRE(play.speed == 0.0);
}

TEST_CASE("the goalie gets in the way of a ball rolling at the goal and clears in the box") {
  const SimParams p;
  BehaviourInput in;
  in.role = to_role_id(Role::goalie);
  in.believed_pose = {{-4.0, 0.0}, 0.0};
  in.ball_valid = true;
  in.believed_ball = {-1.5, 1.0};
  in.believed_ball_velocity = {-1.0, -0.2};  // crosses x = -4.0 at y = 0.5 after 2.5 s
  const RobotCommand c = own_behaviour(in, p);
  REQUIRE(c.walk.left > 0.0);  // sideways to y = 0.5
  REQUIRE_FALSE(c.kick);
  in.believed_ball = {-3.8, 0.0};  // inside the box, in front of it: clear
  in.believed_ball_velocity = {};
  in.believed_pose = {{-4.08, 0.0}, 0.0};
  const RobotCommand k = own_behaviour(in, p);
  REQUIRE(k.kick);
}

TEST_CASE("a requested kick speed sets the ball speed (the default kick keeps speed_mean)") {
  SimParams p;
  p.kick.speed_stddev = 0.0;
  p.kick.direction_stddev = 0.0;
  for (const double requested : {0.0, 1.2, 3.0}) {
    SoccerWorld w(p, 3);
    w.start_playing();
    const Pose2 spot{{-0.23, 0.0}, 0.0};
    w.place_robot(Side::own, 7, spot);
    w.set_ball({0.0, 0.0}, {});
    std::vector<RobotCommand> own(7), opp(7);
    own[6].kick = true;
    own[6].kick_speed = requested;
    w.step(own, opp);
    own[6] = {};
    for (int i = 0; i < 90 && w.robot(Side::own, 7).status == BodyStatus::kicking; ++i) {
      w.step(own, opp);
    }
    REQUIRE(w.robot(Side::own, 7).kicks_connected == 1);
    const double expected = requested > 0.0 ? requested : p.kick.speed_mean;
    REQUIRE(w.ball().velocity.norm() == Approx(expected).epsilon(0.05));
  }
}
