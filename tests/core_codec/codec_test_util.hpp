#pragma once
// Shared helpers of the codec tests: hand-made events, a seeded random event, an exact
// field-by-field comparison (TeamEvent has no operator==) and bit access to a payload's stream.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "tacit/core/codec.hpp"

namespace tacit::test {

/// A teammate's record as a relay carries it (values on the codec's grid).
inline SharedRecord sample_relay(RobotId origin, bool ball = true) {
  SharedRecord r;
  r.origin = origin;
  r.counter = static_cast<std::uint8_t>(origin % 15);
  r.stamp = 120.0 + 0.25 * origin;
  r.pose = {{-4.0 + 0.5 * origin, 0.5}, 3.141592653589793};
  r.walk_target = {-4.5, 0.25 * origin};
  r.role = origin % 15;
  r.fallen = origin % 2 == 0;
  r.penalized = origin % 3 == 0;
  r.restart = origin % 4 == 0;
  r.loss = static_cast<double>(origin % 16) / 15.0;
  r.ball_valid = ball;
  if (ball) {
    r.ball_position = {3.0, 1.0};
    r.ball_velocity = {0.5, -0.25};
    r.ball_confidence = 21.0 / 63.0;
  }
  return r;
}

/// Sender 3 with a ball, five acks, `obstacles` obstacles and `relays` relays (origins 1, 2,
/// 4, 5, ...: never the sender).
inline TeamEvent sample_event(std::size_t obstacles = 2, std::size_t relays = 0) {
  TeamEvent e;
  e.sender = 3;
  e.stamp = 123.45;
  e.reasons = kReasonPeriodic | kReasonBallFound;
  e.game_state = GameState::playing;
  e.counter = 4;
  e.pose = {{1.25, -0.5}, 1.5707963267948966};
  e.pose_confidence = 0.6;
  e.velocity = {0.25, -0.15};
  e.walk_target = {2.0, 1.0};
  e.role = 2;
  e.fallen = false;
  e.penalized = false;
  e.loss = 0.2;  // 3/15
  e.ball_valid = true;
  e.ball_position = {3.5, 0.75};
  e.ball_velocity = {-1.0, 0.5};
  e.ball_confidence = 0.2;
  e.ball_age = 0.5;
  e.acks = {2, kNoRecord, 4, kNoRecord, kNoRecord};
  for (std::size_t i = 0; i < obstacles; ++i) {
    const double k = static_cast<double>(i);
    e.obstacles.push_back({{-1.0 + 0.5 * k, 2.0 - 0.25 * k}, 0.0, 0.2 + 0.04 * k});
  }
  for (std::size_t i = 0; i < relays; ++i) {
    const auto origin = static_cast<RobotId>(i < 2 ? i + 1 : i + 2);
    e.relays.push_back(sample_relay(origin));
  }
  return e;
}

/// Sender 2 without a ball, restart set, loss 0.4 (6/15), three acks and one relay (origin 1,
/// penalized, loss 0.6 (9/15), with a ball, restart not set): the "small payload with one relay"
/// whose 41 bytes test_codec_encode spells out.
inline TeamEvent small_relay_event() {
  TeamEvent e;
  e.sender = 2;
  e.stamp = 10.0;
  e.reasons = kReasonRepair;
  e.game_state = GameState::playing;
  e.counter = 5;
  e.pose = {{1.0, -2.0}, 0.0};
  e.pose_confidence = 1.0;
  e.velocity = {0.1, 0.0};
  e.walk_target = {0.5, 0.25};
  e.role = 1;
  e.restart = true;
  e.loss = 0.4;
  e.acks = {3, 5, kNoRecord};
  SharedRecord r;
  r.origin = 1;
  r.counter = 3;
  r.stamp = 9.5;
  r.pose = {{-3.0, 0.0}, 1.5707963267948966};
  r.walk_target = {-3.5, 0.0};
  r.role = 0;
  r.penalized = true;
  r.loss = 0.6;
  r.ball_valid = true;
  r.ball_position = {0.5, -0.25};
  r.ball_velocity = {1.0, 0.0};
  r.ball_confidence = 1.0;
  e.relays.push_back(r);
  return e;
}

/// A random record body for a relay of `origin` whose stamp is near `stamp`.
inline SharedRecord random_relay(std::mt19937_64& rng, RobotId origin, double stamp, bool wild) {
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::uniform_real_distribution<double> wide(-40.0, 40.0);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  std::uniform_real_distribution<double> unit(-0.2, 1.2);
  std::uniform_real_distribution<double> age(-320.0, 320.0);
  std::uniform_int_distribution<int> coin(0, 1);
  std::uniform_int_distribution<int> role(-1, kCodecMaxRole);
  std::uniform_int_distribution<int> counter(0, kCodecMaxCounter);
  auto p = [&] { return wild && coin(rng) && coin(rng) ? wide(rng) : pos(rng); };
  SharedRecord r;
  r.origin = origin;
  r.counter = static_cast<std::uint8_t>(counter(rng));
  r.stamp = std::max(0.0, stamp - age(rng));
  r.pose = {{p(), p()}, angle(rng)};
  r.walk_target = {p(), p()};
  r.role = role(rng);
  r.fallen = coin(rng) != 0;
  r.penalized = coin(rng) != 0;
  r.restart = coin(rng) != 0;
  r.loss = unit(rng);  // also below 0 and above 1: saturates
  r.ball_valid = coin(rng) != 0;
  if (r.ball_valid || wild) {  // wild: ball fields also when not valid (they are dropped)
    r.ball_position = {p(), p()};
    r.ball_velocity = {p() / 2.0, p() / 2.0};
    r.ball_confidence = unit(rng);
  }
  return r;
}

/// A random event whose values lie in the codec's ranges, plus occasional out-of-range ones
/// when `wild` is set, with up to `max_obstacles` obstacles, `max_relays` relays (distinct
/// origins, now and then the sender's own with another counter; stamps within the delta range)
/// and 0..31 acks. Deterministic
/// for a given generator state.
inline TeamEvent random_event(std::mt19937_64& rng, std::size_t max_obstacles, bool wild,
                              std::size_t max_relays = 0) {
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::uniform_real_distribution<double> wide(-40.0, 40.0);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  std::uniform_real_distribution<double> unit(-0.2, 1.2);
  std::uniform_real_distribution<double> time(-5.0, 3000.0);
  std::uniform_int_distribution<int> coin(0, 1);
  std::uniform_int_distribution<int> role(-1, kCodecMaxRole);
  std::uniform_int_distribution<int> sender(1, kCodecMaxRobot);
  std::uniform_int_distribution<int> state(0, 4);
  std::uniform_int_distribution<int> reasons(0, kCodecKnownReasons);
  std::uniform_int_distribution<int> counter(0, kCodecMaxCounter);
  std::uniform_int_distribution<int> ack(0, 15);
  std::uniform_int_distribution<std::size_t> acks(0, 8);
  std::uniform_int_distribution<std::size_t> count(0, max_obstacles);
  std::uniform_int_distribution<std::size_t> relay_count(0, max_relays);
  auto p = [&] { return wild && coin(rng) && coin(rng) ? wide(rng) : pos(rng); };
  TeamEvent e;
  e.sender = sender(rng);
  e.stamp = time(rng);
  e.reasons = static_cast<std::uint16_t>(reasons(rng));
  e.game_state = static_cast<GameState>(state(rng));
  e.counter = static_cast<std::uint8_t>(counter(rng));
  e.pose = {{p(), p()}, angle(rng)};
  e.pose_confidence = unit(rng);
  e.velocity = {p() / 2.0, p() / 2.0};
  e.walk_target = {p(), p()};
  e.role = role(rng);
  e.fallen = coin(rng) != 0;
  e.penalized = coin(rng) != 0;
  e.restart = coin(rng) != 0;
  e.loss = wild && coin(rng) && coin(rng) ? wide(rng) : unit(rng);
  e.ball_valid = coin(rng) != 0;
  if (e.ball_valid || wild) {
    e.ball_position = {p(), p()};
    e.ball_velocity = {p() / 2.0, p() / 2.0};
    e.ball_confidence = unit(rng);
    e.ball_age = wild ? time(rng) / 100.0 : time(rng) / 150.0;
  }
  const std::size_t n_acks = coin(rng) && coin(rng) && coin(rng) ? kCodecMaxAcks : acks(rng);
  for (std::size_t i = 0; i < n_acks; ++i) e.acks.push_back(static_cast<std::uint8_t>(ack(rng)));
  const std::size_t n = count(rng);
  for (std::size_t i = 0; i < n; ++i) e.obstacles.push_back({{p(), p()}, angle(rng), unit(rng)});
  std::vector<RobotId> origins;
  for (RobotId j = 1; j <= kCodecMaxRobot; ++j) {
    if (j != e.sender || coin(rng)) origins.push_back(j);
  }
  std::shuffle(origins.begin(), origins.end(), rng);
  const std::size_t m = relay_count(rng);
  const double at = std::max(0.0, e.stamp);
  for (std::size_t i = 0; i < m; ++i) {
    SharedRecord r = random_relay(rng, origins[i], at, wild);
    if (r.origin == e.sender) {  // an earlier record of its own: older stamp, another counter
      if (at < 1.0) continue;
      r.stamp = std::max(0.0, at - 0.02 - std::abs(at - r.stamp));
      if (r.counter == e.counter)
        r.counter = static_cast<std::uint8_t>((r.counter + 1) % kRecordCounterModulo);
    }
    e.relays.push_back(r);
  }
  return e;
}

/// Drops obstacles, then relays, from the back until everything in `e` fits one payload.
inline void trim_to_fit(TeamEvent& e, std::size_t max_bytes = kEventMaxBytes) {
  while (encoded_event_size(e) > max_bytes) {
    if (!e.obstacles.empty()) {
      e.obstacles.pop_back();
    } else if (!e.relays.empty()) {
      e.relays.pop_back();
    } else {
      e.acks.pop_back();
    }
  }
}

inline void require_same(const TeamEvent& a, const TeamEvent& b) {
  REQUIRE(a.sender == b.sender);
  REQUIRE(a.stamp == b.stamp);
  REQUIRE(a.reasons == b.reasons);
  REQUIRE(a.game_state == b.game_state);
  REQUIRE(a.counter == b.counter);
  REQUIRE(a.pose.position.x == b.pose.position.x);
  REQUIRE(a.pose.position.y == b.pose.position.y);
  REQUIRE(a.pose.heading == b.pose.heading);
  REQUIRE(a.pose_confidence == b.pose_confidence);
  REQUIRE(a.velocity == b.velocity);
  REQUIRE(a.walk_target == b.walk_target);
  REQUIRE(a.role == b.role);
  REQUIRE(a.fallen == b.fallen);
  REQUIRE(a.penalized == b.penalized);
  REQUIRE(a.restart == b.restart);
  REQUIRE(a.loss == b.loss);
  REQUIRE(a.ball_valid == b.ball_valid);
  REQUIRE(a.ball_position == b.ball_position);
  REQUIRE(a.ball_velocity == b.ball_velocity);
  REQUIRE(a.ball_confidence == b.ball_confidence);
  REQUIRE(a.ball_age == b.ball_age);
  REQUIRE(a.acks == b.acks);
  REQUIRE(a.obstacles.size() == b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    REQUIRE(a.obstacles[i].position == b.obstacles[i].position);
    REQUIRE(a.obstacles[i].heading == b.obstacles[i].heading);
    REQUIRE(a.obstacles[i].confidence == b.obstacles[i].confidence);
  }
  REQUIRE(a.relays.size() == b.relays.size());
  for (std::size_t i = 0; i < a.relays.size(); ++i) {
    INFO("relay " << i);
    REQUIRE(a.relays[i] == b.relays[i]);
  }
}

inline TeamEvent roundtrip(const TeamEvent& e, std::size_t max_bytes = kEventMaxBytes) {
  const std::vector<std::uint8_t> bytes = encode_event(e, max_bytes);
  const DecodeResult r = decode_event(bytes);
  REQUIRE(r.status == DecodeStatus::ok);
  return r.event;
}

/// Bits [bit, bit + width) of the stream of `bytes` (stream bit i = bit i % 8 of byte 8 + i / 8).
inline std::uint32_t stream_bits(const std::vector<std::uint8_t>& bytes, std::size_t bit,
                                 unsigned width) {
  std::uint32_t v = 0;
  for (unsigned k = 0; k < width; ++k) {
    const std::size_t i = kEventStreamOffset * 8 + bit + k;
    v |= static_cast<std::uint32_t>((bytes.at(i / 8) >> (i % 8)) & 1u) << k;
  }
  return v;
}

/// Overwrites bits [bit, bit + width) of the stream with the low bits of `value`.
inline void set_stream_bits(std::vector<std::uint8_t>& bytes, std::size_t bit, unsigned width,
                            std::uint32_t value) {
  for (unsigned k = 0; k < width; ++k) {
    const std::size_t i = kEventStreamOffset * 8 + bit + k;
    const auto mask = static_cast<std::uint8_t>(1u << (i % 8));
    if ((value >> k) & 1u) {
      bytes.at(i / 8) = static_cast<std::uint8_t>(bytes.at(i / 8) | mask);
    } else {
      bytes.at(i / 8) = static_cast<std::uint8_t>(bytes.at(i / 8) & ~mask);
    }
  }
}

/// Stream bit offsets of sample_event's parts, from the layout table in docs/codec.md (not from
/// the codec's code): game state 0, counter 3, record 7 (114 bits with the ball), extras 121
/// (30 bits with ball_age), ack count 151.
struct SampleOffsets {
  std::size_t acks;       ///< the ack count
  std::size_t obstacles;  ///< the obstacle count
  std::size_t relays;     ///< the relay count
  std::size_t end;        ///< one past the last field
};
inline SampleOffsets offsets_of(const TeamEvent& e) {
  const std::size_t record = 68 + (e.ball_valid ? 46 : 0);
  const std::size_t extras = 22 + (e.ball_valid ? 8 : 0);
  SampleOffsets o;
  o.acks = 7 + record + extras;
  o.obstacles = o.acks + 5 + 4 * e.acks.size();
  o.relays = o.obstacles + 4 + 38 * e.obstacles.size();
  o.end = o.relays + 3;
  for (const SharedRecord& r : e.relays) o.end += 25 + 68 + (r.ball_valid ? 46 : 0);
  return o;
}

}  // namespace tacit::test
