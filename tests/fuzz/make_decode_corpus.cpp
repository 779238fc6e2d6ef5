// Writes the seed corpus of fuzz_decode_event: real encode_event() payloads (defaults, the
// smallest payload, a typical event with every obstacle count 0..15, relays 1..7 with and without
// a ball, acks 0..31, the 128-byte maximum, saturated and extreme values, every game state, flag
// and reason, loss values on the sender and on a relay) and broken ones (one or more per
// DecodeStatus reject reason).
// Usage: make_decode_corpus <output folder>. Deterministic (fixed values, no RNG).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "tacit/core/codec.hpp"

namespace {

using tacit::SharedRecord;
using tacit::TeamEvent;
using Bytes = std::vector<std::uint8_t>;

void write(const std::filesystem::path& dir, const std::string& name, const Bytes& bytes) {
  std::ofstream out(dir / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", (dir / name).c_str());
    std::exit(1);
  }
}

// Sets bits [bit, bit + width) of the stream (stream bit i = bit i % 8 of byte 8 + i / 8).
void set_stream_bits(Bytes& b, std::size_t bit, unsigned width, std::uint32_t value) {
  for (unsigned k = 0; k < width; ++k) {
    const std::size_t i = tacit::kEventStreamOffset * 8 + bit + k;
    const auto mask = static_cast<std::uint8_t>(1u << (i % 8));
    b.at(i / 8) = static_cast<std::uint8_t>(((value >> k) & 1u) ? (b.at(i / 8) | mask)
                                                                : (b.at(i / 8) & ~mask));
  }
}

SharedRecord relay(tacit::RobotId origin, bool ball) {
  SharedRecord r;
  r.origin = origin;
  r.counter = static_cast<std::uint8_t>(origin % 15);
  r.stamp = 120.0 + 0.37 * origin;
  r.pose = {{-4.0 + 0.6 * origin, 2.5 - 0.3 * origin}, -3.0 + 0.5 * origin};
  r.walk_target = {-4.5 + 0.4 * origin, 0.25 * origin};
  r.role = origin % 15;
  r.fallen = origin % 2 == 0;
  r.penalized = origin % 3 == 0;
  r.restart = origin % 4 == 1;
  r.loss = 0.12 * (origin % 9);  // 0 .. 0.96: q = round(loss x 15) 0 .. 14
  r.ball_valid = ball;
  if (ball) {
    r.ball_position = {3.0 - 0.1 * origin, 1.0};
    r.ball_velocity = {0.5, -0.25 * origin};
    r.ball_confidence = 0.1 * origin;
  }
  return r;
}

TeamEvent typical(std::size_t obstacles, std::size_t relays = 0, bool relay_ball = true) {
  TeamEvent e;
  e.sender = 3;
  e.stamp = 123.45;
  e.reasons = tacit::kReasonPeriodic | tacit::kReasonBallFound;
  e.counter = 4;
  e.pose = {{1.25, -0.5}, 1.5707963267948966};
  e.pose_confidence = 0.6;
  e.velocity = {0.25, -0.15};
  e.walk_target = {2.0, 1.0};
  e.role = 2;
  e.loss = 0.06;  // q = 1 (0.9 rounded)
  e.ball_valid = true;
  e.ball_position = {3.5, 0.75};
  e.ball_velocity = {-1.0, 0.5};
  e.ball_confidence = 0.2;
  e.ball_age = 0.5;
  e.acks = {2, tacit::kNoRecord, 4, tacit::kNoRecord, 9};
  for (std::size_t i = 0; i < obstacles; ++i) {
    const double k = static_cast<double>(i);
    e.obstacles.push_back({{-4.0 + 0.5 * k, 3.0 - 0.4 * k}, -3.0 + 0.4 * k, 0.05 + 0.06 * k});
  }
  for (std::size_t i = 0; i < relays; ++i) {
    const auto origin = static_cast<tacit::RobotId>(i < 2 ? i + 1 : i + 2);  // never 3
    e.relays.push_back(relay(origin, relay_ball));
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output folder>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);

  TeamEvent minimal;
  minimal.sender = 1;
  write(dir, "minimal", tacit::encode_event(minimal));  // kEventMinBytes
  for (std::size_t n = 0; n <= tacit::kCodecMaxObstacles; ++n)
    write(dir, "typical-obstacles-" + std::to_string(n), tacit::encode_event(typical(n)));
  // More obstacles than fit: the 15 most confident are kept.
  write(dir, "max-obstacles-from-20", tacit::encode_event(typical(20)));
  // 1..5 relays with a ball (a 6th does not fit), 1..7 without, 7 with every second one a ball.
  for (std::size_t k = 1; k <= tacit::kCodecMaxRelays; ++k) {
    if (k <= 5) write(dir, "relays-" + std::to_string(k), tacit::encode_event(typical(0, k)));
    write(dir, "relays-" + std::to_string(k) + "-no-ball",
          tacit::encode_event(typical(0, k, false)));
  }
  TeamEvent mixed = typical(0, 7, false);
  for (std::size_t i = 1; i < mixed.relays.size(); i += 2)
    mixed.relays[i] = relay(mixed.relays[i].origin, true);
  write(dir, "relays-7-mixed-ball", tacit::encode_event(mixed));
  // The sender's own previous record (origin 3, counter 3, 10 s earlier) among two others.
  TeamEvent own = typical(2, 2);
  own.relays.push_back(relay(3, true));
  own.relays.back().counter = 3;
  own.relays.back().stamp = own.stamp - 10.0;
  write(dir, "relays-own-previous", tacit::encode_event(own));
  // Relays and obstacles filling 128 and 112 bytes.
  write(dir, "relays-3-obstacles-15-max-128", tacit::encode_event(typical(15, 3)));
  write(dir, "relays-7-obstacles-15-max-112", tacit::encode_event(typical(15, 7), 112));
  write(dir, "max-bytes-40", tacit::encode_event(typical(10, 2), 40));
  for (std::size_t a : {0, 1, 7, 31}) {
    TeamEvent e = typical(2, 1);
    e.acks.clear();
    for (std::size_t i = 0; i < a; ++i) e.acks.push_back(static_cast<std::uint8_t>(i % 16));
    write(dir, "acks-" + std::to_string(a), tacit::encode_event(e));
  }

  TeamEvent hi = typical(15, 2);
  const double inf = std::numeric_limits<double>::infinity();
  hi.sender = 31;
  hi.stamp = 1e12;
  hi.reasons = tacit::kCodecKnownReasons;
  hi.game_state = tacit::GameState::finished;
  hi.counter = tacit::kCodecMaxCounter;
  hi.role = tacit::kCodecMaxRole;
  hi.fallen = hi.penalized = hi.restart = hi.ball_valid = true;
  hi.pose = {{inf, -inf}, -3.141592653589793};
  hi.pose_confidence = 2.0;
  hi.loss = inf;  // saturates to 1
  hi.velocity = {40.0, -40.0};
  hi.walk_target = {-inf, inf};
  hi.ball_position = {20.475, -20.485};
  hi.ball_velocity = {1e9, -1e9};
  hi.ball_confidence = -1.0;
  hi.ball_age = 1e6;
  hi.acks.assign(7, 15);
  for (auto& o : hi.obstacles) o.position = {100.0, -100.0};
  hi.relays[0].stamp = (4294967295.0 - 32767.0) / 100.0;  // the largest delta
  hi.relays[1].stamp = 42949672.95;                       // delta 0
  hi.relays[1].origin = 30;
  hi.relays[1].counter = tacit::kCodecMaxCounter;
  hi.relays[1].pose.position = {-inf, inf};
  hi.relays[0].loss = 2.0;   // saturates to 1
  hi.relays[1].loss = -inf;  // saturates to 0
  write(dir, "saturated-extremes", tacit::encode_event(hi));

  TeamEvent lo;
  lo.sender = 2;
  lo.stamp = -5.0;
  lo.role = tacit::kNoRole;
  lo.ball_age = -1.0;
  lo.loss = -1.0;
  lo.pose.heading = 3.141592653589793;
  lo.relays.push_back(relay(1, false));
  lo.relays[0].stamp = 0.0;
  write(dir, "negative-saturated", tacit::encode_event(lo));

  TeamEvent newer = typical(1, 1);
  newer.relays[0].stamp = newer.stamp + 327.68;  // delta -32768: origin newer than the event
  write(dir, "relay-newer-than-event", tacit::encode_event(newer));

  for (int s = 0; s <= static_cast<int>(tacit::GameState::finished); ++s) {
    TeamEvent e = typical(1);
    e.game_state = static_cast<tacit::GameState>(s);
    e.fallen = (s & 1) != 0;
    e.penalized = (s & 2) != 0;
    e.restart = (s & 4) != 0;
    e.reasons = static_cast<std::uint16_t>((1u << s) | (1u << (s + 9)));
    write(dir, "game-state-" + std::to_string(s), tacit::encode_event(e));
  }
  // loss (4 bits, 1/15): the ends, a half-way value and steps near them, on the sender and on a
  // relay with and without a ball.
  for (int q : {0, 1, 7, 8, 14, 15}) {
    TeamEvent e = typical(1, 2);
    e.loss = q / 15.0;
    e.relays[0].loss = (15 - q) / 15.0;
    e.relays[1] = relay(e.relays[1].origin, false);
    e.relays[1].loss = q / 15.0;
    write(dir, "loss-" + std::to_string(q), tacit::encode_event(e));
  }

  // Broken payloads, one per reject reason (from a valid payload with 2 obstacles and 3
  // relays: stream bits 0..2 game state, 3..6 counter, 256 relay count, 259 first origin).
  const TeamEvent base = typical(2, 3);
  const Bytes good = tacit::encode_event(base);
  constexpr std::size_t kRelayCount = 7 + 114 + 30 + 5 + 5 * 4 + 4 + 2 * 38;
  constexpr std::size_t kOrigin0 = kRelayCount + 3;
  constexpr std::size_t kRelayBits = 25 + 68 + 46;
  using tacit::DecodeStatus;
  std::map<std::string, DecodeStatus> expected;  // file name -> its reject status
  auto broken = [&](const std::string& name, DecodeStatus status, auto edit) {
    Bytes b = good;
    edit(b);
    write(dir, "broken-" + name, b);
    expected["broken-" + name] = status;
  };
  broken("empty", DecodeStatus::truncated, [](Bytes& b) { b.clear(); });
  broken("truncated-header", DecodeStatus::truncated, [](Bytes& b) { b.resize(5); });
  broken("truncated-record", DecodeStatus::truncated, [](Bytes& b) { b.resize(15); });
  broken("truncated-relay", DecodeStatus::truncated, [](Bytes& b) { b.pop_back(); });
  broken("bad-version-1", DecodeStatus::bad_version, [](Bytes& b) { b[0] = 1; });
  broken("bad-version-2", DecodeStatus::bad_version, [](Bytes& b) { b[0] = 2; });
  broken("bad-version-4", DecodeStatus::bad_version, [](Bytes& b) { b[0] = 4; });
  broken("bad-length", DecodeStatus::bad_length, [](Bytes& b) { b.resize(129, 0); });
  broken("trailing-byte", DecodeStatus::trailing_bytes, [](Bytes& b) { b.push_back(0); });
  broken("sender-0", DecodeStatus::out_of_range, [](Bytes& b) { b[1] = 0; });
  broken("sender-32", DecodeStatus::out_of_range, [](Bytes& b) { b[1] = 32; });
  broken("unknown-reason-bit", DecodeStatus::out_of_range, [](Bytes& b) { b[7] = 0x40; });
  broken("game-state-5", DecodeStatus::out_of_range, [](Bytes& b) { set_stream_bits(b, 0, 3, 5); });
  broken("counter-15", DecodeStatus::out_of_range, [](Bytes& b) { set_stream_bits(b, 3, 4, 15); });
  broken("relay-count-7", DecodeStatus::truncated,
         [&](Bytes& b) { set_stream_bits(b, kRelayCount, 3, 7); });
  broken("relay-origin-0", DecodeStatus::bad_relay,
         [&](Bytes& b) { set_stream_bits(b, kOrigin0, 5, 0); });
  // The sender's own record (origin 3) with the event's counter 4, or not earlier than it.
  broken("relay-own-same-counter", DecodeStatus::bad_relay, [&](Bytes& b) {
    set_stream_bits(b, kOrigin0, 5, 3);
    set_stream_bits(b, kOrigin0 + 5, 4, 4);
  });
  broken("relay-own-not-earlier", DecodeStatus::bad_relay, [&](Bytes& b) {
    set_stream_bits(b, kOrigin0, 5, 3);
    set_stream_bits(b, kOrigin0 + 9, 16, 0);
  });
  broken("relay-origin-repeated", DecodeStatus::bad_relay,
         [&](Bytes& b) { set_stream_bits(b, kOrigin0 + kRelayBits, 5, 1); });
  broken("relay-counter-15", DecodeStatus::bad_relay,
         [&](Bytes& b) { set_stream_bits(b, kOrigin0 + 5, 4, 15); });
  broken("relay-negative-stamp", DecodeStatus::bad_relay,
         [&](Bytes& b) { set_stream_bits(b, kOrigin0 + 9, 16, 20000); });
  // Non-zero padding: the 1-relay payload has 2 padding bits (398 stream bits).
  Bytes padded = tacit::encode_event(typical(2, 1));
  padded.back() = static_cast<std::uint8_t>(padded.back() | 0x80);
  write(dir, "broken-padding-bit", padded);
  expected["broken-padding-bit"] = DecodeStatus::out_of_range;
  // A version-1 payload (the old 38-byte layout, no obstacles).
  write(dir, "broken-version-1-payload",
        Bytes{0x01, 0x03, 0x39, 0x30, 0x00, 0x00, 0x03, 0x00, 0x03, 0x02, 0x04, 0xE2, 0x04,
              0x0C, 0xFE, 0x00, 0x40, 0x99, 0xFA, 0x00, 0x83, 0xFF, 0xD0, 0x07, 0xE8, 0x03,
              0xAC, 0x0D, 0xEE, 0x02, 0x18, 0xFC, 0xF4, 0x01, 0x33, 0x32, 0x00, 0x00});
  expected["broken-version-1-payload"] = DecodeStatus::bad_version;

  // Every broken payload must be rejected with the status its edit aims at, every other one
  // accepted (a layout change that breaks the generator's assumptions fails here, not silently
  // in the corpus; so does a stale broken-* file this generator no longer writes).
  int bad = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const Bytes b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string name = entry.path().filename().string();
    const tacit::DecodeResult r = tacit::decode_event(b);
    if (name.rfind("broken-", 0) != 0) {
      if (r.ok()) continue;
      std::fprintf(stderr, "%s: decodes as %s, expected ok\n", name.c_str(),
                   std::string(tacit::to_string(r.status)).c_str());
      ++bad;
      continue;
    }
    const auto it = expected.find(name);
    if (it == expected.end()) {
      std::fprintf(stderr, "%s: not written by this generator (stale?)\n", name.c_str());
      ++bad;
    } else if (r.status != it->second) {
      std::fprintf(stderr, "%s: decodes as %s, expected %s\n", name.c_str(),
                   std::string(tacit::to_string(r.status)).c_str(),
                   std::string(tacit::to_string(it->second)).c_str());
      ++bad;
    }
  }
  return bad == 0 ? 0 : 1;
}
