#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "tacit/core/world_merge.hpp"

using namespace tacit;

namespace {

BallBelief ball(Vec2 p, double conf, Vec2 v = {}, double var = 0.01) {
  BallBelief b;
  b.valid = true;
  b.position = p;
  b.velocity = v;
  b.confidence = conf;
  b.position_variance = var;
  b.last_seen = 1.0;
  return b;
}

ObstacleBelief obstacle(Vec2 p, double heading, double conf,
                        ObstacleKind kind = ObstacleKind::opponent) {
  ObstacleBelief o;
  o.position = p;
  o.heading = heading;
  o.confidence = conf;
  o.kind = kind;
  o.last_seen = 2.0;
  return o;
}

TeammateModel teammate(RobotId id, Vec2 pos, double confidence) {
  TeammateModel m;
  m.robot = id;
  m.time = 10.0;
  m.last_event = 9.0;
  m.confidence = confidence;
  m.state.robot = id;
  m.state.pose = {pos, 0.0};
  m.state.stamp = 9.0;
  return m;
}

LocalModel local(RobotId id, Vec2 pos) {
  LocalModel lm;
  lm.time = 10.0;
  lm.self.robot = id;
  lm.self.pose = {pos, 0.0};
  lm.self.stamp = 10.0;
  return lm;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_bits(Vec2 a, Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}

bool identical(const DistributedWorldModel& a, const DistributedWorldModel& b) {
  if (a.team.size() != b.team.size() || a.obstacles.size() != b.obstacles.size()) return false;
  bool ok = same_bits(a.time, b.time) && a.ball.valid == b.ball.valid &&
            same_bits(a.ball.position, b.ball.position) &&
            same_bits(a.ball.velocity, b.ball.velocity) &&
            same_bits(a.ball.confidence, b.ball.confidence) &&
            same_bits(a.ball.position_variance, b.ball.position_variance);
  for (std::size_t i = 0; i < a.team.size(); ++i) {
    ok = ok && a.team[i].robot == b.team[i].robot &&
         same_bits(a.team[i].pose.position, b.team[i].pose.position);
  }
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto& x = a.obstacles[i];
    const auto& y = b.obstacles[i];
    ok = ok && same_bits(x.position, y.position) && same_bits(x.velocity, y.velocity) &&
         same_bits(x.heading, y.heading) && same_bits(x.confidence, y.confidence);
  }
  return ok;
}

}  // namespace

TEST_CASE("f: the outlier ball is rejected (largest consistent group)") {
  LocalModel lm = local(1, {-3, 0});
  lm.ball = ball({1.0, 1.0}, 0.9);
  std::vector<TeammateModel> tms = {teammate(2, {-2, 2}, 1.0), teammate(3, {-2, -2}, 1.0)};
  tms[0].ball = ball({1.1, 1.0}, 0.8);
  tms[1].ball = ball({4.0, -2.0}, 0.95);  // most confident single belief, but alone
  const DistributedWorldModel dwm = merge_world_model(lm, tms);
  REQUIRE(dwm.ball.valid);
  CHECK(dwm.ball.position.x == Approx((0.9 * 1.0 + 0.8 * 1.1) / 1.7));
  CHECK(dwm.ball.position.y == Approx(1.0));
  CHECK(dwm.ball.confidence == Approx(0.9));
  // Invalid and zero-weight beliefs are ignored; none left -> invalid ball.
  LocalModel lm2 = local(1, {0, 0});
  std::vector<TeammateModel> none = {teammate(2, {1, 1}, 0.0)};
  none[0].ball = ball({1.0, 1.0}, 0.9);  // model confidence 0: weight 0
  CHECK_FALSE(merge_world_model(lm2, none).ball.valid);
  CHECK_FALSE(merge_world_ball(lm2, none).valid);
}

TEST_CASE("f: merge_world_ball is the ball of merge_world_model bit for bit / same refusals") {
  LocalModel lm = local(4, {-3, 0});
  lm.ball = ball({1.0, 1.0}, 0.9, {0.3, -0.1}, 0.02);
  std::vector<TeammateModel> tms = {teammate(2, {-2, 2}, 0.7), teammate(6, {-2, -2}, 0.4),
                                    teammate(1, {0, 1}, 0.9)};
  tms[0].ball = ball({1.2, 0.9}, 0.8, {0.1, 0.0}, 0.03);
  tms[1].ball = ball({4.0, -2.0}, 0.95);
  tms[2].ball = ball({0.8, 1.1}, 0.6, {0.0, 0.2}, 0.05);
  tms[2].ball.last_seen = 7.5;
  for (int order = 0; order < 2; ++order) {
    if (order == 1) std::swap(tms[0], tms[2]);
    const BallBelief full = merge_world_model(lm, tms).ball;
    const BallBelief only = merge_world_ball(lm, tms);
    REQUIRE(only.valid == full.valid);
    CHECK(same_bits(only.position, full.position));
    CHECK(same_bits(only.velocity, full.velocity));
    CHECK(same_bits(only.confidence, full.confidence));
    CHECK(same_bits(only.position_variance, full.position_variance));
    CHECK(same_bits(only.last_seen, full.last_seen));
  }
  std::vector<TeammateModel> dup = {teammate(2, {1, 1}, 1.0), teammate(2, {2, 2}, 1.0)};
  CHECK_THROWS_AS(merge_world_ball(lm, dup), std::invalid_argument);
  LocalModel no_id = lm;
  no_id.self.robot = 0;
  CHECK_THROWS_AS(merge_world_ball(no_id, {}), std::invalid_argument);
}

TEST_CASE("f: confidence-weighted ball average / exact on a hand case") {
  LocalModel lm = local(1, {0, 0});
  lm.ball = ball({1.0, 0.0}, 0.75, {0.4, 0.0}, 0.01);
  std::vector<TeammateModel> tms = {teammate(2, {-1, 1}, 0.5)};
  tms[0].ball = ball({1.5, 0.0}, 0.5, {0.8, 0.0}, 0.04);  // weight 0.5 * 0.5 = 0.25
  tms[0].ball.last_seen = 3.0;
  const DistributedWorldModel dwm = merge_world_model(lm, tms);
  REQUIRE(dwm.ball.valid);
  CHECK(dwm.ball.position.x == 1.125);  // (0.75 * 1 + 0.25 * 1.5) / 1
  CHECK(dwm.ball.position.y == 0.0);
  CHECK(dwm.ball.velocity.x == 0.5);  // (0.75 * 0.4 + 0.25 * 0.8) / 1
  CHECK(dwm.ball.confidence == 0.75);
  CHECK(dwm.ball.position_variance == Approx(0.5625 * 0.01 + 0.0625 * 0.04));
  CHECK(dwm.ball.last_seen == 3.0);
}

TEST_CASE("f: opponents seen by 3 models merge to the right count and positions") {
  // True opponents A(1,1), B(2,-1), C(-1,2). Robots 1 (LM), 2, 3 see subsets with small errors;
  // robot 2 also sees robot 3 as an (unknown) obstacle, robot 3 sees a teammate-classified one.
  LocalModel lm = local(1, {-3.0, 0.0});
  lm.obstacles = {obstacle({1.1, 1.0}, 0.0, 0.8), obstacle({2.0, -1.1}, 0.2, 0.6)};
  std::vector<TeammateModel> tms = {teammate(2, {-1.0, -2.0}, 1.0), teammate(3, {0.0, 0.0}, 0.5)};
  tms[0].obstacles = {obstacle({0.9, 1.0}, 0.2, 0.8), obstacle({-1.0, 2.1}, 1.0, 0.9),
                      obstacle({0.1, 0.05}, 0.0, 0.9, ObstacleKind::unknown)};  // = robot 3
  tms[1].obstacles = {obstacle({1.0, 1.1}, 0.1, 1.0), obstacle({2.1, -0.9}, 0.0, 0.8),
                      obstacle({-0.9, 1.9}, 1.2, 0.6),
                      obstacle({-1.0, -2.0}, 0.0, 0.9, ObstacleKind::teammate)};
  const DistributedWorldModel dwm = merge_world_model(lm, tms);
  REQUIRE(dwm.obstacles.size() == 3);
  // Cluster order = first appearance: A (robot 1's first), B, C.
  // A: weights 0.8 (LM), 0.8 (robot 2), 1.0 * 0.5 (robot 3).
  const double wa = 0.8 + 0.8 + 0.5;
  CHECK(dwm.obstacles[0].position.x == Approx((0.8 * 1.1 + 0.8 * 0.9 + 0.5 * 1.0) / wa));
  CHECK(dwm.obstacles[0].position.y == Approx((0.8 * 1.0 + 0.8 * 1.0 + 0.5 * 1.1) / wa));
  CHECK(dwm.obstacles[0].heading ==
        Approx(std::atan2(0.8 * std::sin(0.2) + 0.5 * std::sin(0.1),
                          0.8 + 0.8 * std::cos(0.2) + 0.5 * std::cos(0.1))));
  CHECK(dwm.obstacles[0].confidence == Approx(1.0 - 0.2 * 0.2 * 0.5));
  // B: 0.6 (LM), 0.8 * 0.5.
  CHECK(dwm.obstacles[1].position.x == Approx((0.6 * 2.0 + 0.4 * 2.1) / 1.0));
  CHECK(dwm.obstacles[1].position.y == Approx((0.6 * -1.1 + 0.4 * -0.9) / 1.0));
  // C: 0.9 (robot 2), 0.6 * 0.5.
  CHECK(dwm.obstacles[2].position.x == Approx((0.9 * -1.0 + 0.3 * -0.9) / 1.2));
  CHECK(dwm.obstacles[2].position.y == Approx((0.9 * 2.1 + 0.3 * 1.9) / 1.2));
  for (const ObstacleBelief& o : dwm.obstacles) {
    CHECK(o.kind == ObstacleKind::opponent);
    CHECK(o.track_id == -1);
    CHECK(o.last_seen == 2.0);
  }
  // Team: all three, sorted by id.
  REQUIRE(dwm.team.size() == 3);
  CHECK(dwm.team[0].robot == 1);
  CHECK(dwm.team[1].robot == 2);
  CHECK(dwm.team[2].robot == 3);
  CHECK(dwm.time == 10.0);
}

TEST_CASE("f: deterministic / independent of the order of the teammates and of who is LM") {
  LocalModel lm = local(1, {-3.0, 0.0});
  lm.ball = ball({0.3, 0.2}, 0.7, {0.1, 0.0});
  lm.obstacles = {obstacle({1.1, 1.0}, 0.3, 0.8), obstacle({2.0, -1.1}, -2.0, 0.6)};
  std::vector<TeammateModel> tms = {teammate(2, {-1.0, -2.0}, 1.0), teammate(3, {-2.0, 2.0}, 1.0),
                                    teammate(4, {-4.0, 1.0}, 1.0)};
  tms[0].ball = ball({0.35, 0.25}, 0.6);
  tms[0].obstacles = {obstacle({0.9, 1.0}, 2.9, 0.8), obstacle({-1.0, 2.1}, -2.9, 0.9)};
  tms[1].ball = ball({0.2, 0.1}, 0.9, {0.05, 0.02});
  tms[1].obstacles = {obstacle({1.0, 1.1}, 0.1, 1.0), obstacle({2.1, -0.9}, 3.1, 0.8)};
  tms[2].ball = ball({3.0, 3.0}, 0.99);  // outlier
  const DistributedWorldModel a = merge_world_model(lm, tms);
  const DistributedWorldModel b = merge_world_model(lm, tms);
  CHECK(identical(a, b));
  std::vector<TeammateModel> reversed(tms.rbegin(), tms.rend());
  CHECK(identical(a, merge_world_model(lm, reversed)));

  // Robot 2's view: its LM has the content robot 1 holds as TLM_2, and it holds TLM_1 equal to
  // robot 1's LM. Same models, so the same DWM, bit for bit.
  LocalModel lm2 = local(2, tms[0].state.pose.position);
  lm2.ball = tms[0].ball;
  lm2.obstacles = tms[0].obstacles;
  TeammateModel tm1 = teammate(1, lm.self.pose.position, 1.0);
  tm1.ball = lm.ball;
  tm1.obstacles = lm.obstacles;
  const std::vector<TeammateModel> view2 = {tms[2], tm1, tms[1]};
  const DistributedWorldModel c = merge_world_model(lm2, view2);
  CHECK(identical(a, c));
  CHECK(a.ball.valid);
  CHECK(a.ball.position.x < 1.0);  // the outlier at (3, 3) was rejected
}

TEST_CASE("f: bad input is refused / unheard teammates are inactive / NaN is not merged") {
  LocalModel lm = local(1, {0, 0});
  std::vector<TeammateModel> dup = {teammate(2, {1, 1}, 1.0), teammate(2, {2, 2}, 1.0)};
  CHECK_THROWS_AS(merge_world_model(lm, dup), std::invalid_argument);
  std::vector<TeammateModel> self_dup = {teammate(1, {1, 1}, 1.0)};
  CHECK_THROWS_AS(merge_world_model(lm, self_dup), std::invalid_argument);
  std::vector<TeammateModel> bad_id = {teammate(0, {1, 1}, 1.0)};
  CHECK_THROWS_AS(merge_world_model(lm, bad_id), std::invalid_argument);
  std::vector<TeammateModel> mismatch = {teammate(2, {1, 1}, 1.0)};
  mismatch[0].state.robot = 5;
  CHECK_THROWS_AS(merge_world_model(lm, mismatch), std::invalid_argument);
  LocalModel no_id = lm;
  no_id.self.robot = 0;
  CHECK_THROWS_AS(merge_world_model(no_id, {}), std::invalid_argument);
  MergeParams bad;
  bad.obstacle_min_pts = 0;
  CHECK_THROWS_AS(merge_world_model(lm, {}, bad), std::invalid_argument);

  TeammateModel unheard;
  unheard.robot = 3;
  unheard.last_event = kNever;
  unheard.state.pose.position = {2.0, 2.0};
  std::vector<TeammateModel> tms = {unheard};
  lm.obstacles = {obstacle({2.0, 2.0}, 0.0, 0.9),  // at the unheard teammate's (unknown) pose
                  obstacle({NAN, 1.0}, 0.0, 0.9)};
  lm.ball = ball({NAN, 0.0}, 0.9);
  const DistributedWorldModel dwm = merge_world_model(lm, tms);
  REQUIRE(dwm.team.size() == 2);
  CHECK_FALSE(dwm.team[1].active);
  REQUIRE(dwm.obstacles.size() == 1);  // not excluded: that pose is not known; NaN one skipped
  CHECK(dwm.obstacles[0].position == Vec2{2.0, 2.0});
  CHECK_FALSE(dwm.ball.valid);
}
