#pragma once
// Internal: cheap trigonometry for the particle filter's inner loops (core/world only).
//  - fast_atan2: polynomial atan2, |error| <= 2e-6 rad over the whole plane (minimax degree-11
//    odd polynomial on [0, 1] plus octant reduction); fast_atan2(0, 0) = 0.
//  - rotate_by_small_turn: the same for |t| <= kSmallTurn only, without a branch (SIMD lanes).
//  - rotate_by_small_angle: turns a unit direction (cos h, sin h) by t with a Taylor sin/cos pair
//    (|t| <= 0.25 rad: truncation < 1e-11) or std::sin/std::cos beyond, and renormalises it (one
//    Newton step), so a direction carried across thousands of frames stays a unit vector.
#include <cmath>

#include "tacit/core/vec2.hpp"

namespace tacit::detail {

inline double fast_atan2(double y, double x) {
  // Branch-free (selects only), so that it runs in SIMD lanes; at (0, 0) the quotient is NaN
  // and the result the 0 selected at the end.
  constexpr double kPi = 3.141592653589793;
  constexpr double kHalfPi = 1.5707963267948966;
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = ax > ay ? ax : ay;
  const double lo = ax > ay ? ay : ax;
  const double z = lo / hi;  // [0, 1]
  const double z2 = z * z;
  double r =
      z * (0.99997726 +
           z2 * (-0.33262347 +
                 z2 * (0.19354346 + z2 * (-0.11643287 + z2 * (0.05265332 + z2 * -0.01172120)))));
  r = ay > ax ? kHalfPi - r : r;
  r = x < 0.0 ? kPi - r : r;
  r = y < 0.0 ? -r : r;
  return hi == 0.0 ? 0.0 : r;
}

/// Largest |t| for which rotate_by_small_turn is accurate (Taylor truncation < 1e-11).
inline constexpr double kSmallTurn = 0.25;

/// rotate_by_small_angle for |t| <= kSmallTurn, branch-free (so it runs in SIMD lanes): the
/// same operations as rotate_by_small_angle's Taylor branch, so the same values bit for bit.
inline void rotate_by_small_turn(double& c, double& s, double t) {
  // Multiplications by the reciprocals, not divisions: a division is on the critical path of
  // each Horner step, and this runs for every particle on every frame (with divisions this
  // polynomial is most of SelfLocator::predict's time; docs/performance.md, "Simulator").
  constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0;
  constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
  const double t2 = t * t;
  const double st = t * (1.0 - t2 * k6 * (1.0 - t2 * k20 * (1.0 - t2 * k42)));
  const double ct = 1.0 - t2 * 0.5 * (1.0 - t2 * k12 * (1.0 - t2 * k30 * (1.0 - t2 * k56)));
  const double nc = c * ct - s * st;
  const double ns = s * ct + c * st;
  const double k = 0.5 * (3.0 - (nc * nc + ns * ns));  // 1 / |v| to second order near |v| = 1
  c = nc * k;
  s = ns * k;
}

/// (c, s) = (cos h, sin h) becomes (cos(h + t), sin(h + t)).
inline void rotate_by_small_angle(double& c, double& s, double t) {
  if (std::abs(t) <= kSmallTurn) {
    rotate_by_small_turn(c, s, t);
    return;
  }
  const double st = std::sin(t);
  const double ct = std::cos(t);
  const double nc = c * ct - s * st;
  const double ns = s * ct + c * st;
  const double k = 0.5 * (3.0 - (nc * nc + ns * ns));
  c = nc * k;
  s = ns * k;
}

}  // namespace tacit::detail
