// ELVD step 3: where bisectors meet the bounds (docs/geometry.md "ELVD").
#include "elvd_builder.hpp"

namespace tacit::elvd_detail {

// ------------------------------------------------------------------------------------------------
// Boundary: walk the four sides; the nearest site cannot change over a stretch where the two
// endpoint gaps (second-nearest minus nearest) sum to more than 4 x its length.

void Builder::scan_boundary() {
  const Vec2 c[4] = {
      {b_.xmin, b_.ymin}, {b_.xmax, b_.ymin}, {b_.xmax, b_.ymax}, {b_.xmin, b_.ymax}};
  const Vec2 inward[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
  struct Item {
    double s0, s1;
    Top3 n0, n1;
  };
  // Gap from the nearer of {x, y} to the nearest other site, at a sample whose nearest site is x
  // or y.
  auto third_gap = [](const Top3& t, std::size_t x, std::size_t y) {
    const bool second_in = t.i2 == x || t.i2 == y;
    return (second_in ? t.d3 : t.d2) - t.d1;
  };
  // Bound of |d/ds d_i| on the stretch q0 -> q1 of a side with direction u: each |P - F| is convex
  // along the line, so the slope of d_i is monotone on it and its extremes are at the ends. At a
  // focus the slope jumps and site_grad() gives 0 there: then the general bound 2.
  auto slope_bound = [&](std::size_t i, Vec2 q0, Vec2 q1, Vec2 u) {
    const Site& si = s_[i];
    for (const Vec2 f : {si.a, si.b}) {
      if (len(q0 - f) < 1e-9 || len(q1 - f) < 1e-9) return 2.0;
    }
    const double e0 = site_grad(si, q0).dot(u), e1 = site_grad(si, q1).dot(u);
    return std::min(2.0, std::max(std::abs(e0), std::abs(e1)));
  };
  std::vector<Item> stack;
  for (int side = 0; side < 4; ++side) {
    const Vec2 p0 = c[side], p1 = c[(side + 1) % 4];
    const double length = len(p1 - p0);
    const Vec2 u = (p1 - p0) / length;
    auto at = [&](double s) { return p0 + u * s; };
    stack.clear();
    stack.push_back({0.0, length, nearest3(p0), nearest3(p1)});
    while (!stack.empty()) {
      if (!budget_left()) {
        complete_ = false;
        return;
      }
      const Item it = stack.back();
      stack.pop_back();
      const double l = it.s1 - it.s0;
      const std::size_t a = it.n0.i1, bb = it.n1.i1;
      if (a == bb) {
        // The nearest site cannot change over a stretch where the two endpoint gaps (second
        // nearest minus nearest) sum to more than 4 x its length (4-Lipschitz differences).
        const double gaps = (it.n0.d2 - it.n0.d1) + (it.n1.d2 - it.n1.d1);
        if (gaps > kLipschitz * l * 1.001) continue;
        // Sharper, with the slopes along the side: a site's distance changes by at most its
        // largest slope at the two ends (slope_bound), any site's by at most 2 per metre. The
        // second-nearest sites of the two ends (j) get their own slope; every other site is at
        // least the third distance away at both ends. Only stretches without a change of nearest
        // site are dropped earlier; the stretches around a change are split at the same points as
        // before, so the boundary nodes are the same.
        const Vec2 q0 = at(it.s0), q1 = at(it.s1);
        const double la = slope_bound(a, q0, q1, u);
        const double far = (it.n0.d3 - it.n0.d1) + (it.n1.d3 - it.n1.d1);
        bool clear = far > (2.0 + la) * l * 1.001;
        for (const std::size_t j : {it.n0.i2, it.n1.i2}) {
          if (!clear) break;
          if (j == kNone) continue;
          // d_j - d_a at each end: its own gap where j is second or third there, else at least
          // the third gap.
          auto gap_at = [&](const Top3& t) { return (j == t.i2 ? t.d2 : t.d3) - t.d1; };
          clear = gap_at(it.n0) + gap_at(it.n1) > (slope_bound(j, q0, q1, u) + la) * l * 1.001;
        }
        if (clear) continue;
        if (l <= opt_.boundary_tolerance) continue;  // a region narrower than the tolerance
      } else if (l <= opt_.boundary_tolerance ||
                 third_gap(it.n0, a, bb) + third_gap(it.n1, a, bb) > kLipschitz * l * 1.001) {
        // Only a and bb can be nearest on this stretch: their crossing, by regula falsi
        // (Illinois) on d_a - d_bb, negative at s0 and positive at s1.
        double lo = it.s0, hi = it.s1;
        double flo = d(a, at(lo)) - d(bb, at(lo)), fhi = d(a, at(hi)) - d(bb, at(hi));
        int side_kept = 0;
        for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
          double x =
              (flo < 0.0 && fhi > 0.0) ? (lo * fhi - hi * flo) / (fhi - flo) : 0.5 * (lo + hi);
          if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
          const Vec2 q = at(x);
          const double fx = d(a, q) - d(bb, q);
          if (fx == 0.0) {
            lo = hi = x;
            break;
          }
          if (fx < 0.0) {
            lo = x;
            flo = fx;
            if (side_kept == -1) fhi *= 0.5;
            side_kept = -1;
          } else {
            hi = x;
            fhi = fx;
            if (side_kept == 1) flo *= 0.5;
            side_kept = 1;
          }
        }
        bnodes_.push_back({at(0.5 * (lo + hi)), ordered(a, bb), inward[side]});
        continue;
      }
      const double mid = 0.5 * (it.s0 + it.s1);
      const Top3 nm = nearest3(at(mid));
      stack.push_back({mid, it.s1, nm, it.n1});  // popped second: keeps the walk ordered
      stack.push_back({it.s0, mid, it.n0, nm});
    }
  }
}

}  // namespace tacit::elvd_detail
