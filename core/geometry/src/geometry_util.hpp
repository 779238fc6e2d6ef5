#pragma once
// Internal helpers of core/geometry (not installed, not part of the public API).
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "tacit/core/field.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit::geometry_detail {

/// Throws std::invalid_argument unless bounds are finite with xmin < xmax and ymin < ymax.
inline void require_valid_bounds(const Bounds& b, const char* what) {
  const bool finite = std::isfinite(b.xmin) && std::isfinite(b.xmax) && std::isfinite(b.ymin) &&
                      std::isfinite(b.ymax);
  if (!finite || !(b.xmin < b.xmax) || !(b.ymin < b.ymax)) {
    throw std::invalid_argument(std::string(what) +
                                ": bounds must be finite with xmin < xmax and ymin < ymax");
  }
}

/// Liang-Barsky: the parameter interval [t0, t1] within [tlo, thi] (either may be infinite) for
/// which origin + t * dir lies in the closed rectangle, or nullopt if there is none. dir must be
/// non-zero when tlo or thi is infinite.
inline std::optional<std::pair<double, double>> clip_to_bounds(Vec2 origin, Vec2 dir, double tlo,
                                                               double thi, const Bounds& b) {
  double t0 = tlo, t1 = thi;
  const double p[4] = {-dir.x, dir.x, -dir.y, dir.y};
  const double q[4] = {origin.x - b.xmin, b.xmax - origin.x, origin.y - b.ymin, b.ymax - origin.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return std::nullopt;  // parallel and outside
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      if (r > t0) t0 = r;
    } else {
      if (r < t1) t1 = r;
    }
  }
  if (t0 > t1) return std::nullopt;
  return std::make_pair(t0, t1);
}

/// Lexicographic (x, then y) order of points.
inline bool less_xy(Vec2 a, Vec2 b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

}  // namespace tacit::geometry_detail
