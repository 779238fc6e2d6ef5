#pragma once
// Plain 2-D vector used by every core module. Metres in field coordinates unless stated.
#include <cmath>

namespace tacit {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2() = default;
  constexpr Vec2(double x_, double y_) : x(x_), y(y_) {}

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const = default;

  /// sqrt(x² + y²), not std::hypot: hypot guards against overflow of x² beyond 1e154, which no
  /// field-scale vector reaches (and a huge one becomes +inf, which every range check refuses),
  /// and it costs 5–6 % of a simulated match (docs/performance.md, "Simulator").
  double norm() const { return std::sqrt(x * x + y * y); }
  constexpr double squared_norm() const { return x * x + y * y; }
  constexpr double dot(Vec2 o) const { return x * o.x + y * o.y; }
  constexpr double cross(Vec2 o) const { return x * o.y - y * o.x; }
  /// Unit vector; the zero vector stays zero.
  Vec2 normalized() const {
    const double n = norm();
    return n > 0.0 ? Vec2{x / n, y / n} : Vec2{};
  }
  /// Angle of the vector in radians, (-pi, pi].
  double angle() const { return std::atan2(y, x); }
  /// Rotated counter-clockwise by `radians`.
  Vec2 rotated(double radians) const {
    const double c = std::cos(radians), s = std::sin(radians);
    return {c * x - s * y, s * x + c * y};
  }
  static Vec2 from_polar(double length, double radians) {
    return {length * std::cos(radians), length * std::sin(radians)};
  }
};

constexpr Vec2 operator*(double s, Vec2 v) {
  return v * s;
}
inline double distance(Vec2 a, Vec2 b) {
  return (a - b).norm();
}
inline bool is_finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

/// std::fmod(x, y) for y > 0, without the call where x is within (-y, 2y): there the remainder
/// is x itself or x - y, which is exact (Sterbenz), so the value is fmod's bit for bit.
inline double fmod_positive(double x, double y) {
  if (x >= 0.0 && x < y) return x;  // also -0.0, as fmod
  if (x >= y && x < 2.0 * y) return x - y;
  if (x < 0.0 && x > -y) return x;
  return std::fmod(x, y);
}

/// Wraps an angle to (-pi, pi].
inline double normalize_angle(double a) {
  constexpr double kTwoPi = 6.283185307179586;
  a = fmod_positive(a + 3.141592653589793, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - 3.141592653589793;
}

}  // namespace tacit
