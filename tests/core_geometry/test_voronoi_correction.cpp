#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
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

namespace {

/// The paper's formula written out directly (the reference both forms must reproduce).
double reference_w(Vec2 v, const std::vector<AsymmetricSite>& obstacles, double alpha) {
  double w = 0.0;
  for (const AsymmetricSite& o : obstacles) {
    const Vec2 r = v - o.at;
    const double dist = std::sqrt(r.squared_norm());
    const double axis = std::sqrt(o.dir.squared_norm());
    const double c = (dist > 0.0 && axis > 0.0) ? o.dir.dot(r) / (axis * dist) : 0.0;
    w += (1.0 + c) * std::exp(-alpha * dist);
  }
  return w;
}

/// Deterministic pseudo-random doubles in [lo, hi) (a fixed LCG, no library distribution).
struct Lcg {
  std::uint64_t s = 12345;
  double next(double lo, double hi) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

}  // namespace

TEST_CASE("voronoi_correction: prepared sites give the same values as the reference formula") {
  Lcg rng;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<AsymmetricSite> o;
    const int n = trial % 12;
    for (int j = 0; j < n; ++j) {
      AsymmetricSite s;
      s.at = {rng.next(-5.0, 5.0), rng.next(-3.5, 3.5)};
      // Every fourth site without an area of interest (zero dir: the isotropic convention).
      if (j % 4 != 3) s.dir = {rng.next(-2.0, 2.0), rng.next(-2.0, 2.0)};
      s.f = 1.0;
      o.push_back(s);
    }
    VoronoiSites prepared;
    prepare_voronoi_sites(o, prepared);
    REQUIRE(prepared.size() == o.size());
    const double alpha = trial % 5 == 0 ? 0.0 : rng.next(0.1, 3.0);
    for (int k = 0; k < 20; ++k) {
      // Some points exactly on a site (v == o_j: cos taken as 0).
      const Vec2 v = (n > 0 && k == 0) ? o[0].at : Vec2{rng.next(-6.0, 6.0), rng.next(-4.0, 4.0)};
      const double ref = reference_w(v, o, alpha);
      CHECK(voronoi_correction(v, o, alpha) == ref);
      CHECK(voronoi_correction(v, prepared, alpha) == ref);
    }
  }
}

TEST_CASE("prepare_voronoi_sites: non-finite sites throw std::invalid_argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VoronoiSites s;
  const std::vector<AsymmetricSite> bad_at{{{0, 0}, {1, 0}, 1.0}, {{nan, 0}, {1, 0}, 1.0}};
  CHECK_THROWS_AS(prepare_voronoi_sites(bad_at, s), std::invalid_argument);
  const std::vector<AsymmetricSite> bad_dir{{{0, 0}, {1, nan}, 1.0}};
  CHECK_THROWS_AS(prepare_voronoi_sites(bad_dir, s), std::invalid_argument);
  prepare_voronoi_sites(std::vector<AsymmetricSite>{}, s);
  CHECK(s.empty());
  CHECK(voronoi_correction({1, 1}, s, 1.0) == 0.0);
}
