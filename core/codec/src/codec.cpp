#include "tacit/core/codec.hpp"

#include <algorithm>
#include <array>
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

// Field widths of the bit stream (docs/codec.md, "Layout"). The static checks keep them and the
// part sizes in codec.hpp consistent.
constexpr unsigned kGameStateBits = 3;
constexpr unsigned kCounterBits = 4;
constexpr unsigned kLengthBits = 12;
constexpr unsigned kHeadingBits = 8;
constexpr unsigned kRoleBits = 4;
constexpr unsigned kSpeedBits = 8;
constexpr unsigned kConfidenceBits = 6;
constexpr unsigned kLossBits = 4;  ///< a record's loss estimate, in 1/15 steps
constexpr unsigned kBallAgeBits = 8;
constexpr unsigned kAckCountBits = 5;
constexpr unsigned kObstacleCountBits = 4;
constexpr unsigned kRelayCountBits = 3;
constexpr unsigned kOriginBits = 5;
constexpr unsigned kDeltaBits = 16;

static_assert(kCodecRecordBits == 4 * kLengthBits + kHeadingBits + kRoleBits + 4 + kLossBits);
static_assert(kCodecRecordBallBits == 2 * kLengthBits + 2 * kSpeedBits + kConfidenceBits);
static_assert(kCodecExtrasBits == kConfidenceBits + 2 * kSpeedBits);
static_assert(kCodecExtrasBallBits == kBallAgeBits);
static_assert(kCodecAckBits == kCounterBits);
static_assert(kCodecObstacleBits == 2 * kLengthBits + kHeadingBits + kConfidenceBits);
static_assert(kCodecRelayHeadBits == kOriginBits + kCounterBits + kDeltaBits);
static_assert(kCodecMinStreamBits == kGameStateBits + kCounterBits + kCodecRecordBits +
                                         kCodecExtrasBits + kAckCountBits + kObstacleCountBits +
                                         kRelayCountBits);
static_assert(kEventMinBytes == 22);  // 105 + 4 stream bits: still 14 bytes
static_assert(kCodecMaxAcks == (1u << kAckCountBits) - 1);
static_assert(kCodecMaxObstacles == (1u << kObstacleCountBits) - 1);
static_assert(kCodecMaxRelays == (1u << kRelayCountBits) - 1);
static_assert(kCodecMaxRobot == (1 << kOriginBits) - 1);
static_assert(kNoRecord == (1u << kCounterBits) - 1 && kCodecMaxCounter + 1 == kNoRecord);

constexpr std::uint32_t kNoRoleCode = (1u << kRoleBits) - 1;  // 15
constexpr std::uint8_t kMaxGameState = static_cast<std::uint8_t>(GameState::finished);
constexpr std::int64_t kDeltaMin = -(std::int64_t{1} << (kDeltaBits - 1));
constexpr std::int64_t kDeltaMax = (std::int64_t{1} << (kDeltaBits - 1)) - 1;

// Stream bits of one record body / one relay.
template <class Record>
std::size_t record_bits(const Record& r) {
  return kCodecRecordBits + (r.ball_valid ? kCodecRecordBallBits : 0);
}
std::size_t relay_bits(const SharedRecord& r) {
  return kCodecRelayHeadBits + record_bits(r);
}
// Stream bits of the part that always goes in: game state, counter, record, extras, acks and
// the three counts.
std::size_t mandatory_bits(const TeamEvent& e) {
  return kCodecMinStreamBits + (e.ball_valid ? kCodecRecordBallBits + kCodecExtrasBallBits : 0) +
         kCodecAckBits * e.acks.size();
}
constexpr std::size_t payload_bytes(std::size_t stream_bits) {
  return kEventStreamOffset + (stream_bits + 7) / 8;
}

// ---- encoding -------------------------------------------------------------------------------

// Appends the header bytes, then the stream fields LSB first: bit i of the stream is bit
// (i % 8) of byte 8 + i / 8.
class BitWriter {
 public:
  explicit BitWriter(std::size_t capacity) { bytes_.reserve(capacity); }
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xFFu));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v & 0xFFFFu));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  // The low `n` (<= 32) bits of `v`; a negative value gives its two's complement of that width.
  void bits(std::int64_t v, unsigned n) {
    acc_ |= (static_cast<std::uint64_t>(v) & ((std::uint64_t{1} << n) - 1)) << pending_;
    pending_ += n;
    while (pending_ >= 8) {
      bytes_.push_back(static_cast<std::uint8_t>(acc_ & 0xFFu));
      acc_ >>= 8;
      pending_ -= 8;
    }
  }
  // Flushes the last partial byte; its padding bits are zero.
  std::vector<std::uint8_t> take() {
    if (pending_ > 0) bytes_.push_back(static_cast<std::uint8_t>(acc_ & 0xFFu));
    acc_ = 0;
    pending_ = 0;
    return std::move(bytes_);
  }

 private:
  std::vector<std::uint8_t> bytes_;
  std::uint64_t acc_ = 0;  // stream bits not yet in bytes_
  unsigned pending_ = 0;   // how many (< 8 between calls)
};

[[noreturn]] void refuse(std::string_view prefix, std::string_view field, const std::string& why) {
  throw CodecError("encode_event: " + std::string(prefix) + std::string(field) + " " + why);
}

std::string num(long long v) {
  return std::to_string(v);
}

// The field names are string views: a message is built only when a check fails (every event
// encoded is checked, so building the names up front cost allocations per obstacle and relay).
void require_not_nan(double v, std::string_view prefix, std::string_view field) {
  if (std::isnan(v)) refuse(prefix, field, "is NaN");
}
void require_finite_heading(double v, std::string_view prefix, std::string_view field) {
  if (std::isnan(v)) refuse(prefix, field, "is NaN");
  if (!std::isfinite(v)) {
    refuse(prefix, field, "must be finite (headings are wrapped, not saturated)");
  }
}
void require_not_nan(Vec2 v, std::string_view prefix, std::string_view field) {
  if (std::isnan(v.x)) refuse(prefix, std::string(field) + ".x", "is NaN");
  if (std::isnan(v.y)) refuse(prefix, std::string(field) + ".y", "is NaN");
}

// The record body's fields (TeamEvent and SharedRecord share their names).
template <class Record>
void validate_record(const Record& r, std::string_view prefix) {
  if (r.role < kNoRole || r.role > kCodecMaxRole) {
    refuse(prefix, "role", num(r.role) + " not in [-1, " + num(kCodecMaxRole) + "]");
  }
  require_not_nan(r.pose.position, prefix, "pose.position");
  require_finite_heading(r.pose.heading, prefix, "pose.heading");
  require_not_nan(r.walk_target, prefix, "walk_target");
  require_not_nan(r.loss, prefix, "loss");
  if (r.ball_valid) {  // otherwise the ball fields are not stored
    require_not_nan(r.ball_position, prefix, "ball_position");
    require_not_nan(r.ball_velocity, prefix, "ball_velocity");
    require_not_nan(r.ball_confidence, prefix, "ball_confidence");
  }
}

// validate_record's checks as a test, so that a relay's field prefix is built only on failure.
template <class Record>
bool record_ok(const Record& r) {
  const bool ball_ok =
      !r.ball_valid || (!std::isnan(r.ball_position.x) && !std::isnan(r.ball_position.y) &&
                        !std::isnan(r.ball_velocity.x) && !std::isnan(r.ball_velocity.y) &&
                        !std::isnan(r.ball_confidence));
  return r.role >= kNoRole && r.role <= kCodecMaxRole && !std::isnan(r.pose.position.x) &&
         !std::isnan(r.pose.position.y) && std::isfinite(r.pose.heading) &&
         !std::isnan(r.walk_target.x) && !std::isnan(r.walk_target.y) && !std::isnan(r.loss) &&
         ball_ok;
}

std::string relay_prefix(std::size_t i) {
  return "relays[" + std::to_string(i) + "].";
}

void validate(const TeamEvent& e) {
  if (e.sender < 1 || e.sender > kCodecMaxRobot) {
    refuse("", "sender", num(e.sender) + " not in [1, " + num(kCodecMaxRobot) + "]");
  }
  if (static_cast<std::uint8_t>(e.game_state) > kMaxGameState) {
    refuse("", "game_state", num(static_cast<int>(e.game_state)) + " is not a GameState");
  }
  if ((e.reasons & ~kCodecKnownReasons) != 0) {
    std::ostringstream os;
    os << "has unknown bits 0x" << std::hex << (e.reasons & ~kCodecKnownReasons);
    refuse("", "reasons", os.str());
  }
  if (e.counter > kCodecMaxCounter) {
    refuse("", "counter", num(e.counter) + " not in [0, " + num(kCodecMaxCounter) + "]");
  }
  require_not_nan(e.stamp, "", "stamp");
  validate_record(e, "");
  require_not_nan(e.pose_confidence, "", "pose_confidence");
  require_not_nan(e.velocity, "", "velocity");
  if (e.ball_valid) require_not_nan(e.ball_age, "", "ball_age");
  if (e.acks.size() > kCodecMaxAcks) {
    refuse("", "acks",
           "has " + num(static_cast<long long>(e.acks.size())) + " entries (at most " +
               num(kCodecMaxAcks) + ")");
  }
  for (std::size_t i = 0; i < e.acks.size(); ++i) {
    if (e.acks[i] > kNoRecord) {
      refuse("", "acks[" + std::to_string(i) + "]", num(e.acks[i]) + " not in [0, 15]");
    }
  }
  for (std::size_t i = 0; i < e.obstacles.size(); ++i) {
    const EventObstacle& o = e.obstacles[i];
    if (!std::isnan(o.position.x) && !std::isnan(o.position.y) && std::isfinite(o.heading) &&
        !std::isnan(o.confidence)) {
      continue;
    }
    const std::string name = "obstacles[" + std::to_string(i) + "].";
    require_not_nan(o.position, name, "position");
    require_finite_heading(o.heading, name, "heading");
    require_not_nan(o.confidence, name, "confidence");
  }
  std::array<bool, kCodecMaxRobot + 1> origin_seen{};
  for (std::size_t i = 0; i < e.relays.size(); ++i) {
    const SharedRecord& r = e.relays[i];
    if (r.origin < 1 || r.origin > kCodecMaxRobot) {
      refuse(relay_prefix(i), "origin", num(r.origin) + " not in [1, " + num(kCodecMaxRobot) + "]");
    }
    if (r.origin == e.sender && r.counter == e.counter) {
      refuse(relay_prefix(i), "counter",
             num(r.counter) +
                 " is the event's own counter (the sender relays only an earlier "
                 "record of its own)");
    }
    if (origin_seen[static_cast<std::size_t>(r.origin)]) {
      refuse(relay_prefix(i), "origin", num(r.origin) + " repeats an earlier relay's origin");
    }
    origin_seen[static_cast<std::size_t>(r.origin)] = true;
    if (r.counter > kCodecMaxCounter) {
      refuse(relay_prefix(i), "counter",
             num(r.counter) + " not in [0, " + num(kCodecMaxCounter) + "]");
    }
    if (std::isnan(r.stamp)) refuse(relay_prefix(i), "stamp", "is NaN");
    if (!record_ok(r)) validate_record(r, relay_prefix(i));  // throws, naming the field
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

void write_vec_centi(BitWriter& w, Vec2 v) {
  w.bits(to_centi12(v.x), kLengthBits);
  w.bits(to_centi12(v.y), kLengthBits);
}
void write_vec_speed(BitWriter& w, Vec2 v) {
  w.bits(to_speed8(v.x), kSpeedBits);
  w.bits(to_speed8(v.y), kSpeedBits);
}

template <class Record>
void write_record(BitWriter& w, const Record& r) {
  write_vec_centi(w, r.pose.position);
  w.bits(to_turn8(r.pose.heading), kHeadingBits);
  write_vec_centi(w, r.walk_target);
  w.bits(r.role == kNoRole ? kNoRoleCode : static_cast<std::uint32_t>(r.role), kRoleBits);
  w.bits(r.fallen ? 1 : 0, 1);
  w.bits(r.penalized ? 1 : 0, 1);
  w.bits(r.restart ? 1 : 0, 1);
  w.bits(to_loss4(r.loss), kLossBits);
  w.bits(r.ball_valid ? 1 : 0, 1);
  if (!r.ball_valid) return;
  write_vec_centi(w, r.ball_position);
  write_vec_speed(w, r.ball_velocity);
  w.bits(to_unit6(r.ball_confidence), kConfidenceBits);
}

// ---- decoding -------------------------------------------------------------------------------

// Bounds-checked reader of the bit stream: read() fails (and the caller answers truncated) when
// the field does not lie entirely inside the span.
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> bytes)
      : bytes_(bytes), bit_(kEventStreamOffset * 8) {}
  [[nodiscard]] bool read(unsigned bits, std::uint32_t& out) {
    if (bit_ + bits > bytes_.size() * 8) return false;
    const std::size_t first = bit_ / 8;
    const unsigned shift = static_cast<unsigned>(bit_ % 8);
    std::uint64_t v = 0;
    for (unsigned k = 0; 8 * k < shift + bits; ++k) {
      v |= static_cast<std::uint64_t>(bytes_[first + k]) << (8 * k);
    }
    out = static_cast<std::uint32_t>((v >> shift) & ((std::uint64_t{1} << bits) - 1));
    bit_ += bits;
    return true;
  }
  [[nodiscard]] bool read_signed(unsigned bits, std::int32_t& out) {
    std::uint32_t u = 0;
    if (!read(bits, u)) return false;
    const std::uint32_t sign = 1u << (bits - 1);
    out = static_cast<std::int32_t>(u ^ sign) - static_cast<std::int32_t>(sign);
    return true;
  }
  // Bits after the last field up to the byte boundary.
  bool padding_is_zero() const {
    if (bit_ % 8 == 0) return true;
    return (bytes_[bit_ / 8] >> (bit_ % 8)) == 0;
  }
  std::size_t bytes_used() const { return (bit_ + 7) / 8; }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t bit_;
};

DecodeResult reject(DecodeStatus status) {
  DecodeResult r;
  r.status = status;
  return r;
}

// Each returns false when the bytes end inside the field (→ truncated).
bool read_vec_centi(BitReader& r, Vec2& out) {
  std::int32_t x = 0, y = 0;
  if (!r.read_signed(kLengthBits, x) || !r.read_signed(kLengthBits, y)) return false;
  out = {from_centi12(x), from_centi12(y)};
  return true;
}
bool read_vec_speed(BitReader& r, Vec2& out) {
  std::int32_t x = 0, y = 0;
  if (!r.read_signed(kSpeedBits, x) || !r.read_signed(kSpeedBits, y)) return false;
  out = {from_speed8(x), from_speed8(y)};
  return true;
}
bool read_heading(BitReader& r, double& out) {
  std::uint32_t q = 0;
  if (!r.read(kHeadingBits, q)) return false;
  out = from_turn8(q);
  return true;
}
bool read_unit(BitReader& r, double& out) {
  std::uint32_t q = 0;
  if (!r.read(kConfidenceBits, q)) return false;
  out = from_unit6(q);
  return true;
}
bool read_loss(BitReader& r, double& out) {
  std::uint32_t q = 0;
  if (!r.read(kLossBits, q)) return false;
  out = from_loss4(q);
  return true;
}
bool read_flag(BitReader& r, bool& out) {
  std::uint32_t q = 0;
  if (!r.read(1, q)) return false;
  out = q != 0;
  return true;
}

// Every value of every record field has a meaning, so the record can only be truncated.
template <class Record>
bool read_record(BitReader& r, Record& out) {
  std::uint32_t role = 0;
  if (!read_vec_centi(r, out.pose.position) || !read_heading(r, out.pose.heading) ||
      !read_vec_centi(r, out.walk_target) || !r.read(kRoleBits, role) ||
      !read_flag(r, out.fallen) || !read_flag(r, out.penalized) || !read_flag(r, out.restart) ||
      !read_loss(r, out.loss) || !read_flag(r, out.ball_valid)) {
    return false;
  }
  out.role = role == kNoRoleCode ? kNoRole : static_cast<RoleId>(role);
  if (!out.ball_valid) return true;
  return read_vec_centi(r, out.ball_position) && read_vec_speed(r, out.ball_velocity) &&
         read_unit(r, out.ball_confidence);
}

}  // namespace

std::vector<std::uint8_t> encode_event(const TeamEvent& e, std::size_t max_bytes) {
  if (max_bytes < kEventMinBytes || max_bytes > kEventMaxBytes) {
    throw CodecError("encode_event: max_bytes " + std::to_string(max_bytes) + " not in [" +
                     std::to_string(kEventMinBytes) + ", " + std::to_string(kEventMaxBytes) + "]");
  }
  validate(e);
  const std::size_t budget = (max_bytes - kEventStreamOffset) * 8;  // stream bits available
  std::size_t used = mandatory_bits(e);
  if (used > budget) {
    throw CodecError("encode_event: header, record, extras and " + std::to_string(e.acks.size()) +
                     " acks need " + std::to_string(payload_bytes(used)) +
                     " bytes, more than max_bytes " + std::to_string(max_bytes));
  }
  const std::uint32_t stamp = to_centi_u32(e.stamp);

  // Relays in input order while they fit; an unrepresentable stamp skips the relay.
  struct Relay {
    std::size_t index;
    std::int64_t delta;
  };
  std::array<Relay, kCodecMaxRelays> relays{};
  std::size_t relay_count = 0;
  for (std::size_t i = 0; i < e.relays.size() && relay_count < kCodecMaxRelays; ++i) {
    const SharedRecord& r = e.relays[i];
    const std::int64_t origin_stamp = to_centi_wide(r.stamp);
    const std::int64_t delta = static_cast<std::int64_t>(stamp) - origin_stamp;
    if (origin_stamp < 0 || delta < kDeltaMin || delta > kDeltaMax) continue;
    if (r.origin == e.sender && delta <= 0) continue;  // not an earlier record of its own
    const std::size_t bits = relay_bits(r);
    if (used + bits > budget) break;
    used += bits;
    relays[relay_count++] = {i, delta};
  }
  const std::size_t room = (budget - used) / kCodecObstacleBits;
  const std::vector<std::size_t> sent =
      obstacles_to_send(e.obstacles, std::min(room, kCodecMaxObstacles));
  used += kCodecObstacleBits * sent.size();

  BitWriter w(payload_bytes(used));
  w.u8(kCodecVersion);                        // 0
  w.u8(static_cast<std::uint8_t>(e.sender));  // 1
  w.u32(stamp);                               // 2..5
  w.u16(e.reasons);                           // 6..7
  // The bit stream.
  w.bits(static_cast<std::uint8_t>(e.game_state), kGameStateBits);
  w.bits(e.counter, kCounterBits);
  write_record(w, e);
  w.bits(to_unit6(e.pose_confidence), kConfidenceBits);
  write_vec_speed(w, e.velocity);
  if (e.ball_valid) w.bits(to_tenths_u8(e.ball_age), kBallAgeBits);
  w.bits(static_cast<std::int64_t>(e.acks.size()), kAckCountBits);
  for (std::uint8_t a : e.acks) w.bits(a, kCodecAckBits);
  w.bits(static_cast<std::int64_t>(sent.size()), kObstacleCountBits);
  for (std::size_t i : sent) {
    const EventObstacle& o = e.obstacles[i];
    write_vec_centi(w, o.position);
    w.bits(to_turn8(o.heading), kHeadingBits);
    w.bits(to_unit6(o.confidence), kConfidenceBits);
  }
  w.bits(static_cast<std::int64_t>(relay_count), kRelayCountBits);
  for (std::size_t k = 0; k < relay_count; ++k) {
    const SharedRecord& r = e.relays[relays[k].index];
    w.bits(r.origin, kOriginBits);
    w.bits(r.counter, kCounterBits);
    w.bits(relays[k].delta, kDeltaBits);
    write_record(w, r);
  }
  return w.take();
}

DecodeResult decode_event(std::span<const std::uint8_t> bytes,
                          const DecodeOptions& options) noexcept {
  try {
    if (bytes.empty()) return reject(DecodeStatus::truncated);
    if (bytes[0] != kCodecVersion) return reject(DecodeStatus::bad_version);
    if (bytes.size() > kEventMaxBytes) return reject(DecodeStatus::bad_length);
    if (bytes.size() < kEventStreamOffset) return reject(DecodeStatus::truncated);

    DecodeResult out;
    TeamEvent& e = out.event;
    e.sender = bytes[1];
    const std::uint32_t stamp =
        static_cast<std::uint32_t>(bytes[2]) | static_cast<std::uint32_t>(bytes[3]) << 8 |
        static_cast<std::uint32_t>(bytes[4]) << 16 | static_cast<std::uint32_t>(bytes[5]) << 24;
    e.stamp = from_centi(stamp);
    e.reasons = static_cast<std::uint16_t>(bytes[6] | bytes[7] << 8);
    if (e.sender < 1 || e.sender > kCodecMaxRobot || (e.reasons & ~kCodecKnownReasons) != 0) {
      return reject(DecodeStatus::out_of_range);
    }

    BitReader r(bytes);
    std::uint32_t q = 0;
    if (!r.read(kGameStateBits, q)) return reject(DecodeStatus::truncated);
    if (q > kMaxGameState) return reject(DecodeStatus::out_of_range);
    e.game_state = static_cast<GameState>(q);
    if (!r.read(kCounterBits, q)) return reject(DecodeStatus::truncated);
    if (q > kCodecMaxCounter) return reject(DecodeStatus::out_of_range);
    e.counter = static_cast<std::uint8_t>(q);
    if (!read_record(r, e) || !read_unit(r, e.pose_confidence) || !read_vec_speed(r, e.velocity)) {
      return reject(DecodeStatus::truncated);
    }
    if (e.ball_valid) {
      if (!r.read(kBallAgeBits, q)) return reject(DecodeStatus::truncated);
      e.ball_age = from_tenths_u8(q);
    }

    if (!r.read(kAckCountBits, q)) return reject(DecodeStatus::truncated);
    e.acks.resize(q);
    for (std::uint8_t& a : e.acks) {
      if (!r.read(kCodecAckBits, q)) return reject(DecodeStatus::truncated);
      a = static_cast<std::uint8_t>(q);
    }

    if (!r.read(kObstacleCountBits, q)) return reject(DecodeStatus::truncated);
    e.obstacles.resize(q);
    for (EventObstacle& o : e.obstacles) {
      if (!read_vec_centi(r, o.position) || !read_heading(r, o.heading) ||
          !read_unit(r, o.confidence)) {
        return reject(DecodeStatus::truncated);
      }
    }

    if (!r.read(kRelayCountBits, q)) return reject(DecodeStatus::truncated);
    e.relays.resize(q);
    std::array<bool, kCodecMaxRobot + 1> origin_seen{};
    for (SharedRecord& rel : e.relays) {
      if (!r.read(kOriginBits, q)) return reject(DecodeStatus::truncated);
      if (q == 0 || origin_seen[q]) return reject(DecodeStatus::bad_relay);
      origin_seen[q] = true;
      rel.origin = static_cast<RobotId>(q);
      if (!r.read(kCounterBits, q)) return reject(DecodeStatus::truncated);
      if (q > kCodecMaxCounter) return reject(DecodeStatus::bad_relay);
      rel.counter = static_cast<std::uint8_t>(q);
      std::int32_t delta = 0;
      if (!r.read_signed(kDeltaBits, delta)) return reject(DecodeStatus::truncated);
      // The sender's own earlier record (its previous event): older, another counter.
      if (rel.origin == e.sender && (delta <= 0 || rel.counter == e.counter))
        return reject(DecodeStatus::bad_relay);
      const std::int64_t origin_stamp = static_cast<std::int64_t>(stamp) - delta;
      if (origin_stamp < 0) return reject(DecodeStatus::bad_relay);
      rel.stamp = from_centi(origin_stamp);
      if (!read_record(r, rel)) return reject(DecodeStatus::truncated);
    }

    if (!r.padding_is_zero()) return reject(DecodeStatus::out_of_range);
    if (bytes.size() > r.bytes_used()) return reject(DecodeStatus::trailing_bytes);
    if (options.expected_sender && *options.expected_sender != e.sender) {
      return reject(DecodeStatus::unexpected_sender);
    }
    out.status = DecodeStatus::ok;
    return out;
  } catch (...) {
    // Only std::bad_alloc is possible (the lists hold at most 31, 15 and 7 entries).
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

std::size_t encoded_event_size(const TeamEvent& e) noexcept {
  std::size_t bits = mandatory_bits(e) + kCodecObstacleBits * e.obstacles.size();
  for (const SharedRecord& r : e.relays) bits += relay_bits(r);
  return payload_bytes(bits);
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
    case DecodeStatus::trailing_bytes:
      return "trailing_bytes";
    case DecodeStatus::out_of_range:
      return "out_of_range";
    case DecodeStatus::bad_relay:
      return "bad_relay";
    case DecodeStatus::unexpected_sender:
      return "unexpected_sender";
    case DecodeStatus::out_of_memory:
      return "out_of_memory";
  }
  return "unknown";
}

}  // namespace tacit
