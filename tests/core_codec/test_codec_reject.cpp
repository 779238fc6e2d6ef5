// decode_event rejects: one test per reason, plus the order in which they are checked.
#include <string>

#include "codec_test_util.hpp"

using namespace tacit;
using tacit::test::sample_event;

namespace {
using Bytes = std::vector<std::uint8_t>;
DecodeStatus status_of(const Bytes& b) {
  return decode_event(b).status;
}
}  // namespace

TEST_CASE("every strict prefix of a valid payload is truncated") {
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{15}}) {
    const Bytes full = encode_event(sample_event(n));
    REQUIRE(decode_event(full).ok());
    for (std::size_t len = 0; len < full.size(); ++len) {
      INFO("obstacles " << n << ", length " << len);
      const DecodeResult r = decode_event(std::span<const std::uint8_t>(full.data(), len));
      REQUIRE(r.status == DecodeStatus::truncated);
      REQUIRE(r.event.obstacles.empty());
    }
  }
}

TEST_CASE("decode never looks past the span it is given") {
  // The buffer holds a valid 128-byte payload; every shorter view of it must be rejected, which
  // it would not be if the decoder read the bytes beyond the view.
  const Bytes full = encode_event(sample_event(15));
  REQUIRE(full.size() == 128);
  for (std::size_t len = 0; len < full.size(); ++len) {
    REQUIRE_FALSE(decode_event(std::span<const std::uint8_t>(full.data(), len)).ok());
  }
  CHECK(decode_event(std::span<const std::uint8_t>(full.data(), 128)).ok());
}

TEST_CASE("a version byte other than 1 is bad_version") {
  for (std::uint8_t v : {0, 2, 0x7F, 0xFF}) {
    Bytes b = encode_event(sample_event(2));
    b[0] = v;
    CHECK(status_of(b) == DecodeStatus::bad_version);
  }
  CHECK(status_of(Bytes{0x02}) == DecodeStatus::bad_version);
}

TEST_CASE("more than 128 bytes is bad_length") {
  Bytes b = encode_event(sample_event(15));
  b.push_back(0);
  CHECK(status_of(b) == DecodeStatus::bad_length);
  CHECK(status_of(Bytes(1000, 0x01)) == DecodeStatus::bad_length);
}

TEST_CASE("an obstacle count above 15 is bad_obstacle_count") {
  for (std::uint8_t count : {16, 17, 100, 255}) {
    Bytes b = encode_event(sample_event(0));
    b[37] = count;
    CHECK(status_of(b) == DecodeStatus::bad_obstacle_count);
    Bytes full = encode_event(sample_event(15));
    full[37] = count;
    CHECK(status_of(full) == DecodeStatus::bad_obstacle_count);
  }
}

TEST_CASE("a count that does not match the length: fewer bytes truncated / more trailing") {
  Bytes b = encode_event(sample_event(3));
  b[37] = 4;
  CHECK(status_of(b) == DecodeStatus::truncated);
  b[37] = 2;
  CHECK(status_of(b) == DecodeStatus::trailing_bytes);
  b[37] = 0;
  CHECK(status_of(b) == DecodeStatus::trailing_bytes);
  Bytes c = encode_event(sample_event(0));
  c.push_back(0);
  CHECK(status_of(c) == DecodeStatus::trailing_bytes);
  Bytes d = encode_event(sample_event(14));
  d.insert(d.end(), 6, 0);  // 128 bytes but the count says 14
  CHECK(status_of(d) == DecodeStatus::trailing_bytes);
}

TEST_CASE("enum / role / flag and reason values without a meaning are out_of_range") {
  const Bytes good = encode_event(sample_event(1));
  struct Case {
    std::size_t offset;
    std::uint8_t value;
    bool accepted;
  };
  const Case cases[] = {
      {8, 4, true},     {8, 5, false},     {8, 0xFF, false},                     // game state
      {9, 0x7F, true},  {9, 0xFF, true},   {9, 0xFE, false},  {9, 0x80, false},  // role int8
      {10, 0x07, true}, {10, 0x08, false}, {10, 0x80, false},                    // flags
      {6, 0xFF, true},  {7, 0x0F, true},   {7, 0x10, false},  {7, 0x80, false},  // reasons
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
}

TEST_CASE("expected_sender hook rejects a payload from someone else") {
  const Bytes b = encode_event(sample_event(0));  // sender 3
  CHECK(decode_event(b, DecodeOptions{3}).ok());
  CHECK(decode_event(b, DecodeOptions{4}).status == DecodeStatus::unexpected_sender);
  CHECK(decode_event(b, DecodeOptions{}).ok());
}

TEST_CASE("checks happen in the documented order") {
  // bad_version before bad_length before truncated.
  CHECK(status_of(Bytes(200, 0x00)) == DecodeStatus::bad_version);
  CHECK(status_of(Bytes(5, 0x00)) == DecodeStatus::bad_version);
  Bytes tiny{0x01, 0x00, 0x00};
  CHECK(status_of(tiny) == DecodeStatus::truncated);
  // bad_obstacle_count before out_of_range.
  Bytes b = encode_event(sample_event(0));
  b[8] = 9;
  b[37] = 16;
  CHECK(status_of(b) == DecodeStatus::bad_obstacle_count);
  // out_of_range before unexpected_sender.
  b[37] = 0;
  CHECK(decode_event(b, DecodeOptions{9}).status == DecodeStatus::out_of_range);
}

TEST_CASE("every status has a distinct lower-case name") {
  CHECK(to_string(DecodeStatus::ok) == "ok");
  CHECK(to_string(DecodeStatus::truncated) == "truncated");
  CHECK(to_string(DecodeStatus::bad_version) == "bad_version");
  CHECK(to_string(DecodeStatus::bad_length) == "bad_length");
  CHECK(to_string(DecodeStatus::bad_obstacle_count) == "bad_obstacle_count");
  CHECK(to_string(DecodeStatus::trailing_bytes) == "trailing_bytes");
  CHECK(to_string(DecodeStatus::out_of_range) == "out_of_range");
  CHECK(to_string(DecodeStatus::unexpected_sender) == "unexpected_sender");
  CHECK(to_string(DecodeStatus::out_of_memory) == "out_of_memory");
  CHECK(to_string(static_cast<DecodeStatus>(200)) == "unknown");
}
