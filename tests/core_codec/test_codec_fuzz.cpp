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
  } else {
    REQUIRE(r.event.obstacles.empty());
  }
}

}  // namespace

TEST_CASE("100k random byte strings: decode or reject / accepted ones re-encode identically") {
  std::mt19937_64 rng(0x7AC17);
  std::uniform_int_distribution<std::size_t> length(0, 160);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> mode(0, 3);
  std::map<DecodeStatus, int> seen;
  for (int i = 0; i < 100000; ++i) {
    std::vector<std::uint8_t> b;
    switch (mode(rng)) {
      case 0: {  // pure noise
        b.resize(length(rng));
        for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
        break;
      }
      case 1: {  // noise with a plausible version byte
        b.resize(length(rng));
        for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
        if (!b.empty()) b[0] = kCodecVersion;
        break;
      }
      case 2: {  // noise with a consistent header: version and length match the count
        const std::size_t count = static_cast<std::size_t>(byte(rng)) % 17;
        b.resize(encoded_event_size(count));
        for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
        b[0] = kCodecVersion;
        b[37] = static_cast<std::uint8_t>(count);
        if (b.size() > kEventMaxBytes) b.resize(kEventMaxBytes);
        break;
      }
      default: {  // a valid payload with a few flipped bytes
        b = encode_event(tacit::test::random_event(rng, 15, true));
        std::uniform_int_distribution<std::size_t> at(0, b.size() - 1);
        const int flips = byte(rng) % 4;
        for (int k = 0; k < flips; ++k)
          b[at(rng)] ^= static_cast<std::uint8_t>(1 + byte(rng) % 255);
        break;
      }
    }
    check_one(b, seen);
  }
  // The soup reaches every format-level verdict (so the property above is not vacuous).
  for (DecodeStatus s : {DecodeStatus::ok, DecodeStatus::truncated, DecodeStatus::bad_version,
                         DecodeStatus::bad_length, DecodeStatus::bad_obstacle_count,
                         DecodeStatus::trailing_bytes, DecodeStatus::out_of_range}) {
    INFO(to_string(s));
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
  const std::vector<std::uint8_t> good = encode_event(tacit::test::sample_event(3));
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int v = 0; v < 256; ++v) {
      std::vector<std::uint8_t> b = good;
      b[i] = static_cast<std::uint8_t>(v);
      check_one(b, seen);
    }
  }
  CHECK(seen[DecodeStatus::ok] > 0);
}
