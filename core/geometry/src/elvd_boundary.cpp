// ELVD step 3: where bisectors meet the bounds (docs/geometry.md "ELVD").
#include "elvd_builder.hpp"

namespace tacit::elvd_detail {
namespace {

/// The distance of site x at a sample if the sample's three nearest include x, else +inf.
double distance_in(const Top3& t, std::size_t x) {
  if (t.i1 == x) return t.d1;
  if (t.i2 == x) return t.d2;
  if (t.i3 == x) return t.d3;
  return std::numeric_limits<double>::infinity();
}

/// An owner of a stretch of length l: a site that may be nearest there, with its distances (or
/// upper bounds of them) at the two ends. Its distance is convex along the side (a sum of
/// |P - F|), so it stays below the chord of these values; an end where it is not among the
/// three nearest gets the bound from the other end (2-Lipschitz along the side).
struct OwnerChord {
  double v0, v1;
  OwnerChord(double at0, double at1, double l)
      : v0(std::min(at0, at1 + 2.0 * l)), v1(std::min(at1, at0 + 2.0 * l)) {}
  double at(double t, double l) const { return v0 + (v1 - v0) * (t / l); }
};

/// True if no site but the owners p and q (p == q for one) can be nearest anywhere on a stretch
/// of length l > 0 of a side. others0 and others1 are the smallest distances of the other sites
/// at the two ends; each other site is 2-Lipschitz along the side, so it stays above
/// max(others0 - 2t, others1 - 2(l - t)), and each owner stays below its chord. The difference
/// of the two bounds is convex and piecewise linear in t, so its minimum is at an end or at one
/// of its two kinks (where the two lower lines meet, where the two chords meet). This implies the
/// plain Lipschitz test (endpoint gaps summing to more than 4 l) and is up to twice as sharp
/// where the owner's distance is flat.
bool others_stay_out(double others0, double others1, const OwnerChord& p, const OwnerChord& q,
                     double l) {
  auto margin = [&](double t) {
    const double lower = std::max(others0 - 2.0 * t, others1 - 2.0 * (l - t));
    return lower - std::min(p.at(t, l), q.at(t, l));
  };
  // Slack for rounding, as the Lipschitz test's factor 1.001 on 4 l.
  const double need = 0.002 * l + 1e-12;
  if (!(margin(0.0) > need && margin(l) > need)) return false;
  const double t_lower = 0.25 * (others0 - others1 + 2.0 * l);
  if (t_lower > 0.0 && t_lower < l && !(margin(t_lower) > need)) return false;
  const double slope_gap = (p.v1 - p.v0) - (q.v1 - q.v0);
  if (slope_gap != 0.0) {
    const double t_chords = (q.v0 - p.v0) * l / slope_gap;
    if (t_chords > 0.0 && t_chords < l && !(margin(t_chords) > need)) return false;
  }
  return true;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Boundary: walk the four sides, splitting each until no site but the nearest one (or, between
// two nearest sites, no third one) can be nearest on a stretch (others_stay_out).

void Builder::scan_boundary() {
  const Vec2 c[4] = {
      {b_.xmin, b_.ymin}, {b_.xmax, b_.ymin}, {b_.xmax, b_.ymax}, {b_.xmin, b_.ymax}};
  const Vec2 inward[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
  struct Item {
    double s0, s1;
    Top3 n0, n1;
  };
  // The nearest distance of a site other than x and y, at a sample whose nearest site is x or y.
  auto third = [](const Top3& t, std::size_t x, std::size_t y) {
    const bool second_in = t.i2 == x || t.i2 == y;
    return second_in ? t.d3 : t.d2;
  };
  // A point of a side seen by a pair (x, y) of sites: f = d_x - d_y, the slopes of d_x and d_y
  // along the side, and whether it is at a focus of either (where a slope jumps).
  struct PairPoint {
    double s = 0.0, f = 0.0, xs = 0.0, ys = 0.0;
    bool bb = false;  // y nearer than x
    bool focus = false;
  };
  Vec2 side_p0, side_u;
  auto pair_point = [&](std::size_t x, std::size_t y, double s) {
    PairPoint e;
    e.s = s;
    const Vec2 q = side_p0 + side_u * s;
    auto slope = [&](const Site& si) {
      // d/ds |P - F| = (P - F) . u / |P - F|
      auto term = [&](Vec2 f) {
        const Vec2 w = q - f;
        const double r = len(w);
        if (r < 1e-9) e.focus = true;
        return r > 0.0 ? w.dot(side_u) / r : 0.0;
      };
      return si.point ? 2.0 * term(si.a) : term(si.a) + term(si.b);
    };
    e.xs = slope(s_[x]);
    e.ys = slope(s_[y]);
    e.f = d(x, q) - d(y, q);
    e.bb = e.f > 0.0;
    return e;
  };
  // True if d_x - d_y is strictly monotone between the points e0 and e1, so that it has one zero
  // there when its signs at the ends differ. Each |P - F| is convex along the side, so each slope
  // is monotone (increasing) there and the slope of the difference lies in
  // [x'(e0) - y'(e1), x'(e1) - y'(e0)]. Without this test a pair whose bisector crosses the side
  // three times within one stretch (two segments crossing just inside the side, both distances
  // near 0 there) gave one boundary node instead of three.
  auto single_crossing = [](const PairPoint& e0, const PairPoint& e1) {
    return !e0.focus && !e1.focus && (e0.xs - e1.ys > 1e-9 || e1.xs - e0.ys < -1e-9);
  };
  // True if d_x - d_y keeps its sign (strictly) between e0 and e1. With its slope in [lo, hi] as
  // above, f >= max(f0 + lo t, f1 - hi (l - t)) at s0 + t; that bound is convex in t, so its
  // minimum is at an end or where the two lines meet (and the same for -f). Cheaper than splitting
  // a piece with the same nearer site at both ends down to the tolerance where the pair's
  // bisector runs close to the side.
  auto no_zero = [](const PairPoint& e0, const PairPoint& e1) {
    if (e0.focus || e1.focus) return false;
    const double lo = e0.xs - e1.ys, hi = e1.xs - e0.ys, l = e1.s - e0.s;
    auto positive = [&](double g0, double g1, double mlo, double mhi) {
      double m = std::min(std::max(g0, g1 - mhi * l), std::max(g0 + mlo * l, g1));
      if (mhi > mlo) {
        const double t = (g1 - mhi * l - g0) / (mlo - mhi);
        if (t > 0.0 && t < l) m = std::min(m, g0 + mlo * t);
      }
      return m > 1e-12;
    };
    return e0.f > 0.0 ? positive(e0.f, e1.f, lo, hi) : positive(-e0.f, -e1.f, -hi, -lo);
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
        // The nearest site cannot change where no other site can come below its chord.
        const OwnerChord owner(it.n0.d1, it.n1.d1, l);
        if (l > 0.0 && others_stay_out(it.n0.d2, it.n1.d2, owner, owner, l)) continue;
        if (l <= opt_.boundary_tolerance) continue;  // a region narrower than the tolerance
      } else {
        // Only a and bb can be nearest on this stretch when no third site can compete.
        const bool only_two =
            l > 0.0 && others_stay_out(third(it.n0, a, bb), third(it.n1, a, bb),
                                       OwnerChord(it.n0.d1, distance_in(it.n1, a), l),
                                       OwnerChord(distance_in(it.n0, bb), it.n1.d1, l), l);
        PairPoint e0, e1;
        if (only_two && l > opt_.boundary_tolerance) {
          e0 = pair_point(a, bb, it.s0);
          e1 = pair_point(a, bb, it.s1);
          e0.bb = false;  // the ends' nearest sites decide (a tie there goes to the lower index)
          e1.bb = true;
        }
        if (l <= opt_.boundary_tolerance || (only_two && single_crossing(e0, e1))) {
          // ... and they cross once: their crossing.
          bnodes_.push_back({at(crossing(a, bb, it.s0, it.s1)), ordered(a, bb), inward[side]});
          continue;
        }
        if (only_two) {
          // d_a - d_bb may change sign three or more times here: split the stretch with these
          // two distances alone (no third site can enter) until each piece is monotone or
          // shorter than the tolerance, and solve every piece whose ends differ, left to right.
          std::vector<std::pair<PairPoint, PairPoint>> pieces{{e0, e1}};
          while (!pieces.empty() && budget_left()) {
            const auto [p0, p1] = pieces.back();
            pieces.pop_back();
            const bool short_piece = p1.s - p0.s <= opt_.boundary_tolerance;
            if (p0.bb == p1.bb && !short_piece && no_zero(p0, p1)) {
              continue;  // the same site nearer all along: no crossing here
            }
            if (short_piece || single_crossing(p0, p1)) {
              if (p0.bb != p1.bb) {
                const double x = p0.bb ? crossing(bb, a, p0.s, p1.s) : crossing(a, bb, p0.s, p1.s);
                bnodes_.push_back({at(x), ordered(a, bb), inward[side]});
              }
              continue;
            }
            const PairPoint pm = pair_point(a, bb, 0.5 * (p0.s + p1.s));
            pieces.emplace_back(pm, p1);  // popped second: left to right
            pieces.emplace_back(p0, pm);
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
