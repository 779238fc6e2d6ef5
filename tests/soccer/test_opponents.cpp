// The scripted opponent team.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tacit/soccer/opponents.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

SimParams params() {
  SimParams p;
  p.fall.rate_per_min = 0.0;
  p.fall.contact_rate_per_s = 0.0;
  p.penalty.enabled = false;
  return p;
}

}  // namespace

TEST_CASE("opponents head towards the ball: the chaser closes in and faces it") {
  SimParams p = params();
  SoccerWorld w(p, 1);
  w.start_playing();
  w.set_ball({-1.0, 1.5}, {});
  OpponentTeam team(p);
  std::vector<RobotCommand> own(7), opp(7);
  team.decide(w, opp);
  int chaser = 0;
  for (std::size_t i = 0; i < 7; ++i) {
    if (team.intents()[i].role == OpponentRole::chaser) chaser = static_cast<int>(i) + 1;
  }
  REQUIRE(chaser >= 2);  // a field player, not the keeper
  // The chaser is the field player nearest the ball.
  const double d0 = distance(w.robot(Side::opponent, chaser).pose.position, w.ball().position);
  for (const RobotBody& r : w.robots(Side::opponent)) {
    if (r.number != 1) REQUIRE(distance(r.pose.position, w.ball().position) >= d0 - 1e-9);
  }
  // Its area of interest points from the ball towards our half (it kicks towards -x).
  REQUIRE(std::cos(team.intents()[static_cast<std::size_t>(chaser - 1)].heading) < 0.0);
  double prev = d0;
  for (int i = 0; i < 30 * 4; ++i) {
    team.decide(w, opp);
    w.step(own, opp);
    const double d = distance(w.robot(Side::opponent, chaser).pose.position, w.ball().position);
    if (i % 30 == 29) {
      REQUIRE(d < prev);  // closer every second
      prev = d;
    }
  }
  REQUIRE(prev < d0 - 0.5);
}

TEST_CASE("opponents kick the ball towards our goal") {
  SimParams p = params();
  SoccerWorld w(p, 2);
  w.start_playing();
  w.set_ball({-1.0, 0.5}, {});
  OpponentTeam team(p);
  std::vector<RobotCommand> own(7), opp(7);
  // Our robots stay out of the way.
  for (int n = 1; n <= 7; ++n) w.place_robot(Side::own, n, {{-4.0 + 0.3 * n, 2.8}, 0.0});
  int kicks = 0;
  for (int i = 0; i < 30 * 60 && kicks == 0; ++i) {
    team.decide(w, opp);
    w.step(own, opp);
    for (const WorldEvent& e : w.events()) {
      if (e.kind == WorldEventKind::kick && e.side == Side::opponent) ++kicks;
    }
  }
  REQUIRE(kicks >= 1);
  REQUIRE(w.ball().velocity.x < 0.0);
}

TEST_CASE("keeper guards its goal / defenders stand between ball and their goal / markers mark") {
  SimParams p = params();
  SoccerWorld w(p, 3);
  w.start_playing();
  w.set_ball({-2.0, 0.0}, {});
  OpponentTeam team(p);
  std::vector<RobotCommand> opp(7);
  team.decide(w, opp);
  int chasers = 0, defenders = 0, markers = 0, keepers = 0;
  for (const OpponentIntent& i : team.intents()) {
    switch (i.role) {
      case OpponentRole::keeper:
        ++keepers;
        REQUIRE(i.target.x > p.field.half_length() - 0.5);
        REQUIRE(std::abs(i.target.y) < p.field.goal_width / 2);
        break;
      case OpponentRole::chaser:
      case OpponentRole::second_chaser:
        ++chasers;
        break;
      case OpponentRole::defender: {
        ++defenders;
        // On the segment from their goal to the ball.
        const Vec2 g = p.field.opponent_goal();
        const Vec2 u = (w.ball().position - g).normalized();
        REQUIRE(std::abs(u.cross(i.target - g)) < 1e-9);
        break;
      }
      case OpponentRole::marker:
        ++markers;
        break;
      case OpponentRole::none:
        break;
    }
  }
  REQUIRE(keepers == 1);
  REQUIRE(chasers == 2);
  REQUIRE(defenders == 2);
  REQUIRE(markers == 2);
  REQUIRE_THROWS_AS(team.decide(w, std::span<RobotCommand>(opp.data(), 3)), std::invalid_argument);
}

TEST_CASE("opponents walk to their kick-off spots in ready") {
  SimParams p = params();
  SoccerWorld w(p, 4);
  for (int n = 1; n <= 7; ++n) w.place_robot(Side::opponent, n, {{1.0, -2.0 + 0.5 * n}, 0.0});
  OpponentTeam team(p);
  std::vector<RobotCommand> own(7), opp(7);
  REQUIRE(w.game_state() == GameState::ready);
  while (w.game_state() == GameState::ready) {
    team.decide(w, opp);
    w.step(own, opp);
  }
  // Ready ended because everyone arrived (well before the referee's 30 s).
  REQUIRE(w.time() < p.game.ready_max_s);
  for (const RobotBody& r : w.robots(Side::opponent)) {
    REQUIRE(distance(r.pose.position, w.kickoff_pose(Side::opponent, r.number).position) <=
            p.game.placement_tolerance + 1e-9);
  }
}
