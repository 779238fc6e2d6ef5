#pragma once
// Internal: cheap trigonometry for the particle filter's inner loops (core/world only).
//  - fast_atan2: polynomial atan2, |error| <= 2e-6 rad over the whole plane (minimax degree-11
//    odd polynomial on [0, 1] plus octant reduction); fast_atan2(0, 0) = 0.
//  - rotate_by_small_angle: turns a unit direction (cos h, sin h) by t with a Taylor sin/cos pair
//    (|t| <= 0.25 rad: truncation < 1e-11) or std::sin/std::cos beyond, and renormalises it (one
//    Newton step), so a direction carried across thousands of frames stays a unit vector.
#include <cmath>

#include "tacit/core/vec2.hpp"

namespace tacit::detail {

inline double fast_atan2(double y, double x) {
  constexpr double kPi = 3.141592653589793;
  constexpr double kHalfPi = 1.5707963267948966;
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = ax > ay ? ax : ay;
  if (hi == 0.0) return 0.0;
  const double lo = ax > ay ? ay : ax;
  const double z = lo / hi;  // [0, 1]
  const double z2 = z * z;
  double r =
      z * (0.99997726 +
           z2 * (-0.33262347 +
                 z2 * (0.19354346 + z2 * (-0.11643287 + z2 * (0.05265332 + z2 * -0.01172120)))));
  if (ay > ax) r = kHalfPi - r;
  if (x < 0.0) r = kPi - r;
  return y < 0.0 ? -r : r;
}

/// (c, s) = (cos h, sin h) becomes (cos(h + t), sin(h + t)).
inline void rotate_by_small_angle(double& c, double& s, double t) {
  double ct, st;
  if (std::abs(t) <= 0.25) {
    // Multiplications by the reciprocals, not divisions: a division is on the critical path of
    // each Horner step, and this runs for every particle on every frame (the divisions were
    // most of SelfLocator::predict's time; docs/performance.md, "Round 4").
    constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0;
    constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
    const double t2 = t * t;
    st = t * (1.0 - t2 * k6 * (1.0 - t2 * k20 * (1.0 - t2 * k42)));
    ct = 1.0 - t2 * 0.5 * (1.0 - t2 * k12 * (1.0 - t2 * k30 * (1.0 - t2 * k56)));
  } else {
    st = std::sin(t);
    ct = std::cos(t);
  }
  const double nc = c * ct - s * st;
  const double ns = s * ct + c * st;
  const double k = 0.5 * (3.0 - (nc * nc + ns * ns));  // 1 / |v| to second order near |v| = 1
  c = nc * k;
  s = ns * k;
}

}  // namespace tacit::detail
