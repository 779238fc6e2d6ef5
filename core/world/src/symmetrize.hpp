#pragma once
// Internal to core/world: makes a covariance exactly symmetric, P <- (P + P^T) / 2.
// Not `p = 0.5 * (p + p.transpose())`: Eigen evaluates that coefficient-wise into p itself, so
// the lower triangle is averaged with entries already overwritten (aliasing) and the result is
// not symmetric. Here each off-diagonal pair is averaged once and written to both places; the
// diagonal stays as it is (its average with itself is itself).
#include <Eigen/Core>

namespace tacit::detail {

template <int N>
void symmetrize(Eigen::Matrix<double, N, N>& p) {
  for (int c = 1; c < N; ++c) {
    for (int r = 0; r < c; ++r) {
      const double v = 0.5 * (p(r, c) + p(c, r));
      p(r, c) = v;
      p(c, r) = v;
    }
  }
}

}  // namespace tacit::detail
