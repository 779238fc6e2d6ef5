// ELVD: Newton on d_a = d_b = d_c, the equidistant point of three sites (docs/geometry.md "ELVD",
// step 2).
#include "elvd_triple_solver.hpp"

#include <algorithm>
#include <cmath>

#include "elvd_tolerances.hpp"

namespace tacit::elvd_detail {

namespace {
// Newton's limits. A solve that converges does so within 16 iterations on the 40 bench scenes
// and its backtracking rarely halves the step more than twice; the solves that fail (no
// equidistant point near the seed: the three bisectors nearly meet, the iterates creep along a
// valley of the residual) would otherwise run on: with 60 iterations and halvings down to 1e-4
// they took 60 % of all residual evaluations at 100 sites. The certified nodes of the bench
// scenes and of test_elvd_certified are the same with these limits as with the looser ones
// (docs/geometry.md, "ELVD" step 2). The halvings' limit is kNewtonHalvings (elvd_tolerances.hpp).
constexpr int kNewtonIterations = 24;
// Below this residual norm, solve() checks whether the next step's remainder bound makes
// the evaluation after it unnecessary.
constexpr double kEarlyNorm = 1e-5;
}  // namespace

std::optional<Vec2> TripleSolver::solve(const Triple& t, Vec2 seed, double radius) {
  constexpr double min_step = 1.0 / static_cast<double>(1 << kNewtonHalvings);  // smallest step
  const Site& A = s_[t[0]];
  const Site& B = s_[t[1]];
  const Site& C = s_[t[2]];
  Vec2 p = seed, ga, gb, gc;
  double da = 0.0;  // d_a at the last residual point
  auto residual = [&](Vec2 q, double& r1, double& r2) {
    s_.count(3);
    da = site_dist_grad(A, q, ga);
    r1 = da - site_dist_grad(B, q, gb);
    r2 = da - site_dist_grad(C, q, gc);
  };
  double r1, r2;
  residual(p, r1, r2);
  double p_da = da;  // d_a at p
  for (int it = 0; it < kNewtonIterations; ++it) {
    const double norm = std::max(std::abs(r1), std::abs(r2));
    if (norm < kSolveTol) {
      if (len(p - seed) > radius) return std::nullopt;
      return p;
    }
    const Vec2 j1 = ga - gb;
    const Vec2 j2 = ga - gc;
    const double det = j1.x * j2.y - j1.y * j2.x;
    if (!(std::abs(det) > 1e-14)) return std::nullopt;
    Vec2 step{-(j2.y * r1 - j1.y * r2) / det, -(-j2.x * r1 + j1.x * r2) / det};
    const double sl = len(step);
    if (sl > 2.0) step = step * (2.0 / sl);
    double lambda = 1.0;
    double q1, q2;
    Vec2 q = p + step;
    if (norm < kEarlyNorm) {
      // Converged one evaluation early. The full step's residual is Newton's Taylor remainder:
      // at most |step|^2 / 2 x a bound of the Hessians of d_a - d_b and d_a - d_c on the step.
      // A site's Hessian has norm 1 / |P - F| + 1 / |P - F'| <= 4 / d (both foci are at least
      // d / 2 away: |P - F| >= (|P - F| + |P - F'| - |F F'|) / 2), and that at most doubles
      // while |step| <= dmin / 4 (each focus stays beyond half its distance). So the remainder
      // is at most 8 |step|^2 / dmin; below kSolveTol / 2 (distances of a few metres round to
      // ~1e-15), the evaluation at q would accept the full step and the next iteration return
      // q: return it now (the same point, after the same checks).
      const double dmin = std::min({p_da, p_da - r1, p_da - r2});
      if (sl <= 0.25 * dmin && 8.0 * sl * sl <= 0.5 * kSolveTol * dmin) {
        if (!is_finite(q) || !inside_solve_box(q) || len(q - seed) > radius) return std::nullopt;
        return q;
      }
    }
    // Backtracking on the residual norm (the gradients of the accepted point are kept).
    residual(q, q1, q2);
    while (std::max(std::abs(q1), std::abs(q2)) >= norm && lambda > min_step) {
      lambda *= 0.5;
      q = p + step * lambda;
      residual(q, q1, q2);
    }
    if (lambda <= min_step) return std::nullopt;
    p = q;
    r1 = q1;
    r2 = q2;
    p_da = da;
    if (!is_finite(p) || !inside_solve_box(p) || len(p - seed) > 2.0 * radius) {
      return std::nullopt;
    }
  }
  if (std::max(std::abs(r1), std::abs(r2)) < 1e-9 && len(p - seed) <= radius) return p;
  return std::nullopt;
}

}  // namespace tacit::elvd_detail
