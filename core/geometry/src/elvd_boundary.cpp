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
  // True if d_x - d_y is strictly monotone on the stretch q0 -> q1, so that it has one zero there
  // when its signs at the ends differ. Each slope is monotone (increasing) along the side, so the
  // slope of the difference lies in [x'(q0) - y'(q1), x'(q1) - y'(q0)]. Without this test a pair
  // whose bisector crosses the side three times within one stretch (two segments crossing just
  // inside the side, both distances near 0 there) gave one boundary node instead of three.
  auto single_crossing = [&](std::size_t x, std::size_t y, Vec2 q0, Vec2 q1, Vec2 u) {
    for (const std::size_t i : {x, y}) {
      for (const Vec2 f : {s_[i].a, s_[i].b}) {
        if (len(q0 - f) < 1e-9 || len(q1 - f) < 1e-9) return false;  // slope jumps at a focus
      }
    }
    const double x0 = site_grad(s_[x], q0).dot(u), x1 = site_grad(s_[x], q1).dot(u);
    const double y0 = site_grad(s_[y], q0).dot(u), y1 = site_grad(s_[y], q1).dot(u);
    return x0 - y1 > 1e-9 || x1 - y0 < -1e-9;
  };
  // True if d_x - d_y keeps its sign (strictly) on [s0, s1] of the current side. Its slope lies in
  // [lo, hi] = [x'(s0) - y'(s1), x'(s1) - y'(s0)] (single_crossing()), so with f0, f1 its values at
  // the ends, f >= max(f0 + lo t, f1 - hi (l - t)) at s0 + t; that bound is convex in t, so its
  // minimum is at an end or where the two lines meet (and the same for -f). Cheaper than splitting
  // a piece with the same nearest site at both ends down to the tolerance where the pair's
  // bisector runs close to the side.
  Vec2 side_p0, side_u;
  auto no_zero = [&](std::size_t x, std::size_t y, double s0, double s1) {
    auto at = [&](double s) { return side_p0 + side_u * s; };
    const Vec2 q0 = at(s0), q1 = at(s1);
    for (const std::size_t i : {x, y}) {
      for (const Vec2 f : {s_[i].a, s_[i].b}) {
        if (len(q0 - f) < 1e-9 || len(q1 - f) < 1e-9) return false;  // slope jumps at a focus
      }
    }
    const double lo = site_grad(s_[x], q0).dot(side_u) - site_grad(s_[y], q1).dot(side_u);
    const double hi = site_grad(s_[x], q1).dot(side_u) - site_grad(s_[y], q0).dot(side_u);
    const double f0 = d(x, q0) - d(y, q0), f1 = d(x, q1) - d(y, q1), l = s1 - s0;
    auto positive = [&](double g0, double g1, double mlo, double mhi) {
      double m = std::min(std::max(g0, g1 - mhi * l), std::max(g0 + mlo * l, g1));
      if (mhi > mlo) {
        const double t = (g1 - mhi * l - g0) / (mlo - mhi);
        if (t > 0.0 && t < l) m = std::min(m, g0 + mlo * t);
      }
      return m > 1e-12;
    };
    return f0 > 0.0 ? positive(f0, f1, lo, hi) : positive(-f0, -f1, -hi, -lo);
  };
  // The zero of d_x - d_y between s0 and s1 of the current side (negative at s0, positive at s1),
  // by regula falsi (Illinois), to ~1e-12 m.
  auto crossing = [&](std::size_t x, std::size_t y, double s0, double s1) {
    auto at = [&](double s) { return side_p0 + side_u * s; };
    double lo = s0, hi = s1;
    double flo = d(x, at(lo)) - d(y, at(lo)), fhi = d(x, at(hi)) - d(y, at(hi));
    // An end that is an exact zero (a piece split there, by symmetry for instance) is the answer.
    if (flo == 0.0) return lo;
    if (fhi == 0.0) return hi;
    int side_kept = 0;
    for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
      double t = (flo < 0.0 && fhi > 0.0) ? (lo * fhi - hi * flo) / (fhi - flo) : 0.5 * (lo + hi);
      if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
      const Vec2 q = at(t);
      const double ft = d(x, q) - d(y, q);
      if (ft == 0.0) {
        lo = hi = t;
        break;
      }
      if (ft < 0.0) {
        lo = t;
        flo = ft;
        if (side_kept == -1) fhi *= 0.5;
        side_kept = -1;
      } else {
        hi = t;
        fhi = ft;
        if (side_kept == 1) flo *= 0.5;
        side_kept = 1;
      }
    }
    return 0.5 * (lo + hi);
  };
  std::vector<Item> stack;
  for (int side = 0; side < 4; ++side) {
    const Vec2 p0 = c[side], p1 = c[(side + 1) % 4];
    const double length = len(p1 - p0);
    const Vec2 u = (p1 - p0) / length;
    auto at = [&](double s) { return p0 + u * s; };
    side_p0 = p0;
    side_u = u;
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
      } else {
        // Only a and bb can be nearest on this stretch when no third site can compete.
        const bool only_two =
            third_gap(it.n0, a, bb) + third_gap(it.n1, a, bb) > kLipschitz * l * 1.001;
        if (l <= opt_.boundary_tolerance ||
            (only_two && single_crossing(a, bb, at(it.s0), at(it.s1), u))) {
          // ... and they cross once: their crossing.
          bnodes_.push_back({at(crossing(a, bb, it.s0, it.s1)), ordered(a, bb), inward[side]});
          continue;
        }
        if (only_two) {
          // d_a - d_bb may change sign three or more times here: split the stretch with these
          // two distances alone (no third site can enter) until each piece is monotone or
          // shorter than the tolerance, and solve every piece whose ends differ, left to right.
          struct Piece {
            double s0, s1;
            bool bb0, bb1;  // bb nearer than a at the ends
          };
          std::vector<Piece> pieces{{it.s0, it.s1, false, true}};
          while (!pieces.empty() && budget_left()) {
            const Piece pc = pieces.back();
            pieces.pop_back();
            if (pc.bb0 == pc.bb1 && pc.s1 - pc.s0 > opt_.boundary_tolerance &&
                no_zero(a, bb, pc.s0, pc.s1)) {
              continue;  // the same site nearer all along: no crossing here
            }
            const bool monotone = pc.s1 - pc.s0 <= opt_.boundary_tolerance ||
                                  single_crossing(a, bb, at(pc.s0), at(pc.s1), u);
            if (monotone) {
              if (pc.bb0 != pc.bb1) {
                const double x =
                    pc.bb0 ? crossing(bb, a, pc.s0, pc.s1) : crossing(a, bb, pc.s0, pc.s1);
                bnodes_.push_back({at(x), ordered(a, bb), inward[side]});
              }
              continue;
            }
            const double m = 0.5 * (pc.s0 + pc.s1);
            const bool bbm = d(a, at(m)) > d(bb, at(m));
            pieces.push_back({m, pc.s1, bbm, pc.bb1});  // popped second: left to right
            pieces.push_back({pc.s0, m, pc.bb0, bbm});
          }
          continue;
        }
      }
      const double mid = 0.5 * (it.s0 + it.s1);
      const Top3 nm = nearest3(at(mid));
      stack.push_back({mid, it.s1, nm, it.n1});  // popped second: keeps the walk ordered
      stack.push_back({it.s0, mid, it.n0, nm});
    }
  }
}

}  // namespace tacit::elvd_detail
