#pragma once
// The team event codec: a TeamEvent (the paper's network event e, the input of
// δ: TLM_{j,t} = δ(TLM_{j,t-1}, e)) as a compact little-endian binary payload of at most 128
// bytes (the RoboCup SPL packet limit). The byte layout, resolutions and ranges are in
// docs/codec.md; the constants below are the normative numbers.
//
// encode_event refuses bad input with CodecError (NaN anywhere, an identity/enum field that has
// no encoding) and saturates continuous values that lie outside their range. decode_event is a
// pure function of its bytes: it never throws, never reads outside the span and answers either
// the event or a DecodeStatus saying why the bytes were rejected.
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
inline constexpr std::uint8_t kCodecVersion = 1;
/// Largest payload the codec ever produces or accepts (SPL limit; = kMaxTeamPayload).
inline constexpr std::size_t kEventMaxBytes = 128;
/// Bytes before the obstacle list (version .. obstacle count).
inline constexpr std::size_t kEventHeaderBytes = 38;
/// Bytes per encoded obstacle.
inline constexpr std::size_t kEventObstacleBytes = 6;
/// Most obstacles one payload carries: (128 - 38) / 6.
inline constexpr std::size_t kEventMaxObstacles =
    (kEventMaxBytes - kEventHeaderBytes) / kEventObstacleBytes;

/// Resolutions (one unit of the stored integer, in SI units).
inline constexpr double kCodecStampResolution = 0.01;    ///< s (uint32 → up to ~497 days)
inline constexpr double kCodecLengthResolution = 0.001;  ///< m (int16 → ±32.767 m)
inline constexpr double kCodecSpeedResolution = 0.001;   ///< m/s (int16 → ±32.767 m/s)
inline constexpr double kCodecPoseHeadingResolution = 6.283185307179586 / 65536.0;    ///< rad
inline constexpr double kCodecObstacleHeadingResolution = 6.283185307179586 / 256.0;  ///< rad
inline constexpr double kCodecConfidenceResolution = 1.0 / 255.0;
inline constexpr double kCodecBallAgeResolution = 0.01;  ///< s (uint16 → up to 655.35 s)

/// EventReason bits the layout knows (bits 0..11). Unknown bits are refused by encode_event and
/// rejected by decode_event. Extend together with EventReason in world_types.hpp.
inline constexpr std::uint16_t kCodecKnownReasons = 0x0FFF;

/// Encoding refused: the event (or the size limit) cannot be represented. what() names the
/// field and the offending value.
class CodecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Encodes `event` into at most `max_bytes` bytes (layout in docs/codec.md).
///
/// Preconditions (violations throw CodecError, nothing is returned):
///  - kEventHeaderBytes <= max_bytes <= kEventMaxBytes;
///  - no NaN in any double (dropped obstacles included); headings finite;
///  - 0 <= sender <= 255; kNoRole (-1) <= role <= 127; game_state one of GameState's values;
///    reasons only has bits of kCodecKnownReasons.
/// Saturation (not an error): positions/targets to [-32.768, 32.767] m, velocities to
/// [-32.768, 32.767] m/s, stamp to [0, 42949672.95] s, ball_age to [0, 655.35] s, confidences
/// to [0, 1]; ±infinity saturates the same way. Headings are wrapped, not saturated.
/// Obstacles: at most min(kEventMaxObstacles, (max_bytes - 38) / 6) are kept; the ones with the
/// lowest confidence are dropped first (equal confidence: the later one is dropped first); the
/// kept ones stay in their input order.
/// Returns the payload; its size is kEventHeaderBytes + 6·(obstacles kept) <= max_bytes.
std::vector<std::uint8_t> encode_event(const TeamEvent& event,
                                       std::size_t max_bytes = kEventMaxBytes);

/// Why decode_event rejected a payload (checked in this order).
enum class DecodeStatus : std::uint8_t {
  ok = 0,
  truncated,           ///< shorter than the header or than the obstacle count implies
  bad_version,         ///< byte 0 is not kCodecVersion
  bad_length,          ///< longer than kEventMaxBytes
  bad_obstacle_count,  ///< obstacle count above kEventMaxObstacles
  trailing_bytes,      ///< longer than the obstacle count implies
  out_of_range,        ///< game state, role, flags or reasons hold a value with no meaning
  unexpected_sender,   ///< DecodeOptions::expected_sender is set and differs
  out_of_memory,       ///< allocating the obstacle list failed (not caused by the bytes)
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

/// Size of a payload carrying `obstacles` obstacles (no bound check).
constexpr std::size_t encoded_event_size(std::size_t obstacles) {
  return kEventHeaderBytes + kEventObstacleBytes * obstacles;
}

}  // namespace tacit
