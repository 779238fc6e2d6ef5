#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "../../core/world/src/fast_trig.hpp"  // internal: the particles' direction update
#include "tacit/core/fast_normal.hpp"
#include "tacit/core/field_landmarks.hpp"
#include "tacit/core/self_locator.hpp"

using namespace tacit;

namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180.0;

// Landmarks visible from `truth` (range <= 6 m, |bearing| <= 90 deg) with Gaussian noise.
std::vector<LandmarkObservation> observe(const Pose2& truth, std::span<const Landmark> landmarks,
                                         Rng& rng) {
  std::vector<LandmarkObservation> out;
  for (const Landmark& l : landmarks) {
    const Vec2 rel = truth.to_local(l.position);
    const double r = rel.norm();
    const double b = rel.angle();
    if (r > 6.0 || std::abs(b) > kPi / 2) continue;
    out.push_back({l.id, rng.normal(r, 0.05 + 0.03 * r), rng.normal(b, 0.03)});
  }
  return out;
}

Pose2 apply(const Pose2& p, const Odometry& o) {
  return {p.position + Vec2{o.dx, o.dy}.rotated(p.heading), normalize_angle(p.heading + o.dtheta)};
}

double heading_error(const Pose2& a, const Pose2& b) {
  return std::abs(normalize_angle(a.heading - b.heading));
}

}  // namespace

TEST_CASE("field_landmarks: 31 landmarks with unique ids equal to their index") {
  const FieldDimensions field;
  const auto lms = field_landmarks(field);
  REQUIRE(lms.size() == 31);
  std::set<std::pair<double, double>> positions;
  for (std::size_t i = 0; i < lms.size(); ++i) {
    CHECK(lms[i].id == static_cast<int>(i));
    CHECK(field.inside(lms[i].position));
    positions.insert({lms[i].position.x, lms[i].position.y});
  }
  CHECK(positions.size() == lms.size());  // all distinct
  CHECK(lms[0].position == Vec2{0, 0});
  CHECK(lms[1].kind == LandmarkKind::goal_post);
  CHECK(lms[1].position == Vec2{-4.5, 0.75});
  CHECK(lms[9].kind == LandmarkKind::penalty_mark);
  CHECK(lms[9].position == Vec2{-3.2, 0.0});
  CHECK(lms[29].kind == LandmarkKind::x_junction);
  CHECK(lms[29].position == Vec2{0.0, 0.75});
  CHECK(find_landmark(lms, 12)->position == Vec2{0.0, -3.0});
  CHECK(find_landmark(lms, 31) == nullptr);
  CHECK(find_landmark(lms, -1) == nullptr);
  FieldDimensions bad;
  bad.goal_width = 3.0;  // wider than the goal area
  CHECK_THROWS_AS(field_landmarks(bad), std::invalid_argument);
  bad = {};
  bad.length = NAN;
  CHECK_THROWS_AS(validate_field(bad), std::invalid_argument);
}

TEST_CASE("SelfLocator: converges from a uniform start over the own half") {
  Rng rng(31337);
  const FieldDimensions field;
  SelfLocator loc({}, field, Pose2{}, rng);
  loc.initialise_own_half(rng);
  Pose2 truth{{-2.0, 1.0}, 0.5};
  const Odometry turn{0.0, 0.0, 0.02};
  for (int k = 0; k < 150; ++k) {
    truth = apply(truth, turn);
    loc.predict(turn, rng);
    loc.update(observe(truth, loc.landmarks(), rng), rng);
  }
  const PoseEstimate e = loc.estimate();
  CHECK(distance(e.pose.position, truth.position) < 0.3);
  CHECK(heading_error(e.pose, truth) < 10 * kDeg);
  CHECK(e.confidence > 0.5);
}

TEST_CASE("SelfLocator: recovers from a wrong start (sensor resetting)") {
  Rng rng(4242);
  const FieldDimensions field;
  // Believes it is in the own-left corner facing backwards; it really is near the centre.
  SelfLocator loc({}, field, Pose2{{-3.5, -2.0}, kPi}, rng);
  Pose2 truth{{-1.0, 1.5}, 0.0};
  const Odometry step{0.005, 0.0, 0.01};
  int converged_frames = 0;
  for (int k = 0; k < 200; ++k) {
    truth = apply(truth, step);
    loc.predict(step, rng);
    loc.update(observe(truth, loc.landmarks(), rng), rng);
    const PoseEstimate e = loc.estimate();
    if (k >= 150) {
      converged_frames += distance(e.pose.position, truth.position) < 0.3 &&
                                  heading_error(e.pose, truth) < 10 * kDeg
                              ? 1
                              : 0;
    }
  }
  CHECK(converged_frames == 50);  // every one of the last 50 frames within 0.3 m and 10 deg
}

TEST_CASE("SelfLocator: follows odometry without landmarks / spread and confidence degrade") {
  Rng rng(9);
  const FieldDimensions field;
  SelfLocatorParams params;
  params.initial_position_stddev = 0.02;
  params.initial_heading_stddev = 0.01;
  const Pose2 start{{-3.0, -1.0}, 0.2};
  SelfLocator loc(params, field, start, rng);
  const double c0 = loc.estimate().confidence;
  Pose2 truth = start;
  const Odometry step{0.01, 0.002, 0.004};  // walking a gentle arc at 30 Hz
  for (int k = 0; k < 300; ++k) {
    truth = apply(truth, step);
    loc.predict(step, rng);
    CHECK(loc.update({}, rng) == 0);  // nothing to update with
  }
  const PoseEstimate e = loc.estimate();
  CHECK(distance(start.position, truth.position) > 2.5);  // it really walked
  CHECK(distance(e.pose.position, truth.position) < 0.15);
  CHECK(heading_error(e.pose, truth) < 5 * kDeg);
  CHECK(e.position_variance > 0.02 * 0.02);
  CHECK(e.confidence < c0);
}

TEST_CASE("SelfLocator: tracks a walking robot with landmarks / deterministic per seed") {
  const FieldDimensions field;
  auto run = [&](std::uint64_t seed, double* max_err) {
    Rng rng(seed);
    Pose2 truth{{-3.0, 0.0}, 0.0};
    SelfLocator loc({}, field, truth, rng);
    const Odometry step{0.008, 0.0, 0.003};
    *max_err = 0.0;
    for (int k = 0; k < 300; ++k) {
      truth = apply(truth, step);
      // Odometry is biased by 5 % (slipping feet): landmarks correct it.
      loc.predict({step.dx * 1.05, step.dy, step.dtheta * 1.05}, rng);
      loc.update(observe(truth, loc.landmarks(), rng), rng);
      *max_err = std::max(*max_err, distance(loc.estimate().pose.position, truth.position));
    }
    return loc.estimate();
  };
  double err1 = 0.0, err2 = 0.0;
  const PoseEstimate a = run(1, &err1);
  const PoseEstimate b = run(1, &err2);
  CHECK(a.pose == b.pose);  // bit-identical with the same seed
  CHECK(err1 == err2);
  CHECK(err1 < 0.3);
  SelfLocatorParams bad;
  bad.particle_count = 0;
  Rng rng(1);
  CHECK_THROWS_AS(SelfLocator(bad, field, Pose2{}, rng), std::invalid_argument);
  CHECK_THROWS_AS(SelfLocator({}, field, Pose2{{NAN, 0}, 0}, rng), std::invalid_argument);
}

TEST_CASE("rotate_by_small_angle turns a unit direction like cos/sin and keeps it a unit vector") {
  // Taylor pair for |t| <= 0.25 (truncation < 1e-11), std::sin/std::cos beyond.
  for (double h : {-3.0, -1.2, 0.0, 0.4, 2.9}) {
    for (double t : {-2.0, -0.3, -0.25, -0.1, -1e-3, 0.0, 1e-6, 0.05, 0.2, 0.25, 0.26, 1.5}) {
      double c = std::cos(h), s = std::sin(h);
      tacit::detail::rotate_by_small_angle(c, s, t);
      INFO("h " << h << " t " << t);
      CHECK(std::abs(c - std::cos(h + t)) < 2e-11);
      CHECK(std::abs(s - std::sin(h + t)) < 2e-11);
    }
  }
  // A direction carried across many frames (like a particle's) stays a unit vector and follows
  // the summed angle.
  tacit::Rng rng(5);
  double c = 1.0, s = 0.0, h = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double t = rng.uniform(-0.25, 0.25);
    tacit::detail::rotate_by_small_angle(c, s, t);
    h += t;
  }
  CHECK(std::abs(std::hypot(c, s) - 1.0) < 1e-12);
  CHECK(std::abs(c - std::cos(h)) < 1e-7);
  CHECK(std::abs(s - std::sin(h)) < 1e-7);
}

TEST_CASE("rotate_by_small_turn is rotate_by_small_angle's Taylor branch bit for bit") {
  // predict() runs the branch-free form in SIMD lanes when every turn is within kSmallTurn.
  tacit::Rng rng(9);
  for (int k = 0; k < 10000; ++k) {
    const double h = rng.uniform(-kPi, kPi);
    const double t = rng.uniform(-tacit::detail::kSmallTurn, tacit::detail::kSmallTurn);
    double c1 = std::cos(h), s1 = std::sin(h);
    double c2 = c1, s2 = s1;
    tacit::detail::rotate_by_small_angle(c1, s1, t);
    tacit::detail::rotate_by_small_turn(c2, s2, t);
    REQUIRE(c1 == c2);
    REQUIRE(s1 == s2);
  }
}

TEST_CASE("fast_atan2 is within 2e-6 rad of std::atan2 on every octant, the axes and the origin") {
  CHECK(tacit::detail::fast_atan2(0.0, 0.0) == 0.0);
  for (double a = -kPi; a <= kPi; a += kPi / 360.0) {
    for (double r : {1e-9, 0.3, 1.0, 7.5}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      INFO("a " << a << " r " << r);
      CHECK(std::abs(tacit::detail::fast_atan2(y, x) - std::atan2(y, x)) <= 2e-6);
    }
  }
  for (double v : {-2.0, 2.0}) {  // exactly on the axes
    CHECK(std::abs(tacit::detail::fast_atan2(0.0, v) - std::atan2(0.0, v)) <= 2e-6);
    CHECK(std::abs(tacit::detail::fast_atan2(v, 0.0) - std::atan2(v, 0.0)) <= 2e-6);
  }
}

TEST_CASE("SelfLocator: the SIMD and the scalar motion update agree (small and large turns)") {
  // One frame with every turn within kSmallTurn (the SIMD loop) and one with large turns (the
  // scalar loop, std::sin/std::cos), each against a direct particle-by-particle replay of the
  // motion model from the same seed.
  const FieldDimensions field;
  for (double dtheta : {0.02, 0.9}) {
    tacit::Rng rng(21), replay_rng(21);
    SelfLocator loc({}, field, Pose2{{5.0, -3.5}, 0.3}, rng);
    SelfLocator ref({}, field, Pose2{{5.0, -3.5}, 0.3}, replay_rng);
    const Odometry odo{0.3, 0.1, dtheta};
    loc.predict(odo, rng);
    // Replay: the same draws, particle by particle, through the scalar helpers.
    std::vector<Particle> expect = ref.particles();
    const double trans = std::hypot(odo.dx, odo.dy), rot = std::abs(odo.dtheta);
    const SelfLocatorParams p;
    const double s_xy =
        p.translation_noise * trans + p.translation_per_rotation * rot + p.min_translation_stddev;
    const double s_th =
        p.rotation_noise * rot + p.rotation_per_translation * trans + p.min_rotation_stddev;
    const double cx = field.half_length() + field.border, cy = field.half_width() + field.border;
    for (Particle& q : expect) {
      const double sx = odo.dx + s_xy * fast_normal(replay_rng);
      const double sy = odo.dy + s_xy * fast_normal(replay_rng);
      const double turn = odo.dtheta + s_th * fast_normal(replay_rng);
      double c = std::cos(q.pose.heading), s = std::sin(q.pose.heading);
      q.pose.position.x = std::clamp(q.pose.position.x + (c * sx - s * sy), -cx, cx);
      q.pose.position.y = std::clamp(q.pose.position.y + (s * sx + c * sy), -cy, cy);
      q.pose.heading = normalize_angle(q.pose.heading + turn);
      tacit::detail::rotate_by_small_angle(c, s, turn);
    }
    const std::vector<Particle> got = loc.particles();
    REQUIRE(got.size() == expect.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      INFO("dtheta " << dtheta << " particle " << i);
      CHECK(got[i].pose.position.x == expect[i].pose.position.x);
      CHECK(got[i].pose.position.y == expect[i].pose.position.y);
      CHECK(std::abs(got[i].pose.heading - expect[i].pose.heading) <= 1e-15);
    }
    // Some particles were clamped to the carpet's edge (the start is 0.2 m inside it).
    CHECK(std::any_of(got.begin(), got.end(),
                      [&](const Particle& q) { return q.pose.position.x == cx; }));
  }
}
