#pragma once
// Internal: angle wrapping that leaves angles already in (-pi, pi] bit-identical (normalize_angle
// goes through fmod and may change the last bit of an in-range angle).
#include "tacit/core/vec2.hpp"

namespace tacit::detail {

inline double wrap_angle(double a) {
  constexpr double kPi = 3.141592653589793;
  return (a > -kPi && a <= kPi) ? a : normalize_angle(a);
}

}  // namespace tacit::detail
