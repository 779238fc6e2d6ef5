#pragma once
// Internal to core/geometry: ELVD step 3, the boundary scan. Finds the boundary nodes, the points
// of the sides of the bounds where the nearest site changes (docs/geometry.md "ELVD").
#include <cstddef>
#include <utility>
#include <vector>

#include "elvd_nodes.hpp"
#include "elvd_site_set.hpp"
#include "tacit/core/field.hpp"

namespace tacit::elvd_detail {

/// Walks the four sides (counter-clockwise from (xmin, ymin)), splitting each until no site but
/// the nearest one, or between two nearest sites no third one, can be nearest on a stretch; the
/// crossings of the two nearest sites are then solved to ~1e-12 m. Boundary nodes are appended
/// in walk order.
class BoundaryScan {
 public:
  /// Appends to `out`; `tolerance` is ElvdOptions::boundary_tolerance (stretches shorter than it
  /// are not split further).
  BoundaryScan(SiteSet& sites, const Bounds& bounds, double tolerance, std::vector<BNode>& out);
  /// Scans every side. False if the evaluation budget ran out (the nodes found so far are kept).
  bool run();

 private:
  /// A stretch [s0, s1] of the current side with the three nearest sites at its ends.
  struct Stretch {
    double s0, s1;
    Top3 n0, n1;
  };
  /// A point of a side seen by a pair (x, y) of sites: f = d_x - d_y, the slopes of d_x and d_y
  /// along the side, and whether it is at a focus of either (where a slope jumps).
  struct PairPoint {
    double s = 0.0, f = 0.0, xs = 0.0, ys = 0.0;
    bool bb = false;  // y nearer than x
    bool focus = false;
  };

  /// Scans the side from p0 to p1; false if the budget ran out.
  bool scan_side(Vec2 p0, Vec2 p1, Vec2 inward);
  /// A stretch whose ends have different nearest sites: true if it needs no split (its
  /// boundary nodes found and added).
  bool owner_change_settled(const Stretch& it);
  /// Only a and bb can be nearest between e0 and e1: every crossing of their distances there,
  /// left to right (the pair's bisector may cross the side several times).
  void solve_pair_crossings(std::size_t a, std::size_t bb, const PairPoint& e0,
                            const PairPoint& e1);
  /// Adds the boundary node of (a, b) at s.
  void add(double s, std::size_t a, std::size_t b);
  PairPoint pair_point(std::size_t x, std::size_t y, double s);
  /// True if d_x - d_y is strictly monotone between the points e0 and e1, so that it has one
  /// zero there when its signs at the ends differ. Each |P - F| is convex along the side, so
  /// each slope is monotone (increasing) there and the slope of the difference lies in
  /// [x'(e0) - y'(e1), x'(e1) - y'(e0)]. Without this test a pair whose bisector crosses the
  /// side three times within one stretch (two segments crossing just inside the side, both
  /// distances near 0 there) gave one boundary node instead of three.
  static bool single_crossing(const PairPoint& e0, const PairPoint& e1);
  /// True if d_x - d_y keeps its sign (strictly) between e0 and e1. With its slope in [lo, hi]
  /// as above, f >= max(f0 + lo t, f1 - hi (l - t)) at s0 + t; that bound is convex in t, so its
  /// minimum is at an end or where the two lines meet (and the same for -f). Cheaper than
  /// splitting a piece with the same nearer site at both ends down to the tolerance where the
  /// pair's bisector runs close to the side.
  static bool no_zero(const PairPoint& e0, const PairPoint& e1);
  /// The zero of d_x - d_y between s0 and s1 of the current side (negative at s0, positive at
  /// s1), by regula falsi (Illinois), to ~1e-12 m.
  double crossing(std::size_t x, std::size_t y, double s0, double s1);
  Vec2 at(double s) const { return side_p0_ + side_u_ * s; }

  SiteSet& s_;
  Bounds b_;
  double tol_;
  std::vector<BNode>& out_;
  Vec2 side_p0_, side_u_, inward_;  // the side being scanned: start, unit direction, normal
  std::vector<Stretch> stack_;
  std::vector<std::pair<PairPoint, PairPoint>> pieces_;
};

}  // namespace tacit::elvd_detail
