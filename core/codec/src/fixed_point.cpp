#include "fixed_point.hpp"

#include <cmath>
#include <limits>

#include "tacit/core/vec2.hpp"

namespace tacit::codec_detail {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Whole turns: heading → integer step index modulo `steps` (a power of two).
std::int64_t turn_steps(double radians, double steps) {
  // normalize_angle gives (-π, π]; the product is then in (-steps/2, steps/2].
  const double scaled = normalize_angle(radians) * (steps / kTwoPi);
  const auto n = static_cast<std::int64_t>(std::llround(scaled));
  const auto total = static_cast<std::int64_t>(steps);
  return ((n % total) + total) % total;
}

double from_steps(std::int64_t q, double steps) {
  const auto half = static_cast<std::int64_t>(steps) / 2;
  const std::int64_t s = q <= half ? q : q - static_cast<std::int64_t>(steps);
  return static_cast<double>(s) * (kTwoPi / steps);
}

}  // namespace

std::int64_t quantize_clamped(double value, double scale, std::int64_t lo, std::int64_t hi) {
  const double scaled = value * scale;
  // Compare in double before converting: llround of a huge value is undefined.
  if (!(scaled < static_cast<double>(hi))) return hi;
  if (!(scaled > static_cast<double>(lo))) return lo;
  const std::int64_t q = std::llround(scaled);
  return q < lo ? lo : (q > hi ? hi : q);
}

std::int16_t to_milli(double value) {
  return static_cast<std::int16_t>(quantize_clamped(value, 1000.0,
                                                    std::numeric_limits<std::int16_t>::min(),
                                                    std::numeric_limits<std::int16_t>::max()));
}
double from_milli(std::int16_t q) {
  return static_cast<double>(q) / 1000.0;
}

std::uint32_t to_centi_u32(double seconds) {
  return static_cast<std::uint32_t>(
      quantize_clamped(seconds, 100.0, 0, std::numeric_limits<std::uint32_t>::max()));
}
double from_centi_u32(std::uint32_t q) {
  return static_cast<double>(q) / 100.0;
}

std::uint16_t to_centi_u16(double seconds) {
  return static_cast<std::uint16_t>(
      quantize_clamped(seconds, 100.0, 0, std::numeric_limits<std::uint16_t>::max()));
}
double from_centi_u16(std::uint16_t q) {
  return static_cast<double>(q) / 100.0;
}

std::uint8_t to_unit_u8(double value) {
  return static_cast<std::uint8_t>(quantize_clamped(value, 255.0, 0, 255));
}
double from_unit_u8(std::uint8_t q) {
  return static_cast<double>(q) / 255.0;
}

std::uint16_t to_turn_u16(double radians) {
  return static_cast<std::uint16_t>(turn_steps(radians, 65536.0));
}
double from_turn_u16(std::uint16_t q) {
  return from_steps(q, 65536.0);
}

std::uint8_t to_turn_u8(double radians) {
  return static_cast<std::uint8_t>(turn_steps(radians, 256.0));
}
double from_turn_u8(std::uint8_t q) {
  return from_steps(q, 256.0);
}

}  // namespace tacit::codec_detail
