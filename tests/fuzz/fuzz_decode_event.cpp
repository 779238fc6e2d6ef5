// libFuzzer target: decode_event (core/codec) over arbitrary bytes, with a round-trip oracle.
// Every input must decode or be rejected with a known status (never crash, never read outside
// the span: ASan). For an accepted payload b (codec.hpp's promise):
//  - its size is encoded_event_size of the decoded event, in [kEventMinBytes, 128];
//  - encode_event(decode_event(b).event) == b, byte for byte;
//  - decoding that re-encoding gives the identical event (every double compared bitwise, acks
//    and relays included);
//  - quantize_event(event) is the event itself (decoded values are already quantized);
//  - DecodeOptions::expected_sender accepts the payload's sender and rejects any other;
//  - re-encoding into a smaller max_bytes refuses (CodecError) exactly when the mandatory part
//    does not fit; otherwise it fits, decodes, keeps a prefix of the relays and the most
//    confident obstacles, and nothing more would have fitted.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_check.hpp"
#include "tacit/core/codec.hpp"

namespace {

using tacit::SharedRecord;
using tacit::TeamEvent;

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same(tacit::Vec2 a, tacit::Vec2 b) {
  return same(a.x, b.x) && same(a.y, b.y);
}

bool same(const SharedRecord& a, const SharedRecord& b) {
  return a.origin == b.origin && a.counter == b.counter && same(a.stamp, b.stamp) &&
         same(a.pose.position, b.pose.position) && same(a.pose.heading, b.pose.heading) &&
         same(a.walk_target, b.walk_target) && a.role == b.role && a.fallen == b.fallen &&
         a.penalized == b.penalized && a.restart == b.restart && same(a.loss, b.loss) &&
         a.ball_valid == b.ball_valid && same(a.ball_position, b.ball_position) &&
         same(a.ball_velocity, b.ball_velocity) && same(a.ball_confidence, b.ball_confidence);
}

bool same(const TeamEvent& a, const TeamEvent& b) {
  if (a.sender != b.sender || !same(a.stamp, b.stamp) || a.reasons != b.reasons ||
      a.game_state != b.game_state || a.counter != b.counter ||
      !same(a.pose.position, b.pose.position) || !same(a.pose.heading, b.pose.heading) ||
      !same(a.pose_confidence, b.pose_confidence) || !same(a.velocity, b.velocity) ||
      !same(a.walk_target, b.walk_target) || a.role != b.role || a.fallen != b.fallen ||
      a.penalized != b.penalized || a.restart != b.restart || !same(a.loss, b.loss) ||
      a.ball_valid != b.ball_valid || !same(a.ball_position, b.ball_position) ||
      !same(a.ball_velocity, b.ball_velocity) || !same(a.ball_confidence, b.ball_confidence) ||
      !same(a.ball_age, b.ball_age) || a.acks != b.acks ||
      a.obstacles.size() != b.obstacles.size() || a.relays.size() != b.relays.size())
    return false;
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto& p = a.obstacles[i];
    const auto& q = b.obstacles[i];
    if (!same(p.position, q.position) || !same(p.heading, q.heading) ||
        !same(p.confidence, q.confidence))
      return false;
  }
  for (std::size_t i = 0; i < a.relays.size(); ++i) {
    if (!same(a.relays[i], b.relays[i])) return false;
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
    FUZZ_CHECK(r.event.obstacles.empty() && r.event.relays.empty() && r.event.acks.empty(),
               "a rejected payload carries lists");
    FUZZ_CHECK(r.status != tacit::DecodeStatus::out_of_memory, "out_of_memory without OOM");
    return 0;
  }
  const TeamEvent& e = r.event;
  FUZZ_CHECK(size >= tacit::kEventMinBytes && size <= tacit::kEventMaxBytes,
             "accepted payload size outside [22, 128]");
  FUZZ_CHECK(size == tacit::encoded_event_size(e),
             "accepted payload size differs from encoded_event_size");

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
  other.expected_sender = e.sender % tacit::kCodecMaxRobot + 1;
  FUZZ_CHECK(tacit::decode_event(bytes, other).status == tacit::DecodeStatus::unexpected_sender,
             "expected_sender accepts another sender");

  // A smaller budget, taken from the last byte: kEventMinBytes .. 128.
  const std::size_t max_bytes =
      tacit::kEventMinBytes + data[size - 1] % (tacit::kEventMaxBytes - tacit::kEventMinBytes + 1);
  TeamEvent mandatory = e;
  mandatory.relays.clear();
  mandatory.obstacles.clear();
  std::vector<std::uint8_t> small;
  try {
    small = tacit::encode_event(e, max_bytes);
  } catch (const tacit::CodecError&) {
    FUZZ_CHECK(tacit::encoded_event_size(mandatory) > max_bytes,
               "encode_event refused a budget that holds the mandatory part");
    return 0;
  }
  FUZZ_CHECK(tacit::encoded_event_size(mandatory) <= max_bytes,
             "encode_event accepted a budget below the mandatory part");
  FUZZ_CHECK(small.size() <= max_bytes, "encode_event exceeds max_bytes");
  const tacit::DecodeResult r3 = tacit::decode_event(small);
  FUZZ_CHECK(r3.ok(), "a smaller re-encoding is rejected");
  const TeamEvent& s = r3.event;
  // Relays: a prefix of the original ones; the next one would not have fitted.
  FUZZ_CHECK(s.relays.size() <= e.relays.size(), "a smaller re-encoding gained relays");
  for (std::size_t i = 0; i < s.relays.size(); ++i) {
    FUZZ_CHECK(same(s.relays[i], e.relays[i]), "a smaller re-encoding reordered the relays");
  }
  if (s.relays.size() < e.relays.size()) {
    TeamEvent more = s;
    more.obstacles.clear();
    more.relays.push_back(e.relays[s.relays.size()]);
    FUZZ_CHECK(tacit::encoded_event_size(more) > max_bytes, "a relay that fits was dropped");
  }
  // Obstacles: as many as fit, and the most confident ones: every obstacle more confident than
  // the least confident kept one is kept too.
  FUZZ_CHECK(s.obstacles.size() <= e.obstacles.size(), "a smaller re-encoding gained obstacles");
  if (s.obstacles.size() < e.obstacles.size()) {
    TeamEvent more = s;
    more.obstacles.push_back({});
    FUZZ_CHECK(tacit::encoded_event_size(more) > max_bytes, "an obstacle that fits was dropped");
  }
  double least_kept = 2.0;
  for (const auto& o : s.obstacles) least_kept = std::min(least_kept, o.confidence);
  std::size_t above = 0, kept_above = 0;
  for (const auto& o : e.obstacles) above += o.confidence > least_kept ? 1 : 0;
  for (const auto& o : s.obstacles) kept_above += o.confidence > least_kept ? 1 : 0;
  FUZZ_CHECK(above == kept_above, "a more confident obstacle was dropped");
  return 0;
}
