// The context provider and the context profiles.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "tacit/core/context.hpp"

using namespace tacit;

namespace {

AgentState agent(RobotId id, Vec2 at) {
  AgentState a;
  a.robot = id;
  a.pose.position = at;
  a.active = true;
  return a;
}

ObstacleBelief opponent(Vec2 at, double confidence = 1.0) {
  ObstacleBelief o;
  o.position = at;
  o.confidence = confidence;
  o.kind = ObstacleKind::opponent;
  return o;
}

DistributedWorldModel world(Vec2 ball) {
  DistributedWorldModel d;
  d.ball.valid = true;
  d.ball.confidence = 0.9;
  d.ball.position = ball;
  d.team = {agent(1, {-4.0, 0.0}), agent(2, {ball.x - 1.0, ball.y})};
  return d;
}

}  // namespace

TEST_CASE("ball invalid or unconfident → ball_lost") {
  const ContextParams p;
  DistributedWorldModel d = world({1.0, 0.0});
  d.ball.valid = false;
  CHECK(select_context(d, p) == Context::ball_lost);
  d.ball.valid = true;
  d.ball.confidence = 0.05;
  CHECK(select_context(d, p) == Context::ball_lost);
  d.ball.confidence = 0.1;
  CHECK(select_context(d, p) == Context::attack);
}

TEST_CASE("ball deep in our half → defend") {
  const ContextParams p;
  CHECK(select_context(world({-1.6, 0.0}), p) == Context::defend);
  CHECK(select_context(world({-1.4, 0.0}), p) == Context::attack);
}

TEST_CASE("who is nearer the ball decides between attack and defend") {
  const ContextParams p;
  DistributedWorldModel d = world({0.0, 0.0});  // our robot 2 at 1.0 m from the ball
  d.obstacles = {opponent({0.5, 0.0})};         // 1.0 > 0.5 + 0.3: the opponent is nearer
  CHECK(select_context(d, p) == Context::defend);
  d.obstacles = {opponent({0.75, 0.0})};  // 1.0 <= 0.75 + 0.3 → we count as nearer
  CHECK(select_context(d, p) == Context::attack);
  d.obstacles = {opponent({0.2, 0.0}, 0.1)};  // too unconfident to count
  CHECK(select_context(d, p) == Context::attack);
  d.obstacles = {opponent({0.2, 0.0})};
  d.obstacles[0].kind = ObstacleKind::teammate;  // teammates are not opponents
  CHECK(select_context(d, p) == Context::attack);
  // Beyond contest_x we keep attacking even if an opponent is nearer.
  DistributedWorldModel far = world({2.0, 0.0});
  far.obstacles = {opponent({2.1, 0.0})};
  CHECK(select_context(far, p) == Context::attack);
}

TEST_CASE("fallen / penalised or inactive agents do not count as near the ball") {
  const ContextParams p;
  DistributedWorldModel d = world({0.0, 0.0});
  d.team[1].pose.position = {0.1, 0.0};
  d.obstacles = {opponent({0.5, 0.0})};
  CHECK(select_context(d, p) == Context::attack);
  d.team[1].fallen = true;
  CHECK(select_context(d, p) == Context::defend);
  d.team[1].fallen = false;
  d.team[1].penalized = true;
  CHECK(select_context(d, p) == Context::defend);
  d.team[1].penalized = false;
  d.team[1].active = false;
  CHECK(select_context(d, p) == Context::defend);
}

TEST_CASE("context names and profiles") {
  CHECK(to_string(Context::attack) == "attack");
  CHECK(to_string(Context::defend) == "defend");
  CHECK(to_string(Context::ball_lost) == "ball_lost");
  const ContextProfiles ps;
  CHECK(ps.of(Context::attack).field_priority.front() == Role::striker);
  CHECK(ps.of(Context::defend).field_priority[2] == Role::defender2);
  CHECK(ps.of(Context::ball_lost).weights.persistence > ps.of(Context::attack).weights.persistence);
  CHECK_NOTHROW(validate(ps.attack));
  CHECK_NOTHROW(validate(ps.defend));
  CHECK_NOTHROW(validate(ps.ball_lost));
  ContextProfile dup = ps.attack;
  dup.field_priority[1] = Role::striker;
  CHECK_THROWS_WITH(validate(dup), Catch::Contains("appears twice"));
  ContextProfile goalie = ps.attack;
  goalie.field_priority[0] = Role::goalie;
  CHECK_THROWS_AS(validate(goalie), std::invalid_argument);
  ContextProfile neg = ps.attack;
  neg.weights.heading = -0.1;
  CHECK_THROWS_AS(validate(neg), std::invalid_argument);
  ContextParams cp;
  cp.possession_margin = -1.0;
  CHECK_THROWS_AS(validate(cp), std::invalid_argument);
}
