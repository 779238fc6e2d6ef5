#include <catch2/catch.hpp>

#include <cmath>

#include "tacit/core/ball_filter.hpp"
#include "tacit/core/ball_physics.hpp"
#include "tacit/core/pose2.hpp"
#include "tacit/core/rng.hpp"

using namespace tacit;

TEST_CASE("roll_ball: matches the constant-deceleration physics and stops") {
  const Vec2 p0{1.0, 2.0};
  const Vec2 v0{0.6, 0.8};  // speed 1 m/s
  const double a = 0.4;
  // Moving: t = 1 s < 2.5 s stop time.
  BallMotion m = roll_ball(p0, v0, 1.0, a);
  const double s1 = 1.0 * 1.0 - 0.5 * a * 1.0;  // 0.8 m along (0.6, 0.8)
  CHECK(m.position.x == Approx(1.0 + 0.6 * s1).margin(1e-12));
  CHECK(m.position.y == Approx(2.0 + 0.8 * s1).margin(1e-12));
  CHECK(m.velocity.norm() == Approx(0.6).margin(1e-12));
  CHECK(m.velocity.angle() == Approx(v0.angle()).margin(1e-12));
  // Stopped: 10 s > 2.5 s: travelled v^2/(2a) = 1.25 m, velocity exactly zero, never reversed.
  m = roll_ball(p0, v0, 10.0, a);
  CHECK(m.position.x == Approx(1.0 + 0.6 * 1.25).margin(1e-12));
  CHECK(m.position.y == Approx(2.0 + 0.8 * 1.25).margin(1e-12));
  CHECK(m.velocity == Vec2{});
  CHECK(ball_stop_time(1.0, a) == Approx(2.5));
  CHECK(ball_stop_distance(1.0, a) == Approx(1.25));
  // Many small steps equal one big step.
  Vec2 p = p0, v = v0;
  for (int i = 0; i < 100; ++i) {
    const BallMotion s = roll_ball(p, v, 0.05, a);
    p = s.position;
    v = s.velocity;
  }
  CHECK(p.x == Approx(m.position.x).margin(1e-9));
  CHECK(p.y == Approx(m.position.y).margin(1e-9));
  CHECK(v == Vec2{});
  // No friction: constant velocity.
  m = roll_ball(p0, v0, 2.0, 0.0);
  CHECK(m.position.x == Approx(2.2));
  CHECK(m.velocity == v0);
  CHECK_THROWS_AS(roll_ball(p0, v0, -1.0, a), std::invalid_argument);
  CHECK_THROWS_AS(roll_ball(p0, v0, 1.0, -0.1), std::invalid_argument);
  CHECK_THROWS_AS(roll_ball({NAN, 0}, v0, 1.0, a), std::invalid_argument);
}

namespace {

// Simulates a robot at `observer` seeing a ball that rolls from p0 with v0, 30 Hz, noise like the
// filter's own model. Returns the filter after `frames` frames.
BallFilter track_rolling_ball(const Pose2& observer, Vec2 p0, Vec2 v0, int frames, Rng& rng,
                              Vec2* truth_p, Vec2* truth_v, int* asymmetric = nullptr) {
  BallFilter f;
  const auto& prm = f.params();
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0;
    const BallMotion truth = roll_ball(p0, v0, t, prm.rolling_deceleration);
    const Vec2 rel = observer.to_local(truth.position);
    const double d = rel.norm();
    const double sigma = prm.measurement_stddev_base + prm.measurement_stddev_per_metre * d;
    const Vec2 noisy_rel{rng.normal(rel.x, sigma), rng.normal(rel.y, sigma)};
    f.update(observer.to_field(noisy_rel), d, t);
    if (asymmetric && !(f.covariance() == f.covariance().transpose())) ++*asymmetric;
    *truth_p = truth.position;
    *truth_v = truth.velocity;
  }
  return f;
}

}  // namespace

TEST_CASE("BallFilter: converges on a noisy rolling ball") {
  Rng rng(123);
  const Pose2 observer{{-2.0, -1.0}, 0.3};
  Vec2 tp, tv;
  int asymmetric = 0;  // frames whose covariance is not exactly symmetric
  BallFilter f =
      track_rolling_ball(observer, {0.0, 0.0}, {1.5, 0.5}, 90, rng, &tp, &tv, &asymmetric);
  CHECK(asymmetric == 0);  // P <- (P + P^T) / 2 without Eigen's aliasing
  const BallBelief b = f.belief();
  REQUIRE(b.valid);
  CHECK(distance(b.position, tp) < 0.15);
  CHECK(distance(b.velocity, tv) < 0.3);
  CHECK(b.confidence > 0.7);
  CHECK(b.position_variance < 0.02);

  // Statistical bound over 40 independent runs (fixed seed): after 3 s (90 frames) the mean
  // position error is about half of the raw measurement error (sigma grows to ~0.2 m at 4 m).
  double sum_err = 0.0, sum_verr = 0.0, sum_raw = 0.0;
  const BallFilterParams prm;
  for (int run = 0; run < 40; ++run) {
    BallFilter g = track_rolling_ball(observer, {0.5, -0.5}, {-1.0, 1.2}, 90, rng, &tp, &tv);
    sum_err += distance(g.belief().position, tp);
    sum_verr += distance(g.belief().velocity, tv);
    const double d = observer.to_local(tp).norm();
    sum_raw += (prm.measurement_stddev_base + prm.measurement_stddev_per_metre * d) * 1.2533;
  }
  CHECK(sum_err / 40 < 0.1);
  CHECK(sum_err < 0.6 * sum_raw);  // E|raw 2-D error| = sigma * sqrt(pi/2)
  CHECK(sum_verr / 40 < 0.15);
}

TEST_CASE("BallFilter: prediction when unseen follows the friction physics / stops / P grows") {
  BallFilter f;
  // Initialise a known moving ball: position measurement, then an exactly consistent track.
  const double a = f.params().rolling_deceleration;
  const Vec2 p0{0, 0}, v0{1.0, 0.0};
  for (int k = 0; k <= 60; ++k) {
    const double t = k / 30.0;
    f.update(roll_ball(p0, v0, t, a).position, 1.0, t);
  }
  const Vec2 pos = {f.state()(0), f.state()(1)};
  const Vec2 vel = {f.state()(2), f.state()(3)};
  const double t0 = f.time();
  double prev_var = f.belief().position_variance;
  // Unseen: predict in steps and compare with the closed form from the filter's state at t0.
  for (int k = 1; k <= 100; ++k) {
    const double t = t0 + 0.1 * k;
    REQUIRE(f.predict(t));
    const BallMotion expected = roll_ball(pos, vel, t - t0, a);
    REQUIRE(f.state()(0) == Approx(expected.position.x).margin(1e-9));
    REQUIRE(f.state()(1) == Approx(expected.position.y).margin(1e-9));
    const double var = f.belief().position_variance;
    REQUIRE(var > prev_var);  // covariance grows while unseen
    prev_var = var;
  }
  // 10 s later it has stopped (about 0.2 m/s at t0 stops within 0.5 s): velocity exactly zero.
  CHECK(f.state()(2) == 0.0);
  CHECK(f.state()(3) == 0.0);
  const double stop_x = pos.x + vel.norm() * vel.norm() / (2 * a);
  CHECK(f.state()(0) == Approx(stop_x).margin(1e-9));
  // Confidence decays with age; after long enough the ball becomes invalid.
  const BallBelief b10 = f.belief();
  CHECK(b10.confidence < 0.5);
  f.predict(t0 + 60.0);
  CHECK_FALSE(f.belief().valid);
  CHECK(f.belief().position_variance > f.params().max_valid_variance);
  // Time going backwards is refused.
  CHECK_FALSE(f.predict(t0));
}

TEST_CASE("BallFilter: outliers are gated / a consistent series re-initialises (kick)") {
  BallFilter f;
  for (int k = 0; k < 30; ++k) f.update({1.0, 1.0}, 1.0, k / 30.0);
  REQUIRE(distance(f.belief().position, {1.0, 1.0}) < 1e-6);
  // One wild measurement is rejected and does not move the estimate.
  CHECK(f.update({3.0, -2.0}, 1.0, 1.0) == BallUpdateResult::gated);
  CHECK(distance(f.belief().position, {1.0, 1.0}) < 0.01);
  // A good one clears the outlier series.
  CHECK(f.update({1.0, 1.0}, 1.0, 1.0 + 1 / 30.0) == BallUpdateResult::fused);
  // The ball is kicked: it now rolls from (1,1) at 5 m/s along +x; three consistent outliers.
  const double t1 = 1.1;
  CHECK(f.update({1.5, 1.0}, 1.0, t1) == BallUpdateResult::gated);
  CHECK(f.update({2.0, 1.0}, 1.0, t1 + 0.1) == BallUpdateResult::gated);
  CHECK(f.update({2.5, 1.0}, 1.0, t1 + 0.2) == BallUpdateResult::reinitialised);
  CHECK(f.belief().position.x == Approx(2.5));
  CHECK(f.state()(2) == Approx(5.0).margin(1e-9));  // (2.5 - 1.5) / 0.2
  CHECK(f.state()(3) == Approx(0.0).margin(1e-9));
  // Bad input is refused without changing anything.
  const Eigen::Vector4d before = f.state();
  CHECK(f.update({NAN, 0.0}, 1.0, 2.0) == BallUpdateResult::rejected);
  CHECK(f.update({0.0, 0.0}, 1.0, 0.0) == BallUpdateResult::rejected);  // in the past
  CHECK(f.state() == before);
}

TEST_CASE("BallFilter: confidence and variance helpers") {
  CHECK(ball_confidence(0.0, 0.0, 0.3, 4.0) == 1.0);
  CHECK(ball_confidence(0.09, 0.0, 0.3, 4.0) == Approx(0.5));
  CHECK(ball_confidence(0.0, 4.0, 0.3, 4.0) == Approx(0.5));
  CHECK(ball_confidence(0.0, INFINITY, 0.3, 4.0) == 0.0);
  CHECK(ball_variance_from_confidence(0.5, 0.3) == Approx(0.09));
  CHECK(ball_variance_from_confidence(1.0, 0.3) == 0.0);
  CHECK(std::isinf(ball_variance_from_confidence(0.0, 0.3)));
  BallFilterParams bad;
  bad.gate_mahalanobis2 = -1;
  CHECK_THROWS_AS(BallFilter(bad), std::invalid_argument);
  bad = {};
  bad.confidence_half_life = 0;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
}
