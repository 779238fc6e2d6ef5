#pragma once
// The team event codec: a TeamEvent (the paper's network event e, the input of
// δ: TLM_{j,t} = δ(TLM_{j,t-1}, e)) as a compact binary payload of at most 128 bytes (the
// RoboCup SPL packet limit): an 8-byte little-endian header, then a bit stream (LSB first)
// holding the sender's record, its extras, acks, obstacles and relayed teammate records. The
// layout, resolutions and ranges are in docs/codec.md; the constants below are the normative
// numbers.
//
// encode_event refuses bad input with CodecError (NaN, an identity/enum field that has no
// encoding, a relay that is a caller bug) and saturates continuous values that lie outside their
// range. decode_event is a pure function of its bytes: it never throws, never reads outside the
// span and answers either the event or a DecodeStatus saying why the bytes were rejected.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tacit/core/world_types.hpp"

namespace tacit {

/// Version byte (byte 0) of the layout this code writes and accepts.
inline constexpr std::uint8_t kCodecVersion = 3;
/// Largest payload the codec ever produces or accepts (SPL limit; = kMaxTeamPayload).
inline constexpr std::size_t kEventMaxBytes = 128;
/// Bytes 0..7 (version, sender, stamp, reasons) are byte-aligned; the bit stream starts here.
inline constexpr std::size_t kEventStreamOffset = 8;

/// Bits of the stream's parts (docs/codec.md, "Layout").
inline constexpr std::size_t kCodecRecordBits = 68;      ///< record body without the ball
inline constexpr std::size_t kCodecRecordBallBits = 46;  ///< added to a record when ball_valid
inline constexpr std::size_t kCodecExtrasBits = 22;      ///< pose_confidence, velocity
inline constexpr std::size_t kCodecExtrasBallBits = 8;   ///< ball_age, when ball_valid
inline constexpr std::size_t kCodecAckBits = 4;          ///< per ack entry
inline constexpr std::size_t kCodecObstacleBits = 38;    ///< per obstacle
inline constexpr std::size_t kCodecRelayHeadBits = 25;   ///< origin, counter, stamp delta
/// Stream bits of an event with no ball, no acks, obstacles or relays: game state, counter,
/// record, extras and the three counts.
inline constexpr std::size_t kCodecMinStreamBits =
    3 + 4 + kCodecRecordBits + kCodecExtrasBits + 5 + 4 + 3;
/// The smallest valid payload (no ball, no acks, no obstacles, no relays): 22 bytes.
inline constexpr std::size_t kEventMinBytes = kEventStreamOffset + (kCodecMinStreamBits + 7) / 8;

/// Limits of the identity and list fields.
inline constexpr RobotId kCodecMaxRobot = 31;  ///< sender and relay origins: 1..31
inline constexpr RoleId kCodecMaxRole = 14;    ///< roles 0..14 (and kNoRole)
inline constexpr std::uint8_t kCodecMaxCounter = kRecordCounterModulo - 1;  ///< 14
inline constexpr std::size_t kCodecMaxAcks = 31;
inline constexpr std::size_t kCodecMaxObstacles = 15;
inline constexpr std::size_t kCodecMaxRelays = 7;

/// Resolutions (one unit of the stored integer, in SI units).
inline constexpr double kCodecStampResolution = 0.01;   ///< s (stamp; relay stamp delta)
inline constexpr double kCodecLengthResolution = 0.01;  ///< m (12 bits → −20.48 … 20.47 m)
inline constexpr double kCodecSpeedResolution = 0.05;   ///< m/s (8 bits → −6.40 … 6.35)
inline constexpr double kCodecHeadingResolution = 6.283185307179586 / 256.0;  ///< rad
inline constexpr double kCodecConfidenceResolution = 1.0 / 63.0;
inline constexpr double kCodecBallAgeResolution = 0.1;  ///< s (8 bits → 0 … 25.5 s)

/// EventReason bits the layout knows (bits 0..13). Unknown bits are refused by encode_event and
/// rejected by decode_event. Extend together with EventReason in world_types.hpp.
inline constexpr std::uint16_t kCodecKnownReasons = 0x3FFF;

/// Encoding refused: the event (or the size limit) cannot be represented. what() names the
/// field and the offending value.
class CodecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Encodes `event` into at most `max_bytes` bytes (layout in docs/codec.md).
///
/// Refused with CodecError (nothing is returned):
///  - max_bytes outside [kEventMinBytes, kEventMaxBytes], or the mandatory part (header, record,
///    extras, acks) larger than max_bytes;
///  - NaN in any double the layout stores (every obstacle and relay, dropped ones included;
///    ball fields only when their ball_valid is set); an infinite heading;
///  - sender or a relay origin outside 1..31, role outside kNoRole..14, game_state not a
///    GameState, reasons with bits outside kCodecKnownReasons, counter (own or a relay's) > 14,
///    more than 31 acks or an ack > 15, a relay origin equal to an earlier relay's origin, a relay
///    of the sender's own record with the event's counter.
/// Saturation (not an error): lengths to [−20.48, 20.47] m, velocities to [−6.40, 6.35] m/s,
/// stamp to [0, 42949672.95] s, ball_age to [0, 25.5] s, confidences and loss (1/15 steps) to
/// [0, 1]; ±infinity saturates the same way. Headings are wrapped, not saturated. With ball_valid
/// false the ball fields are not stored (they decode as zeros).
/// Filling: the mandatory part, then relays in input order while they fit (at most 7; a relay
/// whose stamp delta is outside 16 signed bits of 10 ms or whose origin stamp quantises below 0
/// is skipped, and so is a relay of the sender's own record whose delta is not positive), then at
/// most 15 obstacles, as many as fit: the ones with the lowest confidence are dropped first (equal
/// confidence: the later one first), the kept ones stay in input order.
std::vector<std::uint8_t> encode_event(const TeamEvent& event,
                                       std::size_t max_bytes = kEventMaxBytes);

/// Why decode_event rejected a payload (docs/codec.md, "Decoding: rejects", for the order).
enum class DecodeStatus : std::uint8_t {
  ok = 0,
  truncated,          ///< empty, or the bytes end before a field
  bad_version,        ///< byte 0 is not kCodecVersion
  bad_length,         ///< longer than kEventMaxBytes
  trailing_bytes,     ///< bytes left after the padding byte
  out_of_range,       ///< sender, reasons, game state, counter or padding bits without a meaning
  bad_relay,          ///< relay origin 0 / repeated, counter 15, negative stamp; the sender's
                      ///< own record with delta <= 0 or the event's counter
  unexpected_sender,  ///< DecodeOptions::expected_sender is set and differs
  out_of_memory,      ///< allocating a list failed (not caused by the bytes)
};

/// Stable lower-case name of a status ("ok", "truncated", ...). Unknown values → "unknown".
std::string_view to_string(DecodeStatus status) noexcept;

/// The answer of decode_event: `event` is meaningful only when status == ok (otherwise it is a
/// default TeamEvent).
struct DecodeResult {
  DecodeStatus status = DecodeStatus::truncated;
  TeamEvent event;
  bool ok() const noexcept { return status == DecodeStatus::ok; }
  explicit operator bool() const noexcept { return ok(); }
};

/// Optional checks on top of the format. The team id and the transport-level sender are the
/// transport's job; this hook only compares the sender byte inside the payload.
struct DecodeOptions {
  std::optional<RobotId> expected_sender;  ///< reject with unexpected_sender if it differs
};

/// Decodes a payload produced by encode_event. Any byte sequence is a valid argument: the
/// function never throws, never reads outside `bytes` and returns a status instead. Decoded
/// values are the integers times their resolution; headings come back in (-π, π].
/// For every accepted payload b, encode_event(decode_event(b).event) == b.
DecodeResult decode_event(std::span<const std::uint8_t> bytes,
                          const DecodeOptions& options = {}) noexcept;

/// What a receiver will decode from encode_event(event, max_bytes): the event at the codec's
/// resolution (the basis of "self as seen by teammates"). Throws CodecError like encode_event.
TeamEvent quantize_event(const TeamEvent& event, std::size_t max_bytes = kEventMaxBytes);

/// Size of the payload that holds everything in `event`: every ack, relay and obstacle, the
/// ball parts where ball_valid is set. No bound check (the counts may exceed what the layout
/// can hold, the size may exceed 128) and no validation: a size, not a promise that it encodes.
std::size_t encoded_event_size(const TeamEvent& event) noexcept;

}  // namespace tacit
