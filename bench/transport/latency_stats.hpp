#pragma once
// Summary statistics of latency samples (nanoseconds) for the benchmarks.
#include <cstdint>
#include <vector>

namespace tacit::bench {

struct LatencySummary {
  std::size_t count = 0;
  double min_ns = 0, median_ns = 0, p99_ns = 0, max_ns = 0, mean_ns = 0;
};

/// Nearest-rank percentile (q in [0, 1]) of `sorted` (ascending): the value at rank
/// ceil(q·n), 1-based. Returns 0 for an empty vector; q is clamped to [0, 1].
double percentile_sorted(const std::vector<std::int64_t>& sorted, double q);

/// min, median (nearest rank 0.5), p99, max and mean of `samples` (any order). All zero when
/// `samples` is empty.
LatencySummary summarize(std::vector<std::int64_t> samples);

}  // namespace tacit::bench
