// The striker rule (striker.hpp): time to the ball by hand, the choice among candidates, the
// parameters' validation; and coordinate()'s `striker` argument: the robot chosen beforehand gets
// the striker's column, the others are auctioned as without it.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tacit/core/coordinate.hpp"
#include "tacit/core/striker.hpp"

using namespace tacit;

namespace {

constexpr double kPi = 3.141592653589793;
const Vec2 kGoal{4.5, 0.0};  // the opponent goal of the default field

StrikerCandidate candidate(RobotId robot, Vec2 at, double heading, Vec2 ball,
                           bool sees_ball = true) {
  StrikerCandidate c;
  c.robot = robot;
  c.pose = {at, heading};
  c.sees_ball = sees_ball;
  c.ball = ball;
  return c;
}

/// The message of the std::invalid_argument `params.validate()` throws ("" if none).
std::string validate_message(const StrikerParams& params) {
  try {
    params.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

AgentState agent(RobotId id, Vec2 at, double heading = 0.0) {
  AgentState a;
  a.robot = id;
  a.pose.position = at;
  a.pose.heading = heading;
  a.active = true;
  return a;
}

/// 7 robots, ball at (1.0, 0.5), two opponents (as test_coordinate.cpp's match).
DistributedWorldModel match_dwm() {
  DistributedWorldModel d;
  d.time = 100.0;
  d.ball.valid = true;
  d.ball.confidence = 0.9;
  d.ball.position = {1.0, 0.5};
  d.team = {agent(1, {-4.2, 0.0}),       agent(2, {0.6, 0.4}, 0.3), agent(3, {-2.0, 0.5}),
            agent(4, {1.5, -2.0}, 1.0),  agent(5, {-3.0, -1.0}),    agent(6, {-2.5, 1.5}),
            agent(7, {-0.5, -0.5}, -0.4)};
  ObstacleBelief o;
  o.position = {2.5, 1.0};
  o.heading = kPi;
  o.confidence = 0.8;
  d.obstacles = {o};
  o.position = {0.0, -1.5};
  o.heading = 0.5 * kPi;
  d.obstacles.push_back(o);
  return d;
}

std::vector<AsymmetricSite> sites_of(const DistributedWorldModel& d) {
  std::vector<AsymmetricSite> s;
  for (const ObstacleBelief& o : d.obstacles)
    s.push_back({o.position, Vec2::from_polar(1.0, o.heading), 0.6});
  return s;
}

std::size_t row_of(const TeamAssignment& t, RobotId robot) {
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (t.rows[i] == robot) return i;
  FAIL("robot " << robot << " is not a UEM row");
  return 0;
}

/// `m` without row `row` and column 0.
UtilityMatrix without(const UtilityMatrix& m, std::size_t row) {
  UtilityMatrix out(m.rows() - 1, m.cols() - 1);
  for (Eigen::Index i = 0, k = 0; i < m.rows(); ++i) {
    if (static_cast<std::size_t>(i) == row) continue;
    for (Eigen::Index j = 1; j < m.cols(); ++j) out(k, j - 1) = m(i, j);
    ++k;
  }
  return out;
}

void check_same(const TeamAssignment& a, const TeamAssignment& b) {
  CHECK(a.rows == b.rows);
  CHECK(a.selected == b.selected);
  REQUIRE(a.uem.rows() == b.uem.rows());
  REQUIRE(a.uem.cols() == b.uem.cols());
  CHECK((a.uem.array() == b.uem.array()).all());
  CHECK(a.assignment == b.assignment);
  CHECK(a.agents == b.agents);
  CHECK(a.persistence == b.persistence);
}

}  // namespace

TEST_CASE("time_to_ball: walk to the kick pose behind the ball at walk_speed") {
  const StrikerParams p;  // walk 0.25 m/s, turn 1 rad/s, behind 0.25 m
  // Ball (2, 0) on the line to the goal: kick pose (1.75, 0), 1.75 m away, facing the ball.
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, 0.0, {2.0, 0.0}), kGoal, p) ==
        Approx(7.0).epsilon(1e-12));
  // Behind means away from the goal: a robot beyond the ball walks round it (2.25 m).
  CHECK(time_to_ball(candidate(2, {4.0, 0.0}, kPi, {2.0, 0.0}), kGoal, p) ==
        Approx(9.0).epsilon(1e-12));
  // The goal straight "above" the ball: the kick pose is below it, (2, -0.25); 1 m to walk.
  CHECK(time_to_ball(candidate(2, {2.0, -1.25}, kPi / 2, {2.0, 0.0}), {2.0, 3.0}, p) ==
        Approx(4.0).epsilon(1e-12));
  // Robot on the ball: the kick pose is `behind` away, no turn (no direction to the ball).
  CHECK(time_to_ball(candidate(2, {2.0, 0.0}, 1.0, {2.0, 0.0}), kGoal, p) ==
        Approx(1.0).epsilon(1e-12));
  // Ball on the goal point: no direction to the goal, the kick pose is the ball.
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, 0.0, kGoal), kGoal, p) == 18.0);
  // behind = 0: the ball itself.
  StrikerParams q = p;
  q.behind = 0.0;
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, 0.0, {2.0, 0.0}), kGoal, q) == 8.0);
}

TEST_CASE("time_to_ball: the turn to face the ball at turn_speed (shortest way round)") {
  const StrikerParams p;
  const Vec2 ball{2.0, 0.0};
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, kPi / 2, ball), kGoal, p) ==
        Approx(7.0 + kPi / 2).epsilon(1e-12));
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, -kPi / 2, ball), kGoal, p) ==
        Approx(7.0 + kPi / 2).epsilon(1e-12));
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, 1.5 * kPi, ball), kGoal, p) ==
        Approx(7.0 + kPi / 2).epsilon(1e-12));  // −π/2, not 3π/2
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, kPi, ball), kGoal, p) ==
        Approx(7.0 + kPi).epsilon(1e-12));
  StrikerParams q;
  q.walk_speed = 0.5;
  q.turn_speed = 2.0;
  q.behind = 0.5;
  // Kick pose (1.5, 0): 3 s; facing away: π / 2 rad/s.
  CHECK(time_to_ball(candidate(2, {0.0, 0.0}, kPi, ball), kGoal, q) ==
        Approx(3.0 + kPi / 2).epsilon(1e-12));
}

TEST_CASE("time_to_ball: no ball penalty / stay bonus / bonus") {
  StrikerParams p;  // no_ball_penalty 3 (the default), stay_bonus 1.5
  p.stay_bonus = 1.5;
  // Robot at the ball's height, the kick pose (1.5, 0) exactly 1.5 m ahead: 6 s.
  StrikerCandidate c = candidate(2, {0.0, 0.0}, 0.0, {1.75, 0.0});
  const Vec2 goal{2.75, 0.0};  // 1 m beyond the ball: the kick pose is exact
  REQUIRE(time_to_ball(c, goal, p) == 6.0);
  c.sees_ball = false;
  CHECK(time_to_ball(c, goal, p) == 9.0);
  c.holds_striker = true;  // a striker that lost the ball keeps no bonus
  CHECK(time_to_ball(c, goal, p) == 9.0);
  c.bonus = 0.5;
  CHECK(time_to_ball(c, goal, p) == 8.5);
  c.sees_ball = true;  // one that sees it does
  CHECK(time_to_ball(c, goal, p) == 4.0);
  StrikerParams q;
  q.no_ball_penalty = 0.0;
  q.stay_bonus = 0.0;
  CHECK(time_to_ball(c, goal, q) == 5.5);  // only the caller's bonus is left
}

TEST_CASE("choose_striker: the least time wins") {
  const StrikerParams p;
  const Vec2 ball{2.0, 0.0};
  const std::vector<StrikerCandidate> c = {candidate(4, {-1.0, 0.0}, 0.0, ball),
                                           candidate(2, {0.5, 0.0}, 0.0, ball),
                                           candidate(3, {1.0, 0.0}, kPi, ball)};
  // 2: 1.25 m → 5 s; 3: 0.75 m → 3 s + π s of turn = 6.14 s; 4: 11 s.
  CHECK(choose_striker(c, kGoal, p) == 2);
  StrikerParams fast_turn = p;
  fast_turn.turn_speed = 10.0;  // 3: 3.31 s
  CHECK(choose_striker(c, kGoal, fast_turn) == 3);
}

TEST_CASE("choose_striker: equal times go to the lower robot id") {
  const StrikerParams p;
  const Vec2 ball{2.0, 0.0};
  // Mirror images about the ball-goal line: the same distance and turn.
  const StrikerCandidate a = candidate(5, {0.0, 1.0}, 0.0, ball);
  const StrikerCandidate b = candidate(3, {0.0, -1.0}, 0.0, ball);
  REQUIRE(time_to_ball(a, kGoal, p) == time_to_ball(b, kGoal, p));
  CHECK(choose_striker(std::vector{a, b}, kGoal, p) == 3);
  CHECK(choose_striker(std::vector{b, a}, kGoal, p) == 3);
}

TEST_CASE("choose_striker: the stay bonus and the no-ball penalty move the choice") {
  StrikerParams p;
  p.stay_bonus = 1.5;
  const Vec2 ball{2.0, 0.0};
  StrikerCandidate near = candidate(2, {1.0, 0.0}, 0.0, ball);  // 3 s
  StrikerCandidate far = candidate(3, {0.5, 0.0}, 0.0, ball);   // 5 s
  CHECK(choose_striker(std::vector{near, far}, kGoal, p) == 2);
  far.holds_striker = true;  // 3.5 s: still slower
  CHECK(choose_striker(std::vector{near, far}, kGoal, p) == 2);
  near.sees_ball = false;  // 6 s
  CHECK(choose_striker(std::vector{near, far}, kGoal, p) == 3);
  // A time below zero is a time like any other.
  far.bonus = 10.0;
  CHECK(time_to_ball(far, kGoal, p) < 0.0);
  CHECK(choose_striker(std::vector{near, far}, kGoal, p) == 3);
}

TEST_CASE("choose_striker: non-finite candidates are skipped / none gives nullopt") {
  const StrikerParams p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vec2 ball{2.0, 0.0};
  CHECK_FALSE(choose_striker({}, kGoal, p).has_value());
  const StrikerCandidate good = candidate(6, {-2.0, 0.0}, 0.0, ball);
  // Each bad one would win by far if it counted.
  std::vector<StrikerCandidate> bad = {
      candidate(1, {nan, 0.0}, 0.0, ball), candidate(2, {1.9, inf}, 0.0, ball),
      candidate(3, {1.7, 0.0}, nan, ball), candidate(4, {1.7, 0.0}, inf, ball),
      candidate(5, {1.7, 0.0}, 0.0, {nan, 0.0})};
  bad.push_back(candidate(7, {1.7, 0.0}, 0.0, {2.0, -inf}));
  CHECK_FALSE(choose_striker(bad, kGoal, p).has_value());
  bad.push_back(good);
  CHECK(choose_striker(bad, kGoal, p) == 6);
}

TEST_CASE("StrikerParams::validate names the bad field / choose_striker refuses bad params") {
  CHECK(validate_message(StrikerParams{}) == "");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    double StrikerParams::*field;
    double value;
    const char* name;
  };
  const std::vector<Bad> bad = {
      {&StrikerParams::walk_speed, 0.0, "walk_speed"},
      {&StrikerParams::walk_speed, -0.25, "walk_speed"},
      {&StrikerParams::walk_speed, nan, "walk_speed"},
      {&StrikerParams::walk_speed, inf, "walk_speed"},
      {&StrikerParams::turn_speed, 0.0, "turn_speed"},
      {&StrikerParams::turn_speed, inf, "turn_speed"},
      {&StrikerParams::behind, -0.01, "behind"},
      {&StrikerParams::behind, nan, "behind"},
      {&StrikerParams::stay_bonus, -1.0, "stay_bonus"},
      {&StrikerParams::stay_bonus, inf, "stay_bonus"},
      {&StrikerParams::no_ball_penalty, -1.0, "no_ball_penalty"},
      {&StrikerParams::no_ball_penalty, nan, "no_ball_penalty"},
      {&StrikerParams::event_margin, -0.5, "event_margin"},
      {&StrikerParams::event_margin, inf, "event_margin"},
  };
  for (const Bad& b : bad) {
    StrikerParams p;
    p.*b.field = b.value;
    INFO(b.name << " = " << b.value);
    const std::string what = validate_message(p);
    CHECK(what.find(std::string("StrikerParams.") + b.name) != std::string::npos);
    CHECK_THROWS_AS(choose_striker({}, kGoal, p), std::invalid_argument);
  }
  // Zero is fine where the rule says >= 0.
  StrikerParams zero;
  zero.behind = 0.0;
  zero.stay_bonus = 0.0;
  zero.no_ball_penalty = 0.0;
  zero.event_margin = 0.0;
  CHECK(validate_message(zero) == "");
}

TEST_CASE("coordinate: the given striker gets column 0 and the rest is auctioned as without it") {
  const DistributedWorldModel d = match_dwm();
  const CoordinationParams params;
  const TeamAssignment base = coordinate(d, {}, {}, params, {}, 100.0, Method::greedy);
  REQUIRE(base.columns[0].role == Role::striker);
  REQUIRE(base.find(2)->role == Role::striker);  // robot 2 stands behind the ball
  const std::size_t r6 = row_of(base, 6), r2 = row_of(base, 2);
  REQUIRE(base.uem(static_cast<Eigen::Index>(r6), 0) < base.uem(static_cast<Eigen::Index>(r2), 0));

  const TeamAssignment t = coordinate(d, {}, {}, params, {}, 100.0, Method::greedy, 6);
  CHECK(t.rows == base.rows);
  CHECK(t.selected == base.selected);
  CHECK(t.assignment.task_of_agent[r6] == 0);
  CHECK(t.assignment.agent_of_task(0) == static_cast<int>(r6));
  CHECK(t.find(6)->role == Role::striker);
  CHECK(t.find(6)->target == t.columns[0].target);
  CHECK(t.persistence.find(6)->role == Role::striker);
  CHECK(t.find(1)->role == Role::goalie);
  // The others: the priority greedy on the UEM without robot 6 and the striker's column.
  const Assignment rest = assign_priority_greedy(without(base.uem, r6));
  for (std::size_t i = 0, k = 0; i < t.rows.size(); ++i) {
    if (i == r6) continue;
    INFO("robot " << t.rows[i]);
    CHECK(t.assignment.task_of_agent[i] == rest.task_of_agent[k] + 1);
    ++k;
  }
  CHECK(t.find(2)->role != Role::striker);
  // The total is the sum of the cells (row order), no forced value in it.
  CHECK(t.assignment.total == assignment_total(t.uem, t.assignment.task_of_agent));
  CHECK(t.assignment.total ==
        Approx(rest.total + base.uem(static_cast<Eigen::Index>(r6), 0)).epsilon(1e-12));
  CHECK(t.assignment.total < base.assignment.total);  // the greedy's own choice was better
  CHECK(t.assignment.total <= static_cast<double>(t.rows.size()) * t.uem.maxCoeff());
  CHECK((t.uem.array() == base.uem.array()).all());  // no W: every cell as without the striker
}

TEST_CASE("coordinate: with W the others are auctioned on the corrected UEM") {
  const DistributedWorldModel d = match_dwm();
  const std::vector<AsymmetricSite> sites = sites_of(d);
  const CoordinationParams params;
  // Method::optimal corrects every cell: the fully corrected UEM.
  const TeamAssignment full = coordinate(d, {}, sites, params, {}, 100.0, Method::optimal);
  const TeamAssignment t = coordinate(d, {}, sites, params, {}, 100.0, Method::greedy, 6);
  REQUIRE(t.rows == full.rows);
  const std::size_t r6 = row_of(t, 6);
  CHECK(t.assignment.task_of_agent[r6] == 0);
  const Assignment rest = assign_priority_greedy(without(full.uem, r6));
  for (std::size_t i = 0, k = 0; i < t.rows.size(); ++i) {
    if (i == r6) continue;
    INFO("robot " << t.rows[i]);
    const int col = t.assignment.task_of_agent[i];
    CHECK(col == rest.task_of_agent[k] + 1);
    // The cells the others won are corrected as in the full UEM.
    if (col >= 0)
      CHECK(t.uem(static_cast<Eigen::Index>(i), col) ==
            full.uem(static_cast<Eigen::Index>(i), col));
    ++k;
  }
  CHECK(t.assignment.total == assignment_total(t.uem, t.assignment.task_of_agent));
  CHECK(t.assignment.total < 10.0);
}

TEST_CASE("coordinate: a striker that is not a UEM row changes nothing") {
  DistributedWorldModel d = match_dwm();
  d.team[4].fallen = true;  // robot 5
  const std::vector<AsymmetricSite> sites = sites_of(d);
  const CoordinationParams params;
  const TeamAssignment base = coordinate(d, {}, sites, params, {}, 100.0, Method::greedy);
  for (RobotId striker : {1, 5, 0, 8, 42, -3}) {  // the goalie, fallen, unknown ids
    INFO("striker " << striker);
    check_same(coordinate(d, {}, sites, params, {}, 100.0, Method::greedy, striker), base);
  }
}

TEST_CASE("coordinate: the striker the auction picks anyway gives the same result (no W)") {
  const DistributedWorldModel d = match_dwm();
  const CoordinationParams params;
  const TeamAssignment base = coordinate(d, {}, {}, params, {}, 100.0, Method::greedy);
  REQUIRE(base.find(2)->role == Role::striker);
  check_same(coordinate(d, {}, {}, params, {}, 100.0, Method::greedy, 2), base);
}

TEST_CASE("coordinate: Method::optimal ignores the striker") {
  const DistributedWorldModel d = match_dwm();
  const std::vector<AsymmetricSite> sites = sites_of(d);
  const CoordinationParams params;
  const TeamAssignment base = coordinate(d, {}, sites, params, {}, 100.0, Method::optimal);
  REQUIRE(base.find(6)->role != Role::striker);
  check_same(coordinate(d, {}, sites, params, {}, 100.0, Method::optimal, 6), base);
}
