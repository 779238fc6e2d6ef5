// encode_event: layout bytes, payload size, relay and obstacle filling, skipped relays and
// refused input.
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "codec_test_util.hpp"

using namespace tacit;
using tacit::test::sample_event;
using tacit::test::sample_relay;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Stream bits of the parts, from the layout table (docs/codec.md), not from the codec's code.
constexpr std::size_t kMinBits = 109;        // game state .. relay count, no ball
constexpr std::size_t kBallBits = 46 + 8;    // record ball part + ball_age
constexpr std::size_t kRelayBits = 25 + 68;  // relay without ball
constexpr std::size_t kRelayBallBits = 139;  // relay with ball
constexpr std::size_t kObstacleBits = 38;
std::size_t bytes_for(std::size_t stream_bits) {
  return 8 + (stream_bits + 7) / 8;
}

// The sizes-table event of docs/codec.md: a ball, 7 acks, `relays` relays with a ball and
// `obstacles` obstacles.
TeamEvent table_event(std::size_t relays, std::size_t obstacles) {
  TeamEvent e = sample_event(obstacles, relays);
  e.acks = {1, 2, 4, 3, 5, 6, 7};
  return e;
}
}  // namespace

TEST_CASE("layout: header bytes and the whole payload of a hand event") {
  const std::vector<std::uint8_t> b = encode_event(sample_event(0));
  REQUIRE(b.size() == 31);
  const std::vector<std::uint8_t> header(b.begin(), b.begin() + 8);
  CHECK(header == std::vector<std::uint8_t>{
                      0x03,                    // version 3
                      0x03,                    // sender 3
                      0x39, 0x30, 0x00, 0x00,  // stamp 12345 x 10 ms
                      0x03, 0x00,              // reasons periodic|ball_found
                  });
  // The stream: game state 3, counter 4, pose 125 / -50 cm, heading 64 (pi/2), target 200 /
  // 100 cm, role 2, flags (fallen, penalized, restart) 0 0 0, loss 3 (0.2 x 15), ball_valid 1,
  // ball 350 / 75 cm, ball velocity -20 / 10 (5 cm/s), ball confidence 13 (0.2 x 63 = 12.6),
  // pose confidence 38 (37.8), velocity 5 / -3, ball age 5, 5 acks 2 15 4 15 15, no obstacles,
  // no relays, 1 padding bit (183 stream bits).
  const std::vector<std::uint8_t> expected = {0x03, 0x03, 0x39, 0x30, 0x00, 0x00, 0x03, 0x00,
                                              0xA3, 0x3E, 0x70, 0x7E, 0x20, 0x64, 0x20, 0x03,
                                              0xC1, 0xF4, 0x8A, 0x25, 0x60, 0x57, 0x68, 0xCC,
                                              0x82, 0xFE, 0x82, 0x22, 0x4F, 0xFF, 0x00};
  CHECK(b == expected);
  // A few fields read back from their documented bit offsets.
  CHECK(tacit::test::stream_bits(b, 0, 3) == 3);        // game state
  CHECK(tacit::test::stream_bits(b, 3, 4) == 4);        // counter
  CHECK(tacit::test::stream_bits(b, 7, 12) == 125);     // pose.x
  CHECK(tacit::test::stream_bits(b, 19, 12) == 0xFCE);  // pose.y -50, 12-bit two's complement
  CHECK(tacit::test::stream_bits(b, 31, 8) == 64);      // heading
  CHECK(tacit::test::stream_bits(b, 63, 4) == 2);       // role
  CHECK(tacit::test::stream_bits(b, 67, 3) == 0);       // fallen, penalized, restart
  CHECK(tacit::test::stream_bits(b, 70, 4) == 3);       // loss (record offset 63)
  CHECK(tacit::test::stream_bits(b, 74, 1) == 1);       // ball_valid (record offset 67)
  CHECK(tacit::test::stream_bits(b, 75, 12) == 350);    // ball_position.x
  CHECK(tacit::test::stream_bits(b, 121, 6) == 38);     // pose_confidence
  CHECK(tacit::test::stream_bits(b, 151, 5) == 5);      // ack count
}

TEST_CASE("layout: the exact bytes of a small payload with one relay") {
  const std::vector<std::uint8_t> b = encode_event(tacit::test::small_relay_event());
  // Header: version 3, sender 2, stamp 1000, reasons repair (bit 13).
  // Stream: game state 3, counter 5, pose 100 / -200 cm, heading 0, target 50 / 25 cm, role 1,
  // flags (fallen, penalized, restart) 0 0 1, loss 6 (0.4 x 15), ball_valid 0; pose confidence
  // 63, velocity 2 / 0; acks 3: 3 5 15; obstacles 0; relays 1: origin 1, counter 3, delta 50
  // (0.5 s), pose -300 / 0 cm, heading 64, target -350 / 0 cm, role 0, flags 0 1 0, loss 9
  // (0.6 x 15), ball_valid 1, ball 50 / -25 cm, ball velocity 20 / 0, ball confidence 63;
  // padding 4 bits. 260 stream bits = 33 bytes.
  const std::vector<std::uint8_t> expected = {
      0x03, 0x02, 0xE8, 0x03, 0x00, 0x00, 0x00, 0x20, 0x2B, 0x32, 0xC0, 0x79, 0x00, 0x19,
      0xC8, 0x80, 0xA0, 0xF9, 0x05, 0x00, 0xC6, 0xD4, 0x43, 0xC2, 0xC8, 0x00, 0x50, 0x3B,
      0x00, 0x00, 0x89, 0x3A, 0x00, 0x80, 0xB2, 0x0C, 0x9C, 0x3F, 0x05, 0xC0, 0x0F};
  CHECK(b == expected);
  CHECK(b.size() == 41);
  // The flags and losses of both records at their documented offsets: the sender's record
  // starts at stream bit 7, the relay's at 146 (ack count 97, obstacle count 114, relay count
  // 118, origin 121).
  CHECK(tacit::test::stream_bits(b, 7 + 60, 3) == 0b100);    // restart only
  CHECK(tacit::test::stream_bits(b, 7 + 63, 4) == 6);        // loss
  CHECK(tacit::test::stream_bits(b, 7 + 67, 1) == 0);        // ball_valid
  CHECK(tacit::test::stream_bits(b, 121, 5) == 1);           // relay origin
  CHECK(tacit::test::stream_bits(b, 146 + 60, 3) == 0b010);  // penalized
  CHECK(tacit::test::stream_bits(b, 146 + 63, 4) == 9);      // loss
  CHECK(tacit::test::stream_bits(b, 146 + 67, 1) == 1);      // ball_valid
  CHECK(encoded_event_size(tacit::test::small_relay_event()) == 41);
  const TeamEvent d = decode_event(b).event;
  REQUIRE(d.relays.size() == 1);
  CHECK(d.relays[0].stamp == 9.5);
  CHECK(d.relays[0].origin == 1);
  CHECK(d.relays[0].penalized);
  CHECK(!d.relays[0].restart);
  CHECK(d.relays[0].loss == 0.6);
  CHECK(d.restart);
  CHECK(d.loss == 0.4);
}

TEST_CASE("sizes: smallest payload and encoded_event_size of every part") {
  TeamEvent e;
  e.sender = 1;
  const std::vector<std::uint8_t> b = encode_event(e);
  CHECK(b.size() == kEventMinBytes);
  CHECK(kEventMinBytes == 22);
  CHECK(encoded_event_size(e) == 22);
  // Header: version 3, sender 1, stamp 0, reasons 0. Stream: game state 3 (playing), zeros,
  // role 15 (none) in stream bits 63..66, zeros; 109 bits, 3 padding bits.
  CHECK(b == std::vector<std::uint8_t>{0x03, 0x01, 0, 0, 0,    0,    0, 0, 0x03, 0, 0,
                                       0,    0,    0, 0, 0x80, 0x07, 0, 0, 0,    0, 0});
  // restart set: stream bit 69.
  e.restart = true;
  std::vector<std::uint8_t> with_restart = b;
  with_restart[16] = 0x27;
  CHECK(encode_event(e) == with_restart);
  e.restart = false;
  // loss: stream bits 70..73 (record offset 63, after restart and before ball_valid); 1.0 is
  // q = 15 (bits 70, 71 in byte 16, 72, 73 in byte 17), 0.5 is q = 8 (bit 73 only).
  e.loss = 1.0;
  std::vector<std::uint8_t> with_loss = b;
  with_loss[16] = 0xC7;
  with_loss[17] = 0x03;
  CHECK(encode_event(e) == with_loss);
  e.loss = 0.5;
  with_loss[16] = 0x07;
  with_loss[17] = 0x02;
  CHECK(encode_event(e) == with_loss);
  CHECK(encoded_event_size(e) == 22);
  e.loss = 0.0;
  e.ball_valid = true;
  CHECK(encoded_event_size(e) == bytes_for(kMinBits + kBallBits));  // 29
  CHECK(encode_event(e).size() == 29);
  e.acks.assign(7, kNoRecord);
  CHECK(encoded_event_size(e) == bytes_for(kMinBits + kBallBits + 28));
  e.relays.push_back(sample_relay(2, false));
  CHECK(encoded_event_size(e) == bytes_for(kMinBits + kBallBits + 28 + kRelayBits));
  e.relays.push_back(sample_relay(3, true));
  CHECK(encoded_event_size(e) ==
        bytes_for(kMinBits + kBallBits + 28 + kRelayBits + kRelayBallBits));
  e.obstacles.resize(3);
  const std::size_t all = kMinBits + kBallBits + 28 + kRelayBits + kRelayBallBits + 3 * 38;
  CHECK(encoded_event_size(e) == bytes_for(all));
  CHECK(encode_event(e).size() == bytes_for(all));
  // No bound check: 20 relays and 40 obstacles are counted in full.
  TeamEvent big = sample_event(40, 20);
  CHECK(encoded_event_size(big) ==
        bytes_for(kMinBits + kBallBits + 20 + 20 * kRelayBallBits + 40 * kObstacleBits));
}

TEST_CASE("sizes: the docs table of ball + 7 acks + k relays + n obstacles in 128 and 112") {
  struct Row {
    std::size_t relays, obstacles_128, obstacles_112;
  };
  // 128 bytes hold at most 5 relays with a ball (then 1 obstacle), 112 bytes 4 (then 2).
  const Row rows[] = {{0, 15, 15}, {1, 15, 13}, {2, 12, 9}, {3, 9, 5}, {4, 5, 2}, {5, 1, 2}};
  for (const Row& row : rows) {
    INFO("relays " << row.relays);
    const TeamEvent d128 = tacit::test::roundtrip(table_event(row.relays, 15), 128);
    CHECK(d128.relays.size() == std::min<std::size_t>(row.relays, 5));
    CHECK(d128.obstacles.size() == row.obstacles_128);
    const TeamEvent d112 = tacit::test::roundtrip(table_event(row.relays, 15), 112);
    CHECK(d112.obstacles.size() == row.obstacles_112);
    CHECK(d112.relays.size() == std::min<std::size_t>(row.relays, 4));
  }
  // The payload sizes of the table, and one obstacle more does not fit.
  CHECK(encoded_event_size(table_event(0, 15)) == 104);
  CHECK(encoded_event_size(table_event(1, 15)) == 121);
  CHECK(encoded_event_size(table_event(2, 12)) == 124);
  CHECK(encoded_event_size(table_event(2, 13)) == 129);
  CHECK(encoded_event_size(table_event(3, 9)) == 127);
  CHECK(encoded_event_size(table_event(3, 10)) == 132);
  CHECK(encoded_event_size(table_event(4, 5)) == 126);
  CHECK(encoded_event_size(table_event(4, 6)) == 130);
  CHECK(encoded_event_size(table_event(5, 1)) == 124);
  CHECK(encoded_event_size(table_event(5, 2)) == 129);
  CHECK(encoded_event_size(table_event(6, 0)) > 128);  // a 6th relay with a ball never fits
  // In 112 bytes.
  CHECK(tacit::test::roundtrip(table_event(1, 15), 112).obstacles.size() == 13);
  CHECK(encode_event(table_event(1, 15), 112).size() == 111);
  CHECK(encode_event(table_event(2, 15), 112).size() == 110);
  CHECK(encode_event(table_event(3, 15), 112).size() == 108);
  CHECK(encode_event(table_event(4, 15), 112).size() == 111);
  CHECK(encode_event(table_event(5, 15), 112).size() == 111);
}

TEST_CASE("0 to 15 obstacles / the payload never exceeds max_bytes") {
  CHECK(encode_event(sample_event(0)).size() == 31);
  CHECK(encode_event(sample_event(15)).size() == bytes_for(183 + 15 * kObstacleBits));
  CHECK(encode_event(sample_event(40)).size() == bytes_for(183 + 15 * kObstacleBits));
  CHECK(decode_event(encode_event(sample_event(15))).event.obstacles.size() == 15);
  CHECK(decode_event(encode_event(sample_event(40))).event.obstacles.size() == 15);

  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::size_t> limit(kEventMinBytes, kEventMaxBytes);
  int encoded = 0;
  for (int i = 0; i < 3000; ++i) {
    TeamEvent e = tacit::test::random_event(rng, 40, true, 12);
    if (i % 3 == 0) e.acks.clear();
    const std::size_t max_bytes = i % 2 == 0 ? kEventMaxBytes : limit(rng);
    TeamEvent mandatory = e;
    mandatory.relays.clear();
    mandatory.obstacles.clear();
    if (encoded_event_size(mandatory) > max_bytes) {
      CHECK_THROWS_AS(encode_event(e, max_bytes), CodecError);
      continue;
    }
    const std::vector<std::uint8_t> b = encode_event(e, max_bytes);
    ++encoded;
    REQUIRE(b.size() <= max_bytes);
    const DecodeResult d = decode_event(b);
    REQUIRE(d.ok());
    REQUIRE(d.event.relays.size() <= kCodecMaxRelays);
    REQUIRE(d.event.obstacles.size() <= kCodecMaxObstacles);
    REQUIRE(b.size() == encoded_event_size(d.event));
    // Nothing more fits: one more obstacle (if any was left out) would exceed max_bytes.
    if (d.event.obstacles.size() < std::min(e.obstacles.size(), kCodecMaxObstacles)) {
      TeamEvent more = d.event;
      more.obstacles.push_back({});
      REQUIRE(encoded_event_size(more) > max_bytes);
    }
  }
  CHECK(encoded > 2000);
}

TEST_CASE("max_bytes outside 22..128 or below the mandatory part is refused") {
  const TeamEvent e = sample_event(15, 3);
  CHECK_THROWS_WITH(encode_event(e, 21), Catch::Contains("max_bytes 21 not in [22, 128]"));
  CHECK_THROWS_AS(encode_event(e, 129), CodecError);
  CHECK_THROWS_AS(encode_event(e, 0), CodecError);
  // Ball and five acks: 183 stream bits, 31 bytes.
  CHECK(encode_event(e, 31).size() == 31);
  CHECK_THROWS_WITH(encode_event(e, 30), Catch::Contains("5 acks need 31 bytes"));
  CHECK_THROWS_AS(quantize_event(e, 30), CodecError);
  // No ball, no acks: the smallest payload fits max_bytes 22.
  TeamEvent small = e;
  small.ball_valid = false;
  small.acks.clear();
  CHECK(encode_event(small, 22).size() == 22);
  // 31 acks with a ball: 109 + 54 + 124 = 287 bits, 44 bytes; one obstacle more is 49 bytes,
  // a relay (with a ball, 139 bits) more 62.
  TeamEvent many = e;
  many.acks.assign(31, 1);
  CHECK(encode_event(many, 44).size() == 44);
  CHECK_THROWS_WITH(encode_event(many, 43), Catch::Contains("31 acks need 44 bytes"));
  CHECK(decode_event(encode_event(many, 48)).event.obstacles.empty());
  CHECK(decode_event(encode_event(many, 49)).event.obstacles.size() == 1);
  CHECK(decode_event(encode_event(many, 61)).event.relays.empty());
  CHECK(decode_event(encode_event(many, 61)).event.obstacles.size() == 3);
  CHECK(decode_event(encode_event(many, 62)).event.relays.size() == 1);
  CHECK(decode_event(encode_event(many, 62)).event.obstacles.empty());
}

TEST_CASE("filling: relays in input order first then obstacles in the rest - 128 and 112") {
  // Ball, 7 acks (191 bits), 7 relays with a ball (139 bits each), 15 obstacles (38 bits).
  const TeamEvent e = table_event(7, 15);
  const TeamEvent d128 = tacit::test::roundtrip(e, 128);  // 960 bits: 5 relays, 1 obstacle
  REQUIRE(d128.relays.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) CHECK(d128.relays[i].origin == e.relays[i].origin);
  REQUIRE(d128.obstacles.size() == 1);
  // The most confident obstacle (14).
  CHECK(d128.obstacles[0].position == Vec2{6.0, -1.5});
  const TeamEvent d112 = tacit::test::roundtrip(e, 112);  // 832 bits: 4 relays, 2 obstacles
  CHECK(d112.relays.size() == 4);
  REQUIRE(d112.obstacles.size() == 2);
  // The two most confident obstacles (13 and 14), in input order.
  CHECK(d112.obstacles[0].position == Vec2{5.5, -1.25});
  CHECK(d112.obstacles[1].position == Vec2{6.0, -1.5});
  const TeamEvent d60 = tacit::test::roundtrip(e, 60);  // 416 bits: 1 relay, 2 obstacles
  CHECK(d60.relays.size() == 1);
  CHECK(d60.obstacles.size() == 2);
  const TeamEvent d50 = tacit::test::roundtrip(e, 50);  // 336 bits: 191 + 139, 6 bits left
  CHECK(d50.relays.size() == 1);
  CHECK(d50.obstacles.empty());
  const TeamEvent d49 = tacit::test::roundtrip(e, 49);  // 328 bits: no relay, 3 obstacles
  CHECK(d49.relays.empty());
  CHECK(d49.obstacles.size() == 3);

  // Relays without a ball take 93 bits: at 128, 7 of them (651) + 3 obstacles (114) = 956; a
  // 4th obstacle (994) does not fit.
  TeamEvent light = table_event(0, 15);
  for (RobotId j : {1, 2, 4, 5, 6, 7, 8}) light.relays.push_back(sample_relay(j, false));
  light.relays.push_back(sample_relay(9, false));  // the 8th is never sent
  const TeamEvent dl = tacit::test::roundtrip(light, 128);
  CHECK(dl.relays.size() == 7);
  CHECK(dl.relays.back().origin == 8);
  CHECK(dl.obstacles.size() == 3);
  CHECK(encode_event(light, 128).size() == 128);
  // At 112 (832 bits): 6 relays (749 bits; the 7th would need 842) and 2 obstacles (825 bits,
  // 112 bytes).
  const TeamEvent dl112 = tacit::test::roundtrip(light, 112);
  CHECK(dl112.relays.size() == 6);
  CHECK(dl112.relays.back().origin == 7);
  CHECK(dl112.obstacles.size() == 2);
  CHECK(encode_event(light, 112).size() == 112);

  // In input order: the first relay that does not fit ends the relays (a later, smaller one is
  // not taken); the space left goes to obstacles. 4 relays with a ball and one without take
  // 191 + 4 x 139 + 93 = 840 bits, 120 left.
  TeamEvent order = table_event(4, 15);
  order.relays.push_back(sample_relay(6, false));  // 5th: fits
  order.relays.push_back(sample_relay(7, true));   // 6th: 139 bits, does not fit
  order.relays.push_back(sample_relay(8, false));  // would fit (93 bits), not taken
  const TeamEvent dorder = tacit::test::roundtrip(order, 128);
  CHECK(dorder.relays.size() == 5);
  CHECK(dorder.relays.back().origin == 6);
  CHECK(dorder.obstacles.size() == 3);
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

  // 183 + 2 x 38 = 259 bits = 33 bytes + 8: the two most confident remain, 10 (0.95), 17 (0.92).
  const TeamEvent small = tacit::test::roundtrip(e, 41);
  REQUIRE(small.obstacles.size() == 2);
  CHECK(small.obstacles[0].position.x == 10.0);
  CHECK(small.obstacles[1].position.x == 17.0);
  CHECK(tacit::test::roundtrip(e, 40).obstacles.size() == 1);
}

TEST_CASE("equal confidences: the later obstacle is dropped first") {
  TeamEvent e = sample_event(0);
  for (int i = 0; i < 17; ++i) e.obstacles.push_back({{i * 1.0, 0.0}, 0.0, 0.5});
  const TeamEvent d = tacit::test::roundtrip(e);
  REQUIRE(d.obstacles.size() == 15);
  CHECK(d.obstacles.front().position.x == 0.0);
  CHECK(d.obstacles.back().position.x == 14.0);
}

TEST_CASE("relays whose stamp delta does not fit 16 bits or whose stamp is negative are skipped") {
  TeamEvent e = sample_event(0);  // stamp 123.45 s = 12345
  e.stamp = 400.0;                // 40000
  auto relay = [](RobotId origin, double stamp) {
    SharedRecord r = sample_relay(origin, false);
    r.stamp = stamp;
    return r;
  };
  e.relays = {
      relay(1, 400.0 - 327.67),  // delta 32767: the largest, sent
      relay(2, 400.0 - 327.68),  // delta 32768: skipped
      relay(4, 400.0 + 327.68),  // delta -32768: the smallest, sent (origin newer than event)
      relay(5, 400.0 + 327.69),  // delta -32769: skipped
      relay(6, -kInf),           // skipped
      relay(7, kInf),            // skipped
      relay(8, 400.0),           // delta 0: sent
  };
  const TeamEvent d = tacit::test::roundtrip(e);
  REQUIRE(d.relays.size() == 3);
  CHECK(d.relays[0].origin == 1);
  CHECK(d.relays[0].stamp == 72.33);
  CHECK(d.relays[1].origin == 4);
  CHECK(d.relays[1].stamp == 727.68);
  CHECK(d.relays[2].origin == 8);
  CHECK(d.relays[2].stamp == 400.0);

  // A negative origin stamp: -0.005 s rounds to -1 (skipped), -0.004 s to 0 (sent as 0).
  TeamEvent n = sample_event(0);
  n.relays = {relay(1, -0.005), relay(2, -0.004), relay(4, -2.0)};
  const TeamEvent dn = tacit::test::roundtrip(n);
  REQUIRE(dn.relays.size() == 1);
  CHECK(dn.relays[0].origin == 2);
  CHECK(dn.relays[0].stamp == 0.0);

  // Skipped relays do not count towards the 7: 3 skipped then 7 sent.
  TeamEvent many = sample_event(0);
  many.acks.clear();
  many.ball_valid = false;
  for (RobotId j : {10, 11, 12}) many.relays.push_back(relay(j, -1.0));
  for (RobotId j : {1, 2, 4, 5, 6, 7, 8, 9}) many.relays.push_back(relay(j, 100.0));
  const TeamEvent dm = tacit::test::roundtrip(many);
  REQUIRE(dm.relays.size() == 7);
  CHECK(dm.relays.front().origin == 1);
  CHECK(dm.relays.back().origin == 8);
}

TEST_CASE("the sender's own earlier record is relayed - a later or same-stamp one is skipped") {
  TeamEvent e = sample_event(0);  // sender 3, counter 4, stamp 123.45 s
  auto own = [](std::uint8_t counter, double stamp) {
    SharedRecord r = sample_relay(3, false);
    r.counter = counter;
    r.stamp = stamp;
    return r;
  };
  const auto sent = [&](double stamp) {
    TeamEvent with = e;
    with.relays = {sample_relay(1, false), own(3, stamp)};
    const TeamEvent d = tacit::test::roundtrip(with);
    CHECK(quantize_event(with).relays == d.relays);
    return d.relays;
  };
  const std::vector<SharedRecord> earlier = sent(123.44);  // delta 1: sent
  REQUIRE(earlier.size() == 2);
  CHECK(earlier[1].origin == 3);
  CHECK(earlier[1].counter == 3);
  CHECK(earlier[1].stamp == 123.44);
  CHECK(sent(123.45).size() == 1);   // delta 0: skipped
  CHECK(sent(123.46).size() == 1);   // delta -1: skipped
  CHECK(sent(123.454).size() == 1);  // rounds to the event's stamp
}

TEST_CASE("NaN in any stored field refuses the encoding with CodecError naming the field") {
  using Mut = std::function<void(TeamEvent&)>;
  const std::vector<std::pair<std::string, Mut>> cases = {
      {"stamp", [](TeamEvent& e) { e.stamp = kNaN; }},
      {"pose.position.x", [](TeamEvent& e) { e.pose.position.x = kNaN; }},
      {"pose.position.y", [](TeamEvent& e) { e.pose.position.y = kNaN; }},
      {"pose.heading", [](TeamEvent& e) { e.pose.heading = kNaN; }},
      {"pose_confidence", [](TeamEvent& e) { e.pose_confidence = kNaN; }},
      {"velocity.x", [](TeamEvent& e) { e.velocity.x = kNaN; }},
      {"velocity.y", [](TeamEvent& e) { e.velocity.y = kNaN; }},
      {"walk_target.x", [](TeamEvent& e) { e.walk_target.x = kNaN; }},
      {"walk_target.y", [](TeamEvent& e) { e.walk_target.y = kNaN; }},
      {"loss", [](TeamEvent& e) { e.loss = kNaN; }},
      {"ball_position.x", [](TeamEvent& e) { e.ball_position.x = kNaN; }},
      {"ball_position.y", [](TeamEvent& e) { e.ball_position.y = kNaN; }},
      {"ball_velocity.x", [](TeamEvent& e) { e.ball_velocity.x = kNaN; }},
      {"ball_velocity.y", [](TeamEvent& e) { e.ball_velocity.y = kNaN; }},
      {"ball_confidence", [](TeamEvent& e) { e.ball_confidence = kNaN; }},
      {"ball_age", [](TeamEvent& e) { e.ball_age = kNaN; }},
      {"obstacles[1].position.x", [](TeamEvent& e) { e.obstacles[1].position.x = kNaN; }},
      {"obstacles[0].heading", [](TeamEvent& e) { e.obstacles[0].heading = kNaN; }},
      {"obstacles[1].confidence", [](TeamEvent& e) { e.obstacles[1].confidence = kNaN; }},
      // Even an obstacle or relay that would be dropped for space is checked.
      {"obstacles[19].position.y", [](TeamEvent& e) { e.obstacles[19].position.y = kNaN; }},
      {"relays[0].stamp", [](TeamEvent& e) { e.relays[0].stamp = kNaN; }},
      {"relays[1].pose.position.x", [](TeamEvent& e) { e.relays[1].pose.position.x = kNaN; }},
      {"relays[1].pose.position.y", [](TeamEvent& e) { e.relays[1].pose.position.y = kNaN; }},
      {"relays[2].pose.heading", [](TeamEvent& e) { e.relays[2].pose.heading = kNaN; }},
      {"relays[0].walk_target.x", [](TeamEvent& e) { e.relays[0].walk_target.x = kNaN; }},
      {"relays[0].walk_target.y", [](TeamEvent& e) { e.relays[0].walk_target.y = kNaN; }},
      {"relays[0].loss", [](TeamEvent& e) { e.relays[0].loss = kNaN; }},
      {"relays[4].loss", [](TeamEvent& e) { e.relays[4].loss = -kNaN; }},
      {"relays[0].ball_position.x", [](TeamEvent& e) { e.relays[0].ball_position.x = kNaN; }},
      {"relays[0].ball_position.y", [](TeamEvent& e) { e.relays[0].ball_position.y = kNaN; }},
      {"relays[3].ball_velocity.x", [](TeamEvent& e) { e.relays[3].ball_velocity.x = kNaN; }},
      {"relays[3].ball_velocity.y", [](TeamEvent& e) { e.relays[3].ball_velocity.y = kNaN; }},
      {"relays[1].ball_confidence", [](TeamEvent& e) { e.relays[1].ball_confidence = kNaN; }},
      {"relays[6].walk_target.y", [](TeamEvent& e) { e.relays[6].walk_target.y = kNaN; }},
      {"relays[6].loss", [](TeamEvent& e) { e.relays[6].loss = kNaN; }},  // not sent: no room
      // loss is stored with and without a ball, so it is checked either way.
      {"loss",
       [](TeamEvent& e) {
         e.ball_valid = false;
         e.loss = kNaN;
       }},
      {"relays[2].loss",
       [](TeamEvent& e) {
         e.relays[2].ball_valid = false;
         e.relays[2].loss = kNaN;
       }},
      // A relay beyond the seven that are sent, and one skipped for its stamp, are checked too.
      {"relays[7].loss",
       [](TeamEvent& e) {
         e.relays.push_back(sample_relay(20, false));
         e.relays[7].loss = kNaN;
       }},
      {"relays[3].loss",
       [](TeamEvent& e) {
         e.relays[3].stamp = -100.0;  // skipped: negative origin stamp
         e.relays[3].loss = kNaN;
       }},
  };
  for (const auto& [field, mutate] : cases) {
    TeamEvent e = sample_event(20, 7);
    REQUIRE_NOTHROW(encode_event(e));
    mutate(e);
    INFO(field);
    CHECK_THROWS_WITH(encode_event(e), Catch::Contains(field + " is NaN"));
    CHECK_THROWS_AS(encode_event(e), CodecError);
  }
}

TEST_CASE("ball_valid false: the ball fields are not stored - not even checked for NaN") {
  TeamEvent e = sample_event(1, 1);
  e.ball_valid = false;
  e.relays[0].ball_valid = false;
  TeamEvent zero = e;
  zero.ball_position = zero.ball_velocity = {};
  zero.ball_confidence = zero.ball_age = 0.0;
  zero.relays[0].ball_position = zero.relays[0].ball_velocity = {};
  zero.relays[0].ball_confidence = 0.0;
  CHECK(encode_event(e) == encode_event(zero));
  CHECK(encode_event(e).size() == 41);  // 109 + 20 (acks) + 38 + 93 bits
  const TeamEvent d = tacit::test::roundtrip(e);
  CHECK(d.ball_position == Vec2{});
  CHECK(d.ball_velocity == Vec2{});
  CHECK(d.ball_confidence == 0.0);
  CHECK(d.ball_age == 0.0);
  CHECK(d.relays[0].ball_position == Vec2{});
  CHECK(d.relays[0].ball_velocity == Vec2{});
  CHECK(d.relays[0].ball_confidence == 0.0);
  e.ball_position.x = kNaN;
  e.ball_age = kNaN;
  e.relays[0].ball_confidence = kNaN;
  CHECK(encode_event(e) == encode_event(zero));
}

TEST_CASE("infinite headings are refused (they cannot be wrapped)") {
  TeamEvent e = sample_event(1, 1);
  e.pose.heading = kInf;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("pose.heading must be finite"));
  e = sample_event(1, 1);
  e.obstacles[0].heading = -kInf;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("obstacles[0].heading"));
  e = sample_event(1, 1);
  e.relays[0].pose.heading = kInf;
  CHECK_THROWS_WITH(encode_event(e), Catch::Contains("relays[0].pose.heading must be finite"));
}

TEST_CASE("identity / enum / counter and ack values without an encoding are refused") {
  struct Case {
    std::string message;
    std::function<void(TeamEvent&)> mutate;
  };
  const std::vector<Case> cases = {
      {"sender 0 not in [1, 31]", [](TeamEvent& e) { e.sender = 0; }},
      {"sender 32 not in [1, 31]", [](TeamEvent& e) { e.sender = 32; }},
      {"sender -1", [](TeamEvent& e) { e.sender = -1; }},
      {"role -2 not in [-1, 14]", [](TeamEvent& e) { e.role = -2; }},
      {"role 15 not in [-1, 14]", [](TeamEvent& e) { e.role = 15; }},
      {"game_state 5 is not a GameState",
       [](TeamEvent& e) { e.game_state = static_cast<GameState>(5); }},
      {"reasons has unknown bits 0x4000", [](TeamEvent& e) { e.reasons = 0x4001; }},
      {"reasons has unknown bits 0x8000", [](TeamEvent& e) { e.reasons = 0x8000; }},
      {"counter 15 not in [0, 14]", [](TeamEvent& e) { e.counter = 15; }},
      {"counter 255", [](TeamEvent& e) { e.counter = 255; }},
      {"acks has 32 entries (at most 31)", [](TeamEvent& e) { e.acks.assign(32, 0); }},
      {"acks[4] 16 not in [0, 15]", [](TeamEvent& e) { e.acks[4] = 16; }},
      {"relays[1].origin 0 not in [1, 31]", [](TeamEvent& e) { e.relays[1].origin = 0; }},
      {"relays[0].origin 32 not in [1, 31]", [](TeamEvent& e) { e.relays[0].origin = 32; }},
      {"relays[2].counter 4 is the event's own counter",
       [](TeamEvent& e) { e.relays[2].origin = 3, e.relays[2].counter = 4; }},
      {"relays[2].origin 1 repeats an earlier relay's origin",
       [](TeamEvent& e) { e.relays[2].origin = 1; }},
      {"relays[1].counter 15 not in [0, 14]", [](TeamEvent& e) { e.relays[1].counter = 15; }},
      {"relays[0].role 15 not in [-1, 14]", [](TeamEvent& e) { e.relays[0].role = 15; }},
      {"relays[0].role -2", [](TeamEvent& e) { e.relays[0].role = -2; }},
      // A relay beyond the seven that are sent is checked too.
      {"relays[8].origin 20 repeats an earlier relay's origin",
       [](TeamEvent& e) {
         for (RobotId j : {20, 20}) e.relays.push_back(sample_relay(j, false));
       }},
  };
  for (const Case& c : cases) {
    TeamEvent e = sample_event(0, 7);
    REQUIRE_NOTHROW(encode_event(e));
    c.mutate(e);
    INFO(c.message);
    CHECK_THROWS_WITH(encode_event(e), Catch::Contains(c.message));
    CHECK_THROWS_AS(encode_event(e), CodecError);
    CHECK_THROWS_AS(quantize_event(e), CodecError);
  }
  // The limits themselves are accepted.
  TeamEvent e = sample_event(0, 1);
  e.sender = 31;
  e.role = 14;
  e.counter = 14;
  e.reasons = kCodecKnownReasons;
  e.acks.assign(31, 15);
  e.relays[0].origin = 30;
  e.relays[0].counter = 14;
  e.relays[0].role = kNoRole;
  CHECK_NOTHROW(encode_event(e));
}

TEST_CASE("quantize_event equals what the receiver decodes") {
  TeamEvent e = sample_event(20, 3);
  e.pose.position = {1.2344, 0.0};
  const TeamEvent q = quantize_event(e, 90);
  tacit::test::require_same(q, decode_event(encode_event(e, 90)).event);
  CHECK(q.relays.size() == 3);     // 183 + 3 x 139 = 600 of 656 bits
  CHECK(q.obstacles.size() == 1);  // 56 bits left: one obstacle of 38
  CHECK(q.pose.position.x == 1.23);
}
