// core/common's small algorithms used on the cognition tick's hot path: they must give exactly
// what the standard functions they replace give.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "tacit/core/rng.hpp"
#include "tacit/core/small_stable_sort.hpp"
#include "tacit/core/vec2.hpp"

using namespace tacit;

TEST_CASE("small_stable_sort orders as std::stable_sort (ties keep their order) at every size") {
  Rng rng(17);
  for (std::size_t n : {0u, 1u, 2u, 3u, 7u, 20u, 32u, 33u, 100u}) {
    for (int trial = 0; trial < 50; ++trial) {
      // (key, original index): few distinct keys, so there are many ties.
      std::vector<std::pair<int, std::size_t>> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = {static_cast<int>(rng.uniform_int(5)), i};
      auto expect = v;
      const auto by_key = [](const auto& a, const auto& b) { return a.first < b.first; };
      std::stable_sort(expect.begin(), expect.end(), by_key);
      small_stable_sort(v.begin(), v.end(), by_key);
      INFO("n " << n << " trial " << trial);
      REQUIRE(v == expect);
    }
  }
}

TEST_CASE("small_stable_sort moves its elements (move-only types work)") {
  std::vector<std::unique_ptr<int>> v;
  for (int k : {3, 1, 2, 1}) v.push_back(std::make_unique<int>(k));
  small_stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return *a < *b; });
  std::vector<int> got;
  for (const auto& p : v) got.push_back(*p);
  CHECK(got == std::vector<int>{1, 1, 2, 3});
}

TEST_CASE("fmod_positive is std::fmod bit for bit, inside its fast range and beyond") {
  constexpr double kTwoPi = 6.283185307179586;
  Rng rng(3);
  std::vector<double> xs = {0.0,
                            -0.0,
                            kTwoPi,
                            -kTwoPi,
                            2.0 * kTwoPi,
                            1e-300,
                            -1e-300,
                            kTwoPi * 0.5,
                            -3.0,
                            12.566370614359172,
                            1e6,
                            -1e6,
                            std::nextafter(kTwoPi, 0.0)};
  for (int k = 0; k < 100000; ++k) xs.push_back(rng.uniform(-4.0 * kTwoPi, 4.0 * kTwoPi));
  for (double x : xs) {
    const double a = fmod_positive(x, kTwoPi), b = std::fmod(x, kTwoPi);
    INFO("x " << x);
    REQUIRE(std::signbit(a) == std::signbit(b));
    REQUIRE(a == b);
  }
  CHECK(std::isnan(fmod_positive(std::nan(""), kTwoPi)));
  CHECK(std::isnan(fmod_positive(INFINITY, kTwoPi)));
}

TEST_CASE("normalize_angle wraps into -pi exclusive to pi inclusive") {
  constexpr double kPi = 3.141592653589793;
  CHECK(normalize_angle(kPi) == Approx(kPi));
  CHECK(normalize_angle(-kPi) == Approx(kPi));
  CHECK(normalize_angle(3.0 * kPi / 2.0) == Approx(-kPi / 2.0));
  CHECK(normalize_angle(-7.0) == Approx(-7.0 + 2.0 * kPi));
  CHECK(normalize_angle(100.0) == Approx(std::remainder(100.0, 2.0 * kPi)));
}
