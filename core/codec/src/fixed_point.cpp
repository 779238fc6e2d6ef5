#include "fixed_point.hpp"

#include <cmath>
#include <limits>

#include "tacit/core/vec2.hpp"

namespace tacit::codec_detail {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kTurnSteps = 256.0;

}  // namespace

std::int64_t quantize_clamped(double value, double scale, std::int64_t lo, std::int64_t hi) {
  const double scaled = value * scale;
  // Compare in double before converting: llround of a huge value is undefined.
  if (!(scaled < static_cast<double>(hi))) return hi;
  if (!(scaled > static_cast<double>(lo))) return lo;
  const std::int64_t q = std::llround(scaled);
  return q < lo ? lo : (q > hi ? hi : q);
}

std::int32_t to_signed(double value, double scale, unsigned bits) {
  const std::int64_t hi = (std::int64_t{1} << (bits - 1)) - 1;
  return static_cast<std::int32_t>(quantize_clamped(value, scale, -hi - 1, hi));
}

std::int32_t to_centi12(double metres) {
  return to_signed(metres, 100.0, 12);
}
double from_centi12(std::int32_t q) {
  return static_cast<double>(q) / 100.0;
}

std::int32_t to_speed8(double metres_per_second) {
  return to_signed(metres_per_second, 20.0, 8);
}
double from_speed8(std::int32_t q) {
  return static_cast<double>(q) / 20.0;
}

std::uint32_t to_centi_u32(double seconds) {
  return static_cast<std::uint32_t>(
      quantize_clamped(seconds, 100.0, 0, std::numeric_limits<std::uint32_t>::max()));
}
std::int64_t to_centi_wide(double seconds) {
  constexpr std::int64_t kWide = std::int64_t{1} << 40;
  return quantize_clamped(seconds, 100.0, -kWide, kWide);
}
double from_centi(std::int64_t q) {
  return static_cast<double>(q) / 100.0;
}

std::uint32_t to_tenths_u8(double seconds) {
  return static_cast<std::uint32_t>(quantize_clamped(seconds, 10.0, 0, 255));
}
double from_tenths_u8(std::uint32_t q) {
  return static_cast<double>(q) / 10.0;
}

std::uint32_t to_unit6(double value) {
  return static_cast<std::uint32_t>(quantize_clamped(value, 63.0, 0, 63));
}
double from_unit6(std::uint32_t q) {
  return static_cast<double>(q) / 63.0;
}

std::uint32_t to_loss4(double value) {
  return static_cast<std::uint32_t>(quantize_clamped(value, 15.0, 0, 15));
}
double from_loss4(std::uint32_t q) {
  return static_cast<double>(q) / 15.0;
}

std::uint32_t to_turn8(double radians) {
  // normalize_angle gives (−π, π]; the product is then in (−128, 128].
  const double scaled = normalize_angle(radians) * (kTurnSteps / kTwoPi);
  const auto n = static_cast<std::int64_t>(std::llround(scaled));
  const auto total = static_cast<std::int64_t>(kTurnSteps);
  return static_cast<std::uint32_t>(((n % total) + total) % total);
}
double from_turn8(std::uint32_t q) {
  const auto half = static_cast<std::int64_t>(kTurnSteps) / 2;
  const auto v = static_cast<std::int64_t>(q);
  const std::int64_t s = v <= half ? v : v - static_cast<std::int64_t>(kTurnSteps);
  return static_cast<double>(s) * (kTwoPi / kTurnSteps);
}

}  // namespace tacit::codec_detail
