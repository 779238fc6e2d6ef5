// Roles (names, ids) and the candidate tasks with their target functions.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "tacit/core/roles.hpp"
#include "tacit/core/tasks.hpp"

using namespace tacit;

namespace {

DistributedWorldModel dwm_with_ball(Vec2 b) {
  DistributedWorldModel d;
  d.ball.valid = true;
  d.ball.confidence = 1.0;
  d.ball.position = b;
  return d;
}

const Task& by_name(const std::vector<Task>& ts, const std::string& name) {
  const auto it = std::find_if(ts.begin(), ts.end(), [&](const Task& t) { return t.name == name; });
  REQUIRE(it != ts.end());
  return *it;
}

void check_vec(Vec2 got, Vec2 want) {
  CHECK(got.x == Approx(want.x).margin(1e-12));
  CHECK(got.y == Approx(want.y).margin(1e-12));
}

}  // namespace

TEST_CASE("role names round-trip and unknown names are rejected") {
  const char* names[] = {"goalie",    "striker", "defender1", "jolly",
                         "defender2", "libero",  "supporter"};
  for (std::size_t i = 0; i < kRoleCount; ++i) {
    CHECK(to_string(kAllRoles[i]) == names[i]);
    CHECK(role_from_string(names[i]) == kAllRoles[i]);
    CHECK(to_role_id(kAllRoles[i]) == static_cast<RoleId>(i));
    CHECK(role_from_id(static_cast<RoleId>(i)) == kAllRoles[i]);
  }
  CHECK_FALSE(role_from_string("Striker").has_value());
  CHECK_FALSE(role_from_string("").has_value());
  CHECK_FALSE(role_from_string("defender").has_value());
  CHECK_FALSE(role_from_id(kNoRole).has_value());
  CHECK_FALSE(role_from_id(7).has_value());
  CHECK(to_role_id(std::optional<Role>{}) == kNoRole);
  CHECK(to_string(static_cast<Role>(42)) == "invalid");
}

TEST_CASE("make_tasks gives M > N candidates in rank order / goalie first / all roles present") {
  const ContextProfiles profiles;
  const std::vector<Task> ts = make_tasks(dwm_with_ball({1.0, 0.5}), Context::attack,
                                          profiles.attack, FieldDimensions{}, TaskParams{});
  CHECK(ts.size() == 11);  // goalie + 6 primaries + 4 alternatives > 7 robots
  CHECK(ts.front().role == Role::goalie);
  std::set<Role> roles;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    CHECK(ts[i].rank == static_cast<int>(i));
    roles.insert(ts[i].role);
    if (ts[i].variant == 0) CHECK(ts[i].name == to_string(ts[i].role));
  }
  CHECK(roles.size() == kRoleCount);
  // Field roles follow the attack priority: striker, defender1, jolly(+alt), defender2(+alt), ...
  const std::vector<std::string> want = {
      "goalie",           "striker",   "defender1",           "jolly",
      "jolly_centre",     "defender2", "defender2_ball_side", "libero",
      "libero_ball_side", "supporter", "second_forward"};
  for (std::size_t i = 0; i < want.size(); ++i) CHECK(ts[i].name == want[i]);
  // Defend profile: defender2 and libero move before jolly.
  const std::vector<Task> td = make_tasks(dwm_with_ball({1.0, 0.5}), Context::defend,
                                          profiles.defend, FieldDimensions{}, TaskParams{});
  CHECK(td[3].name == "defender2");
  CHECK(td[5].name == "libero");
  CHECK(td[7].name == "jolly");
}

TEST_CASE("role targets: exact values with the ball on the centre spot") {
  const FieldDimensions f;
  const TaskParams p;
  const std::vector<Task> ts =
      make_tasks(dwm_with_ball({0.0, 0.0}), Context::attack, ContextProfiles{}.attack, f, p);
  check_vec(by_name(ts, "goalie").target, {-4.0, 0.0});
  check_vec(by_name(ts, "striker").target, {-0.25, 0.0});
  check_vec(by_name(ts, "defender1").target, {-4.5 + 2.2, 0.0});   // min(2.2, 4.5 − 0.8)
  check_vec(by_name(ts, "defender2").target, {-4.5 + 1.6, -0.8});  // other side (s = +1)
  check_vec(by_name(ts, "defender2_ball_side").target, {-4.5 + 1.6, 0.8});
  check_vec(by_name(ts, "jolly").target, {1.5, -1.8});
  check_vec(by_name(ts, "jolly_centre").target, {2.0, 0.0});
  check_vec(by_name(ts, "libero").target, {-4.5 + 1.65 + 0.5, 0.0});
  check_vec(by_name(ts, "libero_ball_side").target, {-4.5 + 1.65 + 0.5, 1.5});
  check_vec(by_name(ts, "supporter").target, {-0.25 - 1.2, -0.5});
  check_vec(by_name(ts, "second_forward").target, {2.0, 1.2});
  CHECK(role_target(Role::jolly, {0.0, 0.0}, Context::attack, f, p).y == Approx(-1.8));
}

TEST_CASE("role targets: geometry relations for an off-centre ball") {
  const FieldDimensions f;
  const TaskParams p;
  const Vec2 b{1.0, -1.2};
  const Vec2 goal = f.own_goal();
  const std::vector<Task> ts =
      make_tasks(dwm_with_ball(b), Context::attack, ContextProfiles{}.attack, f, p);
  // Striker: behind the ball on the line ball → opponent goal, 0.25 m from the ball.
  const Vec2 s = by_name(ts, "striker").target;
  CHECK(distance(s, b) == Approx(0.25));
  CHECK(std::abs((b - s).normalized().cross((f.opponent_goal() - b).normalized())) < 1e-12);
  // Defender1 on the segment own goal → ball.
  const Vec2 d1 = by_name(ts, "defender1").target;
  CHECK(std::abs((d1 - goal).cross(b - goal)) < 1e-9);
  CHECK(distance(d1, goal) == Approx(2.2));
  // Defender2 is deeper than defender1, on the other side (ball at y < 0).
  const Vec2 d2 = by_name(ts, "defender2").target;
  CHECK(d2.x < d1.x);
  CHECK(d2.y > by_name(ts, "defender2_ball_side").target.y);
  // Jolly: ahead of the ball, other side.
  const Vec2 j = by_name(ts, "jolly").target;
  CHECK(j.x == Approx(b.x + 1.5));
  CHECK(j.y == Approx(1.8));
  // Supporter behind the striker.
  CHECK(by_name(ts, "supporter").target.x < s.x);
  // Goalie in its goal area.
  const Vec2 g = by_name(ts, "goalie").target;
  CHECK(g.x >= -4.5);
  CHECK(g.x <= -4.5 + f.goal_area_length);
  CHECK(std::abs(g.y) <= f.goal_width / 2.0);
}

TEST_CASE("defend context pulls defenders back and forward spots in") {
  const FieldDimensions f;
  const TaskParams p;
  const Vec2 b{0.0, 0.0};
  CHECK(role_target(Role::defender1, b, Context::defend, f, p).x == Approx(-4.5 + 2.2 * 0.8));
  CHECK(role_target(Role::jolly, b, Context::ball_lost, f, p).x == Approx(1.5));
  CHECK(role_target(Role::defender1, b, Context::ball_lost, f, p).x == Approx(-4.5 + 2.2));
}

TEST_CASE("in defence the jolly blocks the shot line, between defender1 and the ball") {
  const FieldDimensions f;
  TaskParams p;
  // Ball far: d1 = 2.2·0.8 = 1.76, the jolly 0.7 m in front of it on the line to the ball.
  const Vec2 j = role_target(Role::jolly, {0.0, 0.0}, Context::defend, f, p);
  CHECK(j.x == Approx(-4.5 + 1.76 + 0.7));
  CHECK(j.y == Approx(0.0));
  // Ball near: never nearer the ball than defender_ball_gap / 2 (0.4 m) ...
  const Vec2 b{-3.0, 1.0};
  const Vec2 g = f.own_goal();
  const Vec2 near = role_target(Role::jolly, b, Context::defend, f, p);
  CHECK(distance(near, b) == Approx(0.4));
  CHECK(std::abs((near - g).cross(b - g)) < 1e-9);  // on the ball-goal line
  // ... nor behind defender1 (the ball within its minimum depth: both on one spot).
  const Vec2 close{-4.2, 0.0};
  CHECK(distance(role_target(Role::jolly, close, Context::defend, f, p),
                 role_target(Role::defender1, close, Context::defend, f, p)) == Approx(0.0));
  // defend_jolly_gap = 0: SPQR's forward jolly, its offset shrunk by fs = 0.4.
  p.defend_jolly_gap = 0.0;
  CHECK(role_target(Role::jolly, {0.0, 0.0}, Context::defend, f, p).x == Approx(1.5 * 0.4));
  p.defend_jolly_gap = -0.1;
  CHECK_THROWS_AS(validate(p, f), std::invalid_argument);
}

TEST_CASE("targets are clamped into the field / also for a ball outside it") {
  const FieldDimensions f;
  const TaskParams p;
  for (Vec2 b : {Vec2{4.5, 3.0}, Vec2{7.0, -5.0}, Vec2{-4.5, 0.0}, Vec2{-6.0, 2.9}}) {
    const std::vector<Task> ts =
        make_tasks(dwm_with_ball(b), Context::attack, ContextProfiles{}.attack, f, p);
    for (const Task& t : ts) {
      INFO(t.name << " for ball " << b.x << "," << b.y);
      CHECK(f.inside(t.target, -p.field_margin + 1e-12));
    }
  }
  CHECK(role_target(Role::jolly, {4.5, 3.0}, Context::attack, f, p).x == Approx(4.3));
  CHECK(clamp_to_field({10.0, -10.0}, f, 0.5).x == 4.0);
  CHECK(clamp_to_field({10.0, -10.0}, f, 0.5).y == -2.5);
}

TEST_CASE("bad input to the target functions is rejected") {
  const FieldDimensions f;
  TaskParams p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(role_target(Role::striker, {nan, 0.0}, Context::attack, f, p),
                  std::invalid_argument);
  CHECK_THROWS_AS(
      make_tasks(dwm_with_ball({0.0, nan}), Context::attack, ContextProfiles{}.attack, f, p),
      std::invalid_argument);
  CHECK_NOTHROW(validate(p, f));
  p.jolly_y = -1.0;
  CHECK_THROWS_AS(validate(p, f), std::invalid_argument);
  p = TaskParams{};
  p.field_margin = 3.0;
  CHECK_THROWS_AS(validate(p, f), std::invalid_argument);
  FieldDimensions bad;
  bad.length = 0.0;
  CHECK_THROWS_AS(validate(TaskParams{}, bad), std::invalid_argument);
}
