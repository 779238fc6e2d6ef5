#pragma once
// Fixed-point conversions of the event codec (internal). Every to_* function takes a value that
// is not NaN (the encoder checks first) and saturates at the field's range; every from_*
// function is total.
#include <cstdint>

namespace tacit::codec_detail {

/// round(value · scale) (half away from zero) clamped to [lo, hi]; ±inf saturates.
/// Precondition: !isnan(value), scale > 0. The scales are exact integers (100, 20, 63, 10, 15) so
/// that decoding q / scale and encoding again gives q back.
std::int64_t quantize_clamped(double value, double scale, std::int64_t lo, std::int64_t hi);

/// round(value · scale) clamped to the two's complement range of `bits` bits.
std::int32_t to_signed(double value, double scale, unsigned bits);

/// Metres at 1 cm, 12 bits signed: [−2048, 2047].
std::int32_t to_centi12(double metres);
double from_centi12(std::int32_t q);

/// m/s at 5 cm/s, 8 bits signed: [−128, 127].
std::int32_t to_speed8(double metres_per_second);
double from_speed8(std::int32_t q);

/// Time in 10 ms units, saturating to [0, UINT32_MAX].
std::uint32_t to_centi_u32(double seconds);
/// Time in 10 ms units without the uint32 bound (clamped to ±2^40 so it stays an integer); used
/// for a relayed record's stamp, whose delta to the event's stamp is checked by the caller.
std::int64_t to_centi_wide(double seconds);
double from_centi(std::int64_t q);

/// Ball age in 0.1 s units, saturating to [0, 255].
std::uint32_t to_tenths_u8(double seconds);
double from_tenths_u8(std::uint32_t q);

/// Confidence [0, 1] in 1/63 steps, saturating to [0, 63].
std::uint32_t to_unit6(double value);
double from_unit6(std::uint32_t q);

/// A loss fraction [0, 1] in 1/15 steps (4 bits), saturating.
std::uint32_t to_loss4(double value);
double from_loss4(std::uint32_t q);

/// Heading in 2π/256 steps. Precondition: finite. Wrapped, so π and −π both encode as half a
/// turn (128); decoded headings are in (−π, π].
std::uint32_t to_turn8(double radians);
double from_turn8(std::uint32_t q);

}  // namespace tacit::codec_detail
