// decode(encode(x)) equals x quantised to the documented resolution, field by field.
#include <cmath>
#include <limits>

#include "codec_test_util.hpp"

using namespace tacit;
using tacit::test::roundtrip;
using tacit::test::sample_event;

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("values already on the grid come back bit-identical") {
  const TeamEvent e = sample_event(3);
  tacit::test::require_same(roundtrip(e), [&] {
    TeamEvent q = e;
    // Obstacle confidences 0.2, 0.24, 0.28 → 51/255, 61.2→61/255, 71.4→71/255.
    q.obstacles[1].confidence = 61.0 / 255.0;
    q.obstacles[2].confidence = 71.0 / 255.0;
    return q;
  }());
}

TEST_CASE("positions / targets and ball position quantise to 1 mm / rounding to nearest") {
  TeamEvent e = sample_event(1);
  e.pose.position = {1.2344, -2.0006};
  e.walk_target = {4.5004, -3.0004};
  e.ball_position = {-0.0004, 0.0006};
  e.obstacles[0].position = {0.1237, -0.1233};
  const TeamEvent d = roundtrip(e);
  CHECK(d.pose.position == Vec2{1.234, -2.001});
  CHECK(d.walk_target == Vec2{4.5, -3.0});
  CHECK(d.ball_position == Vec2{0.0, 0.001});
  CHECK(d.obstacles[0].position == Vec2{0.124, -0.123});
}

TEST_CASE("velocities quantise to 1 mm/s") {
  TeamEvent e = sample_event(0);
  e.velocity = {0.2504, -0.0996};
  e.ball_velocity = {-3.2101, 7.0};
  const TeamEvent d = roundtrip(e);
  CHECK(d.velocity == Vec2{0.25, -0.1});
  CHECK(d.ball_velocity == Vec2{-3.21, 7.0});
}

TEST_CASE("stamp quantises to 10 ms and ball age to 10 ms") {
  TeamEvent e = sample_event(0);
  e.stamp = 123.456;
  e.ball_age = 2.004;
  TeamEvent d = roundtrip(e);
  CHECK(d.stamp == 123.46);
  CHECK(d.ball_age == 2.0);
  e.stamp = 599.994;
  e.ball_age = 0.006;
  d = roundtrip(e);
  CHECK(d.stamp == 599.99);
  CHECK(d.ball_age == 0.01);
}

TEST_CASE("confidences quantise to 1/255") {
  TeamEvent e = sample_event(1);
  e.pose_confidence = 0.33;  // 84.15 → 84
  e.ball_confidence = 1.0;
  e.obstacles[0].confidence = 0.0;
  const TeamEvent d = roundtrip(e);
  CHECK(d.pose_confidence == 84.0 / 255.0);
  CHECK(d.ball_confidence == 1.0);
  CHECK(d.obstacles[0].confidence == 0.0);
}

TEST_CASE("pose heading quantises to 2pi/65536 and comes back in (-pi / pi)") {
  TeamEvent e = sample_event(0);
  const double step = 2.0 * kPi / 65536.0;
  struct Case {
    double in, out;
  };
  const Case cases[] = {
      {0.0, 0.0},
      {kPi / 2.0, kPi / 2.0},
      {-kPi / 2.0, -kPi / 2.0},
      {3.0 * kPi / 2.0, -kPi / 2.0},  // wrapped
      {kPi, kPi},
      {-kPi, kPi},           // -pi and pi are the same heading
      {0.001, 10.0 * step},  // 0.001 / step = 10.43
      {-0.001, -10.0 * step},
      {2.0 * kPi + 0.001, 10.0 * step},
      {kPi - step / 4.0, kPi},  // rounds up to the half turn
  };
  for (const Case& c : cases) {
    e.pose.heading = c.in;
    INFO("heading " << c.in);
    CHECK(roundtrip(e).pose.heading == c.out);
  }
}

TEST_CASE("obstacle heading quantises to 2pi/256") {
  TeamEvent e = sample_event(1);
  const double step = 2.0 * kPi / 256.0;
  e.obstacles[0].heading = 0.1;  // 4.07 steps
  CHECK(roundtrip(e).obstacles[0].heading == 4.0 * step);
  e.obstacles[0].heading = -kPi / 4.0;  // -32 steps
  CHECK(roundtrip(e).obstacles[0].heading == -32.0 * step);
  e.obstacles[0].heading = kPi;
  CHECK(roundtrip(e).obstacles[0].heading == kPi);
}

TEST_CASE("identity / enums and flags round-trip exactly") {
  TeamEvent e = sample_event(0);
  for (int sender : {0, 1, 7, 255}) {
    e.sender = sender;
    CHECK(roundtrip(e).sender == sender);
  }
  for (int role : {kNoRole, 0, 6, 127}) {
    e.role = role;
    CHECK(roundtrip(e).role == role);
  }
  for (int s = 0; s <= 4; ++s) {
    e.game_state = static_cast<GameState>(s);
    CHECK(roundtrip(e).game_state == static_cast<GameState>(s));
  }
  for (std::uint16_t bits :
       {std::uint16_t{0}, std::uint16_t{kReasonRecovered}, std::uint16_t{kCodecKnownReasons}}) {
    e.reasons = bits;
    CHECK(roundtrip(e).reasons == bits);
  }
  for (int mask = 0; mask < 8; ++mask) {
    e.fallen = (mask & 1) != 0;
    e.penalized = (mask & 2) != 0;
    e.ball_valid = (mask & 4) != 0;
    const TeamEvent d = roundtrip(e);
    CHECK(d.fallen == e.fallen);
    CHECK(d.penalized == e.penalized);
    CHECK(d.ball_valid == e.ball_valid);
  }
}

TEST_CASE("out-of-range values saturate at the ends of their integer range") {
  TeamEvent e = sample_event(1);
  e.pose.position = {100.0, -100.0};
  e.velocity = {kInf, -kInf};
  e.walk_target = {32.7674, -32.7684};
  e.ball_position = {1e300, -1e300};
  e.ball_velocity = {40.0, -40.0};
  e.obstacles[0].position = {-kInf, kInf};
  e.pose_confidence = 2.0;
  e.ball_confidence = -0.5;
  e.obstacles[0].confidence = kInf;
  e.stamp = -5.0;
  e.ball_age = kInf;
  TeamEvent d = roundtrip(e);
  CHECK(d.pose.position == Vec2{32.767, -32.768});
  CHECK(d.velocity == Vec2{32.767, -32.768});
  CHECK(d.walk_target == Vec2{32.767, -32.768});
  CHECK(d.ball_position == Vec2{32.767, -32.768});
  CHECK(d.ball_velocity == Vec2{32.767, -32.768});
  CHECK(d.obstacles[0].position == Vec2{-32.768, 32.767});
  CHECK(d.pose_confidence == 1.0);
  CHECK(d.ball_confidence == 0.0);
  CHECK(d.obstacles[0].confidence == 1.0);
  CHECK(d.stamp == 0.0);
  CHECK(d.ball_age == 655.35);

  e.stamp = 1e12;
  e.ball_age = -1.0;
  d = roundtrip(e);
  CHECK(d.stamp == 42949672.95);
  CHECK(d.ball_age == 0.0);
  e.stamp = kInf;
  e.ball_age = 1000.0;
  d = roundtrip(e);
  CHECK(d.stamp == 42949672.95);
  CHECK(d.ball_age == 655.35);
}

TEST_CASE("random in-range events: error within half a step / re-encoding is a fixed point") {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 2000; ++i) {
    const TeamEvent e = tacit::test::random_event(rng, kEventMaxObstacles, false);
    const std::vector<std::uint8_t> bytes = encode_event(e);
    const DecodeResult r = decode_event(bytes);
    REQUIRE(r.ok());
    const TeamEvent& d = r.event;
    const double half_mm = 0.0005 + 1e-12;
    REQUIRE(std::abs(d.pose.position.x - e.pose.position.x) <= half_mm);
    REQUIRE(std::abs(d.ball_velocity.y - e.ball_velocity.y) <= half_mm);
    REQUIRE(std::abs(normalize_angle(d.pose.heading - e.pose.heading)) <=
            kCodecPoseHeadingResolution / 2.0 + 1e-12);
    REQUIRE(d.obstacles.size() == e.obstacles.size());
    for (std::size_t k = 0; k < d.obstacles.size(); ++k) {
      REQUIRE(std::abs(normalize_angle(d.obstacles[k].heading - e.obstacles[k].heading)) <=
              kCodecObstacleHeadingResolution / 2.0 + 1e-12);
    }
    if (e.stamp >= 0.0) REQUIRE(std::abs(d.stamp - e.stamp) <= 0.005 + 1e-9);
    // Quantising twice changes nothing, and the bytes are reproduced exactly.
    REQUIRE(encode_event(d) == bytes);
    tacit::test::require_same(quantize_event(d), d);
  }
}
