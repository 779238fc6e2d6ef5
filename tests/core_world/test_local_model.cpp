#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "tacit/core/local_model.hpp"

using namespace tacit;

namespace {

constexpr double kPi = 3.141592653589793;

std::vector<LandmarkObservation> observe_landmarks(const Pose2& truth,
                                                   std::span<const Landmark> landmarks) {
  std::vector<LandmarkObservation> out;
  for (const Landmark& l : landmarks) {
    const Vec2 rel = truth.to_local(l.position);
    if (rel.norm() > 6.0 || std::abs(rel.angle()) > kPi / 2) continue;
    out.push_back(LandmarkObservation::from_relative(l.id, rel));
  }
  return out;
}

bool finite_model(const LocalModel& m) {
  bool ok = is_finite(m.self.pose.position) && std::isfinite(m.self.pose.heading) &&
            is_finite(m.self.velocity) && std::isfinite(m.self.pose_confidence) &&
            is_finite(m.ball.position) && is_finite(m.ball.velocity) &&
            std::isfinite(m.ball.confidence) && std::isfinite(m.ball.position_variance);
  for (const ObstacleBelief& o : m.obstacles) {
    ok = ok && is_finite(o.position) && is_finite(o.velocity) && std::isfinite(o.heading) &&
         std::isfinite(o.confidence);
  }
  return ok;
}

}  // namespace

TEST_CASE("Psi: one estimator localises / tracks the ball and an opponent") {
  Rng rng(2718);
  const LocalModelParams params;
  const Pose2 truth{{-2.0, 0.5}, 0.3};
  LocalModelEstimator psi(3, params, Pose2{{-2.5, 0.0}, 0.0}, rng);  // slightly wrong start
  psi.set_intent(2, {-1.0, 1.0});
  const Vec2 ball{-0.5, 1.2};
  const Vec2 opponent{0.5, -0.5};
  LocalModel lm;
  for (int k = 0; k < 60; ++k) {
    PerceptionFrame f;
    f.time = 10.0 + k / 30.0;
    f.landmarks = observe_landmarks(truth, psi.self_locator().landmarks());
    f.balls.push_back({truth.to_local(ball)});
    f.obstacles.push_back({truth.to_local(opponent), ObstacleKind::opponent, std::nullopt});
    f.obstacles.push_back({truth.to_local({-1.0, -1.0}), ObstacleKind::teammate, std::nullopt});
    lm = psi.update(f, rng);
  }
  CHECK(lm.time == Approx(10.0 + 59 / 30.0));
  CHECK(lm.self.robot == 3);
  CHECK(lm.self.role == 2);
  CHECK(lm.self.walk_target == Vec2{-1.0, 1.0});
  CHECK(lm.self.active);
  CHECK(lm.self.stamp == lm.time);
  CHECK(distance(lm.self.pose.position, truth.position) < 0.1);
  CHECK(std::abs(normalize_angle(lm.self.pose.heading - truth.heading)) < 0.05);
  CHECK(lm.self.pose_confidence > 0.5);
  REQUIRE(lm.ball.valid);
  CHECK(distance(lm.ball.position, ball) < 0.1);
  CHECK(lm.ball.velocity.norm() < 0.2);
  CHECK(lm.ball.last_seen == lm.time);
  REQUIRE(lm.obstacles.size() == 1);  // the teammate is tracked but not reported
  CHECK(distance(lm.obstacles[0].position, opponent) < 0.15);
  CHECK(lm.obstacles[0].kind == ObstacleKind::opponent);
  CHECK(psi.rejects().total() == 0);
  CHECK(&psi.model() != nullptr);
  CHECK(psi.model().time == lm.time);
}

TEST_CASE("Psi: self velocity from odometry / fallen and penalised flags") {
  Rng rng(1);
  LocalModelEstimator psi(1, {}, Pose2{{0.0, 0.0}, kPi / 2}, rng);
  PerceptionFrame f;
  f.time = 0.0;
  psi.update(f, rng);
  const double heading_before = psi.model().self.pose.heading;  // PF heading: pi/2 +- noise
  CHECK(heading_before == Approx(kPi / 2).margin(0.1));
  f.time = 0.5;
  f.odometry = {0.1, 0.0, 0.0};  // 0.1 m forward in 0.5 s, facing +y
  const LocalModel lm = psi.update(f, rng);
  // Exactly the odometry over dt, turned into the field by the heading believed before it.
  const Vec2 expected = Vec2{0.2, 0.0}.rotated(heading_before);
  CHECK(lm.self.velocity.x == Approx(expected.x).margin(1e-12));
  CHECK(lm.self.velocity.y == Approx(expected.y).margin(1e-12));
  CHECK(lm.self.velocity.y == Approx(0.2).margin(1e-3));
  f.time = 0.6;
  f.odometry = {};
  f.fallen = true;
  CHECK_FALSE(psi.update(f, rng).self.active);
  CHECK(psi.model().self.fallen);
  f.time = 0.7;
  f.fallen = false;
  f.penalized = true;
  CHECK_FALSE(psi.update(f, rng).self.active);
  f.time = 0.8;
  f.penalized = false;
  CHECK(psi.update(f, rng).self.active);
}

TEST_CASE("Psi: an external pose replaces the particle filter") {
  Rng rng(5);
  LocalModelEstimator psi(2, {}, Pose2{{-3.0, -2.0}, 0.0}, rng);
  PerceptionFrame f;
  f.time = 1.0;
  f.external_pose = ExternalPose{{{1.0, 2.0}, 0.4}, 0.9};
  f.balls.push_back({{1.0, 0.0}});
  const LocalModel lm = psi.update(f, rng);
  CHECK(lm.self.pose.position == Vec2{1.0, 2.0});
  CHECK(lm.self.pose.heading == 0.4);
  CHECK(lm.self.pose_confidence == 0.9);
  const Vec2 expected_ball = Pose2{{1.0, 2.0}, 0.4}.to_field({1.0, 0.0});
  CHECK(distance(lm.ball.position, expected_ball) < 1e-9);
  // The particles were re-centred there, so without the external pose the estimate stays.
  f.time = 1.1;
  f.external_pose.reset();
  f.balls.clear();
  const LocalModel lm2 = psi.update(f, rng);
  CHECK(distance(lm2.self.pose.position, {1.0, 2.0}) < 0.1);
}

TEST_CASE("Psi: NaN / infinite and absurd perception is rejected with a reason and counted") {
  Rng rng(77);
  LocalModelEstimator psi(4, {}, Pose2{{-1.0, 0.0}, 0.0}, rng);
  PerceptionFrame good;
  good.time = 5.0;
  good.balls.push_back({{1.0, 0.0}});
  psi.update(good, rng);
  REQUIRE(psi.model().ball.valid);
  const LocalModel before = psi.model();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  PerceptionFrame bad;
  bad.time = 5.1;
  bad.odometry = {nan, 0.0, 0.0};
  bad.balls = {{{nan, 0.0}}, {{50.0, 0.0}}, {{0.0, 8.0}}};  // non-finite, out of range, off field
  bad.obstacles = {{{inf, 1.0}, ObstacleKind::opponent, std::nullopt},
                   {{1.0, 1.0}, ObstacleKind::opponent, nan}};
  bad.landmarks = {{0, nan, 0.0}, {99, 1.0, 0.0}, {0, -1.0, 0.0}};
  bad.external_pose = ExternalPose{{{0.0, 0.0}, 0.0}, 1.5};
  const LocalModel after = psi.update(bad, rng);

  const PerceptionRejects& r = psi.rejects();
  CHECK(r.frames == 0);
  CHECK(r.odometry == 1);
  CHECK(r.balls == 3);
  CHECK(r.obstacles == 2);
  CHECK(r.landmarks == 3);
  CHECK(r.external_poses == 1);
  CHECK(r.total() == 10);
  const std::vector<PerceptionReject> expected = {
      {PerceptionItem::odometry, RejectReason::non_finite, 0},
      {PerceptionItem::external_pose, RejectReason::bad_confidence, 0},
      {PerceptionItem::landmark, RejectReason::non_finite, 0},
      {PerceptionItem::landmark, RejectReason::unknown_landmark, 1},
      {PerceptionItem::landmark, RejectReason::out_of_range, 2},
      {PerceptionItem::ball, RejectReason::non_finite, 0},
      {PerceptionItem::ball, RejectReason::out_of_range, 1},
      {PerceptionItem::ball, RejectReason::off_field, 2},
      {PerceptionItem::obstacle, RejectReason::non_finite, 0},
      {PerceptionItem::obstacle, RejectReason::non_finite, 1},
  };
  REQUIRE(psi.last_rejects().size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CHECK(psi.last_rejects()[i].item == expected[i].item);
    CHECK(psi.last_rejects()[i].reason == expected[i].reason);
    CHECK(psi.last_rejects()[i].index == expected[i].index);
  }
  // Nothing bad reached the model: it is finite, the ball did not move, no obstacle appeared.
  CHECK(finite_model(after));
  CHECK(after.time == 5.1);
  CHECK(distance(after.ball.position, before.ball.position) < 1e-9);
  CHECK(after.obstacles.empty());

  // Whole frames: NaN time and time going backwards are refused; the model is unchanged.
  PerceptionFrame nan_time = good;
  nan_time.time = nan;
  CHECK(psi.update(nan_time, rng).time == 5.1);
  REQUIRE(psi.last_rejects().size() == 1);
  CHECK(psi.last_rejects()[0].reason == RejectReason::non_finite);
  PerceptionFrame past = good;
  past.time = 4.0;
  CHECK(psi.update(past, rng).time == 5.1);
  REQUIRE(psi.last_rejects().size() == 1);
  CHECK(psi.last_rejects()[0].item == PerceptionItem::frame);
  CHECK(psi.last_rejects()[0].reason == RejectReason::time_went_backwards);
  CHECK(psi.rejects().frames == 2);
  // Absurd odometry (a 3 m jump in one frame) is rejected as out of range.
  PerceptionFrame jump;
  jump.time = 5.2;
  jump.odometry = {3.0, 0.0, 0.0};
  psi.update(jump, rng);
  CHECK(psi.rejects().odometry == 2);
  CHECK(psi.last_rejects()[0].reason == RejectReason::out_of_range);
  CHECK(distance(psi.model().self.pose.position, before.self.pose.position) < 0.2);
  CHECK(std::string(to_string(RejectReason::off_field)) == "off_field");
  CHECK(std::string(to_string(PerceptionItem::landmark)) == "landmark");
}

TEST_CASE("Psi: bad set-up is refused") {
  Rng rng(1);
  CHECK_THROWS_AS(LocalModelEstimator(0, {}, Pose2{}, rng), std::invalid_argument);
  LocalModelParams p;
  p.limits.max_observation_range = -1.0;
  CHECK_THROWS_AS(LocalModelEstimator(1, p, Pose2{}, rng), std::invalid_argument);
  p = {};
  p.ball.max_valid_variance = NAN;
  CHECK_THROWS_AS(LocalModelEstimator(1, p, Pose2{}, rng), std::invalid_argument);
  LocalModelEstimator ok(1, {}, Pose2{}, rng);
  CHECK_THROWS_AS(ok.set_intent(0, {NAN, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(ok.reset_pose(Pose2{{0.0, INFINITY}, 0.0}, rng), std::invalid_argument);
}
