#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tacit/core/asymmetric_site.hpp"

using namespace tacit;
using Catch::Matchers::WithinAbs;

TEST_CASE("confocal_ellipse_distance: exact values on hand cases") {
  const Vec2 f1{1.0, 2.0}, f2{4.0, 2.0};  // |F1F2| = 3 along +x
  // On the segment F1F2 (ends included): 0.
  for (double t : {0.0, 0.25, 0.5, 1.0}) {
    CHECK_THAT(confocal_ellipse_distance(f1 + (f2 - f1) * t, f1, f2), WithinAbs(0.0, 1e-12));
  }
  // On the axis beyond F2 by x: 2x; behind F1 by x: 2x as well.
  for (double x : {0.1, 1.0, 7.5}) {
    CHECK_THAT(confocal_ellipse_distance(f2 + Vec2{x, 0}, f1, f2), WithinAbs(2.0 * x, 1e-12));
    CHECK_THAT(confocal_ellipse_distance(f1 - Vec2{x, 0}, f1, f2), WithinAbs(2.0 * x, 1e-12));
  }
  // Perpendicular at F1 by y: y + sqrt(y^2 + f^2) - f.
  for (double y : {0.2, 1.0, 4.0}) {
    const double f = 3.0;
    CHECK_THAT(confocal_ellipse_distance(f1 + Vec2{0, y}, f1, f2),
               WithinAbs(y + std::sqrt(y * y + f * f) - f, 1e-12));
    CHECK_THAT(confocal_ellipse_distance(f1 - Vec2{0, y}, f1, f2),
               WithinAbs(y + std::sqrt(y * y + f * f) - f, 1e-12));
  }
  // Equal foci: twice the Euclidean distance (the factor common to all point sites).
  CHECK_THAT(confocal_ellipse_distance({3, 6}, {0, 2}, {0, 2}), WithinAbs(10.0, 1e-12));
  // Symmetric in the foci; 2(a - f) form: P on the ellipse with semi-major axis a.
  CHECK(confocal_ellipse_distance({0, 0}, f1, f2) == confocal_ellipse_distance({0, 0}, f2, f1));
  const double a = 2.5, c = 1.5;  // half focal distance c, so |F1F2| = 3
  const double b = std::sqrt(a * a - c * c);
  const Vec2 centre = (f1 + f2) * 0.5;
  for (double th : {0.0, 0.7, 2.0, 3.0}) {
    const Vec2 p = centre + Vec2{a * std::cos(th), b * std::sin(th)};
    CHECK_THAT(confocal_ellipse_distance(p, f1, f2), WithinAbs(2.0 * (a - c), 1e-12));
  }
}

TEST_CASE("site_foci: second focus at distance f along dir - point sites") {
  const SiteFoci s = site_foci({{1, 1}, {0, 5}, 2.0});  // dir not unit
  CHECK(s.first == Vec2{1, 1});
  CHECK_THAT(s.second.x, WithinAbs(1.0, 1e-15));
  CHECK_THAT(s.second.y, WithinAbs(3.0, 1e-15));
  const SiteFoci p0 = site_foci({{1, 1}, {0, 5}, 0.0});
  CHECK(p0.second == p0.first);
  const SiteFoci p1 = site_foci({{1, 1}, {0, 0}, 3.0});
  CHECK(p1.second == p1.first);
  CHECK_THAT(site_distance({4, 5}, {{1, 1}, {0, 0}, 3.0}), WithinAbs(10.0, 1e-12));
  CHECK_THAT(site_distance({1, 6}, {{1, 1}, {0, 1}, 2.0}), WithinAbs(2.0 * 3.0, 1e-12));
}

TEST_CASE("site_foci: invalid sites throw std::invalid_argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(site_foci({{nan, 0}, {1, 0}, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(site_foci({{0, 0}, {inf, 0}, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(site_foci({{0, 0}, {1, 0}, -0.5}), std::invalid_argument);
  CHECK_THROWS_AS(site_foci({{0, 0}, {1, 0}, nan}), std::invalid_argument);
  CHECK_THROWS_AS(site_distance({0, 0}, {{0, 0}, {1, 0}, inf}), std::invalid_argument);
}
