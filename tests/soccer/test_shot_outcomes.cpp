// ShotTracker: what became of the opponents' shots on target.
#include <catch2/catch.hpp>
#include <vector>

#include "tacit/soccer/shot_outcomes.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

constexpr double kPi = 3.141592653589793;

/// `own` players against one opponent; no falls, no penalties, exact kicks of 0.5 s.
SimParams scripted_kicks(int own) {
  SimParams p;
  p.own_players = own;
  p.opponent_players = 1;
  p.fall.rate_per_min = 0.0;
  p.penalty.enabled = false;
  p.kick.duration_min = p.kick.duration_max = 0.5;
  p.kick.direction_stddev = 0.0;
  p.kick.speed_stddev = 0.0;
  return p;
}

/// One opponent shoots from 2 m in front of our goal (−x in the first half) straight at its
/// centre; our player 1 stands far off, our player 2 on the shot line 1 m in front of the
/// goal or far off. Returns the tracker's outcomes after the ball has come to rest or 10 s.
ShotOutcomes shoot(bool blocker, RoleId blocker_role) {
  const SimParams p = scripted_kicks(2);
  SoccerWorld w(p, 3);
  w.start_playing();
  const double goal_x = -p.field.half_length();
  const double gap = p.walk.robot_radius + p.ball.radius + 0.03;
  w.place_robot(Side::opponent, 1, {{goal_x + 2.0 + gap, 0.0}, kPi});
  w.set_ball({goal_x + 2.0, 0.0}, {});
  w.place_robot(Side::own, 1, {{0.0, 2.5}, 0.0});
  w.place_robot(Side::own, 2, blocker ? Pose2{{goal_x + 1.0, 0.0}, 0.0} : Pose2{{1.0, -2.5}, 0.0});
  const std::vector<RoleId> roles = {to_role_id(Role::goalie), blocker_role};
  std::vector<RobotCommand> own(2), opp(1);
  opp[0].kick = true;
  opp[0].kick_direction = kPi;
  opp[0].kick_speed = 2.0;
  ShotTracker tracker;
  w.step(own, opp);
  tracker.after_step(w, roles);
  opp[0] = {};
  for (int i = 0; i < 300; ++i) {
    w.step(own, opp);
    tracker.after_step(w, roles);
    const ShotOutcomes o = tracker.outcomes();
    if (o.shots == 1 && o.pending == 0) break;
  }
  return tracker.outcomes();
}

int stopped(const ShotOutcomes& o) {
  int n = 0;
  for (int v : o.stopped_by) n += v;
  return n;
}

}  // namespace

TEST_CASE("a shot that nobody touches is a goal") {
  const ShotOutcomes o = shoot(false, to_role_id(Role::defender1));
  CHECK(o.shots == 1);
  CHECK(o.goal == 1);
  CHECK(stopped(o) == 0);
  CHECK(o.pending == 0);
}

TEST_CASE("a shot that hits one of ours counts for the role that robot held") {
  const ShotOutcomes o = shoot(true, to_role_id(Role::defender1));
  CHECK(o.shots == 1);
  CHECK(o.goal == 0);
  CHECK(o.stopped_by[static_cast<std::size_t>(Role::defender1)] == 1);
  CHECK(stopped(o) == 1);
  CHECK(o.pending == 0);
}

TEST_CASE("a robot without a role that stops a shot counts as no role") {
  const ShotOutcomes o = shoot(true, kNoRole);
  CHECK(o.shots == 1);
  CHECK(o.stopped_by[kRoleCount] == 1);
  CHECK(stopped(o) == 1);
}

TEST_CASE("kicks that are not shots on target are not followed") {
  const SimParams p = scripted_kicks(1);
  SoccerWorld w(p, 4);
  w.start_playing();
  const double gap = p.walk.robot_radius + p.ball.radius + 0.03;
  w.place_robot(Side::opponent, 1, {{0.0, -gap}, kPi / 2});
  w.set_ball({0.0, 0.0}, {});
  w.place_robot(Side::own, 1, {{3.0, 2.5}, 0.0});
  std::vector<RobotCommand> own(1), opp(1);
  opp[0].kick = true;
  opp[0].kick_direction = kPi / 2;  // along the half-way line: not at a goal
  ShotTracker tracker;
  const std::vector<RoleId> roles = {to_role_id(Role::goalie)};
  for (int i = 0; i < 60; ++i) {
    w.step(own, opp);
    tracker.after_step(w, roles);
    opp[0] = {};
  }
  REQUIRE(w.robot(Side::opponent, 1).kicks_connected == 1);
  CHECK(tracker.outcomes().shots == 0);
  CHECK(tracker.outcomes().pending == 0);
}
