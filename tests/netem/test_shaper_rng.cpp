#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "tacit/core/rng.hpp"
#include "tacit/core/splitmix64.hpp"
#include "tacit/netem/delay_model.hpp"
#include "tacit/netem/stream_seed.hpp"

using namespace tacit;

TEST_CASE("splitmix64 and xoshiro256** match the reference outputs") {
  std::uint64_t state = 0;
  CHECK(splitmix64_next(state) == 0xE220A8397B1DCDAFULL);
  CHECK(splitmix64_next(state) == 0x6E789E6AA1B965F4ULL);
  // xoshiro256** from state {1, 2, 3, 4} (reference implementation by Blackman & Vigna).
  Rng x = Rng::from_state({1, 2, 3, 4});
  CHECK(x() == 11520ULL);
  CHECK(x() == 0ULL);
  CHECK(x() == 1509978240ULL);
  CHECK(x() == 1215971899390074240ULL);
  // Seeding from 0 takes the first four splitmix64 outputs as the state.
  std::uint64_t sm = 0;
  const std::uint64_t w0 = splitmix64_next(sm), w1 = splitmix64_next(sm);
  const std::uint64_t w2 = splitmix64_next(sm), w3 = splitmix64_next(sm);
  Rng seeded(0), explicit_state = Rng::from_state({w0, w1, w2, w3});
  CHECK(seeded == explicit_state);
}

TEST_CASE("a seed reproduces its stream and streams differ") {
  Rng a(123), b(123), c(124);
  bool any_diff = false;
  for (int i = 0; i < 100; ++i) {
    const auto va = a();
    CHECK(va == b());
    any_diff = any_diff || va != c();
  }
  CHECK(any_diff);
  std::set<std::uint64_t> seeds;
  for (std::uint64_t id = 0; id < 1000; ++id) seeds.insert(derive_stream_seed(7, id));
  for (std::uint64_t s = 0; s < 1000; ++s) seeds.insert(derive_stream_seed(s, 1));
  CHECK(seeds.size() == 1999);  // (7, 1) appears in both loops
  CHECK(derive_stream_seed(7, 1) == derive_stream_seed(7, 1));
}

TEST_CASE("uniform / bernoulli and uniform_int have the right moments and ranges") {
  Rng rng(99);
  const int n = 200'000;
  double sum = 0, sum2 = 0;
  int hits = 0;
  std::vector<int> buckets(7, 0);
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum2 += u * u;
    hits += rng.bernoulli(0.3) ? 1 : 0;
    const auto k = rng.uniform_int(7);
    REQUIRE(k < 7);
    ++buckets[k];
  }
  const double mean = sum / n;
  CHECK(mean == Approx(0.5).margin(0.005));
  CHECK(sum2 / n - mean * mean == Approx(1.0 / 12).margin(0.002));
  CHECK(static_cast<double>(hits) / n == Approx(0.3).margin(0.005));
  for (int b : buckets) CHECK(static_cast<double>(b) / n == Approx(1.0 / 7).margin(0.004));
  CHECK_THROWS_AS(rng.uniform_int(0), std::invalid_argument);
  CHECK(rng.uniform_int(1) == 0);
  CHECK_FALSE(rng.bernoulli(0.0));
  CHECK(rng.bernoulli(1.0));
}

TEST_CASE("normal and pareto transforms have the analytic mean and standard deviation") {
  Rng rng(2024);
  const int n = 200'000;
  double s = 0, s2 = 0, p = 0;
  double pmin = 1e9;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    s += z;
    s2 += z * z;
    const double x = pareto_unit(rng, 5.0);
    p += x;
    pmin = std::min(pmin, x);
  }
  CHECK(s / n == Approx(0.0).margin(0.01));
  CHECK(std::sqrt(s2 / n - (s / n) * (s / n)) == Approx(1.0).epsilon(0.01));
  CHECK(p / n == Approx(5.0 / 4.0).epsilon(0.01));  // mean α/(α−1)
  CHECK(pmin >= 1.0);
}

TEST_CASE("standard jitter draws have mean 0 and the documented spread") {
  const int n = 200'000;
  auto moments = [&](DelayDistribution d, double shape, std::uint64_t seed) {
    Rng rng(seed);
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double v = draw_standard_jitter(d, shape, rng);
      s += v;
      s2 += v * v;
    }
    const double mean = s / n;
    return std::pair{mean, std::sqrt(s2 / n - mean * mean)};
  };
  auto [um, us] = moments(DelayDistribution::uniform, 3.0, 1);
  CHECK(um == Approx(0.0).margin(0.01));
  CHECK(us == Approx(1.0 / std::sqrt(3.0)).epsilon(0.01));
  auto [nm, ns] = moments(DelayDistribution::normal, 3.0, 2);
  CHECK(nm == Approx(0.0).margin(0.01));
  CHECK(ns == Approx(1.0).epsilon(0.01));
  auto [pm, ps] = moments(DelayDistribution::pareto, 6.0, 3);
  CHECK(pm == Approx(0.0).margin(0.02));
  CHECK(ps == Approx(1.0).epsilon(0.05));
}
