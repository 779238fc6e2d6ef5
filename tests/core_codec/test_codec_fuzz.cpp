// Deterministic byte soup: 100k inputs (fixed seed) must each decode or be rejected, never
// crash; every accepted input re-encodes to exactly the same bytes.
#include <array>
#include <map>

#include "codec_test_util.hpp"

using namespace tacit;

namespace {

bool known_status(DecodeStatus s) {
  return s >= DecodeStatus::ok && s <= DecodeStatus::out_of_memory;
}

void check_one(const std::vector<std::uint8_t>& bytes, std::map<DecodeStatus, int>& seen) {
  const DecodeResult r = decode_event(bytes);
  REQUIRE(known_status(r.status));
  ++seen[r.status];
  if (r.ok()) {
    REQUIRE(encode_event(r.event) == bytes);
    REQUIRE(encoded_event_size(r.event) == bytes.size());
  } else {
    REQUIRE(r.event.obstacles.empty());
    REQUIRE(r.event.relays.empty());
    REQUIRE(r.event.acks.empty());
  }
}

// A valid header: version 2, sender 1..31, known reason bits; the rest noise.
void plausible_header(std::vector<std::uint8_t>& b, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> byte(0, 255);
  if (b.size() < 8) b.resize(8);
  b[0] = kCodecVersion;
  b[1] = static_cast<std::uint8_t>(1 + byte(rng) % 31);
  b[7] = static_cast<std::uint8_t>(b[7] & 0x3F);
}

}  // namespace

TEST_CASE("100k random byte strings: decode or reject / accepted ones re-encode identically") {
  std::mt19937_64 rng(0x7AC17);
  std::uniform_int_distribution<std::size_t> length(0, 160);
  std::uniform_int_distribution<std::size_t> valid_length(kEventMinBytes, kEventMaxBytes);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> mode(0, 5);
  std::map<DecodeStatus, int> seen;
  for (int i = 0; i < 100000; ++i) {
    std::vector<std::uint8_t> b;
    switch (mode(rng)) {
      case 0: {  // pure noise
        b.resize(length(rng));
        for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
        break;
      }
      case 1: {  // noise with the version byte
        b.resize(length(rng));
        for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
        if (!b.empty()) b[0] = kCodecVersion;
        break;
      }
      case 2: {  // noise behind a valid header, mostly zero bits (small counts, zero padding)
        b.resize(valid_length(rng));
        for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng) & byte(rng) & byte(rng));
        plausible_header(b, rng);
        b[8] = static_cast<std::uint8_t>((b[8] & 0xF8) | (byte(rng) % 5));
        break;
      }
      case 3: {  // a valid payload with relays and acks, 1..4 flipped bits
        b = encode_event(tacit::test::random_event(rng, 15, true, 7));
        const int flips = 1 + byte(rng) % 4;
        std::uniform_int_distribution<std::size_t> at(0, b.size() * 8 - 1);
        for (int k = 0; k < flips; ++k) {
          const std::size_t bit = at(rng);
          b[bit / 8] = static_cast<std::uint8_t>(b[bit / 8] ^ (1u << (bit % 8)));
        }
        break;
      }
      case 4: {  // a valid payload cut short or extended
        b = encode_event(tacit::test::random_event(rng, 15, true, 7));
        if (byte(rng) % 2 == 0) {
          b.resize(static_cast<std::size_t>(byte(rng)) % b.size());
        } else {
          const std::size_t extra = 1 + static_cast<std::size_t>(byte(rng)) % 8;
          for (std::size_t k = 0; k < extra; ++k) b.push_back(static_cast<std::uint8_t>(byte(rng)));
        }
        break;
      }
      default: {  // a valid payload with a few replaced bytes in its stream
        b = encode_event(tacit::test::random_event(rng, 15, true, 7));
        std::uniform_int_distribution<std::size_t> at(kEventStreamOffset, b.size() - 1);
        const int changes = byte(rng) % 3;
        for (int k = 0; k < changes; ++k) b[at(rng)] = static_cast<std::uint8_t>(byte(rng));
        break;
      }
    }
    check_one(b, seen);
  }
  // The soup reaches every format-level verdict (so the property above is not vacuous).
  for (DecodeStatus s : {DecodeStatus::ok, DecodeStatus::truncated, DecodeStatus::bad_version,
                         DecodeStatus::bad_length, DecodeStatus::trailing_bytes,
                         DecodeStatus::out_of_range, DecodeStatus::bad_relay}) {
    INFO(to_string(s) << " " << seen[s]);
    CHECK(seen[s] > 100);
  }
  CHECK(seen[DecodeStatus::unexpected_sender] == 0);
  CHECK(seen[DecodeStatus::out_of_memory] == 0);
}

TEST_CASE("every 1- and 2-byte string and every single-byte change of a payload") {
  std::map<DecodeStatus, int> seen;
  for (int a = 0; a < 256; ++a) {
    check_one({static_cast<std::uint8_t>(a)}, seen);
    for (int c = 0; c < 256; ++c) {
      check_one({static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(c)}, seen);
    }
  }
  TeamEvent e = tacit::test::sample_event(3, 3);
  e.stamp = 2.0;  // small, so that stamp deltas reach negative origin stamps
  for (SharedRecord& r : e.relays) r.stamp = 1.5;
  const std::vector<std::uint8_t> good = encode_event(e);
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int v = 0; v < 256; ++v) {
      std::vector<std::uint8_t> b = good;
      b[i] = static_cast<std::uint8_t>(v);
      check_one(b, seen);
    }
  }
  CHECK(seen[DecodeStatus::ok] > 1000);
  CHECK(seen[DecodeStatus::bad_relay] > 100);
  CHECK(seen[DecodeStatus::out_of_range] > 100);
}
