// encode_event: layout bytes, payload size, obstacle dropping and refused input.
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "codec_test_util.hpp"

using namespace tacit;
using tacit::test::sample_event;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("layout: header bytes of a hand event are the documented little-endian integers") {
  const std::vector<std::uint8_t> b = encode_event(sample_event(0));
  REQUIRE(b.size() == kEventHeaderBytes);
  const std::vector<std::uint8_t> expected = {
      0x01,                    // version
      0x03,                    // sender
      0x39, 0x30, 0x00, 0x00,  // stamp 12345 × 10 ms
      0x03, 0x00,              // reasons periodic|ball_found
      0x03,                    // game state playing
      0x02,                    // role 2
      0x04,                    // flags: ball_valid
      0xE2, 0x04, 0x0C, 0xFE,  // pose 1250 mm, -500 mm
      0x00, 0x40,              // heading 16384 (pi/2)
      0x99,                    // pose confidence 153 (0.6)
      0xFA, 0x00, 0x83, 0xFF,  // velocity 250, -125 mm/s
      0xD0, 0x07, 0xE8, 0x03,  // walk target 2000, 1000 mm
      0xAC, 0x0D, 0xEE, 0x02,  // ball 3500, 750 mm
      0x18, 0xFC, 0xF4, 0x01,  // ball velocity -1000, 500 mm/s
      0x33,                    // ball confidence 51 (0.2)
      0x32, 0x00,              // ball age 50 × 10 ms
      0x00,                    // obstacle count
  };
  CHECK(b == expected);

  TeamEvent e = sample_event(0);
  e.role = kNoRole;
  e.fallen = e.penalized = true;
  e.ball_valid = false;
  e.obstacles.push_back({{-1.0, 0.25}, 3.141592653589793 / 2.0, 1.0});
  const std::vector<std::uint8_t> c = encode_event(e);
  REQUIRE(c.size() == encoded_event_size(1));
  CHECK(c[9] == 0xFF);   // role -1 as int8
  CHECK(c[10] == 0x03);  // fallen | penalised
  CHECK(c[37] == 1);
  const std::vector<std::uint8_t> obstacle(c.begin() + 38, c.end());
  CHECK(obstacle == std::vector<std::uint8_t>{0x18, 0xFC, 0xFA, 0x00, 0x40, 0xFF});
}

TEST_CASE("0 obstacles and the maximum of 15 fit - the payload never exceeds 128 bytes") {
  CHECK(encode_event(sample_event(0)).size() == 38);
  CHECK(encode_event(sample_event(15)).size() == 128);
  CHECK(encode_event(sample_event(40)).size() == 128);
  CHECK(decode_event(encode_event(sample_event(15))).event.obstacles.size() == 15);

  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> limit(kEventHeaderBytes, kEventMaxBytes);
  for (int i = 0; i < 3000; ++i) {
    const TeamEvent e = tacit::test::random_event(rng, 40, true);
    const std::size_t max_bytes = i % 2 == 0 ? kEventMaxBytes : limit(rng);
    const std::vector<std::uint8_t> b = encode_event(e, max_bytes);
    REQUIRE(b.size() <= max_bytes);
    REQUIRE(b.size() <= kEventMaxBytes);
    const std::size_t fit = std::min(kEventMaxObstacles, (max_bytes - 38) / 6);
    REQUIRE(b.size() == encoded_event_size(std::min(fit, e.obstacles.size())));
    REQUIRE(decode_event(b).ok());
  }
}

TEST_CASE("max_bytes below 128 keeps as many obstacles as fit") {
  const TeamEvent e = sample_event(15);
  CHECK(encode_event(e, 38).size() == 38);
  CHECK(encode_event(e, 43).size() == 38);
  CHECK(encode_event(e, 44).size() == 44);
  CHECK(encode_event(e, 127).size() == 38 + 14 * 6);
  CHECK_THROWS_AS(encode_event(e, 37), CodecError);
  CHECK_THROWS_AS(encode_event(e, 129), CodecError);
  CHECK_THROWS_AS(encode_event(e, 0), CodecError);
}

TEST_CASE("obstacles are dropped lowest confidence first / kept ones stay in input order") {
  TeamEvent e = sample_event(0);
  // 18 obstacles; x = index, confidence a permutation so the three lowest are 5, 11, 16.
  const double conf[18] = {0.50, 0.60, 0.70, 0.80, 0.90, 0.01, 0.55, 0.65, 0.75,
                           0.85, 0.95, 0.02, 0.52, 0.62, 0.72, 0.82, 0.03, 0.92};
  for (int i = 0; i < 18; ++i) e.obstacles.push_back({{i * 1.0, 0.0}, 0.0, conf[i]});
  const TeamEvent d = tacit::test::roundtrip(e);
  REQUIRE(d.obstacles.size() == 15);
  std::vector<double> xs;
  for (const EventObstacle& o : d.obstacles) xs.push_back(o.position.x);
  CHECK(xs == std::vector<double>{0, 1, 2, 3, 4, 6, 7, 8, 9, 10, 12, 13, 14, 15, 17});

  // With a 50-byte limit (2 obstacles) the two most confident remain: 10 (0.95), 17 (0.92).
  const TeamEvent small = tacit::test::roundtrip(e, 50);
  REQUIRE(small.obstacles.size() == 2);
  CHECK(small.obstacles[0].position.x == 10.0);
  CHECK(small.obstacles[1].position.x == 17.0);
}

TEST_CASE("equal confidences: the later obstacle is dropped first") {
  TeamEvent e = sample_event(0);
  for (int i = 0; i < 17; ++i) e.obstacles.push_back({{i * 1.0, 0.0}, 0.0, 0.5});
  const TeamEvent d = tacit::test::roundtrip(e);
  REQUIRE(d.obstacles.size() == 15);
  CHECK(d.obstacles.front().position.x == 0.0);
  CHECK(d.obstacles.back().position.x == 14.0);
}

TEST_CASE("NaN in any field refuses the encoding with CodecError naming the field") {
  using Mut = std::function<void(TeamEvent&)>;
  const std::vector<std::pair<std::string, Mut>> cases = {
      {"stamp", [](TeamEvent& e) { e.stamp = kNaN; }},
      {"pose.position.x", [](TeamEvent& e) { e.pose.position.x = kNaN; }},
      {"pose.position.y", [](TeamEvent& e) { e.pose.position.y = kNaN; }},
      {"pose.heading", [](TeamEvent& e) { e.pose.heading = kNaN; }},
      {"pose_confidence", [](TeamEvent& e) { e.pose_confidence = kNaN; }},
      {"velocity.x", [](TeamEvent& e) { e.velocity.x = kNaN; }},
      {"walk_target.y", [](TeamEvent& e) { e.walk_target.y = kNaN; }},
      {"ball_position.x", [](TeamEvent& e) { e.ball_position.x = kNaN; }},
      {"ball_velocity.y", [](TeamEvent& e) { e.ball_velocity.y = kNaN; }},
      {"ball_confidence", [](TeamEvent& e) { e.ball_confidence = kNaN; }},
      {"ball_age", [](TeamEvent& e) { e.ball_age = kNaN; }},
      {"obstacles[1].position.x", [](TeamEvent& e) { e.obstacles[1].position.x = kNaN; }},
      {"obstacles[0].heading", [](TeamEvent& e) { e.obstacles[0].heading = kNaN; }},
      {"obstacles[1].confidence", [](TeamEvent& e) { e.obstacles[1].confidence = kNaN; }},
      // Even an obstacle that would be dropped for space is checked.
      {"obstacles[19].position.y", [](TeamEvent& e) { e.obstacles[19].position.y = kNaN; }},
  };
  for (const auto& [field, mutate] : cases) {
    TeamEvent e = sample_event(20);
    mutate(e);
    INFO(field);
    CHECK_THROWS_WITH(encode_event(e), Catch::Contains(field));
    CHECK_THROWS_AS(encode_event(e), CodecError);
  }
}

TEST_CASE("infinite headings are refused (they cannot be wrapped)") {
  TeamEvent e = sample_event(1);
  e.pose.heading = kInf;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("pose.heading"));
  e = sample_event(1);
  e.obstacles[0].heading = -kInf;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("obstacles[0].heading"));
}

TEST_CASE("identity and enum fields without an encoding are refused") {
  TeamEvent e = sample_event(0);
  e.sender = -1;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("sender"));
  e.sender = 256;
  CHECK_THROWS_AS(encode_event(e), CodecError);
  e = sample_event(0);
  e.role = -2;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("role"));
  e.role = 128;
  CHECK_THROWS_AS(encode_event(e), CodecError);
  e = sample_event(0);
  e.game_state = static_cast<GameState>(5);
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("game_state"));
  e = sample_event(0);
  e.reasons = static_cast<std::uint16_t>(1u << 12);
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("reasons") && Catch::Contains("0x1000"));
  e.reasons = 0x8001;
  CHECK_THROWS_AS(encode_event(e), CodecError);
  CHECK_THROWS_AS(quantize_event(e), CodecError);
}

TEST_CASE("quantize_event equals what the receiver decodes") {
  TeamEvent e = sample_event(20);
  e.pose.position = {1.2344, 0.0};
  const TeamEvent q = quantize_event(e, 60);
  tacit::test::require_same(q, decode_event(encode_event(e, 60)).event);
  CHECK(q.obstacles.size() == 3);
  CHECK(q.pose.position.x == 1.234);
}
