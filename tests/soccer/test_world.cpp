// World physics and referee of the soccer simulator.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tacit/core/ball_physics.hpp"
#include "tacit/soccer/world.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

constexpr double kPi = 3.141592653589793;

SimParams lone_goalie() {
  SimParams p;
  p.own_players = 1;
  p.opponent_players = 0;
  return p;
}

void step_n(SoccerWorld& w, int n, const RobotCommand& own_cmd = {}) {
  std::vector<RobotCommand> own(static_cast<std::size_t>(w.params().own_players), own_cmd);
  std::vector<RobotCommand> opp(static_cast<std::size_t>(w.params().opponent_players));
  for (int i = 0; i < n; ++i) w.step(own, opp);
}

}  // namespace

TEST_CASE("ball decelerates at the documented rate and stops where the model says") {
  SimParams p = lone_goalie();
  SoccerWorld w(p, 1);
  w.start_playing();
  const Vec2 start{-1.0, 0.5};
  const double v0 = 1.6;
  w.set_ball(start, {v0, 0.0});
  const double a = p.ball.deceleration;
  REQUIRE(a == kDefaultBallDeceleration);
  double prev_speed = v0;
  for (int i = 1; i <= 30 * 6; ++i) {
    step_n(w, 1);
    const double t = i * p.dt();
    const double expected = std::max(0.0, v0 - a * t);
    const double speed = w.ball().velocity.norm();
    REQUIRE(speed == Approx(expected).margin(1e-9));
    REQUIRE(speed <= prev_speed + 1e-12);
    prev_speed = speed;
  }
  // v0^2 / (2a) = 3.2 m along +x, then at rest.
  REQUIRE(w.ball().velocity.norm() == 0.0);
  REQUIRE(w.ball().position.x == Approx(start.x + ball_stop_distance(v0, a)).margin(1e-9));
  REQUIRE(w.ball().position.y == Approx(start.y).margin(1e-12));
  step_n(w, 30);
  REQUIRE(w.ball().position.x == Approx(2.2).margin(1e-9));
}

TEST_CASE("a robot never exceeds its walk limits whatever it is told") {
  SimParams p = lone_goalie();
  p.fall.rate_per_min = 0.0;
  SoccerWorld w(p, 2);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.3});
  const std::vector<WalkCommand> commands = {{10.0, 0.0, 0.0},   {-10.0, 0.0, 0.0},
                                             {0.0, 10.0, 0.0},   {10.0, -10.0, 10.0},
                                             {-3.0, 4.0, -10.0}, {0.1, 0.05, 0.2}};
  for (const WalkCommand& c : commands) {
    w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.3});
    RobotCommand rc;
    rc.walk = c;
    for (int i = 0; i < 20; ++i) {
      const Pose2 before = w.robot(Side::own, 1).pose;
      step_n(w, 1, rc);
      const Pose2 after = w.robot(Side::own, 1).pose;
      const double dt = p.dt();
      const double turn = normalize_angle(after.heading - before.heading) / dt;
      REQUIRE(std::abs(turn) <= p.walk.turn_max + 1e-9);
      // Velocity in the robot frame at mid-step heading.
      const double mid = before.heading + 0.5 * turn * dt;
      const Vec2 v = ((after.position - before.position) / dt).rotated(-mid);
      const double fmax = v.x >= 0.0 ? p.walk.forward_max : p.walk.backward_max;
      const double e = std::hypot(v.x / fmax, v.y / p.walk.sideways_max);
      REQUIRE(e <= 1.0 + 1e-6);
      REQUIRE(w.robot(Side::own, 1).velocity.norm() <= p.walk.forward_max + 1e-9);
    }
  }
  // The first command (full forward) reaches the limit exactly.
  w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.0});
  RobotCommand fwd;
  fwd.walk = {10.0, 0.0, 0.0};
  step_n(w, 1, fwd);
  REQUIRE(w.robot(Side::own, 1).velocity.x == Approx(p.walk.forward_max));
}

TEST_CASE("a fallen robot stays down for the configured time and ignores commands") {
  SimParams p = lone_goalie();
  p.fall.rate_per_min = 0.0;
  p.fall.down_min = p.fall.down_max = 7.0;
  p.fall.getup_position_stddev = 0.0;
  p.fall.getup_heading_stddev = 0.0;
  SoccerWorld w(p, 3);
  w.start_playing();
  const double t0 = w.time();
  w.force_fall(Side::own, 1);
  const Pose2 at_fall = w.robot(Side::own, 1).pose;
  REQUIRE(w.robot(Side::own, 1).status == BodyStatus::fallen);
  REQUIRE(w.robot(Side::own, 1).falls == 1);
  RobotCommand walk;
  walk.walk = {0.25, 0.0, 0.0};
  int ticks_down = 0;
  while (w.robot(Side::own, 1).status == BodyStatus::fallen) {
    REQUIRE(w.robot(Side::own, 1).pose == at_fall);
    step_n(w, 1, walk);
    ++ticks_down;
    REQUIRE(ticks_down < 1000);
  }
  // Gets up in the first tick that starts at or after t0 + 7 s.
  const double down = w.time() - t0;
  REQUIRE(down >= 7.0);
  REQUIRE(down <= 7.0 + 2.5 * p.dt());
  step_n(w, 1, walk);
  REQUIRE(w.robot(Side::own, 1).pose.position.x > at_fall.position.x);
}

TEST_CASE("falls: none without hazards / more while robots touch") {
  SimParams p;
  p.own_players = 2;
  p.opponent_players = 0;
  p.fall.rate_per_min = 0.0;
  p.fall.contact_rate_per_s = 0.0;
  {
    SoccerWorld w(p, 4);
    w.start_playing();
    w.place_robot(Side::own, 2, {{-1.0, 0.0}, 0.0});
    w.place_robot(Side::own, 1, {{-0.8, 0.0}, kPi});
    RobotCommand push;
    push.walk = {0.25, 0.0, 0.0};
    step_n(w, 30 * 60, push);
    REQUIRE(w.robot(Side::own, 1).falls + w.robot(Side::own, 2).falls == 0);
  }
  p.fall.contact_rate_per_s = 0.3;
  SoccerWorld w(p, 4);
  w.start_playing();
  // Kept touching for 60 s (re-placed every tick): each upright robot falls at 0.3 per second,
  // i.e. after ~3.3 s upright, then lies 5-10 s: about 5.5 falls per robot.
  for (int i = 0; i < 30 * 60; ++i) {
    w.place_robot(Side::own, 2, {{-1.0, 0.0}, 0.0});
    w.place_robot(Side::own, 1, {{-0.75, 0.0}, kPi});
    step_n(w, 1);
  }
  const int falls = w.robot(Side::own, 1).falls + w.robot(Side::own, 2).falls;
  REQUIRE(falls >= 6);
  REQUIRE(falls <= 18);
}

TEST_CASE("robots are pushed apart and never overlap after a step") {
  SimParams p;
  p.own_players = 2;
  p.opponent_players = 2;
  p.fall.rate_per_min = 0.0;
  p.fall.contact_rate_per_s = 0.0;
  p.penalty.enabled = false;
  SoccerWorld w(p, 5);
  w.start_playing();
  w.place_robot(Side::own, 2, {{0.0, 1.0}, 0.0});
  w.place_robot(Side::opponent, 2, {{0.5, 1.0}, kPi});
  std::vector<RobotCommand> own(2), opp(2);
  own[1].walk = {0.25, 0.0, 0.0};
  opp[1].walk = {0.25, 0.0, 0.0};
  for (int i = 0; i < 120; ++i) {
    w.step(own, opp);
    const double d =
        distance(w.robot(Side::own, 2).pose.position, w.robot(Side::opponent, 2).pose.position);
    // Two robots pushing head-on at full speed close at most 2 * v * h per sub-step.
    REQUIRE(d >= 2 * p.walk.robot_radius - 2 * p.walk.forward_max * p.dt() / p.substeps - 1e-9);
  }
  REQUIRE(w.robot(Side::own, 2).in_contact);
}

TEST_CASE("penalty: out for the configured time / back on the touch line facing the field") {
  SimParams p = lone_goalie();
  p.fall.rate_per_min = 0.0;
  SoccerWorld w(p, 6);
  w.start_playing();
  w.set_ball({1.0, 2.0}, {});
  w.force_penalty(Side::own, 1);
  REQUIRE(w.robot(Side::own, 1).status == BodyStatus::penalized);
  REQUIRE_FALSE(w.robot(Side::own, 1).on_field());
  const double t0 = w.time();
  while (w.robot(Side::own, 1).status == BodyStatus::penalized) step_n(w, 1);
  REQUIRE(w.time() - t0 >= p.penalty.duration);
  REQUIRE(w.time() - t0 <= p.penalty.duration + 2.5 * p.dt());
  const Pose2 pose = w.robot(Side::own, 1).pose;
  REQUIRE(pose.position.x == Approx(-p.field.half_length() + p.field.penalty_mark_distance));
  REQUIRE(pose.position.y == Approx(-p.field.half_width()));  // the side away from the ball
  REQUIRE(pose.heading == Approx(kPi / 2));                   // facing into the field
  REQUIRE(w.robot(Side::own, 1).placements == 1);
  REQUIRE(w.robot(Side::own, 1).penalties == 1);
}

TEST_CASE("leaving the field is penalised") {
  SimParams p = lone_goalie();
  p.fall.rate_per_min = 0.0;
  SoccerWorld w(p, 7);
  w.start_playing();
  w.place_robot(Side::own, 1, {{0.0, p.field.half_width() - 0.1}, kPi / 2});
  RobotCommand out;
  out.walk = {0.25, 0.0, 0.0};
  int ticks = 0;
  while (w.robot(Side::own, 1).on_field() && ticks < 300) {
    step_n(w, 1, out);
    ++ticks;
  }
  REQUIRE(w.robot(Side::own, 1).status == BodyStatus::penalized);
  // 0.1 m to the line + 0.3 m margin at 0.25 m/s: about 1.6 s.
  REQUIRE(ticks * p.dt() == Approx(1.6).margin(0.1));
}

TEST_CASE("a goal counts / resets to ready with the ball at the centre and the other kick-off") {
  SimParams p = lone_goalie();
  SoccerWorld w(p, 8);
  w.start_playing();
  REQUIRE(w.kickoff_side() == Side::own);
  w.set_ball({4.3, 0.2}, {1.5, 0.0});
  for (int i = 0; i < 30 && w.score(Side::own) == 0; ++i) step_n(w, 1);
  REQUIRE(w.score(Side::own) == 1);
  REQUIRE(w.score(Side::opponent) == 0);
  REQUIRE(w.game_state() == GameState::ready);
  REQUIRE(w.ball().position == Vec2{});
  REQUIRE(w.kickoff_side() == Side::opponent);
}

TEST_CASE("ball out: touch line / goal kick and corner kick placements") {
  SimParams p = lone_goalie();
  SoccerWorld w(p, 9);
  w.start_playing();
  const FieldDimensions& f = p.field;
  // Touch line, last touched by us: 1 m back towards our goal, 0.1 m inside.
  w.set_ball({0.5, 2.9}, {0.0, 1.0});
  step_n(w, 10);
  REQUIRE(w.ball().position.x == Approx(-0.5).margin(1e-9));
  REQUIRE(w.ball().position.y == Approx(f.half_width() - 0.1));
  REQUIRE(w.ball().velocity == Vec2{});
  // Over their goal line outside the posts, last touched by us (attackers): goal kick.
  w.set_ball({4.4, 1.5}, {1.0, 0.0});
  step_n(w, 10);
  REQUIRE(w.ball().position.x == Approx(f.half_length() - f.goal_area_length));
  REQUIRE(w.ball().position.y == Approx(f.goal_area_width / 2));
  // Over our goal line, last touched by us (defenders): corner for them.
  w.set_ball({-4.4, -1.5}, {-1.0, 0.0});
  step_n(w, 10);
  REQUIRE(w.ball().position.x == Approx(-f.half_length() + 0.1));
  REQUIRE(w.ball().position.y == Approx(-f.half_width() + 0.1));
  REQUIRE(w.score(Side::own) + w.score(Side::opponent) == 0);
}

TEST_CASE("a kick connects only when the robot is truly at the ball") {
  SimParams p = lone_goalie();
  p.fall.rate_per_min = 0.0;
  p.kick.duration_min = p.kick.duration_max = 1.5;
  p.kick.direction_stddev = 0.0;
  p.kick.speed_stddev = 0.0;
  SoccerWorld w(p, 10);
  w.start_playing();
  const double gap = p.walk.robot_radius + p.ball.radius + 0.03;
  w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.0});
  w.set_ball({-2.0 + gap, 0.0}, {});
  RobotCommand kick;
  kick.kick = true;
  kick.kick_direction = 0.2;
  step_n(w, 1, kick);
  REQUIRE(w.robot(Side::own, 1).status == BodyStatus::kicking);
  // Standing for the kick's duration; the ball leaves at its end.
  step_n(w, 44);
  REQUIRE(w.ball().velocity.norm() == 0.0);
  step_n(w, 2);
  REQUIRE(w.ball().velocity.norm() ==
          Approx(p.kick.speed_mean - p.ball.deceleration * p.dt()).margin(0.05));
  REQUIRE(w.ball().velocity.angle() == Approx(0.2).margin(1e-9));
  REQUIRE(w.robot(Side::own, 1).kicks_connected == 1);

  // Same kick with the ball 0.5 m away: the motion runs, the ball does not move.
  w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.0});
  w.set_ball({-1.5, 0.0}, {});
  step_n(w, 1, kick);
  step_n(w, 60);
  REQUIRE(w.ball().velocity.norm() == 0.0);
  REQUIRE(w.robot(Side::own, 1).kicks == 2);
  REQUIRE(w.robot(Side::own, 1).kicks_connected == 1);
}

TEST_CASE("game flow: ready / set / playing / halves of playing time / finished") {
  SimParams p;
  p.own_players = 3;
  p.opponent_players = 2;
  p.game.half_minutes = 0.05;  // 3 s of play per half
  p.fall.rate_per_min = 0.0;
  SoccerWorld w(p, 11);
  REQUIRE(w.game_state() == GameState::ready);
  // Everyone starts on the spot: set at the first step, playing after set_s.
  step_n(w, 1);
  REQUIRE(w.game_state() == GameState::set);
  int ticks = 0;
  while (w.game_state() == GameState::set) {
    step_n(w, 1);
    ++ticks;
  }
  REQUIRE(w.game_state() == GameState::playing);
  REQUIRE(ticks * p.dt() == Approx(p.game.set_s).margin(1.5 * p.dt()));
  while (w.half() == 0) step_n(w, 1);
  REQUIRE(w.playing_time() == Approx(3.0).margin(1e-6));
  REQUIRE(w.game_state() == GameState::ready);
  REQUIRE(w.kickoff_side() == Side::opponent);
  while (!w.finished()) step_n(w, 1);
  REQUIRE(w.playing_time() == Approx(6.0).margin(1e-6));
  // Kick-off spots: the taker of the kicking team at the ball, the other team outside the circle.
  const Pose2 taker = w.kickoff_pose(Side::opponent, 2);
  REQUIRE(taker.position.x > 0.0);
  REQUIRE(taker.position.x < p.field.centre_circle_radius);
  REQUIRE(w.kickoff_pose(Side::own, 3).position.x <= -p.field.centre_circle_radius);
}

TEST_CASE("invalid parameters and commands are refused with a clear error") {
  SimParams p;
  p.own_players = 8;
  REQUIRE_THROWS_WITH(SoccerWorld(p, 1), Catch::Contains("own_players"));
  p = SimParams{};
  p.tick_hz = 0.0;
  REQUIRE_THROWS_WITH(SoccerWorld(p, 1), Catch::Contains("tick_hz"));
  p = SimParams{};
  p.kick.duration_min = 3.0;
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains("kick.duration_min"));
  p = SimParams{};
  p.field.length = -1.0;
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains("SimParams.field"));

  SoccerWorld w(SimParams{}, 1);
  std::vector<RobotCommand> own(7), opp(6);
  REQUIRE_THROWS_AS(w.step(own, opp), std::invalid_argument);
  opp.resize(7);
  own[2].walk.forward = std::nan("");
  REQUIRE_THROWS_WITH(w.step(own, opp), Catch::Contains("not finite"));
  REQUIRE_THROWS_AS(w.robot(Side::own, 8), std::out_of_range);
}

TEST_CASE("the world is deterministic from its seed") {
  SimParams p;
  auto run = [&](std::uint64_t seed) {
    SoccerWorld w(p, seed);
    w.start_playing();
    std::vector<RobotCommand> own(7), opp(7);
    for (auto& c : own) c.walk = {0.2, 0.05, 0.3};
    for (auto& c : opp) c.walk = {0.2, -0.05, -0.2};
    for (int i = 0; i < 3000; ++i) w.step(own, opp);
    std::vector<double> out;
    for (Side s : {Side::own, Side::opponent}) {
      for (const RobotBody& r : w.robots(s)) {
        out.push_back(r.pose.position.x);
        out.push_back(r.pose.position.y);
        out.push_back(r.falls);
        out.push_back(r.penalties);
      }
    }
    return out;
  };
  REQUIRE(run(42) == run(42));
  REQUIRE(run(42) != run(43));
}
