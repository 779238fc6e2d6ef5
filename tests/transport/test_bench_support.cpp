// The benchmark's latency statistics.
#include <catch2/catch.hpp>

#include "latency_stats.hpp"

using tacit::bench::percentile_sorted;
using tacit::bench::summarize;

TEST_CASE("percentiles are nearest-rank / exact on small samples") {
  const std::vector<std::int64_t> v{10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  CHECK(percentile_sorted(v, 0.5) == 50);
  CHECK(percentile_sorted(v, 0.99) == 100);
  CHECK(percentile_sorted(v, 0.0) == 10);
  CHECK(percentile_sorted(v, 1.0) == 100);
  CHECK(percentile_sorted(v, 0.91) == 100);
  CHECK(percentile_sorted(v, 0.9) == 90);
  CHECK(percentile_sorted(v, -3.0) == 10);
  CHECK(percentile_sorted({}, 0.5) == 0);

  std::vector<std::int64_t> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);  // unsorted on purpose
  const auto s = summarize(hundred);
  CHECK(s.count == 100);
  CHECK(s.min_ns == 1);
  CHECK(s.median_ns == 50);
  CHECK(s.p99_ns == 99);
  CHECK(s.max_ns == 100);
  CHECK(s.mean_ns == Approx(50.5));
  CHECK(summarize({}).count == 0);
}
