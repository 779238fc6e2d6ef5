#pragma once
// Fixed-point conversions of the event codec (internal). Every to_* function takes a value that
// is not NaN (the encoder checks first) and saturates at the integer's range; every from_*
// function is total.
#include <cstdint>

namespace tacit::codec_detail {

/// round(value · scale) (half away from zero) clamped to [lo, hi]; ±inf saturates.
/// Precondition: !isnan(value), scale > 0. The scales are exact integers (1000, 100, 255) so
/// that decoding q / scale and encoding again gives q back.
std::int64_t quantize_clamped(double value, double scale, std::int64_t lo, std::int64_t hi);

/// Metres (or m/s) at 1 mm (mm/s) resolution, saturating to int16.
std::int16_t to_milli(double value);
double from_milli(std::int16_t q);

/// Time in 10 ms units, saturating to [0, UINT32_MAX].
std::uint32_t to_centi_u32(double seconds);
double from_centi_u32(std::uint32_t q);

/// Age in 10 ms units, saturating to [0, UINT16_MAX].
std::uint16_t to_centi_u16(double seconds);
double from_centi_u16(std::uint16_t q);

/// Confidence [0, 1] in 1/255 steps, saturating.
std::uint8_t to_unit_u8(double value);
double from_unit_u8(std::uint8_t q);

/// Heading in 2π/65536 (u16) or 2π/256 (u8) steps. Precondition: finite. Wrapped, so π and -π
/// both encode as half a turn; decoded headings are in (-π, π].
std::uint16_t to_turn_u16(double radians);
double from_turn_u16(std::uint16_t q);
std::uint8_t to_turn_u8(double radians);
double from_turn_u8(std::uint8_t q);

}  // namespace tacit::codec_detail
