#pragma once
// Internal to core/geometry: a site of the ELVD builder (the two foci F_i, F_{i+1} of an
// asymmetric obstacle, deduplicated) and its distance d(P, s) = |PF_i| + |PF_{i+1}| - |F_i F_{i+1}|
// with gradient and curvature bound; the small vector helpers the builder's parts share.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>

#include "tacit/core/vec2.hpp"

namespace tacit::elvd_detail {

using Pair = std::array<std::size_t, 2>;
using Triple = std::array<std::size_t, 3>;

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

inline double len(Vec2 v) {
  return std::sqrt(v.x * v.x + v.y * v.y);
}
inline Vec2 unit_or_zero(Vec2 v) {
  const double n = len(v);
  return n > 0.0 ? Vec2{v.x / n, v.y / n} : Vec2{};
}
inline Vec2 perp(Vec2 v) {
  return {-v.y, v.x};
}
inline Pair ordered(std::size_t a, std::size_t b) {
  return a < b ? Pair{a, b} : Pair{b, a};
}
/// Key of an (unordered) pair of internal site ids.
inline std::uint64_t pair_key(Pair p) {
  return (static_cast<std::uint64_t>(std::min(p[0], p[1])) << 32) | std::max(p[0], p[1]);
}

/// A deduplicated site: foci a = F_i, b = F_{i+1}.
struct Site {
  Vec2 a, b;
  Vec2 mid;          // (a + b) / 2
  double sep = 0.0;  // |ab|
  bool point = true;
  std::size_t input = 0;  // input index
};

inline double site_dist(const Site& s, Vec2 p) {
  if (s.point) return 2.0 * len(p - s.a);
  return len(p - s.a) + len(p - s.b) - s.sep;
}
inline Vec2 site_grad(const Site& s, Vec2 p) {
  if (s.point) return unit_or_zero(p - s.a) * 2.0;
  return unit_or_zero(p - s.a) + unit_or_zero(p - s.b);
}
/// Distance, its gradient and a bound of its second directional derivative (the Hessian of |P - F|
/// has norm 1 / |P - F|) at once.
inline double site_dist_grad_curv(const Site& s, Vec2 p, Vec2& grad, double& curv) {
  const Vec2 u = p - s.a;
  const double lu = len(u);
  const Vec2 gu = lu > 0.0 ? u / lu : Vec2{};
  if (s.point) {
    grad = gu * 2.0;
    curv = lu > 0.0 ? 2.0 / lu : std::numeric_limits<double>::infinity();
    return 2.0 * lu;
  }
  const Vec2 v = p - s.b;
  const double lv = len(v);
  grad = gu + (lv > 0.0 ? v / lv : Vec2{});
  curv = (lu > 0.0 && lv > 0.0) ? 1.0 / lu + 1.0 / lv : std::numeric_limits<double>::infinity();
  return lu + lv - s.sep;
}
/// Distance and its gradient at once (shares the square roots; one division per focus).
inline double site_dist_grad(const Site& s, Vec2 p, Vec2& grad) {
  const Vec2 u = p - s.a;
  const double lu = len(u);
  const Vec2 gu = lu > 0.0 ? u * (1.0 / lu) : Vec2{};
  if (s.point) {
    grad = gu * 2.0;
    return 2.0 * lu;
  }
  const Vec2 v = p - s.b;
  const double lv = len(v);
  grad = gu + (lv > 0.0 ? v * (1.0 / lv) : Vec2{});
  return lu + lv - s.sep;
}

/// The points where both distances vanish, i.e. where the two site segments cross, touch or
/// overlap: the singular points of their bisector (two branches cross there). Returned as a
/// segment (both ends equal for a single point), or nullopt. Point sites have none (a point site
/// on another segment is an isolated point of the bisector, never on a traced arc).
inline std::optional<std::pair<Vec2, Vec2>> common_zero_set(const Site& A, const Site& B) {
  if (A.point || B.point) return std::nullopt;
  const Vec2 p = A.a, r = A.b - A.a, q = B.a, sv = B.b - B.a;
  const double rxs = r.cross(sv);
  const double rl = len(r), sl = len(sv);
  constexpr double kEps = 1e-9;
  if (std::abs(rxs) > 1e-12 * rl * sl) {
    const double t = (q - p).cross(sv) / rxs;
    const double u = (q - p).cross(r) / rxs;
    if (t < -kEps / rl || t > 1 + kEps / rl || u < -kEps / sl || u > 1 + kEps / sl) {
      return std::nullopt;
    }
    const Vec2 x = p + r * std::clamp(t, 0.0, 1.0);
    return std::make_pair(x, x);
  }
  if (std::abs((q - p).cross(r)) > kEps * rl) return std::nullopt;  // parallel, not collinear
  const double t0 = (q - p).dot(r) / (rl * rl), t1 = (q + sv - p).dot(r) / (rl * rl);
  const double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(1.0, std::max(t0, t1));
  if (lo > hi) return std::nullopt;
  return std::make_pair(p + r * lo, p + r * hi);
}

inline Vec2 closest_on_segment(Vec2 p, Vec2 s0, Vec2 s1) {
  const Vec2 d = s1 - s0;
  const double l2 = d.squared_norm();
  if (l2 == 0.0) return s0;
  return s0 + d * std::clamp((p - s0).dot(d) / l2, 0.0, 1.0);
}

}  // namespace tacit::elvd_detail
