// libFuzzer target: decode_event (core/codec) over arbitrary bytes, with a round-trip oracle.
// Every input must decode or be rejected with a known status (never crash, never read outside
// the span: ASan). For an accepted payload b (codec.hpp's promise):
//  - encode_event(decode_event(b).event) == b, byte for byte;
//  - decoding that re-encoding gives the identical event (every double compared bitwise);
//  - quantize_event(event) is the event itself (decoded values are already quantized);
//  - DecodeOptions::expected_sender accepts the payload's sender and rejects any other;
//  - re-encoding into a smaller max_bytes keeps the most confident obstacles and decodes.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_check.hpp"
#include "tacit/core/codec.hpp"

namespace {

using tacit::TeamEvent;

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same(tacit::Vec2 a, tacit::Vec2 b) {
  return same(a.x, b.x) && same(a.y, b.y);
}

bool same(const TeamEvent& a, const TeamEvent& b) {
  if (a.sender != b.sender || !same(a.stamp, b.stamp) || a.reasons != b.reasons ||
      a.game_state != b.game_state || !same(a.pose.position, b.pose.position) ||
      !same(a.pose.heading, b.pose.heading) || !same(a.pose_confidence, b.pose_confidence) ||
      !same(a.velocity, b.velocity) || !same(a.walk_target, b.walk_target) || a.role != b.role ||
      a.fallen != b.fallen || a.penalized != b.penalized || a.ball_valid != b.ball_valid ||
      !same(a.ball_position, b.ball_position) || !same(a.ball_velocity, b.ball_velocity) ||
      !same(a.ball_confidence, b.ball_confidence) || !same(a.ball_age, b.ball_age) ||
      a.obstacles.size() != b.obstacles.size())
    return false;
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto& p = a.obstacles[i];
    const auto& q = b.obstacles[i];
    if (!same(p.position, q.position) || !same(p.heading, q.heading) ||
        !same(p.confidence, q.confidence))
      return false;
  }
  return true;
}

bool known(tacit::DecodeStatus s) {
  return s >= tacit::DecodeStatus::ok && s <= tacit::DecodeStatus::out_of_memory &&
         tacit::to_string(s) != "unknown";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const tacit::DecodeResult r = tacit::decode_event(bytes);
  FUZZ_CHECK(known(r.status), "decode_event answered an unknown status");
  if (!r.ok()) {
    FUZZ_CHECK(r.event.obstacles.empty(), "a rejected payload carries obstacles");
    FUZZ_CHECK(r.status != tacit::DecodeStatus::out_of_memory, "out_of_memory without OOM");
    return 0;
  }
  const TeamEvent& e = r.event;
  FUZZ_CHECK(size >= tacit::kEventHeaderBytes && size <= tacit::kEventMaxBytes,
             "accepted payload size outside [38, 128]");
  FUZZ_CHECK(size == tacit::encoded_event_size(e.obstacles.size()),
             "accepted payload size differs from its obstacle count");

  std::vector<std::uint8_t> again;
  try {
    again = tacit::encode_event(e);
  } catch (const tacit::CodecError&) {
    FUZZ_CHECK(false, "encode_event refused a decoded event");
  }
  FUZZ_CHECK(again.size() == size && std::equal(again.begin(), again.end(), data),
             "re-encoding of an accepted payload differs from it");
  const tacit::DecodeResult r2 = tacit::decode_event(again);
  FUZZ_CHECK(r2.ok() && same(r2.event, e), "decode of the re-encoding differs");
  FUZZ_CHECK(same(tacit::quantize_event(e), e), "quantize_event changes a decoded event");

  tacit::DecodeOptions mine;
  mine.expected_sender = e.sender;
  FUZZ_CHECK(tacit::decode_event(bytes, mine).ok(), "expected_sender rejects its own sender");
  tacit::DecodeOptions other;
  other.expected_sender = (e.sender + 1) % 256;
  FUZZ_CHECK(tacit::decode_event(bytes, other).status == tacit::DecodeStatus::unexpected_sender,
             "expected_sender accepts another sender");

  // A smaller budget: header + k obstacles, k taken from the last byte.
  const std::size_t k = data[size - 1] % (tacit::kEventMaxObstacles + 1);
  const std::size_t max_bytes = tacit::encoded_event_size(k);
  const std::vector<std::uint8_t> small = tacit::encode_event(e, max_bytes);
  FUZZ_CHECK(small.size() <= max_bytes, "encode_event exceeds max_bytes");
  const tacit::DecodeResult r3 = tacit::decode_event(small);
  FUZZ_CHECK(r3.ok(), "a smaller re-encoding is rejected");
  FUZZ_CHECK(r3.event.obstacles.size() == std::min(k, e.obstacles.size()),
             "a smaller re-encoding keeps the wrong number of obstacles");
  // The kept obstacles are the most confident ones: every obstacle more confident than the
  // least confident kept one is kept too.
  double least_kept = 2.0;
  for (const auto& o : r3.event.obstacles) least_kept = std::min(least_kept, o.confidence);
  std::size_t above = 0, kept_above = 0;
  for (const auto& o : e.obstacles) above += o.confidence > least_kept ? 1 : 0;
  for (const auto& o : r3.event.obstacles) kept_above += o.confidence > least_kept ? 1 : 0;
  FUZZ_CHECK(above == kept_above, "a more confident obstacle was dropped");
  return 0;
}
