// decode_event rejects: one test per reason, plus the order in which they are checked.
#include <string>

#include "codec_test_util.hpp"

using namespace tacit;
using tacit::test::offsets_of;
using tacit::test::sample_event;
using tacit::test::set_stream_bits;

namespace {
using Bytes = std::vector<std::uint8_t>;
DecodeStatus status_of(const Bytes& b) {
  return decode_event(b).status;
}
// A version-1 payload (the 38-byte header of the old layout, sender 3, no obstacles).
const Bytes kVersion1 = {0x01, 0x03, 0x39, 0x30, 0x00, 0x00, 0x03, 0x00, 0x03, 0x02,
                         0x04, 0xE2, 0x04, 0x0C, 0xFE, 0x00, 0x40, 0x99, 0xFA, 0x00,
                         0x83, 0xFF, 0xD0, 0x07, 0xE8, 0x03, 0xAC, 0x0D, 0xEE, 0x02,
                         0x18, 0xFC, 0xF4, 0x01, 0x33, 0x32, 0x00, 0x00};
// sample_event with 2 obstacles and 3 relays (origins 1, 2, 4): 183 + 76 + 417 = 676 bits,
// 85 bytes of stream, 4 padding bits. With 1 relay: 398 bits, 2 padding bits.
TeamEvent relay_event(std::size_t relays = 3) {
  return sample_event(2, relays);
}
}  // namespace

TEST_CASE("every strict prefix of a valid payload is truncated") {
  std::vector<TeamEvent> events = {
      sample_event(0), sample_event(1), sample_event(7),     sample_event(15),
      relay_event(1),  relay_event(3),  sample_event(15, 7), tacit::test::small_relay_event()};
  TeamEvent bare;
  bare.sender = 1;
  events.push_back(bare);
  TeamEvent light = sample_event(3, 4);
  light.ball_valid = false;
  for (SharedRecord& r : light.relays) r.ball_valid = false;
  light.acks.assign(31, 7);
  events.push_back(light);
  std::mt19937_64 rng(99);
  for (int i = 0; i < 40; ++i) events.push_back(tacit::test::random_event(rng, 15, true, 7));
  for (const TeamEvent& e : events) {
    const Bytes full = encode_event(e);
    REQUIRE(decode_event(full).ok());
    for (std::size_t len = 0; len < full.size(); ++len) {
      INFO("size " << full.size() << ", length " << len);
      const DecodeResult r = decode_event(std::span<const std::uint8_t>(full.data(), len));
      REQUIRE(r.status == DecodeStatus::truncated);
      REQUIRE(r.event.obstacles.empty());
      REQUIRE(r.event.relays.empty());
      REQUIRE(r.event.acks.empty());
    }
  }
}

TEST_CASE("decode never looks past the span it is given") {
  // The buffer holds a valid payload; every shorter view of it must be rejected, which it would
  // not be if the decoder read the bytes beyond the view.
  const Bytes full = encode_event(sample_event(15, 7));
  REQUIRE(full.size() > 120);
  for (std::size_t len = 0; len < full.size(); ++len) {
    REQUIRE_FALSE(decode_event(std::span<const std::uint8_t>(full.data(), len)).ok());
  }
  CHECK(decode_event(std::span<const std::uint8_t>(full.data(), full.size())).ok());
}

TEST_CASE("a version byte other than 3 is bad_version - version-1 and -2 payloads too") {
  for (std::uint8_t v : {0, 1, 2, 4, 0x7F, 0xFF}) {
    Bytes b = encode_event(relay_event());
    b[0] = v;
    CHECK(status_of(b) == DecodeStatus::bad_version);
  }
  CHECK(status_of(Bytes{0x01}) == DecodeStatus::bad_version);
  CHECK(status_of(kVersion1) == DecodeStatus::bad_version);
  CHECK(status_of(Bytes{0x02}) == DecodeStatus::bad_version);
  CHECK(status_of(Bytes{0x03}) == DecodeStatus::truncated);
}

TEST_CASE("more than 128 bytes is bad_length") {
  Bytes b = encode_event(sample_event(15, 7));
  b.resize(129, 0);
  CHECK(status_of(b) == DecodeStatus::bad_length);
  CHECK(status_of(Bytes(1000, 0x03)) == DecodeStatus::bad_length);
}

TEST_CASE("sender / reasons / game state / counter without a meaning are out_of_range") {
  const Bytes good = encode_event(relay_event());
  REQUIRE(good.size() == 93);
  struct Case {
    std::size_t offset;
    std::uint8_t value;
    bool accepted;
  };
  // Header bytes: sender (1), reasons (6, 7). Relays of origins 1, 2 and 4 limit the senders
  // that stay valid.
  const Case cases[] = {
      {1, 31, true},   {1, 5, true},    {1, 0, false},    {1, 32, false},   {1, 255, false},
      {6, 0xFF, true}, {7, 0x3F, true}, {7, 0x40, false}, {7, 0x80, false}, {7, 0xC0, false},
  };
  for (const Case& c : cases) {
    Bytes b = good;
    b[c.offset] = c.value;
    INFO("offset " << c.offset << " value " << int(c.value));
    const DecodeResult r = decode_event(b);
    if (c.accepted) {
      CHECK(r.ok());
    } else {
      CHECK(r.status == DecodeStatus::out_of_range);
    }
  }
  // Stream fields: game state (bits 0..2), counter (bits 3..6).
  for (std::uint32_t gs = 0; gs < 8; ++gs) {
    Bytes b = good;
    set_stream_bits(b, 0, 3, gs);
    INFO("game state " << gs);
    CHECK(status_of(b) == (gs <= 4 ? DecodeStatus::ok : DecodeStatus::out_of_range));
  }
  for (std::uint32_t counter = 0; counter < 16; ++counter) {
    Bytes b = good;
    set_stream_bits(b, 3, 4, counter);
    INFO("counter " << counter);
    CHECK(status_of(b) == (counter <= 14 ? DecodeStatus::ok : DecodeStatus::out_of_range));
  }
  // Every 4-bit role value and every ack value is valid (15 = kNoRole / kNoRecord).
  for (std::uint32_t role = 0; role < 16; ++role) {
    Bytes b = good;
    set_stream_bits(b, 63, 4, role);
    const DecodeResult r = decode_event(b);
    REQUIRE(r.ok());
    CHECK(r.event.role == (role == 15 ? kNoRole : static_cast<RoleId>(role)));
  }
  // Both values of the restart bit are valid: record offset 62, i.e. stream bit 7 + 62 = 69 for
  // the sender's record and 25 + 62 bits after a relay's origin (origin, counter and delta take
  // 25).
  const TeamEvent e = relay_event();
  const std::size_t relay0 = offsets_of(e).relays + 3;
  for (const std::size_t bit : {std::size_t{69}, relay0 + 25 + 62}) {
    for (std::uint32_t v : {0u, 1u}) {
      Bytes b = good;
      set_stream_bits(b, bit, 1, v);
      const DecodeResult r = decode_event(b);
      INFO("bit " << bit << " value " << v);
      REQUIRE(r.ok());
      CHECK((bit == 69 ? r.event.restart : r.event.relays[0].restart) == (v == 1));
    }
  }
  // Every 4-bit loss value is valid (q / 15): record offset 63, i.e. stream bits 70..73 of the
  // sender's record and 25 + 63 bits after a relay's origin.
  REQUIRE(tacit::test::stream_bits(good, 70, 4) == 3);                // sample_event: 0.2
  REQUIRE(tacit::test::stream_bits(good, relay0 + 25 + 63, 4) == 1);  // sample_relay(1): 1/15
  for (const std::size_t bit : {std::size_t{70}, relay0 + 25 + 63}) {
    for (std::uint32_t q = 0; q < 16; ++q) {
      Bytes b = good;
      set_stream_bits(b, bit, 4, q);
      const DecodeResult r = decode_event(b);
      INFO("bit " << bit << " loss " << q);
      REQUIRE(r.ok());
      CHECK((bit == 70 ? r.event.loss : r.event.relays[0].loss) == q / 15.0);
      CHECK(encode_event(r.event) == b);
    }
  }
}

TEST_CASE("relay origin 0 / repeated - counter 15 - negative stamp are bad_relay") {
  const TeamEvent e = relay_event();  // sender 3, relays of origins 1, 2, 4
  const Bytes good = encode_event(e);
  const auto off = offsets_of(e);
  const std::size_t relay0 = off.relays + 3;         // origin of relay 0
  const std::size_t relay1 = relay0 + 25 + 68 + 46;  // origin of relay 1
  const std::size_t relay2 = relay1 + 25 + 68 + 46;  // origin of relay 2
  REQUIRE(tacit::test::stream_bits(good, relay0, 5) == 1);
  REQUIRE(tacit::test::stream_bits(good, relay1, 5) == 2);
  REQUIRE(tacit::test::stream_bits(good, relay2, 5) == 4);
  REQUIRE(tacit::test::stream_bits(good, relay2 + 5, 4) == 4);  // counter of origin 4
  struct Case {
    std::size_t bit;
    unsigned width;
    std::uint32_t value;
    DecodeStatus expected;
  };
  const Case cases[] = {
      {relay0, 5, 0, DecodeStatus::bad_relay},  // origin 0
      {relay1, 5, 3, DecodeStatus::ok},         // the sender's own earlier record
      {relay2, 5, 1, DecodeStatus::bad_relay},  // repeats relay 0
      {relay2, 5, 2, DecodeStatus::bad_relay},  // repeats relay 1
      {relay2, 5, 31, DecodeStatus::ok},        // any other origin
      {relay2, 5, 5, DecodeStatus::ok},
      {relay0 + 5, 4, 15, DecodeStatus::bad_relay},  // counter 15
      {relay0 + 5, 4, 14, DecodeStatus::ok},
      {relay1 + 5, 4, 15, DecodeStatus::bad_relay},
      // Stamp delta (event stamp 12345): origin stamp 12345 - delta < 0 for delta > 12345.
      {relay0 + 9, 16, 12345, DecodeStatus::ok},         // origin stamp 0
      {relay0 + 9, 16, 12346, DecodeStatus::bad_relay},  // -1
      {relay2 + 9, 16, 32767, DecodeStatus::bad_relay},
      {relay2 + 9, 16, 0x8000, DecodeStatus::ok},  // delta -32768: stamp 45113
  };
  for (const Case& c : cases) {
    Bytes b = good;
    set_stream_bits(b, c.bit, c.width, c.value);
    INFO("bit " << c.bit << " value " << c.value);
    CHECK(status_of(b) == c.expected);
  }
  Bytes b = good;
  set_stream_bits(b, relay2 + 9, 16, 0x8000);
  CHECK(decode_event(b).event.relays[2].stamp == 451.13);
  // The sender's own record (origin 3, event counter 4): only an earlier one (delta > 0) with
  // another counter.
  const auto own = [&](std::uint32_t counter, std::uint32_t delta) {
    Bytes o = good;
    set_stream_bits(o, relay1, 5, 3);
    set_stream_bits(o, relay1 + 5, 4, counter);
    set_stream_bits(o, relay1 + 9, 16, delta);
    return status_of(o);
  };
  CHECK(own(3, 1) == DecodeStatus::ok);
  CHECK(own(3, 12345) == DecodeStatus::ok);
  CHECK(own(4, 100) == DecodeStatus::bad_relay);     // the event's own counter
  CHECK(own(3, 0) == DecodeStatus::bad_relay);       // not earlier
  CHECK(own(3, 0xFFFF) == DecodeStatus::bad_relay);  // delta -1: later
  CHECK(own(3, 0x8000) == DecodeStatus::bad_relay);
}

TEST_CASE("padding bits after the last field must be zero") {
  const TeamEvent e = relay_event(1);  // 398 stream bits: 2 padding bits
  const Bytes good = encode_event(e);
  REQUIRE(offsets_of(e).end == 398);
  REQUIRE(good.size() == 8 + 50);
  for (std::size_t bit = 398; bit < 400; ++bit) {
    Bytes b = good;
    set_stream_bits(b, bit, 1, 1);
    INFO("padding bit " << bit);
    CHECK(status_of(b) == DecodeStatus::out_of_range);
  }
  // sample_event(0): 183 bits, 1 padding bit (bit 7 of the last byte).
  Bytes c = encode_event(sample_event(0));
  c.back() = static_cast<std::uint8_t>(c.back() | 0x80);
  CHECK(status_of(c) == DecodeStatus::out_of_range);
}

TEST_CASE("bytes after the padding byte are trailing_bytes") {
  for (const TeamEvent& e : {relay_event(0), relay_event(1), relay_event(3)}) {
    Bytes b = encode_event(e);
    b.push_back(0);
    CHECK(status_of(b) == DecodeStatus::trailing_bytes);
    b.back() = 0xFF;
    CHECK(status_of(b) == DecodeStatus::trailing_bytes);
  }
  TeamEvent bare;
  bare.sender = 1;
  Bytes b = encode_event(bare);
  b.resize(128, 0);
  CHECK(status_of(b) == DecodeStatus::trailing_bytes);
}

TEST_CASE("a count that does not match the bytes: more is truncated / fewer leaves bits over") {
  const TeamEvent e = relay_event(3);
  const Bytes good = encode_event(e);
  const auto off = offsets_of(e);
  REQUIRE(off.relays == 256);  // 151 (acks) + 5 + 20 + 4 + 2 x 38
  // One more ack, obstacle or relay than the bytes hold: the stream ends inside it.
  Bytes b = good;
  set_stream_bits(b, off.relays, 3, 4);
  CHECK(status_of(b) == DecodeStatus::truncated);
  b = good;
  set_stream_bits(b, off.relays, 3, 7);
  CHECK(status_of(b) == DecodeStatus::truncated);
  // Fewer relays: the bits of the last relay are left over. Here the padding bits after the
  // second relay hold bit 2 of origin 4 (out_of_range); after no relay at all, bit 0 of origin 1.
  b = good;
  set_stream_bits(b, off.relays, 3, 2);
  CHECK(status_of(b) == DecodeStatus::out_of_range);
  b = good;
  set_stream_bits(b, off.relays, 3, 0);
  CHECK(status_of(b) == DecodeStatus::out_of_range);
  // Left-over bits that are zero up to the byte boundary: whole bytes are left. (The relay
  // count ends at stream bit 258: five padding bits, the origin 1 of relay 0, only its bit 0
  // set.)
  b = good;
  set_stream_bits(b, off.relays, 3, 0);
  set_stream_bits(b, off.relays + 3, 1, 0);
  CHECK(status_of(b) == DecodeStatus::trailing_bytes);
  // A zero count with a zero-filled rest: whole zero bytes after the padding.
  TeamEvent none = sample_event(0);
  Bytes z = encode_event(none);
  z.insert(z.end(), 10, 0);
  CHECK(status_of(z) == DecodeStatus::trailing_bytes);
  // 31 acks claimed by a 5-ack payload.
  Bytes a = encode_event(sample_event(0));
  set_stream_bits(a, offsets_of(sample_event(0)).acks, 5, 31);
  CHECK(status_of(a) == DecodeStatus::truncated);
  // 15 obstacles claimed by a 2-obstacle payload.
  Bytes o = good;
  set_stream_bits(o, off.obstacles, 4, 15);
  CHECK(status_of(o) == DecodeStatus::truncated);
}

TEST_CASE("expected_sender hook rejects a payload from someone else") {
  const Bytes b = encode_event(relay_event());  // sender 3
  CHECK(decode_event(b, DecodeOptions{3}).ok());
  CHECK(decode_event(b, DecodeOptions{4}).status == DecodeStatus::unexpected_sender);
  CHECK(decode_event(b, DecodeOptions{}).ok());
}

TEST_CASE("checks happen in the documented order") {
  // bad_version before bad_length before truncated.
  CHECK(status_of(Bytes(200, 0x00)) == DecodeStatus::bad_version);
  CHECK(status_of(Bytes(5, 0x00)) == DecodeStatus::bad_version);
  CHECK(status_of(Bytes{0x03, 0x00, 0x00}) == DecodeStatus::truncated);  // sender 0 not read
  // Header out_of_range before the stream is read (8 bytes: the stream is empty).
  CHECK(status_of(Bytes{0x03, 0x00, 0, 0, 0, 0, 0, 0}) == DecodeStatus::out_of_range);
  CHECK(status_of(Bytes{0x03, 0x01, 0, 0, 0, 0, 0, 0x40}) == DecodeStatus::out_of_range);
  CHECK(status_of(Bytes{0x03, 0x01, 0, 0, 0, 0, 0, 0}) == DecodeStatus::truncated);
  // The stream in order: game state 5 before a truncated record.
  CHECK(status_of(Bytes{0x03, 0x01, 0, 0, 0, 0, 0, 0, 0x05}) == DecodeStatus::out_of_range);
  CHECK(status_of(Bytes{0x03, 0x01, 0, 0, 0, 0, 0, 0, 0x03}) == DecodeStatus::truncated);
  // Counter 15 before a truncated record.
  CHECK(status_of(Bytes{0x03, 0x01, 0, 0, 0, 0, 0, 0, 0x7B}) == DecodeStatus::out_of_range);

  const TeamEvent e = relay_event();
  const Bytes good = encode_event(e);
  const auto off = offsets_of(e);
  const std::size_t relay0 = off.relays + 3;
  // out_of_range (game state) before bad_relay.
  Bytes b = good;
  set_stream_bits(b, 0, 3, 7);
  set_stream_bits(b, relay0, 5, 0);
  CHECK(status_of(b) == DecodeStatus::out_of_range);
  // bad_relay before truncated (the last relay cut short).
  b = good;
  set_stream_bits(b, relay0, 5, 0);
  b.pop_back();
  CHECK(status_of(b) == DecodeStatus::bad_relay);
  // bad_relay before trailing_bytes.
  b = good;
  set_stream_bits(b, relay0 + 5, 4, 15);
  b.push_back(0);
  CHECK(status_of(b) == DecodeStatus::bad_relay);
  // Non-zero padding (out_of_range) before trailing_bytes.
  Bytes p = encode_event(relay_event(1));
  set_stream_bits(p, 398, 1, 1);
  p.push_back(0);
  CHECK(status_of(p) == DecodeStatus::out_of_range);
  // trailing_bytes before unexpected_sender.
  Bytes t = good;
  t.push_back(0);
  CHECK(decode_event(t, DecodeOptions{9}).status == DecodeStatus::trailing_bytes);
  // bad_relay before unexpected_sender.
  b = good;
  set_stream_bits(b, relay0, 5, 0);
  CHECK(decode_event(b, DecodeOptions{9}).status == DecodeStatus::bad_relay);
}

TEST_CASE("every status has a distinct lower-case name") {
  CHECK(to_string(DecodeStatus::ok) == "ok");
  CHECK(to_string(DecodeStatus::truncated) == "truncated");
  CHECK(to_string(DecodeStatus::bad_version) == "bad_version");
  CHECK(to_string(DecodeStatus::bad_length) == "bad_length");
  CHECK(to_string(DecodeStatus::trailing_bytes) == "trailing_bytes");
  CHECK(to_string(DecodeStatus::out_of_range) == "out_of_range");
  CHECK(to_string(DecodeStatus::bad_relay) == "bad_relay");
  CHECK(to_string(DecodeStatus::unexpected_sender) == "unexpected_sender");
  CHECK(to_string(DecodeStatus::out_of_memory) == "out_of_memory");
  CHECK(to_string(static_cast<DecodeStatus>(200)) == "unknown");
}
