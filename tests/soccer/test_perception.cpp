// Perception model: field of view, ranges, noise statistics, false positives, odometry.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "tacit/core/rng.hpp"
#include "tacit/soccer/perception.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

constexpr double kPi = 3.141592653589793;

SimParams clean_params() {
  SimParams p;
  p.perception.ball_false_positive_rate = 0.0;
  p.perception.obstacle_false_positive_rate = 0.0;
  p.fall.rate_per_min = 0.0;
  p.fall.contact_rate_per_s = 0.0;
  p.penalty.enabled = false;
  return p;
}

void step(SoccerWorld& w) {
  std::vector<RobotCommand> own(static_cast<std::size_t>(w.params().own_players));
  std::vector<RobotCommand> opp(static_cast<std::size_t>(w.params().opponent_players));
  w.step(own, opp);
}

}  // namespace

TEST_CASE("nothing outside the camera sector or beyond range is ever reported") {
  SimParams p = clean_params();
  SoccerWorld w(p, 1);
  w.start_playing();
  PerceptionModel model(p, 3, 99);
  Rng rng(5);
  std::size_t balls = 0, obstacles = 0, landmarks = 0;
  for (int i = 0; i < 3000; ++i) {
    // Random poses and ball positions every frame.
    for (Side s : {Side::own, Side::opponent}) {
      for (int n = 1; n <= 7; ++n) {
        w.place_robot(s, n,
                      {{rng.uniform(-4.5, 4.5), rng.uniform(-3.0, 3.0)}, rng.uniform(-kPi, kPi)});
      }
    }
    w.set_ball({rng.uniform(-4.5, 4.5), rng.uniform(-3.0, 3.0)}, {});
    const PerceptionFrame& f = model.observe(w, std::nullopt);
    const Pose2 me = w.robot(Side::own, 3).pose;
    const double yaw = model.head_yaw();
    auto inside = [&](Vec2 true_rel, double range) {
      const double r = true_rel.norm();
      return r >= p.perception.min_range && r <= range &&
             std::abs(normalize_angle(true_rel.angle() - yaw)) <= p.perception.camera_half_fov;
    };
    const Vec2 ball_rel = me.to_local(w.ball().position);
    if (!f.balls.empty()) {
      REQUIRE(f.balls.size() == 1);
      REQUIRE(inside(ball_rel, p.perception.ball_range));
      ++balls;
    }
    // Every obstacle report must be near a robot that is inside the sector and range.
    for (const ObstacleObservation& o : f.obstacles) {
      bool explained = false;
      for (Side s : {Side::own, Side::opponent}) {
        for (const RobotBody& r : w.robots(s)) {
          if (s == Side::own && r.number == 3) continue;
          const Vec2 rel = me.to_local(r.pose.position);
          if (inside(rel, p.perception.obstacle_range) && distance(rel, o.relative) < 1.6) {
            explained = true;
          }
        }
      }
      REQUIRE(explained);
      ++obstacles;
    }
    for (const LandmarkObservation& l : f.landmarks) {
      REQUIRE(l.id >= 0);
      ++landmarks;
    }
    REQUIRE(f.time == w.time());
    step(w);
  }
  // The sector is narrow (60 deg) but over 3000 random frames everything is seen sometimes.
  REQUIRE(balls > 50);
  REQUIRE(obstacles > 200);
  REQUIRE(landmarks > 200);
}

TEST_CASE("ball observation noise and detection rate match the parameters") {
  SimParams p = clean_params();
  p.own_players = 1;
  p.opponent_players = 0;
  SoccerWorld w(p, 2);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.0});
  const double d = 2.0;
  w.set_ball({-2.0 + d, 0.0}, {});
  PerceptionModel model(p, 1, 7);
  const int frames = 20000;
  int seen = 0;
  double sum = 0.0, sum2 = 0.0, bsum = 0.0, bsum2 = 0.0;
  for (int i = 0; i < frames; ++i) {
    const PerceptionFrame& f = model.observe(w, 0.0);  // head straight ahead
    if (f.balls.empty()) continue;
    ++seen;
    const double e = f.balls[0].relative.norm() - d;
    const double b = f.balls[0].relative.angle();
    sum += e;
    sum2 += e * e;
    bsum += b;
    bsum2 += b * b;
  }
  const PerceptionParams& q = p.perception;
  const double rate = static_cast<double>(seen) / frames;
  const double expected_rate = q.ball_detect_near + (q.ball_detect_far - q.ball_detect_near) *
                                                        (d - q.min_range) /
                                                        (q.ball_range - q.min_range);
  REQUIRE(rate == Approx(expected_rate).margin(0.015));
  const double mean = sum / seen;
  const double sd = std::sqrt(sum2 / seen - mean * mean);
  const double expected_sd = q.ball_range_noise_base + q.ball_range_noise_per_metre * d;
  // Range: unbiased, standard deviation within 5 % of base + k * d.
  REQUIRE(std::abs(mean) < 4.0 * expected_sd / std::sqrt(seen));
  REQUIRE(sd == Approx(expected_sd).epsilon(0.05));
  const double bmean = bsum / seen;
  const double bsd = std::sqrt(bsum2 / seen - bmean * bmean);
  REQUIRE(std::abs(bmean) < 4.0 * q.ball_bearing_noise / std::sqrt(seen));
  REQUIRE(bsd == Approx(q.ball_bearing_noise).epsilon(0.05));
}

TEST_CASE("false positives appear at the configured rate / inside the camera sector") {
  SimParams p;
  p.own_players = 1;
  p.opponent_players = 0;
  p.perception.ball_false_positive_rate = 0.02;
  p.perception.obstacle_false_positive_rate = 0.05;
  SoccerWorld w(p, 3);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-2.0, 0.0}, 0.0});
  w.set_ball({-3.5, 0.0}, {});  // behind the robot: never truly seen
  PerceptionModel model(p, 1, 11);
  const int frames = 20000;
  int balls = 0, obstacles = 0;
  for (int i = 0; i < frames; ++i) {
    const PerceptionFrame& f = model.observe(w, 0.0);
    for (const BallObservation& b : f.balls) {
      REQUIRE(std::abs(b.relative.angle()) <= p.perception.camera_half_fov + 1e-12);
      REQUIRE(b.relative.norm() <= p.perception.ball_range);
      ++balls;
    }
    for (const ObstacleObservation& o : f.obstacles) {
      REQUIRE(o.kind == ObstacleKind::unknown);
      REQUIRE(o.relative.norm() <= p.perception.obstacle_range);
      ++obstacles;
    }
  }
  // Binomial: mean n p, sd sqrt(n p (1 - p)); allow 4 sd.
  REQUIRE(std::abs(balls - 0.02 * frames) < 4.0 * std::sqrt(frames * 0.02 * 0.98));
  REQUIRE(std::abs(obstacles - 0.05 * frames) < 4.0 * std::sqrt(frames * 0.05 * 0.95));
}

TEST_CASE("the head scans +-90 degrees and can be pointed") {
  SimParams p = clean_params();
  p.own_players = 1;
  p.opponent_players = 0;
  SoccerWorld w(p, 4);
  PerceptionModel model(p, 1, 1);
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < 30 * 8; ++i) {
    model.observe(w, std::nullopt);
    lo = std::min(lo, model.head_yaw());
    hi = std::max(hi, model.head_yaw());
    step(w);
  }
  REQUIRE(hi == Approx(p.perception.head_scan_amplitude).margin(0.05));
  REQUIRE(lo == Approx(-p.perception.head_scan_amplitude).margin(0.05));
  for (int i = 0; i < 30; ++i) {
    model.observe(w, 0.5);
    step(w);
  }
  REQUIRE(model.head_yaw() == Approx(0.5));
  REQUIRE(model.in_view(Vec2::from_polar(1.0, 0.5), 4.0));
  REQUIRE_FALSE(model.in_view(Vec2::from_polar(1.0, 0.5 + 0.6), 4.0));
  REQUIRE_FALSE(model.in_view(Vec2::from_polar(4.5, 0.5), 4.0));
}

TEST_CASE("odometry measures the walked motion with bounded noise / not pushes or falls") {
  SimParams p = clean_params();
  p.own_players = 1;
  p.opponent_players = 0;
  SoccerWorld w(p, 5);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-3.0, 0.0}, 0.0});
  PerceptionModel model(p, 1, 3);
  model.observe(w, std::nullopt);
  std::vector<RobotCommand> own(1), opp;
  own[0].walk = {0.2, 0.0, 0.0};
  double dx = 0.0, sdx = 0.0;
  const int frames = 300;
  for (int i = 0; i < frames; ++i) {
    w.step(own, opp);
    const PerceptionFrame& f = model.observe(w, std::nullopt);
    dx += f.odometry.dx;
    sdx += f.odometry.dx * f.odometry.dx;
  }
  const double per_frame = 0.2 * p.dt();
  REQUIRE(dx == Approx(per_frame * frames).epsilon(0.05));
  const double mean = dx / frames;
  const double sd = std::sqrt(sdx / frames - mean * mean);
  REQUIRE(sd ==
          Approx(p.perception.odometry_translation_noise * per_frame + p.perception.odometry_floor)
              .epsilon(0.2));
  // A referee placement is not motion: zero odometry, but the placement hint is given once.
  w.force_penalty(Side::own, 1);
  own[0].walk = {};
  while (!w.robot(Side::own, 1).on_field()) w.step(own, opp);
  const PerceptionFrame& f = model.observe(w, std::nullopt);
  REQUIRE(f.odometry.dx == 0.0);
  REQUIRE(f.odometry.dy == 0.0);
  REQUIRE(f.external_pose.has_value());
  REQUIRE(f.external_pose->pose == w.robot(Side::own, 1).pose);
  w.step(own, opp);
  REQUIRE_FALSE(model.observe(w, std::nullopt).external_pose.has_value());
}

TEST_CASE("a fallen or penalised robot perceives nothing and says so") {
  SimParams p = clean_params();
  p.fall.down_min = p.fall.down_max = 5.0;
  SoccerWorld w(p, 6);
  w.start_playing();
  PerceptionModel model(p, 2, 3);
  w.force_fall(Side::own, 2);
  const PerceptionFrame& f = model.observe(w, std::nullopt);
  REQUIRE(f.fallen);
  REQUIRE_FALSE(f.penalized);
  REQUIRE(f.balls.empty());
  REQUIRE(f.obstacles.empty());
  REQUIRE(f.landmarks.empty());
  w.force_penalty(Side::own, 2);
  const PerceptionFrame& g = model.observe(w, std::nullopt);
  REQUIRE(g.penalized);
  REQUIRE(g.balls.empty());
  REQUIRE_THROWS_AS(PerceptionModel(p, 8, 1), std::invalid_argument);
}

TEST_CASE("robots near enough are labelled with their team - facing is noisy truth") {
  SimParams p = clean_params();
  p.own_players = 2;
  p.opponent_players = 1;
  p.perception.kind_correct_probability = 1.0;
  p.perception.facing_probability = 1.0;
  p.perception.obstacle_detect_near = p.perception.obstacle_detect_far = 1.0;
  SoccerWorld w(p, 7);
  w.start_playing();
  w.place_robot(Side::own, 1, {{-1.0, 0.0}, 0.0});
  w.place_robot(Side::own, 2, {{0.0, 0.3}, 1.0});
  w.place_robot(Side::opponent, 1, {{0.0, -0.3}, 2.0});
  PerceptionModel model(p, 1, 9);
  const PerceptionFrame& f = model.observe(w, 0.0);
  REQUIRE(f.obstacles.size() == 2);
  int teammates = 0, opponents = 0;
  for (const ObstacleObservation& o : f.obstacles) {
    REQUIRE(o.facing.has_value());
    if (o.kind == ObstacleKind::teammate) {
      ++teammates;
      REQUIRE(*o.facing == Approx(1.0).margin(4 * p.perception.facing_noise));
    }
    if (o.kind == ObstacleKind::opponent) {
      ++opponents;
      REQUIRE(*o.facing == Approx(2.0).margin(4 * p.perception.facing_noise));
    }
  }
  REQUIRE(teammates == 1);
  REQUIRE(opponents == 1);
}
