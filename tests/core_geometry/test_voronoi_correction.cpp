#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tacit/core/voronoi_correction.hpp"

using namespace tacit;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("voronoi_correction: exact values ahead / behind and to the side of one obstacle") {
  const double alpha = 0.7, d = 1.5;
  const std::vector<AsymmetricSite> o{{{1.0, -2.0}, {0.0, 3.0}, 0.8}};  // axis +y, not unit
  // Ahead on the axis: cos = 1 -> 2 e^(-alpha d).
  CHECK_THAT(voronoi_correction({1.0, -2.0 + d}, o, alpha),
             WithinRel(2.0 * std::exp(-alpha * d), 1e-12));
  // Behind: cos = -1 -> 0.
  CHECK_THAT(voronoi_correction({1.0, -2.0 - d}, o, alpha), WithinAbs(0.0, 1e-15));
  // To the side: cos = 0 -> e^(-alpha d).
  CHECK_THAT(voronoi_correction({1.0 + d, -2.0}, o, alpha), WithinRel(std::exp(-alpha * d), 1e-12));
  CHECK_THAT(voronoi_correction({1.0 - d, -2.0}, o, alpha), WithinRel(std::exp(-alpha * d), 1e-12));
  // 60 degrees off the axis: (1 + 1/2) e^(-alpha d).
  const Vec2 v =
      Vec2{1.0, -2.0} + Vec2::from_polar(d, 3.141592653589793 / 2 - 3.141592653589793 / 3);
  CHECK_THAT(voronoi_correction(v, o, alpha), WithinRel(1.5 * std::exp(-alpha * d), 1e-12));
}

TEST_CASE("voronoi_correction: sums over obstacles / conventions for zero dir and v == o") {
  const double alpha = 2.0;
  const std::vector<AsymmetricSite> o{{{0, 0}, {1, 0}, 1.0}, {{4, 0}, {0, 0}, 0.0}};
  // v = (2, 0): ahead of obstacle 0 (2 e^-4) and isotropic for obstacle 1 (e^-4).
  CHECK_THAT(voronoi_correction({2, 0}, o, alpha), WithinRel(3.0 * std::exp(-4.0), 1e-12));
  // v on obstacle 0: cos taken as 0, distance 0 -> 1; plus obstacle 1 at distance 4.
  CHECK_THAT(voronoi_correction({0, 0}, o, alpha), WithinRel(1.0 + std::exp(-8.0), 1e-12));
  // alpha = 0: no decay, just the angular weights (2 for ahead + 1 isotropic).
  CHECK_THAT(voronoi_correction({10, 0}, o, 0.0), WithinRel(3.0, 1e-12));
  CHECK(voronoi_correction({1, 1}, std::vector<AsymmetricSite>{}, alpha) == 0.0);
}

TEST_CASE("voronoi_correction: invalid input throws std::invalid_argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<AsymmetricSite> o{{{0, 0}, {1, 0}, 1.0}};
  CHECK_THROWS_AS(voronoi_correction({0, 0}, o, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(voronoi_correction({0, 0}, o, nan), std::invalid_argument);
  CHECK_THROWS_AS(voronoi_correction({nan, 0}, o, 1.0), std::invalid_argument);
  const std::vector<AsymmetricSite> bad{{{0, nan}, {1, 0}, 1.0}};
  CHECK_THROWS_AS(voronoi_correction({0, 0}, bad, 1.0), std::invalid_argument);
}
