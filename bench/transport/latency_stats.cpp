#include "latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tacit::bench {

double percentile_sorted(const std::vector<std::int64_t>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const auto n = static_cast<double>(sorted.size());
  auto rank = static_cast<std::size_t>(std::ceil(q * n));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return static_cast<double>(sorted[rank - 1]);
}

LatencySummary summarize(std::vector<std::int64_t> samples) {
  LatencySummary s;
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.count = samples.size();
  s.min_ns = static_cast<double>(samples.front());
  s.max_ns = static_cast<double>(samples.back());
  s.median_ns = percentile_sorted(samples, 0.5);
  s.p99_ns = percentile_sorted(samples, 0.99);
  const long double sum = std::accumulate(samples.begin(), samples.end(), 0.0L);
  s.mean_ns = static_cast<double>(sum / static_cast<long double>(samples.size()));
  return s;
}

}  // namespace tacit::bench
