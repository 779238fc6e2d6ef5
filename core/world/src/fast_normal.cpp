#include "tacit/core/fast_normal.hpp"

#include <cmath>

namespace tacit::detail {
namespace {

constexpr double kR = 3.442619855899;  // start of the tail (= kZigguratX[1])

double tail(Rng& rng, bool negative) {
  double x, y;
  do {
    x = std::log(1.0 - rng.uniform()) / kR;  // log of (0, 1]: finite, <= 0
    y = std::log(1.0 - rng.uniform());
  } while (-2.0 * y < x * x);
  return negative ? x - kR : kR - x;
}

}  // namespace

double fast_normal_slow(Rng& rng, std::uint64_t bits) {
  for (;;) {
    const auto i = static_cast<std::size_t>(bits & 0x7F);
    const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;  // [-1, 1)
    if (std::abs(u) < kZigguratRatio[i]) return u * kZigguratX[i];
    if (i == 0) return tail(rng, u < 0.0);
    const double x = u * kZigguratX[i];
    const double f0 = std::exp(-0.5 * (kZigguratX[i] * kZigguratX[i] - x * x));
    const double f1 = std::exp(-0.5 * (kZigguratX[i + 1] * kZigguratX[i + 1] - x * x));
    if (f1 + rng.uniform() * (f0 - f1) < 1.0) return x;
    bits = rng();
  }
}

}  // namespace tacit::detail
