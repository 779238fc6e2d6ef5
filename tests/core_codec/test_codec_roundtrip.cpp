// decode(encode(x)) equals x quantised to the documented resolution, field by field.
#include <cmath>
#include <limits>

#include "codec_test_util.hpp"

using namespace tacit;
using tacit::test::roundtrip;
using tacit::test::sample_event;
using tacit::test::sample_relay;

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("values already on the grid come back bit-identical") {
  TeamEvent e = sample_event(3, 2);
  // Off-grid values of sample_event: confidences 0.6 (37.8/63), 0.2 (12.6), 0.24 (15.12), 0.28
  // (17.64); a grid event has their quantised values.
  e.pose_confidence = 38.0 / 63.0;
  e.ball_confidence = 13.0 / 63.0;
  e.obstacles[0].confidence = 13.0 / 63.0;
  e.obstacles[1].confidence = 15.0 / 63.0;
  e.obstacles[2].confidence = 18.0 / 63.0;
  e.obstacles[0].heading = -kPi / 2.0;
  e.acks = {0, 1, 4, 14, 15, 15, 7};
  e.restart = true;
  e.relays[0].restart = true;
  e.loss = 14.0 / 15.0;
  e.relays[0].loss = 1.0;
  tacit::test::require_same(roundtrip(e), e);
  CHECK(roundtrip(e).relays[1] == sample_relay(2));
  tacit::test::require_same(roundtrip(tacit::test::small_relay_event()),
                            tacit::test::small_relay_event());
}

TEST_CASE("positions / targets / ball and obstacle positions quantise to 1 cm - half away from 0") {
  TeamEvent e = sample_event(1, 1);
  e.pose.position = {1.2344, -2.0061};
  e.walk_target = {0.125, -0.125};  // exactly half a centimetre above 12 / below -12
  e.ball_position = {-0.004, 0.006};
  e.obstacles[0].position = {0.1237, -0.1233};
  e.relays[0].pose.position = {-3.337, 0.375};
  e.relays[0].walk_target = {0.0449, -0.0551};
  e.relays[0].ball_position = {1.0049, -1.0051};
  const TeamEvent d = roundtrip(e);
  CHECK(d.pose.position == Vec2{1.23, -2.01});
  CHECK(d.walk_target == Vec2{0.13, -0.13});
  CHECK(d.ball_position == Vec2{0.0, 0.01});
  CHECK(d.obstacles[0].position == Vec2{0.12, -0.12});
  CHECK(d.relays[0].pose.position == Vec2{-3.34, 0.38});
  CHECK(d.relays[0].walk_target == Vec2{0.04, -0.06});
  CHECK(d.relays[0].ball_position == Vec2{1.0, -1.01});
}

TEST_CASE("velocities quantise to 5 cm/s") {
  TeamEvent e = sample_event(0, 1);
  e.velocity = {0.2624, -0.0874};               // 5.248 -> 5, -1.748 -> -2
  e.ball_velocity = {-3.21, 0.625};             // -64.2 -> -64, 12.5 -> 13 (half away from zero)
  e.relays[0].ball_velocity = {-0.625, 0.024};  // -12.5 -> -13, 0.48 -> 0
  const TeamEvent d = roundtrip(e);
  CHECK(d.velocity == Vec2{0.25, -0.1});
  CHECK(d.ball_velocity == Vec2{-3.2, 0.65});
  CHECK(d.relays[0].ball_velocity == Vec2{-0.65, 0.0});
}

TEST_CASE("stamp and relay stamps quantise to 10 ms / ball age to 0.1 s") {
  TeamEvent e = sample_event(0, 1);
  e.stamp = 123.456;
  e.ball_age = 2.04;
  e.relays[0].stamp = 100.004;
  TeamEvent d = roundtrip(e);
  CHECK(d.stamp == 123.46);
  CHECK(d.ball_age == 2.0);
  CHECK(d.relays[0].stamp == 100.0);
  e.stamp = 299.994;
  e.ball_age = 0.25;          // 2.5 tenths -> 3 (half away from zero)
  e.relays[0].stamp = 0.125;  // 12.5 -> 13
  d = roundtrip(e);
  CHECK(d.stamp == 299.99);
  CHECK(d.ball_age == 0.3);
  CHECK(d.relays[0].stamp == 0.13);
  // The origin stamp is stamp - delta in 10 ms integers, so it is exact for any event stamp.
  e.stamp = 1000.0;
  e.relays[0].stamp = 999.99;
  d = roundtrip(e);
  CHECK(d.relays[0].stamp == 999.99);
  e.relays[0].stamp = 1100.07;  // newer than the event: a negative delta
  CHECK(roundtrip(e).relays[0].stamp == 1100.07);
}

TEST_CASE("confidences quantise to 1/63") {
  TeamEvent e = sample_event(1, 1);
  e.pose_confidence = 0.33;  // 20.79 -> 21
  e.ball_confidence = 1.0;
  e.obstacles[0].confidence = 0.0;
  e.relays[0].ball_confidence = 0.5;  // exactly 31.5 -> 32 (half away from zero)
  const TeamEvent d = roundtrip(e);
  CHECK(d.pose_confidence == 21.0 / 63.0);
  CHECK(d.ball_confidence == 1.0);
  CHECK(d.obstacles[0].confidence == 0.0);
  CHECK(d.relays[0].ball_confidence == 32.0 / 63.0);
}

TEST_CASE("loss quantises to 1/15 - half away from zero - on the sender and on relays") {
  TeamEvent e = sample_event(0, 2);
  struct Case {
    double in;
    std::uint32_t q;  // round(in x 15), half away from zero, clamped to 0..15
  };
  // 0.5 x 15 = 7.5 -> 8 and 0.1 x 15 = 1.5 -> 2 (half away from zero); 0.45 -> 0, 0.9 -> 1,
  // 6.9 -> 7, 14.25 -> 14, 14.85 -> 15.
  const Case cases[] = {{0.0, 0},   {1.0, 15},  {0.2, 3},        {0.5, 8},
                        {0.1, 2},   {0.03, 0},  {0.06, 1},       {0.46, 7},
                        {0.95, 14}, {0.99, 15}, {1.0 / 15.0, 1}, {7.0 / 15.0, 7}};
  for (const Case& c : cases) {
    INFO("loss " << c.in);
    e.loss = c.in;
    e.relays[0].loss = c.in;
    e.relays[1].loss = 1.0 - c.in;
    const TeamEvent d = roundtrip(e);
    CHECK(d.loss == static_cast<double>(c.q) / 15.0);
    CHECK(d.relays[0].loss == static_cast<double>(c.q) / 15.0);
    CHECK(std::abs(d.relays[1].loss - (1.0 - c.in)) <= 0.5 / 15.0 + 1e-12);
    CHECK(record_of(d).loss == d.loss);
  }
  // Every stored value comes back exactly, on the sender and on a relay independently.
  for (int q = 0; q <= 15; ++q) {
    e.loss = q / 15.0;
    e.relays[0].loss = (15 - q) / 15.0;
    const TeamEvent d = roundtrip(e);
    CHECK(d.loss == q / 15.0);
    CHECK(d.relays[0].loss == (15 - q) / 15.0);
    CHECK(d.relays[1].loss == e.relays[1].loss);
  }
  // loss is part of the record: stored with and without a ball.
  e.loss = 0.4;
  e.relays[0].loss = 0.6;
  for (bool ball : {false, true}) {
    e.ball_valid = ball;
    for (SharedRecord& r : e.relays) r.ball_valid = !ball;
    const TeamEvent d = roundtrip(e);
    CHECK(d.loss == 0.4);
    CHECK(d.relays[0].loss == 0.6);
  }
}

TEST_CASE("headings quantise to 2pi/256 and come back in (-pi / pi)") {
  TeamEvent e = sample_event(1, 1);
  const double step = 2.0 * kPi / 256.0;
  struct Case {
    double in, out;
  };
  const Case cases[] = {
      {0.0, 0.0},
      {kPi / 2.0, kPi / 2.0},
      {-kPi / 2.0, -kPi / 2.0},
      {3.0 * kPi / 2.0, -kPi / 2.0},  // wrapped
      {kPi, kPi},
      {-kPi, kPi},        // -pi and pi are the same heading
      {0.1, 4.0 * step},  // 0.1 / step = 4.07
      {-0.1, -4.0 * step},
      {2.0 * kPi + 0.1, 4.0 * step},
      {-kPi / 4.0, -32.0 * step},
      {kPi - step / 4.0, kPi},  // rounds up to the half turn
      {-kPi + step / 4.0, kPi},
  };
  for (const Case& c : cases) {
    INFO("heading " << c.in);
    e.pose.heading = c.in;
    e.obstacles[0].heading = c.in;
    e.relays[0].pose.heading = c.in;
    const TeamEvent d = roundtrip(e);
    CHECK(d.pose.heading == c.out);
    CHECK(d.obstacles[0].heading == c.out);
    CHECK(d.relays[0].pose.heading == c.out);
  }
}

TEST_CASE("identity / enums / counters / flags and acks round-trip exactly") {
  TeamEvent e = sample_event(0, 1);  // relay origin 1
  for (int sender : {2, 3, 7, 31}) {
    e.sender = sender;
    CHECK(roundtrip(e).sender == sender);
  }
  e.sender = 3;
  for (int role = kNoRole; role <= kCodecMaxRole; ++role) {
    e.role = role;
    e.relays[0].role = kCodecMaxRole - role - 1;
    const TeamEvent d = roundtrip(e);
    CHECK(d.role == role);
    CHECK(d.relays[0].role == kCodecMaxRole - role - 1);
  }
  for (int s = 0; s <= 4; ++s) {
    e.game_state = static_cast<GameState>(s);
    CHECK(roundtrip(e).game_state == static_cast<GameState>(s));
  }
  for (std::uint16_t bits :
       {std::uint16_t{0}, std::uint16_t{kReasonRecovered},
        std::uint16_t{kReasonStriker | kReasonRepair}, std::uint16_t{kCodecKnownReasons}}) {
    e.reasons = bits;
    CHECK(roundtrip(e).reasons == bits);
  }
  for (std::uint8_t c = 0; c <= kCodecMaxCounter; ++c) {
    e.counter = c;
    e.relays[0].counter = static_cast<std::uint8_t>(kCodecMaxCounter - c);
    const TeamEvent d = roundtrip(e);
    CHECK(d.counter == c);
    CHECK(d.relays[0].counter == kCodecMaxCounter - c);
  }
  for (RobotId origin : {1, 2, 4, 30, 31}) {
    e.relays[0].origin = origin;
    CHECK(roundtrip(e).relays[0].origin == origin);
  }
  for (int mask = 0; mask < 256; ++mask) {
    e.fallen = (mask & 1) != 0;
    e.penalized = (mask & 2) != 0;
    e.restart = (mask & 4) != 0;
    e.ball_valid = (mask & 8) != 0;
    e.relays[0].fallen = (mask & 16) != 0;
    e.relays[0].penalized = (mask & 32) != 0;
    e.relays[0].restart = (mask & 64) != 0;
    e.relays[0].ball_valid = (mask & 128) != 0;
    const TeamEvent d = roundtrip(e);
    CHECK(d.fallen == e.fallen);
    CHECK(d.penalized == e.penalized);
    CHECK(d.restart == e.restart);
    CHECK(d.ball_valid == e.ball_valid);
    CHECK(d.relays[0].fallen == e.relays[0].fallen);
    CHECK(d.relays[0].penalized == e.relays[0].penalized);
    CHECK(d.relays[0].restart == e.relays[0].restart);
    CHECK(d.relays[0].ball_valid == e.relays[0].ball_valid);
  }
  // Acks: every value 0..15 at every position, and every count 0..31.
  e.acks.clear();
  for (int k = 0; k < 31; ++k) e.acks.push_back(static_cast<std::uint8_t>(k % 16));
  CHECK(roundtrip(e).acks == e.acks);
  for (std::size_t n = 0; n <= kCodecMaxAcks; ++n) {
    e.acks.assign(n, static_cast<std::uint8_t>(15 - n % 16));
    CHECK(roundtrip(e).acks == e.acks);
  }
}

TEST_CASE("restart round-trips on the sender and on each relay on its own") {
  TeamEvent e = sample_event(2, 5);  // relay origins 1, 2, 4, 5, 6
  for (SharedRecord& r : e.relays) r.restart = false;
  e.restart = false;
  TeamEvent d = roundtrip(e);
  CHECK(!d.restart);
  for (const SharedRecord& r : d.relays) CHECK(!r.restart);
  // A relay with restart set, its neighbours without: only that record carries the flag, and
  // the relayed record is record_of the origin's own restart event.
  e.relays[2].restart = true;
  d = roundtrip(e);
  REQUIRE(d.relays.size() == 5);
  CHECK(!d.restart);
  for (std::size_t i = 0; i < d.relays.size(); ++i) {
    INFO("relay " << i);
    CHECK(d.relays[i].restart == (i == 2));
    CHECK(d.relays[i] == e.relays[i]);  // sample_relay's values are on the grid
  }
  // Only the sender's.
  e.relays[2].restart = false;
  e.restart = true;
  d = roundtrip(e);
  CHECK(d.restart);
  CHECK(record_of(d).restart);
  for (const SharedRecord& r : d.relays) CHECK(!r.restart);
  // restart with and without a ball on both sides (the bit sits before ball_valid).
  for (bool ball : {false, true}) {
    e.ball_valid = ball;
    for (SharedRecord& r : e.relays) {
      r.ball_valid = !ball;
      r.restart = true;
    }
    d = roundtrip(e);
    CHECK(d.restart);
    CHECK(d.ball_valid == ball);
    for (const SharedRecord& r : d.relays) {
      CHECK(r.restart);
      CHECK(r.ball_valid == !ball);
    }
  }
}

TEST_CASE("out-of-range values saturate at the ends of their integer range") {
  TeamEvent e = sample_event(1, 1);
  e.pose.position = {100.0, -100.0};
  e.velocity = {kInf, -kInf};
  e.walk_target = {20.4749, -20.4851};
  e.ball_position = {1e300, -1e300};
  e.ball_velocity = {6.374, -6.426};
  e.obstacles[0].position = {-kInf, kInf};
  e.pose_confidence = 2.0;
  e.ball_confidence = -0.5;
  e.obstacles[0].confidence = kInf;
  e.stamp = -5.0;
  e.ball_age = kInf;
  e.loss = 2.0;
  SharedRecord& r = e.relays[0];
  r.loss = -kInf;
  r.pose.position = {-kInf, 21.0};
  r.walk_target = {1e9, -1e9};
  r.ball_position = {20.48, -20.49};
  r.ball_velocity = {kInf, -7.0};
  r.ball_confidence = 1.5;
  r.stamp = 0.0;  // the event stamp saturates to 0: delta 0
  TeamEvent d = roundtrip(e);
  CHECK(d.pose.position == Vec2{20.47, -20.48});
  CHECK(d.velocity == Vec2{6.35, -6.4});
  CHECK(d.walk_target == Vec2{20.47, -20.48});
  CHECK(d.ball_position == Vec2{20.47, -20.48});
  CHECK(d.ball_velocity == Vec2{6.35, -6.4});
  CHECK(d.obstacles[0].position == Vec2{-20.48, 20.47});
  CHECK(d.pose_confidence == 1.0);
  CHECK(d.ball_confidence == 0.0);
  CHECK(d.obstacles[0].confidence == 1.0);
  CHECK(d.stamp == 0.0);
  CHECK(d.ball_age == 25.5);
  CHECK(d.loss == 1.0);
  REQUIRE(d.relays.size() == 1);
  CHECK(d.relays[0].loss == 0.0);
  CHECK(d.relays[0].pose.position == Vec2{-20.48, 20.47});
  CHECK(d.relays[0].walk_target == Vec2{20.47, -20.48});
  CHECK(d.relays[0].ball_position == Vec2{20.47, -20.48});
  CHECK(d.relays[0].ball_velocity == Vec2{6.35, -6.4});
  CHECK(d.relays[0].ball_confidence == 1.0);
  CHECK(d.relays[0].stamp == 0.0);

  e.stamp = 1e12;
  e.ball_age = -1.0;
  e.loss = -0.5;
  e.relays[0].stamp = 42949672.95 - 300.0;
  e.relays[0].loss = 1e300;
  d = roundtrip(e);
  CHECK(d.stamp == 42949672.95);
  CHECK(d.ball_age == 0.0);
  CHECK(d.loss == 0.0);
  CHECK(d.relays[0].stamp == 42949372.95);
  CHECK(d.relays[0].loss == 1.0);
  e.stamp = kInf;
  e.ball_age = 25.54;
  e.loss = kInf;
  e.relays[0].loss = -1e-9;
  d = roundtrip(e);
  CHECK(d.stamp == 42949672.95);
  CHECK(d.ball_age == 25.5);
  CHECK(d.loss == 1.0);
  CHECK(d.relays[0].loss == 0.0);
  e.loss = -kInf;
  e.relays[0].loss = 1.0 + 1.0 / 30.0;  // 15.5: clamped to 15
  d = roundtrip(e);
  CHECK(d.loss == 0.0);
  CHECK(d.relays[0].loss == 1.0);
  e.ball_age = 1e9;
  CHECK(roundtrip(e).ball_age == 25.5);
  e.ball_age = 25.44;
  CHECK(roundtrip(e).ball_age == 25.4);
}

TEST_CASE("random in-range events with relays / acks / obstacles: error within half a step") {
  std::mt19937_64 rng(20240611);
  int relays = 0, obstacles = 0, acks = 0, restarts = 0, losses = 0;
  for (int i = 0; i < 2000; ++i) {
    TeamEvent e = tacit::test::random_event(rng, kCodecMaxObstacles, false, kCodecMaxRelays);
    tacit::test::trim_to_fit(e);  // everything in e is sent, in order
    const std::vector<std::uint8_t> bytes = encode_event(e);
    REQUIRE(bytes.size() == encoded_event_size(e));
    const DecodeResult r = decode_event(bytes);
    REQUIRE(r.ok());
    const TeamEvent& d = r.event;
    const double half_cm = 0.005 + 1e-12;
    const double half_speed = 0.025 + 1e-12;
    const double half_turn = kCodecHeadingResolution / 2.0 + 1e-12;
    const double half_conf = 0.5 / 63.0 + 1e-12;
    const double half_loss = 0.5 / 15.0 + 1e-12;
    auto near_vec = [](Vec2 a, Vec2 b, double tol) {
      return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol;
    };
    auto near_unit = [&](double a, double b) {
      return std::abs(a - std::clamp(b, 0.0, 1.0)) <= half_conf;
    };
    auto near_loss = [&](double a, double b) {
      return std::abs(a - std::clamp(b, 0.0, 1.0)) <= half_loss;
    };
    auto near_turn = [&](double a, double b) {
      return std::abs(normalize_angle(a - b)) <= half_turn;
    };
    REQUIRE(d.sender == e.sender);
    REQUIRE(d.counter == e.counter);
    REQUIRE(d.role == e.role);
    REQUIRE(d.reasons == e.reasons);
    REQUIRE(d.game_state == e.game_state);
    REQUIRE(d.fallen == e.fallen);
    REQUIRE(d.penalized == e.penalized);
    REQUIRE(d.restart == e.restart);
    REQUIRE(d.ball_valid == e.ball_valid);
    restarts += e.restart ? 1 : 0;
    if (e.stamp >= 0.0) REQUIRE(std::abs(d.stamp - e.stamp) <= 0.005 + 1e-9);
    REQUIRE(near_vec(d.pose.position, e.pose.position, half_cm));
    REQUIRE(near_turn(d.pose.heading, e.pose.heading));
    REQUIRE(near_vec(d.walk_target, e.walk_target, half_cm));
    REQUIRE(near_vec(d.velocity, e.velocity, half_speed));
    REQUIRE(near_unit(d.pose_confidence, e.pose_confidence));
    REQUIRE(near_loss(d.loss, e.loss));
    losses += d.loss > 0.0 && d.loss < 1.0 ? 1 : 0;
    if (e.ball_valid) {
      REQUIRE(near_vec(d.ball_position, e.ball_position, half_cm));
      REQUIRE(near_vec(d.ball_velocity, e.ball_velocity, half_speed));
      REQUIRE(near_unit(d.ball_confidence, e.ball_confidence));
      REQUIRE(std::abs(d.ball_age - std::clamp(e.ball_age, 0.0, 25.5)) <= 0.05 + 1e-12);
    }
    REQUIRE(d.acks == e.acks);
    acks += static_cast<int>(e.acks.size());
    REQUIRE(d.obstacles.size() == e.obstacles.size());
    obstacles += static_cast<int>(e.obstacles.size());
    for (std::size_t k = 0; k < d.obstacles.size(); ++k) {
      REQUIRE(near_vec(d.obstacles[k].position, e.obstacles[k].position, half_cm));
      REQUIRE(near_turn(d.obstacles[k].heading, e.obstacles[k].heading));
      REQUIRE(near_unit(d.obstacles[k].confidence, e.obstacles[k].confidence));
    }
    REQUIRE(d.relays.size() == e.relays.size());
    relays += static_cast<int>(e.relays.size());
    for (std::size_t k = 0; k < d.relays.size(); ++k) {
      const SharedRecord& a = d.relays[k];
      const SharedRecord& b = e.relays[k];
      REQUIRE(a.origin == b.origin);
      REQUIRE(a.counter == b.counter);
      REQUIRE(a.role == b.role);
      REQUIRE(a.fallen == b.fallen);
      REQUIRE(a.penalized == b.penalized);
      REQUIRE(a.restart == b.restart);
      REQUIRE(a.ball_valid == b.ball_valid);
      restarts += b.restart ? 1 : 0;
      // The origin stamp is the event's quantised stamp minus an integer delta: within half a
      // step of the relay's own stamp.
      REQUIRE(std::abs(a.stamp - b.stamp) <= 0.005 + 1e-9);
      REQUIRE(near_vec(a.pose.position, b.pose.position, half_cm));
      REQUIRE(near_turn(a.pose.heading, b.pose.heading));
      REQUIRE(near_vec(a.walk_target, b.walk_target, half_cm));
      REQUIRE(near_loss(a.loss, b.loss));
      losses += a.loss > 0.0 && a.loss < 1.0 ? 1 : 0;
      if (b.ball_valid) {
        REQUIRE(near_vec(a.ball_position, b.ball_position, half_cm));
        REQUIRE(near_vec(a.ball_velocity, b.ball_velocity, half_speed));
        REQUIRE(near_unit(a.ball_confidence, b.ball_confidence));
      }
    }
    // Quantising twice changes nothing, and the bytes are reproduced exactly.
    REQUIRE(encode_event(d) == bytes);
    tacit::test::require_same(quantize_event(d), d);
    // A relayed record holds exactly what the origin's own event gives (record_of).
    if (!d.relays.empty()) {
      TeamEvent own;
      const SharedRecord& rec = d.relays[0];
      own.sender = rec.origin;
      own.counter = rec.counter;
      own.stamp = rec.stamp;
      own.pose = rec.pose;
      own.walk_target = rec.walk_target;
      own.role = rec.role;
      own.fallen = rec.fallen;
      own.penalized = rec.penalized;
      own.restart = rec.restart;
      own.loss = rec.loss;
      own.ball_valid = rec.ball_valid;
      own.ball_position = rec.ball_position;
      own.ball_velocity = rec.ball_velocity;
      own.ball_confidence = rec.ball_confidence;
      REQUIRE(record_of(quantize_event(own)) == rec);
    }
  }
  // The generator is not degenerate.
  CHECK(relays > 2000);
  CHECK(obstacles > 2000);
  CHECK(acks > 2000);
  CHECK(restarts > 2000);
  CHECK(losses > 2000);  // strictly between 0 and 1 (not only saturated ones)
}
