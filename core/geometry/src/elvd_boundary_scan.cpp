// ELVD step 3: where bisectors meet the bounds (docs/geometry.md "ELVD").
#include "elvd_boundary_scan.hpp"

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

/// The nearest distance of a site other than x and y, at a sample whose nearest site is x or y.
double third(const Top3& t, std::size_t x, std::size_t y) {
  const bool second_in = t.i2 == x || t.i2 == y;
  return second_in ? t.d3 : t.d2;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Walk the four sides, splitting each until no site but the nearest one (or, between two nearest
// sites, no third one) can be nearest on a stretch (others_stay_out).

BoundaryScan::BoundaryScan(SiteSet& sites, const Bounds& bounds, double tolerance,
                           std::vector<BNode>& out)
    : s_(sites), b_(bounds), tol_(tolerance), out_(out) {}

bool BoundaryScan::run() {
  const Vec2 c[4] = {
      {b_.xmin, b_.ymin}, {b_.xmax, b_.ymin}, {b_.xmax, b_.ymax}, {b_.xmin, b_.ymax}};
  const Vec2 inward[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
  for (int side = 0; side < 4; ++side) {
    if (!scan_side(c[side], c[(side + 1) % 4], inward[side])) return false;
  }
  return true;
}

bool BoundaryScan::scan_side(Vec2 p0, Vec2 p1, Vec2 inward) {
  const double length = len(p1 - p0);
  side_p0_ = p0;
  side_u_ = (p1 - p0) / length;
  inward_ = inward;
  stack_.clear();
  stack_.push_back({0.0, length, s_.nearest3(p0), s_.nearest3(p1)});
  while (!stack_.empty()) {
    if (!s_.budget_left()) return false;
    const Stretch it = stack_.back();
    stack_.pop_back();
    if (it.n0.i1 == it.n1.i1) {
      // The nearest site cannot change where no other site can come below its chord; a region
      // narrower than the tolerance may be missed.
      const double l = it.s1 - it.s0;
      const OwnerChord owner(it.n0.d1, it.n1.d1, l);
      if ((l > 0.0 && others_stay_out(it.n0.d2, it.n1.d2, owner, owner, l)) || l <= tol_) continue;
    } else if (owner_change_settled(it)) {
      continue;
    }
    const double mid = 0.5 * (it.s0 + it.s1);
    const Top3 nm = s_.nearest3(at(mid));
    stack_.push_back({mid, it.s1, nm, it.n1});  // popped second: keeps the walk ordered
    stack_.push_back({it.s0, mid, it.n0, nm});
  }
  return true;
}

bool BoundaryScan::owner_change_settled(const Stretch& it) {
  const double l = it.s1 - it.s0;
  const std::size_t a = it.n0.i1, bb = it.n1.i1;
  // Only a and bb can be nearest on this stretch when no third site can compete.
  const bool only_two =
      l > 0.0 && others_stay_out(third(it.n0, a, bb), third(it.n1, a, bb),
                                 OwnerChord(it.n0.d1, distance_in(it.n1, a), l),
                                 OwnerChord(distance_in(it.n0, bb), it.n1.d1, l), l);
  PairPoint e0, e1;
  if (only_two && l > tol_) {
    e0 = pair_point(a, bb, it.s0);
    e1 = pair_point(a, bb, it.s1);
    e0.bb = false;  // the ends' nearest sites decide (a tie there goes to the lower index)
    e1.bb = true;
  }
  if (l <= tol_ || (only_two && single_crossing(e0, e1))) {
    // ... and they cross once: their crossing.
    add(crossing(a, bb, it.s0, it.s1), a, bb);
    return true;
  }
  if (!only_two) return false;
  solve_pair_crossings(a, bb, e0, e1);
  return true;
}

void BoundaryScan::solve_pair_crossings(std::size_t a, std::size_t bb, const PairPoint& e0,
                                        const PairPoint& e1) {
  // d_a - d_bb may change sign three or more times here: split the stretch with these two
  // distances alone (no third site can enter) until each piece is monotone or shorter than the
  // tolerance, and solve every piece whose ends differ, left to right.
  pieces_.clear();
  pieces_.emplace_back(e0, e1);
  while (!pieces_.empty() && s_.budget_left()) {
    const auto [p0, p1] = pieces_.back();
    pieces_.pop_back();
    const bool short_piece = p1.s - p0.s <= tol_;
    if (p0.bb == p1.bb && !short_piece && no_zero(p0, p1)) {
      continue;  // the same site nearer all along: no crossing here
    }
    if (short_piece || single_crossing(p0, p1)) {
      if (p0.bb != p1.bb) {
        add(p0.bb ? crossing(bb, a, p0.s, p1.s) : crossing(a, bb, p0.s, p1.s), a, bb);
      }
      continue;
    }
    const PairPoint pm = pair_point(a, bb, 0.5 * (p0.s + p1.s));
    pieces_.emplace_back(pm, p1);  // popped second: left to right
    pieces_.emplace_back(p0, pm);
  }
}

void BoundaryScan::add(double s, std::size_t a, std::size_t b) {
  out_.push_back({at(s), ordered(a, b), inward_});
}

BoundaryScan::PairPoint BoundaryScan::pair_point(std::size_t x, std::size_t y, double s) {
  PairPoint e;
  e.s = s;
  const Vec2 q = at(s);
  auto slope = [&](const Site& si) {
    // d/ds |P - F| = (P - F) . u / |P - F|
    auto term = [&](Vec2 f) {
      const Vec2 w = q - f;
      const double r = len(w);
      if (r < 1e-9) e.focus = true;
      return r > 0.0 ? w.dot(side_u_) / r : 0.0;
    };
    return si.point ? 2.0 * term(si.a) : term(si.a) + term(si.b);
  };
  e.xs = slope(s_[x]);
  e.ys = slope(s_[y]);
  e.f = s_.d(x, q) - s_.d(y, q);
  e.bb = e.f > 0.0;
  return e;
}

bool BoundaryScan::single_crossing(const PairPoint& e0, const PairPoint& e1) {
  return !e0.focus && !e1.focus && (e0.xs - e1.ys > 1e-9 || e1.xs - e0.ys < -1e-9);
}

bool BoundaryScan::no_zero(const PairPoint& e0, const PairPoint& e1) {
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
}

double BoundaryScan::crossing(std::size_t x, std::size_t y, double s0, double s1) {
  double lo = s0, hi = s1;
  double flo = s_.d(x, at(lo)) - s_.d(y, at(lo)), fhi = s_.d(x, at(hi)) - s_.d(y, at(hi));
  // An end that is an exact zero (a piece split there, by symmetry for instance) is the answer.
  if (flo == 0.0) return lo;
  if (fhi == 0.0) return hi;
  int side_kept = 0;
  for (int k = 0; k < 100 && hi - lo > 1e-12; ++k) {
    double t = (flo < 0.0 && fhi > 0.0) ? (lo * fhi - hi * flo) / (fhi - flo) : 0.5 * (lo + hi);
    if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    const Vec2 q = at(t);
    const double ft = s_.d(x, q) - s_.d(y, q);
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
}

}  // namespace tacit::elvd_detail
