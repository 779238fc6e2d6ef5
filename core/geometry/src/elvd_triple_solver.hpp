#pragma once
// Internal to core/geometry: the ELVD's triple solver, Newton on d_a = d_b = d_c (docs/geometry.md
// "ELVD", step 2). The seeds, the tracer and the certificate all find their nodes with it.
#include <algorithm>
#include <limits>
#include <optional>

#include "elvd_site.hpp"
#include "elvd_site_set.hpp"
#include "tacit/core/field.hpp"

namespace tacit::elvd_detail {

/// Solves a triple of sites for its equidistant point near a seed, inside a box around the
/// bounds.
class TripleSolver {
 public:
  TripleSolver(SiteSet& sites, const Bounds& bounds) : s_(sites), b_(bounds) {}

  /// Newton on d_a = d_b = d_c from seed; nullopt if it does not converge, or leaves the bounds
  /// by more than twice the seed margin, or ends farther than `radius` from the seed (iterates
  /// beyond 2 x radius are abandoned early), or a step halved kNewtonHalvings times still does
  /// not lower the residual.
  std::optional<Vec2> solve(const Triple& t, Vec2 seed,
                            double radius = std::numeric_limits<double>::infinity());
  /// Seeds farther outside the bounds than this are skipped (2 m + the longest segment).
  double seed_margin() const { return seed_margin_; }
  /// Raises the seed margin to at least m.
  void widen_seed_margin(double m) { seed_margin_ = std::max(seed_margin_, m); }

 private:
  /// Newton iterates farther outside the bounds than twice the seed margin are abandoned: a
  /// node must lie inside the bounds, and the solutions used to seed flips come from seeds
  /// within the seed margin of them (a diverging solve walks off at 2 m per iteration otherwise).
  bool inside_solve_box(Vec2 p) const {
    const double m = 8.0 * seed_margin_;
    return p.x >= b_.xmin - m && p.x <= b_.xmax + m && p.y >= b_.ymin - m && p.y <= b_.ymax + m;
  }

  SiteSet& s_;
  Bounds b_;
  double seed_margin_ = 2.0;
};

}  // namespace tacit::elvd_detail
