#include "tacit/core/codec.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <string_view>

#include "fixed_point.hpp"
#include "tacit/core/small_stable_sort.hpp"

namespace tacit {
namespace {

using namespace codec_detail;

// Byte offsets of the layout (docs/codec.md). Static checks keep them and the constants in
// codec.hpp consistent.
constexpr std::size_t kOffVersion = 0;
constexpr std::size_t kOffObstacleCount = 37;
static_assert(kOffObstacleCount + 1 == kEventHeaderBytes);
static_assert(kEventMaxObstacles == 15);
static_assert(encoded_event_size(kEventMaxObstacles) == kEventMaxBytes);

constexpr std::uint8_t kFlagFallen = 1 << 0;
constexpr std::uint8_t kFlagPenalized = 1 << 1;
constexpr std::uint8_t kFlagBallValid = 1 << 2;
constexpr std::uint8_t kKnownFlags = kFlagFallen | kFlagPenalized | kFlagBallValid;
constexpr std::uint8_t kMaxGameState = static_cast<std::uint8_t>(GameState::finished);
constexpr int kMaxRole = 127;
constexpr int kMaxSender = 255;

// ---- encoding -------------------------------------------------------------------------------

class Writer {
 public:
  explicit Writer(std::size_t capacity) { bytes_.reserve(capacity); }
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) {
    bytes_.push_back(static_cast<std::uint8_t>(v & 0xFFu));
    bytes_.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v & 0xFFFFu));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void vec_milli(Vec2 v) {
    i16(to_milli(v.x));
    i16(to_milli(v.y));
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

[[noreturn]] void refuse(std::string_view field, const std::string& why) {
  throw CodecError("encode_event: " + std::string(field) + " " + why);
}

// The field names are string views: a message is built only when a check fails (every event
// encoded is checked, so building the names up front cost an allocation per obstacle field).
void require_not_nan(double v, std::string_view field) {
  if (std::isnan(v)) refuse(field, "is NaN");
}
void require_finite(double v, std::string_view field) {
  if (!std::isfinite(v)) refuse(field, "must be finite (headings are wrapped, not saturated)");
}
void require_not_nan(Vec2 v, std::string_view field) {
  if (std::isnan(v.x)) refuse(std::string(field) + ".x", "is NaN");
  if (std::isnan(v.y)) refuse(std::string(field) + ".y", "is NaN");
}

std::string num(long long v) {
  return std::to_string(v);
}

void validate(const TeamEvent& e) {
  if (e.sender < 0 || e.sender > kMaxSender) refuse("sender", num(e.sender) + " not in [0, 255]");
  if (e.role < kNoRole || e.role > kMaxRole) refuse("role", num(e.role) + " not in [-1, 127]");
  if (static_cast<std::uint8_t>(e.game_state) > kMaxGameState) {
    refuse("game_state", num(static_cast<int>(e.game_state)) + " is not a GameState");
  }
  if ((e.reasons & ~kCodecKnownReasons) != 0) {
    std::ostringstream os;
    os << "has unknown bits 0x" << std::hex << (e.reasons & ~kCodecKnownReasons);
    refuse("reasons", os.str());
  }
  require_not_nan(e.stamp, "stamp");
  require_not_nan(e.pose.position, "pose.position");
  require_finite(e.pose.heading, "pose.heading");
  require_not_nan(e.pose_confidence, "pose_confidence");
  require_not_nan(e.velocity, "velocity");
  require_not_nan(e.walk_target, "walk_target");
  require_not_nan(e.ball_position, "ball_position");
  require_not_nan(e.ball_velocity, "ball_velocity");
  require_not_nan(e.ball_confidence, "ball_confidence");
  require_not_nan(e.ball_age, "ball_age");
  for (std::size_t i = 0; i < e.obstacles.size(); ++i) {
    const EventObstacle& o = e.obstacles[i];
    if (!std::isnan(o.position.x) && !std::isnan(o.position.y) && std::isfinite(o.heading) &&
        !std::isnan(o.confidence)) {
      continue;
    }
    const std::string name = "obstacles[" + std::to_string(i) + "]";
    require_not_nan(o.position, name + ".position");
    require_finite(o.heading, name + ".heading");
    require_not_nan(o.confidence, name + ".confidence");
  }
}

// Indices of the obstacles that are sent: the `keep` most confident ones (stable: on equal
// confidence the earlier one wins), returned in input order.
std::vector<std::size_t> obstacles_to_send(const std::vector<EventObstacle>& obstacles,
                                           std::size_t keep) {
  std::vector<std::size_t> order(obstacles.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (keep >= obstacles.size()) return order;
  small_stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return obstacles[a].confidence > obstacles[b].confidence;
  });
  order.resize(keep);
  std::sort(order.begin(), order.end());
  return order;
}

// ---- decoding -------------------------------------------------------------------------------

// Bounds-checked little-endian reader: a read past the end sets failed() and yields 0.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  std::uint8_t u8() {
    if (pos_ >= bytes_.size()) {
      failed_ = true;
      return 0;
    }
    return bytes_[pos_++];
  }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    const std::uint16_t hi = u8();
    return static_cast<std::uint16_t>(lo | (hi << 8));
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    const std::uint32_t hi = u16();
    return lo | (hi << 16);
  }
  Vec2 vec_milli() {
    const double x = from_milli(i16());
    const double y = from_milli(i16());
    return {x, y};
  }
  bool failed() const { return failed_; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool failed_ = false;
};

DecodeResult reject(DecodeStatus status) {
  DecodeResult r;
  r.status = status;
  return r;
}

}  // namespace

std::vector<std::uint8_t> encode_event(const TeamEvent& e, std::size_t max_bytes) {
  if (max_bytes < kEventHeaderBytes || max_bytes > kEventMaxBytes) {
    throw CodecError("encode_event: max_bytes " + std::to_string(max_bytes) + " not in [" +
                     std::to_string(kEventHeaderBytes) + ", " + std::to_string(kEventMaxBytes) +
                     "]");
  }
  validate(e);
  const std::size_t room = (max_bytes - kEventHeaderBytes) / kEventObstacleBytes;
  const std::vector<std::size_t> sent =
      obstacles_to_send(e.obstacles, std::min(room, kEventMaxObstacles));

  Writer w(encoded_event_size(sent.size()));
  w.u8(kCodecVersion);                                                // 0
  w.u8(static_cast<std::uint8_t>(e.sender));                          // 1
  w.u32(to_centi_u32(e.stamp));                                       // 2..5
  w.u16(e.reasons);                                                   // 6..7
  w.u8(static_cast<std::uint8_t>(e.game_state));                      // 8
  w.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(e.role)));  // 9
  w.u8(static_cast<std::uint8_t>((e.fallen ? kFlagFallen : 0) | (e.penalized ? kFlagPenalized : 0) |
                                 (e.ball_valid ? kFlagBallValid : 0)));  // 10
  w.vec_milli(e.pose.position);                                          // 11..14
  w.u16(to_turn_u16(e.pose.heading));                                    // 15..16
  w.u8(to_unit_u8(e.pose_confidence));                                   // 17
  w.vec_milli(e.velocity);                                               // 18..21
  w.vec_milli(e.walk_target);                                            // 22..25
  w.vec_milli(e.ball_position);                                          // 26..29
  w.vec_milli(e.ball_velocity);                                          // 30..33
  w.u8(to_unit_u8(e.ball_confidence));                                   // 34
  w.u16(to_centi_u16(e.ball_age));                                       // 35..36
  w.u8(static_cast<std::uint8_t>(sent.size()));                          // 37
  for (std::size_t i : sent) {                                           // 38 + 6k ..
    const EventObstacle& o = e.obstacles[i];
    w.vec_milli(o.position);
    w.u8(to_turn_u8(o.heading));
    w.u8(to_unit_u8(o.confidence));
  }
  return w.take();
}

DecodeResult decode_event(std::span<const std::uint8_t> bytes,
                          const DecodeOptions& options) noexcept {
  try {
    if (bytes.empty()) return reject(DecodeStatus::truncated);
    if (bytes[kOffVersion] != kCodecVersion) return reject(DecodeStatus::bad_version);
    if (bytes.size() > kEventMaxBytes) return reject(DecodeStatus::bad_length);
    if (bytes.size() < kEventHeaderBytes) return reject(DecodeStatus::truncated);
    const std::size_t count = bytes[kOffObstacleCount];
    if (count > kEventMaxObstacles) return reject(DecodeStatus::bad_obstacle_count);
    const std::size_t expected = encoded_event_size(count);
    if (bytes.size() < expected) return reject(DecodeStatus::truncated);
    if (bytes.size() > expected) return reject(DecodeStatus::trailing_bytes);

    Reader r(bytes);
    DecodeResult out;
    TeamEvent& e = out.event;
    r.u8();  // version, checked above
    e.sender = r.u8();
    e.stamp = from_centi_u32(r.u32());
    e.reasons = r.u16();
    const std::uint8_t game_state = r.u8();
    const auto role = static_cast<std::int8_t>(r.u8());
    const std::uint8_t flags = r.u8();
    if ((e.reasons & ~kCodecKnownReasons) != 0 || game_state > kMaxGameState || role < kNoRole ||
        (flags & ~kKnownFlags) != 0) {
      return reject(DecodeStatus::out_of_range);
    }
    e.game_state = static_cast<GameState>(game_state);
    e.role = role;
    e.fallen = (flags & kFlagFallen) != 0;
    e.penalized = (flags & kFlagPenalized) != 0;
    e.ball_valid = (flags & kFlagBallValid) != 0;
    e.pose.position = r.vec_milli();
    e.pose.heading = from_turn_u16(r.u16());
    e.pose_confidence = from_unit_u8(r.u8());
    e.velocity = r.vec_milli();
    e.walk_target = r.vec_milli();
    e.ball_position = r.vec_milli();
    e.ball_velocity = r.vec_milli();
    e.ball_confidence = from_unit_u8(r.u8());
    e.ball_age = from_centi_u16(r.u16());
    r.u8();  // obstacle count, checked above
    e.obstacles.resize(count);
    for (EventObstacle& o : e.obstacles) {
      o.position = r.vec_milli();
      o.heading = from_turn_u8(r.u8());
      o.confidence = from_unit_u8(r.u8());
    }
    // Cannot happen after the length checks; kept so a layout edit cannot turn into a bad read.
    if (r.failed()) return reject(DecodeStatus::truncated);
    if (options.expected_sender && *options.expected_sender != e.sender) {
      return reject(DecodeStatus::unexpected_sender);
    }
    out.status = DecodeStatus::ok;
    return out;
  } catch (...) {
    // Only std::bad_alloc is possible (the obstacle vector holds at most 15 entries).
    return reject(DecodeStatus::out_of_memory);
  }
}

TeamEvent quantize_event(const TeamEvent& event, std::size_t max_bytes) {
  const std::vector<std::uint8_t> bytes = encode_event(event, max_bytes);
  DecodeResult r = decode_event(bytes);
  if (!r.ok()) {
    throw CodecError(std::string("quantize_event: own payload rejected: ") +
                     std::string(to_string(r.status)));
  }
  return std::move(r.event);
}

std::string_view to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::ok:
      return "ok";
    case DecodeStatus::truncated:
      return "truncated";
    case DecodeStatus::bad_version:
      return "bad_version";
    case DecodeStatus::bad_length:
      return "bad_length";
    case DecodeStatus::bad_obstacle_count:
      return "bad_obstacle_count";
    case DecodeStatus::trailing_bytes:
      return "trailing_bytes";
    case DecodeStatus::out_of_range:
      return "out_of_range";
    case DecodeStatus::unexpected_sender:
      return "unexpected_sender";
    case DecodeStatus::out_of_memory:
      return "out_of_memory";
  }
  return "unknown";
}

}  // namespace tacit
