#pragma once
// Shared helpers of the codec tests: a hand-made event, a seeded random event and an exact
// field-by-field comparison (TeamEvent has no operator==).
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "tacit/core/codec.hpp"

namespace tacit::test {

inline TeamEvent sample_event(std::size_t obstacles = 2) {
  TeamEvent e;
  e.sender = 3;
  e.stamp = 123.45;
  e.reasons = kReasonPeriodic | kReasonBallFound;
  e.game_state = GameState::playing;
  e.pose = {{1.25, -0.5}, 1.5707963267948966};
  e.pose_confidence = 0.6;
  e.velocity = {0.25, -0.125};
  e.walk_target = {2.0, 1.0};
  e.role = 2;
  e.fallen = false;
  e.penalized = false;
  e.ball_valid = true;
  e.ball_position = {3.5, 0.75};
  e.ball_velocity = {-1.0, 0.5};
  e.ball_confidence = 0.2;
  e.ball_age = 0.5;
  for (std::size_t i = 0; i < obstacles; ++i) {
    const double k = static_cast<double>(i);
    e.obstacles.push_back({{-1.0 + 0.5 * k, 2.0 - 0.25 * k}, 0.0, 0.2 + 0.04 * k});
  }
  return e;
}

/// A random event whose values lie in the codec's ranges, plus occasional out-of-range ones
/// when `wild` is set. Deterministic for a given generator state.
inline TeamEvent random_event(std::mt19937_64& rng, std::size_t max_obstacles, bool wild) {
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::uniform_real_distribution<double> wide(-60.0, 60.0);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  std::uniform_real_distribution<double> unit(-0.2, 1.2);
  std::uniform_real_distribution<double> time(-5.0, 3000.0);
  std::uniform_int_distribution<int> coin(0, 1);
  std::uniform_int_distribution<int> role(-1, 127);
  std::uniform_int_distribution<int> sender(0, 255);
  std::uniform_int_distribution<int> state(0, 4);
  std::uniform_int_distribution<int> reasons(0, kCodecKnownReasons);
  std::uniform_int_distribution<std::size_t> count(0, max_obstacles);
  auto p = [&] { return wild && coin(rng) && coin(rng) ? wide(rng) : pos(rng); };
  TeamEvent e;
  e.sender = sender(rng);
  e.stamp = time(rng);
  e.reasons = static_cast<std::uint16_t>(reasons(rng));
  e.game_state = static_cast<GameState>(state(rng));
  e.pose = {{p(), p()}, angle(rng)};
  e.pose_confidence = unit(rng);
  e.velocity = {p(), p()};
  e.walk_target = {p(), p()};
  e.role = role(rng);
  e.fallen = coin(rng) != 0;
  e.penalized = coin(rng) != 0;
  e.ball_valid = coin(rng) != 0;
  e.ball_position = {p(), p()};
  e.ball_velocity = {p(), p()};
  e.ball_confidence = unit(rng);
  e.ball_age = wild ? time(rng) : time(rng) / 10.0;
  const std::size_t n = count(rng);
  for (std::size_t i = 0; i < n; ++i) e.obstacles.push_back({{p(), p()}, angle(rng), unit(rng)});
  return e;
}

inline void require_same(const TeamEvent& a, const TeamEvent& b) {
  REQUIRE(a.sender == b.sender);
  REQUIRE(a.stamp == b.stamp);
  REQUIRE(a.reasons == b.reasons);
  REQUIRE(a.game_state == b.game_state);
  REQUIRE(a.pose.position.x == b.pose.position.x);
  REQUIRE(a.pose.position.y == b.pose.position.y);
  REQUIRE(a.pose.heading == b.pose.heading);
  REQUIRE(a.pose_confidence == b.pose_confidence);
  REQUIRE(a.velocity == b.velocity);
  REQUIRE(a.walk_target == b.walk_target);
  REQUIRE(a.role == b.role);
  REQUIRE(a.fallen == b.fallen);
  REQUIRE(a.penalized == b.penalized);
  REQUIRE(a.ball_valid == b.ball_valid);
  REQUIRE(a.ball_position == b.ball_position);
  REQUIRE(a.ball_velocity == b.ball_velocity);
  REQUIRE(a.ball_confidence == b.ball_confidence);
  REQUIRE(a.ball_age == b.ball_age);
  REQUIRE(a.obstacles.size() == b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    REQUIRE(a.obstacles[i].position == b.obstacles[i].position);
    REQUIRE(a.obstacles[i].heading == b.obstacles[i].heading);
    REQUIRE(a.obstacles[i].confidence == b.obstacles[i].confidence);
  }
}

inline TeamEvent roundtrip(const TeamEvent& e, std::size_t max_bytes = kEventMaxBytes) {
  const std::vector<std::uint8_t> bytes = encode_event(e, max_bytes);
  const DecodeResult r = decode_event(bytes);
  REQUIRE(r.status == DecodeStatus::ok);
  return r.event;
}

}  // namespace tacit::test
