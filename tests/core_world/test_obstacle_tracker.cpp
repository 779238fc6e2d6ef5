#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "tacit/core/obstacle_tracker.hpp"
#include "tacit/core/rng.hpp"

using namespace tacit;

namespace {

constexpr double kPi = 3.141592653589793;

ObstacleMeasurement measure(const Pose2& observer, Vec2 truth, const ObstacleTrackerParams& p,
                            Rng& rng, ObstacleKind kind = ObstacleKind::opponent) {
  const double d = distance(observer.position, truth);
  const double s = p.measurement_stddev_base + p.measurement_stddev_per_metre * d;
  ObstacleMeasurement m;
  m.position = {rng.normal(truth.x, s), rng.normal(truth.y, s)};
  m.distance = d;
  m.kind = kind;
  return m;
}

}  // namespace

TEST_CASE("ObstacleTracker: a moving opponent gets its heading from motion and keeps it") {
  Rng rng(5);
  ObstacleTracker tracker;
  const auto& p = tracker.params();
  const Pose2 observer{{-1.0, 0.0}, 0.0};
  Vec2 truth{1.0, -1.0};
  double t = 0.0;
  // 4 s walking +y at 0.3 m/s.
  int asymmetric = 0;  // frames whose track covariance is not exactly symmetric
  for (int k = 0; k < 120; ++k, t += 1.0 / 30) {
    truth = Vec2{1.0, -1.0 + 0.3 * t};
    const std::vector<ObstacleMeasurement> ms = {measure(observer, truth, p, rng)};
    REQUIRE(tracker.update(t, ms, observer, std::nullopt));
    for (const ObstacleTrack& track : tracker.tracks())
      asymmetric += track.p == track.p.transpose() ? 0 : 1;
  }
  CHECK(asymmetric == 0);  // P <- (P + P^T) / 2 without Eigen's aliasing
  REQUIRE(tracker.tracks().size() == 1);
  const ObstacleTrack& tr = tracker.tracks()[0];
  CHECK(std::abs(normalize_angle(tr.heading - kPi / 2)) < 15.0 * kPi / 180);
  CHECK(distance(tr.velocity(), {0.0, 0.3}) < 0.1);
  CHECK(distance(tr.position(), truth) < 0.15);
  // Then it stands still for 3 s: the heading is kept (not the noise of a zero velocity).
  for (int k = 0; k < 90; ++k, t += 1.0 / 30) {
    const std::vector<ObstacleMeasurement> ms = {measure(observer, truth, p, rng)};
    REQUIRE(tracker.update(t, ms, observer, std::nullopt));
  }
  REQUIRE(tracker.tracks().size() == 1);
  CHECK(tracker.tracks()[0].velocity().norm() < 0.2);
  CHECK(std::abs(normalize_angle(tracker.tracks()[0].heading - kPi / 2)) < 15.0 * kPi / 180);
  const auto reported = tracker.reported();
  REQUIRE(reported.size() == 1);
  CHECK(reported[0].kind == ObstacleKind::opponent);
  CHECK(reported[0].track_id == tracker.tracks()[0].id);
  CHECK(reported[0].last_seen == Approx(t - 1.0 / 30));
}

TEST_CASE("ObstacleTracker: one-frame false positives die out and are never reported") {
  for (const bool with_fov : {true, false}) {
    Rng rng(77);
    ObstacleTracker tracker;
    const auto& p = tracker.params();
    const Pose2 observer{{0.0, 0.0}, 0.0};
    const std::optional<FieldOfView> fov =
        with_fov ? std::optional<FieldOfView>(FieldOfView{1.0, 0.0, 6.0}) : std::nullopt;
    const Vec2 real{2.0, 0.5};
    double t = 0.0;
    for (int k = 0; k < 300; ++k, t += 1.0 / 30) {
      std::vector<ObstacleMeasurement> ms = {measure(observer, real, p, rng)};
      if (k % 50 == 10) {  // a ghost somewhere in view (bearing < 0.6 rad, >= 1.5 m away), once
        const Vec2 ghosts[] = {{3.5, -1.5}, {1.5, -1.0}, {3.0, 1.8},
                               {4.0, -0.5}, {2.5, -1.5}, {3.5, 2.0}};
        ms.push_back(measure(observer, ghosts[k / 50], p, rng));
      }
      REQUIRE(tracker.update(t, ms, observer, fov));
      const auto rep = tracker.reported();
      if (k < p.min_hits - 1) {
        REQUIRE(rep.empty());  // not confirmed yet
      } else {
        REQUIRE(rep.size() == 1);  // only the real obstacle, every frame after confirmation
        REQUIRE(distance(rep[0].position, real) < 0.3);
      }
    }
    // Ghosts appeared at k = 10, 60, ..., 260. With a field of view each one is deleted
    // 0.3 s * log2(3) = 0.48 s later. Without, it decays with the long half-life: 0.3 -> 0.1
    // takes 3 s * log2(3) = 4.75 s, so the ghosts of k = 160, 210, 260 (4.6, 3.0 and 1.3 s before
    // the end) are still tracked, unreported.
    CHECK(tracker.tracks().size() == (with_fov ? 1u : 4u));
  }
}

TEST_CASE("ObstacleTracker: unseen tracks decay with the documented half-lives and are deleted") {
  ObstacleTracker tracker;
  const auto& p = tracker.params();
  const Pose2 observer{{0.0, 0.0}, 0.0};
  // Exact measurements; confirm a track with 10 hits.
  double t = 0.0;
  for (int k = 0; k < 10; ++k, t += 0.1) {
    const std::vector<ObstacleMeasurement> ms = {{{2.0, 0.0}, 2.0, ObstacleKind::opponent, {}, 0}};
    tracker.update(t, ms, observer, std::nullopt);
  }
  REQUIRE(tracker.tracks().size() == 1);
  double c = p.initial_confidence;
  for (int k = 1; k < 10; ++k) c += p.hit_gain * (1.0 - c);
  CHECK(tracker.tracks()[0].confidence == Approx(c).epsilon(1e-12));
  const double t_last = t - 0.1;

  // Not seen and out of view (the camera looks the other way): slow decay.
  const FieldOfView fov{0.5, 0.0, 5.0};
  const Pose2 looking_away{{0.0, 0.0}, kPi};
  tracker.update(t_last + 3.0, {}, looking_away, fov);
  REQUIRE(tracker.tracks().size() == 1);
  CHECK(tracker.tracks()[0].confidence == Approx(c * 0.5).epsilon(1e-12));
  CHECK(tracker.reported().size() == 1);  // still believed

  // Now in view but not detected: fast decay (0.3 s half-life), deleted below 0.1.
  const double c_in = c * 0.5;
  tracker.update(t_last + 3.3, {}, observer, fov);
  REQUIRE(tracker.tracks().size() == 1);
  CHECK(tracker.tracks()[0].confidence == Approx(c_in * 0.5).epsilon(1e-12));
  tracker.update(t_last + 4.5, {}, observer, fov);
  CHECK(tracker.tracks().empty());
  CHECK(tracker.reported().empty());
}

TEST_CASE("ObstacleTracker: teammates are tracked but not reported / association is greedy") {
  ObstacleTracker tracker;
  const Pose2 observer{{0.0, 0.0}, 0.0};
  for (int k = 0; k < 5; ++k) {
    const std::vector<ObstacleMeasurement> ms = {
        {{1.0, 0.0}, 1.0, ObstacleKind::teammate, {}, 0},
        {{1.0, 1.0}, 1.4, ObstacleKind::opponent, {}, 0},
        {{3.0, 0.0}, 3.0, ObstacleKind::unknown, {}, 0},
    };
    tracker.update(0.1 * k, ms, observer, std::nullopt);
  }
  REQUIRE(tracker.tracks().size() == 3);
  CHECK(tracker.tracks()[0].kind() == ObstacleKind::teammate);
  CHECK(tracker.tracks()[1].kind() == ObstacleKind::opponent);
  CHECK(tracker.tracks()[2].kind() == ObstacleKind::unknown);
  const auto rep = tracker.reported();
  REQUIRE(rep.size() == 2);
  CHECK(rep[0].kind == ObstacleKind::opponent);
  CHECK(rep[1].kind == ObstacleKind::unknown);
  // New tracks without facing face our goal (default heading pi); with facing, that facing.
  CHECK(rep[0].heading == Approx(kPi));
  ObstacleTracker t2;
  const std::vector<ObstacleMeasurement> faced = {
      {{2.0, 2.0}, 2.8, ObstacleKind::opponent, 0.5, 0}};
  t2.update(0.0, faced, observer, std::nullopt);
  CHECK(t2.tracks()[0].heading == Approx(0.5));
  // Time going backwards is refused.
  CHECK_FALSE(tracker.update(0.0, {}, observer, std::nullopt));
  ObstacleTrackerParams bad;
  bad.min_hits = 0;
  CHECK_THROWS_AS(ObstacleTracker(bad), std::invalid_argument);
}

TEST_CASE("FieldOfView: the sector turns with the head (centre)") {
  FieldOfView fov{0.5, 0.1, 3.0, 1.5707963267948966};  // looking left
  CHECK(fov.contains({0.0, 2.0}));
  CHECK_FALSE(fov.contains({2.0, 0.0}));   // straight ahead is outside a left-turned sector
  CHECK_FALSE(fov.contains({0.0, 3.5}));   // beyond max range
  CHECK_FALSE(fov.contains({0.0, 0.05}));  // closer than min range
  fov.centre = 3.0;                        // looking back: wraps around +-pi
  CHECK(fov.contains({-2.0, -0.1}));
}
