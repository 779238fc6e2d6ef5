#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "tacit/core/fast_normal.hpp"

using namespace tacit;

namespace {

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

}  // namespace

TEST_CASE("fast_normal: moments and tails of 1e6 draws match N(0 1)") {
  Rng rng(2026);
  constexpr int kN = 1000000;
  double sum = 0.0, sum2 = 0.0, sum3 = 0.0, sum4 = 0.0;
  int beyond_2 = 0, beyond_tail = 0;
  for (int i = 0; i < kN; ++i) {
    const double z = fast_normal(rng);
    REQUIRE(std::isfinite(z));
    sum += z;
    sum2 += z * z;
    sum3 += z * z * z;
    sum4 += z * z * z * z;
    beyond_2 += std::abs(z) > 2.0 ? 1 : 0;
    beyond_tail += std::abs(z) > 3.442619855899 ? 1 : 0;
  }
  const double n = kN;
  // Standard errors at n = 1e6: mean 1e-3, variance 1.4e-3, skewness 2.4e-3, kurtosis 4.9e-3;
  // the bounds are about 5 standard errors.
  CHECK(std::abs(sum / n) < 0.005);
  CHECK(std::abs(sum2 / n - 1.0) < 0.007);
  CHECK(std::abs(sum3 / n) < 0.012);
  CHECK(std::abs(sum4 / n - 3.0) < 0.05);
  // P(|z| > 2) = 0.0455 (sd of the count 208), P(|z| > R) = 5.76e-4 (the ziggurat's tail path).
  CHECK(std::abs(beyond_2 - 45500) < 1100);
  CHECK(std::abs(beyond_tail - 576) < 125);
}

TEST_CASE("fast_normal: 40-bin histogram passes a chi-square test") {
  Rng rng(7);
  constexpr int kN = 400000;
  constexpr int kBins = 40;  // equal-width bins on [-4, 4] plus the two outer tails
  std::array<int, kBins + 2> count{};
  for (int i = 0; i < kN; ++i) {
    const double z = fast_normal(rng);
    int b = z < -4.0 ? 0 : z >= 4.0 ? kBins + 1 : 1 + static_cast<int>((z + 4.0) / 8.0 * kBins);
    if (b > kBins) b = kBins;
    ++count[static_cast<std::size_t>(b)];
  }
  double chi2 = 0.0;
  int used = 0;
  for (int b = 0; b < kBins + 2; ++b) {
    double lo = b == 0 ? -INFINITY : -4.0 + 8.0 * (b - 1) / kBins;
    double hi = b == kBins + 1 ? INFINITY : -4.0 + 8.0 * b / kBins;
    const double expected = kN * (normal_cdf(hi) - normal_cdf(lo));
    if (expected < 5.0) continue;
    const double d = count[static_cast<std::size_t>(b)] - expected;
    chi2 += d * d / expected;
    ++used;
  }
  // chi-square with ~39 degrees of freedom: the 99.9 % quantile is about 72.
  CHECK(used >= 38);
  CHECK(chi2 < 72.0);
}

TEST_CASE("fast_normal: deterministic per seed / mean and stddev form") {
  Rng a(99), b(99);
  std::vector<double> xa, xb;
  for (int i = 0; i < 1000; ++i) {
    xa.push_back(fast_normal(a, 2.0, 0.5));
    xb.push_back(fast_normal(b, 2.0, 0.5));
  }
  CHECK(xa == xb);
  Rng c(99), c2(99);
  CHECK(fast_normal(c, 2.0, 0.5) == 2.0 + 0.5 * fast_normal(c2));
  Rng d(5);
  CHECK(fast_normal(d, 1.5, 0.0) == 1.5);
}

TEST_CASE("fast_normal: the literal layer table is Doornik's recurrence") {
  constexpr double kR = 3.442619855899, kV = 9.91256303526217e-3;
  double f = std::exp(-0.5 * kR * kR);
  std::array<double, 129> x{};
  x[0] = kV / f;
  x[1] = kR;
  for (std::size_t i = 2; i < 128; ++i) {
    x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
    f = std::exp(-0.5 * x[i] * x[i]);
  }
  for (std::size_t i = 0; i < 129; ++i) CHECK(detail::kZigguratX[i] == Approx(x[i]).epsilon(1e-14));
  CHECK(detail::kZigguratX[128] == 0.0);
  for (std::size_t i = 0; i < 128; ++i)
    CHECK(detail::kZigguratRatio[i] == Approx(x[i + 1] / x[i]).epsilon(1e-14));
}

TEST_CASE("fast_normal_local: the same values and generator state as fast_normal") {
  // 1e5 draws include ~1200 slow-path (wedge / tail) samples, which go through the home object.
  Rng a(77), home(77);
  Rng local = home;
  int slow_paths_seen = 0;
  for (int k = 0; k < 100000; ++k) {
    const Rng before = local;
    const double x = fast_normal(a);
    const double y = fast_normal_local(local, home);
    REQUIRE(x == y);
    Rng one_draw = before;
    one_draw();
    if (!(one_draw == local)) ++slow_paths_seen;  // more than one 64-bit draw consumed
  }
  CHECK(slow_paths_seen > 100);
  home = local;
  CHECK(home == a);
}
