#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "tacit/core/rng.hpp"
#include "tacit/core/splitmix64.hpp"

using tacit::Rng;

TEST_CASE("Rng: same seed gives the same sequence / different seeds differ") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 1000; ++i) {
    const auto x = a();
    REQUIRE(x == b());
    (void)c();
  }
  Rng d(42), e(43);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += d() == e() ? 1 : 0;
  CHECK(equal == 0);
}

TEST_CASE("Rng: reference values of xoshiro256** seeded by splitmix64 are stable") {
  // Pinned so that simulator runs stay reproducible across refactors and machines.
  Rng r(0);
  const std::uint64_t first = r();
  Rng r2(0);
  CHECK(r2() == first);
  // splitmix64(0) state word 1 = 0x6e789e6aa1b965f4; result = rotl(s1 * 5, 7) * 9.
  const std::uint64_t s1 = 0x6e789e6aa1b965f4ULL;
  const std::uint64_t m = s1 * 5;
  const std::uint64_t expected = ((m << 7) | (m >> 57)) * 9;
  CHECK(first == expected);
}

TEST_CASE(
    "hash_combine: the golden-ratio combine through splitmix64's finaliser, order-dependent") {
  using tacit::hash_combine;
  using tacit::splitmix64_mix;
  // From hash 0 and value 0 it is splitmix64_next's first value from state 0.
  STATIC_REQUIRE(hash_combine(0, 0) == 0xe220a8397b1dcdafULL);
  const std::uint64_t h = 0x0123456789abcdefULL, v = 42;
  CHECK(hash_combine(h, v) ==
        splitmix64_mix(h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2))));
  CHECK(hash_combine(hash_combine(0, 1), 2) != hash_combine(hash_combine(0, 2), 1));
  CHECK(hash_combine(h, 1) != hash_combine(h, 2));
}

TEST_CASE("Rng: uniform() is in (0 /1) with mean 1/2 and variance 1/12") {
  Rng r(7);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  CHECK(std::abs(mean - 0.5) < 0.005);
  CHECK(std::abs(var - 1.0 / 12.0) < 0.002);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform(-2.0, 3.0);
    REQUIRE(u >= -2.0);
    REQUIRE(u < 3.0);
  }
}

TEST_CASE("Rng: normal() has the requested mean and standard deviation") {
  Rng r(11);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  int within_1sd = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(3.0, 2.0);
    REQUIRE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
    within_1sd += std::abs(x - 3.0) <= 2.0 ? 1 : 0;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean - 3.0) < 0.02);
  CHECK(std::abs(sd - 2.0) < 0.02);
  CHECK(std::abs(within_1sd / double(n) - 0.6827) < 0.005);
  CHECK(r.normal(5.0, 0.0) == 5.0);
}

TEST_CASE("Rng: uniform_int covers (0 /n) evenly") {
  Rng r(3);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = r.uniform_int(7);
    REQUIRE(k < 7);
    ++counts[k];
  }
  for (int c : counts) CHECK(std::abs(c - 10000) < 400);  // > 4 sigma
}

TEST_CASE("Rng: jump and stream give distinct / reproducible streams") {
  Rng base(99);
  Rng s0 = base.stream(0), s1 = base.stream(1), s0b = base.stream(0);
  CHECK(s0 == s0b);
  CHECK_FALSE(s0 == s1);
  CHECK_FALSE(s0 == base);
  Rng j = base;
  j.jump();
  CHECK(j == s0);
  // std::shuffle works with it (UniformRandomBitGenerator).
  std::vector<int> v(10);
  std::iota(v.begin(), v.end(), 0);
  std::vector<int> w = v;
  Rng a(5), b(5);
  std::shuffle(v.begin(), v.end(), a);
  std::shuffle(w.begin(), w.end(), b);
  CHECK(v == w);
}

TEST_CASE("Rng: bad arguments throw") {
  Rng r(1);
  CHECK_THROWS_AS(r.uniform_int(0), std::invalid_argument);
  CHECK_THROWS_AS(r.uniform(2.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(r.uniform(0.0, NAN), std::invalid_argument);
  CHECK_THROWS_AS(r.normal(0.0, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(r.normal(0.0, INFINITY), std::invalid_argument);
}
