#pragma once
// Internal to core/geometry: the ELVD builder shared by elvd.cpp (input, run, output),
// elvd_seeds.cpp (nodes from the generators' Delaunay triangles and Newton), elvd_boundary.cpp
// (boundary scan), elvd_trace.cpp (bisector tracing) and elvd_certify.cpp (the completeness
// certificate of ElvdMode::certified). docs/geometry.md "ELVD" describes the steps.
#include "tacit/core/elvd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_set>
#include <utility>
#include "elvd_node_hash.hpp"
#include "elvd_triple_table.hpp"
#include "geometry_util.hpp"
#include "tacit/core/point_voronoi.hpp"
#include "tacit/core/small_stable_sort.hpp"

namespace tacit::elvd_detail {

using geometry_detail::clip_to_bounds;
using geometry_detail::less_xy;
using Pair = std::array<std::size_t, 2>;
using Triple = std::array<std::size_t, 3>;

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
/// Marks a boundary node index among node indices (ends of a pair in the certificate).
constexpr std::size_t kBnodeFlag = std::size_t{1} << 62;
/// Two distances closer than this are a tie (m of ELVD distance).
constexpr double kTie = 1e-7;
/// A site within this of a node's distance is listed among the node's sites.
constexpr double kTieList = 10.0 * kTie;
/// Newton tolerance on the distance equations.
constexpr double kSolveTol = 1e-11;
/// Longest piece of a site segment represented by one seed generator.
constexpr double kGeneratorSpacing = 1.0;
/// Above this many sites, proximity queries use a grid (SiteGrid).
constexpr std::size_t kGridMinSites = 24;
/// Above this many nodes, the merge test of add_node() uses a hash of node positions.
constexpr std::size_t kNodeHashMin = 32;
/// Up to this many seed generators the Delaunay triangles are found by brute force.
constexpr std::size_t kBruteForceDelaunay = 16;
/// The ELVD distance is 2-Lipschitz in P, so the difference of two distances is 4-Lipschitz.
constexpr double kLipschitz = 4.0;
/// Safety factor on Lipschitz steps (the traced arc is slightly longer than its chord).
constexpr double kStepSafety = 0.8;
/// Newton's backtracking (solve_triple) halves a step at most this many times (a solve that
/// converges rarely needs more than two halvings; see elvd_seeds.cpp).
constexpr int kNewtonHalvings = 8;
/// Distance from a singular point of a bisector at which the trace jumps across it.
constexpr double kSingularJump = 1e-4;

inline double len(Vec2 v) {
  return std::sqrt(v.x * v.x + v.y * v.y);
}
inline Vec2 unit_or_zero(Vec2 v) {
  const double n = len(v);
  return n > 0.0 ? Vec2{v.x / n, v.y / n} : Vec2{};
}
inline Vec2 perp(Vec2 v) {
  return {-v.y, v.x};
}
inline Pair ordered(std::size_t a, std::size_t b) {
  return a < b ? Pair{a, b} : Pair{b, a};
}
/// Key of an (unordered) pair of internal site ids.
inline std::uint64_t pair_key(Pair p) {
  return (static_cast<std::uint64_t>(std::min(p[0], p[1])) << 32) | std::max(p[0], p[1]);
}

/// A deduplicated site: foci a = F_i, b = F_{i+1}.
struct Site {
  Vec2 a, b;
  Vec2 mid;          // (a + b) / 2
  double sep = 0.0;  // |ab|
  bool point = true;
  std::size_t input = 0;  // input index
};

inline double site_dist(const Site& s, Vec2 p) {
  if (s.point) return 2.0 * len(p - s.a);
  return len(p - s.a) + len(p - s.b) - s.sep;
}
inline Vec2 site_grad(const Site& s, Vec2 p) {
  if (s.point) return unit_or_zero(p - s.a) * 2.0;
  return unit_or_zero(p - s.a) + unit_or_zero(p - s.b);
}
/// Distance, its gradient and a bound of its second directional derivative (the Hessian of |P - F|
/// has norm 1 / |P - F|) at once.
inline double site_dist_grad_curv(const Site& s, Vec2 p, Vec2& grad, double& curv) {
  const Vec2 u = p - s.a;
  const double lu = len(u);
  const Vec2 gu = lu > 0.0 ? u / lu : Vec2{};
  if (s.point) {
    grad = gu * 2.0;
    curv = lu > 0.0 ? 2.0 / lu : std::numeric_limits<double>::infinity();
    return 2.0 * lu;
  }
  const Vec2 v = p - s.b;
  const double lv = len(v);
  grad = gu + (lv > 0.0 ? v / lv : Vec2{});
  curv = (lu > 0.0 && lv > 0.0) ? 1.0 / lu + 1.0 / lv : std::numeric_limits<double>::infinity();
  return lu + lv - s.sep;
}
/// Distance and its gradient at once (shares the square roots; one division per focus).
inline double site_dist_grad(const Site& s, Vec2 p, Vec2& grad) {
  const Vec2 u = p - s.a;
  const double lu = len(u);
  const Vec2 gu = lu > 0.0 ? u * (1.0 / lu) : Vec2{};
  if (s.point) {
    grad = gu * 2.0;
    return 2.0 * lu;
  }
  const Vec2 v = p - s.b;
  const double lv = len(v);
  grad = gu + (lv > 0.0 ? v * (1.0 / lv) : Vec2{});
  return lu + lv - s.sep;
}

/// The points where both distances vanish, i.e. where the two site segments cross, touch or
/// overlap: the singular points of their bisector (two branches cross there). Returned as a
/// segment (both ends equal for a single point), or nullopt. Point sites have none (a point site
/// on another segment is an isolated point of the bisector, never on a traced arc).
inline std::optional<std::pair<Vec2, Vec2>> common_zero_set(const Site& A, const Site& B) {
  if (A.point || B.point) return std::nullopt;
  const Vec2 p = A.a, r = A.b - A.a, q = B.a, sv = B.b - B.a;
  const double rxs = r.cross(sv);
  const double rl = len(r), sl = len(sv);
  constexpr double kEps = 1e-9;
  if (std::abs(rxs) > 1e-12 * rl * sl) {
    const double t = (q - p).cross(sv) / rxs;
    const double u = (q - p).cross(r) / rxs;
    if (t < -kEps / rl || t > 1 + kEps / rl || u < -kEps / sl || u > 1 + kEps / sl) {
      return std::nullopt;
    }
    const Vec2 x = p + r * std::clamp(t, 0.0, 1.0);
    return std::make_pair(x, x);
  }
  if (std::abs((q - p).cross(r)) > kEps * rl) return std::nullopt;  // parallel, not collinear
  const double t0 = (q - p).dot(r) / (rl * rl), t1 = (q + sv - p).dot(r) / (rl * rl);
  const double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(1.0, std::max(t0, t1));
  if (lo > hi) return std::nullopt;
  return std::make_pair(p + r * lo, p + r * hi);
}

inline Vec2 closest_on_segment(Vec2 p, Vec2 s0, Vec2 s1) {
  const Vec2 d = s1 - s0;
  const double l2 = d.squared_norm();
  if (l2 == 0.0) return s0;
  return s0 + d * std::clamp((p - s0).dot(d) / l2, 0.0, 1.0);
}

/// Buckets sites by segment midpoint M for "every site with d(P, s) <= T" queries: since
/// d(P, s) >= 2 |P - M| - |F F'|, only midpoints within (T + max |F F'|) / 2 of P qualify. Small
/// site sets are scanned whole.
class SiteGrid {
 public:
  /// A site as the grid stores it, in cell order (cells row by row, sites of a cell by index;
  /// index order when the grid is off): its midpoint and |F F'| beside its index, so that a
  /// query reads one array.
  struct Item {
    Vec2 mid;
    double sep;
    std::size_t i;
  };

  void build(const std::vector<Site>& s) {
    n_ = s.size();
    enabled_ = n_ > kGridMinSites;
    items_.resize(n_);
    if (!enabled_) {
      for (std::size_t i = 0; i < n_; ++i) items_[i] = {(s[i].a + s[i].b) * 0.5, s[i].sep, i};
      return;
    }
    std::vector<Vec2> mid(n_);
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t i = 0; i < n_; ++i) {
      mid[i] = (s[i].a + s[i].b) * 0.5;
      max_sep_ = std::max(max_sep_, s[i].sep);
      x0 = std::min(x0, mid[i].x);
      x1 = std::max(x1, mid[i].x);
      y0 = std::min(y0, mid[i].y);
      y1 = std::max(y1, mid[i].y);
    }
    origin_ = {x0, y0};
    cell_ = std::max({std::sqrt((x1 - x0) * (y1 - y0) / static_cast<double>(n_)), 1e-3,
                      (std::max(x1 - x0, y1 - y0)) / 256.0});
    nx_ = static_cast<int>((x1 - x0) / cell_) + 1;
    ny_ = static_cast<int>((y1 - y0) / cell_) + 1;
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (std::size_t i = 0; i < n_; ++i) ++start_[cell_of(mid[i]) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n_; ++i) items_[fill[cell_of(mid[i])]++] = {mid[i], s[i].sep, i};
  }
  /// Calls f(i) for every site i that can have d(p, i) <= t (and possibly a few more).
  template <class F>
  void for_within(Vec2 p, double t, F&& f) const {
    if (!enabled_) {
      for (std::size_t i = 0; i < n_; ++i) f(i);
      return;
    }
    const double r = 0.5 * (t + max_sep_);
    if (!(r >= 0.0)) return;
    const double r2 = r * r * (1.0 + 1e-12) + 1e-18;
    for_cells(p, r, [&](const Item& it) {
      if ((it.mid - p).squared_norm() <= r2) f(it.i);
    });
  }
  /// for_within() that also drops, before calling f, every site with 2 |p - M| - |F F'| > t by
  /// its own |F F'| (with slack for rounding: 4 |p - M|^2 > (t + |F F'|)^2 (1 + 1e-9) + 1e-12),
  /// which cannot have d(p, i) <= t. The test the callers made on the sites for_within() gave.
  template <class F>
  void for_within_tight(Vec2 p, double t, F&& f) const {
    auto beyond = [t](double q2, double sep) {
      const double reach = t + sep;
      return 4.0 * q2 > reach * reach * (1.0 + 1e-9) + 1e-12;
    };
    if (!enabled_) {
      for (const Item& it : items_) {
        if (!beyond((p - it.mid).squared_norm(), it.sep)) f(it.i);
      }
      return;
    }
    const double r = 0.5 * (t + max_sep_);
    if (!(r >= 0.0)) return;
    const double r2 = r * r * (1.0 + 1e-12) + 1e-18;
    for_cells(p, r, [&](const Item& it) {
      const double q2 = (it.mid - p).squared_norm();
      if (!beyond(q2, it.sep) && q2 <= r2) f(it.i);
    });
  }

  /// The three nearest sites at p, exactly as a scan of all sites in index order would find them
  /// (ties to the lowest index). Visits grid rings around p's cell and stops once no unvisited
  /// site can be nearer than the current third: after rings 0..r every unvisited midpoint M is at
  /// least r * cell from p (p's own cell, clamped, is ring 0), so by d(P, s) >= 2 |P - M| - |F F'|
  /// (triangle inequality: |PF| + |PF'| >= |2P - F - F'| = 2 |P - M|) its distance is at least
  /// 2 r cell - max |F F'|. f gets the sites' Items.
  template <class Dist, class Visit>
  void for_nearest(Vec2 p, Dist&& bound_reached, Visit&& f) const {
    const int cx = cell_index((p.x - origin_.x) / cell_, nx_ - 1);
    const int cy = cell_index((p.y - origin_.y) / cell_, ny_ - 1);
    const int rmax = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    auto visit_span = [&](int iy, int ix0, int ix1) {  // cells ix0..ix1 of row iy: one run
      const std::size_t row = static_cast<std::size_t>(iy) * nx_;
      for (std::size_t k = start_[row + ix0]; k < start_[row + ix1 + 1]; ++k) f(items_[k]);
    };
    for (int r = 0; r <= rmax; ++r) {
      const int ix0 = std::max(cx - r, 0), ix1 = std::min(cx + r, nx_ - 1);
      for (int iy = std::max(cy - r, 0); iy <= std::min(cy + r, ny_ - 1); ++iy) {
        if (iy == cy - r || iy == cy + r) {
          visit_span(iy, ix0, ix1);  // an edge row of the ring
        } else {
          // Inside rows: the ring's left and right cells (the interior was visited before).
          if (cx - r >= 0) visit_span(iy, cx - r, cx - r);
          if (cx + r <= nx_ - 1) visit_span(iy, cx + r, cx + r);
        }
      }
      // 1e-9 relative slack for the rounding of the cell index.
      if (bound_reached(2.0 * r * cell_ * (1.0 - 1e-9) - max_sep_ - 1e-12)) return;
    }
  }
  bool enabled() const { return enabled_; }
  /// The sites in index order (grid off).
  const std::vector<Item>& items() const { return items_; }

 private:
  /// Calls f(item) for the sites of every cell that the square of half-side r around p meets,
  /// row by row (the cells of a row are one run of items_).
  template <class F>
  void for_cells(Vec2 p, double r, F&& f) const {
    const int ix0 = cell_index((p.x - r - origin_.x) / cell_, nx_ - 1);
    const int ix1 = cell_index((p.x + r - origin_.x) / cell_, nx_ - 1);
    const int iy0 = cell_index((p.y - r - origin_.y) / cell_, ny_ - 1);
    const int iy1 = cell_index((p.y + r - origin_.y) / cell_, ny_ - 1);
    for (int iy = iy0; iy <= iy1; ++iy) {
      const std::size_t row = static_cast<std::size_t>(iy) * nx_;
      const std::size_t k1 = start_[row + ix1 + 1];
      for (std::size_t k = start_[row + ix0]; k < k1; ++k) f(items_[k]);
    }
  }
  /// floor(v) clamped to [0, hi]. Clamping first and truncating gives the same integer (on
  /// [0, hi] truncation is floor) without std::floor, which is not a single instruction on plain
  /// x86-64 (it was 2 % of the certified ELVD's instructions at 100 sites).
  static int cell_index(double v, int hi) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(hi)));
  }
  std::size_t cell_of(Vec2 m) const {
    const int ix = std::clamp(static_cast<int>((m.x - origin_.x) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>((m.y - origin_.y) / cell_), 0, ny_ - 1);
    return static_cast<std::size_t>(iy) * nx_ + ix;
  }
  std::size_t n_ = 0;
  bool enabled_ = false;
  double max_sep_ = 0.0, cell_ = 1.0;
  Vec2 origin_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<Item> items_;
};

struct Node {
  Vec2 p;
  std::vector<std::size_t> tie;  // internal site ids, sorted
  double d = 0.0;
};

struct BNode {
  Vec2 p;
  Pair pair{};
  Vec2 inward;  // inward normal of the side it lies on
};

/// Where a traced arc starts: a branch of a node or a boundary node.
struct End {
  Vec2 start;  // first point on the arc (slightly away from a node; the boundary node itself)
  Vec2 dir;    // unit tangent pointing along the arc
  Pair pair{};
  std::size_t node = kNone;   // node index, or kNone
  std::size_t bnode = kNone;  // boundary node index, or kNone
  bool done = false;
  bool failed = false;  // tracing from here failed (and the arc was not reached from elsewhere)
};

/// The three nearest sites at a point (i1 nearest, i2 second; d1 <= d2 <= d3).
struct Top3 {
  std::size_t i1 = kNone, i2 = kNone, i3 = kNone;
  double d1 = std::numeric_limits<double>::infinity();
  double d2 = std::numeric_limits<double>::infinity();
  double d3 = std::numeric_limits<double>::infinity();
};

struct ArcResult {
  std::vector<Vec2> points;
  std::size_t to_node = kNone;
  std::size_t to_bnode = kNone;
  bool ok = false;
};

class Builder {
 public:
  Builder(std::vector<Site> sites, const Bounds& bounds, const ElvdOptions& opt)
      : s_(std::move(sites)), b_(bounds), opt_(opt) {
    grid_.build(s_);
  }

  Elvd run(std::span<const AsymmetricSite> input);

 private:
  // --- evaluation -----------------------------------------------------------------------------
  bool budget_left() const { return evals_ < opt_.max_evaluations; }
  /// The certificate completes the seeds afterwards (ElvdMode::certified): try_triple() skips the
  /// flips to triples solved before and the centroid retry.
  bool certificate_completes_seeds() const { return opt_.mode == ElvdMode::certified; }
  double d(std::size_t i, Vec2 p) {
    ++evals_;
    return site_dist(s_[i], p);
  }

  /// The three nearest sites at p (ties to the lowest index), through the grid when it is on.
  Top3 nearest3(Vec2 p) {
    Top3 t;
    std::size_t& i3 = t.i3;
    // (d, i) < (d', i') lexicographically: the result does not depend on the visiting order.
    auto before = [](double d1, std::size_t i1, double d2, std::size_t i2) {
      return d1 < d2 || (d1 == d2 && i1 < i2);
    };
    auto visit = [&](const SiteGrid::Item& it) {
      // d(p, s) >= 2 |p - M| - |F F'|: a site whose bound exceeds the third distance cannot
      // enter (squared comparison, with slack for rounding).
      const double reach = t.d3 + it.sep;
      if (4.0 * (p - it.mid).squared_norm() > reach * reach * (1.0 + 1e-9) + 1e-12) return;
      const std::size_t i = it.i;
      ++evals_;
      const double di = site_dist(s_[i], p);
      if (before(di, i, t.d1, t.i1)) {
        t.d3 = t.d2;
        i3 = t.i2;
        t.d2 = t.d1;
        t.i2 = t.i1;
        t.d1 = di;
        t.i1 = i;
      } else if (before(di, i, t.d2, t.i2)) {
        t.d3 = t.d2;
        i3 = t.i2;
        t.d2 = di;
        t.i2 = i;
      } else if (before(di, i, t.d3, i3)) {
        t.d3 = di;
        i3 = i;
      }
    };
    if (!grid_.enabled()) {
      for (const SiteGrid::Item& it : grid_.items()) visit(it);
      return t;
    }
    // Unvisited sites are at >= lb: strictly beyond the third nearest, they cannot change it.
    grid_.for_nearest(
        p, [&](double lb) { return lb > t.d3; }, visit);
    return t;
  }

  // --- nodes ----------------------------------------------------------------------------------
  /// Newton on d_a = d_b = d_c from seed; nullopt if it does not converge, or leaves the bounds
  /// by more than twice the seed margin, or ends farther than `radius` from the seed (iterates
  /// beyond 2 x radius are abandoned early), or a step halved kNewtonHalvings times still does
  /// not lower the residual.
  std::optional<Vec2> solve_triple(const Triple& t, Vec2 seed,
                                   double radius = std::numeric_limits<double>::infinity());
  /// kNone if p is a valid node of t (no site nearer), else the nearest intruding site.
  std::size_t intruder(Vec2 p, const Triple& t);
  /// Adds (or merges) a validated node whose nearest sites are at distance dist.
  std::size_t add_node(Vec2 p, double dist);
  /// add_node() for the point of the last intruder() call that found no intruder: the tie list
  /// comes from the distances intruder() kept (close_).
  std::size_t add_node_after_intruder(Vec2 p, double dist);
  std::size_t push_node(Node n);
  /// The lowest-index node within merge_distance of p, or kNone.
  std::size_t find_node_within_merge(Vec2 p) const;
  void seed_nodes();
  void seed_triples(std::span<const std::size_t> labels, Vec2 seed);
  void try_triple(Triple t, Vec2 seed, int depth);

  // --- boundary -------------------------------------------------------------------------------
  void scan_boundary();

  // --- tracing --------------------------------------------------------------------------------
  void make_node_ends(std::size_t node);
  void make_bnode_end(std::size_t bnode);
  bool correct(Vec2& p, std::size_t a, std::size_t b);
  /// Puts p back on the (a, b) bisector along the unit direction n, moving it at most h.
  /// With `at`, also gives max(d_a, d_b) and site_grad(a) - site_grad(b) at the result (the
  /// values the march would otherwise compute again there).
  struct AcrossResult {
    double dab = 0.0;
    Vec2 grad_diff;
  };
  /// Newton starts at p + s0 n (a prediction of where the bisector crosses the line).
  bool correct_across(Vec2& p, Vec2 n, double h, std::size_t a, std::size_t b,
                      AcrossResult* at = nullptr, double* dab = nullptr, double s0 = 0.0);
  ArcResult trace(const End& e);
  std::size_t arrive_boundary(Vec2 inside, Vec2 outside, std::size_t a, std::size_t b);
  void mark_arrival(std::size_t node, Pair pair, Vec2 from);
  /// Traces every arc not traced yet, from every node and boundary node (new nodes included);
  /// with `only`, just the arcs whose pair of sites is in it.
  void trace_all(const std::unordered_set<std::uint64_t>* only = nullptr);
  void ensure_ends(std::size_t node);

  // --- completeness certificate (ElvdMode::certified) ------------------------------------------
  /// The pairs of sites with an odd number of arc ends (nodes and boundary nodes listing both),
  /// sorted; fills ends_of_pair_.
  void odd_pairs(std::vector<std::uint64_t>& odd);
  struct ArcNeighbours {
    std::size_t intruder = kNone;  // the nearest site nearer than a and b, or kNone
    std::size_t m = kNone;         // else the nearest other site, if its gap is below the cap
    double g = 0.0;                // its gap d_m - max(d_a, d_b), or the cap
  };
  /// The sites around a point q of the (a, b) bisector that matter to the march (grid query).
  ArcNeighbours arc_neighbours(Vec2 q, std::size_t a, std::size_t b, double cap);
  /// The same with dab = max(d_a, d_b) at q already known.
  ArcNeighbours arc_neighbours(Vec2 q, std::size_t a, std::size_t b, double cap, double dab);
  /// True if some site other than a and b is nearer at q than dab = max(d_a, d_b) (that is,
  /// arc_neighbours(q, a, b, 0, dab).intruder != kNone; stops at the first one).
  bool has_intruder(Vec2 q, std::size_t a, std::size_t b, double dab);
  /// A march from a crossing X of two site segments (probe_crossings) also stops where it comes
  /// back to X: the arc is then a loop from X to X.
  struct MarchHome {
    Vec2 x;                 // the crossing
    double radius = 0.0;    // no node within it of x
    bool left = false;      // the march has been farther than radius from x
    bool returned = false;  // it came back: a chord passed within radius of x
    Vec2 arrival;           // the direction from x of the ray it came back on (when returned)
  };
  /// Follows the (a, b) arc from one of its ends with a cheap march and adds the node it ends at.
  void probe_arc(Vec2 start, Vec2 dir, std::size_t a, std::size_t b, double h = 0.02,
                 MarchHome* home = nullptr);
  /// Newton on t from seed, re-solved with an intruder in place of t[2] (up to 3 times); adds the
  /// node if valid. True if a node was added or found.
  bool settle_node(Triple t, Vec2 seed);
  /// certify(): more solves of a triple whose three segments cross almost at one point and whose
  /// three pairs are all odd (each triple once per run). True if it added a node.
  bool probe_concurrent_crossings(const std::vector<std::uint64_t>& odd);
  /// Marches the four arcs leaving every crossing of two site segments inside the bounds.
  void probe_crossings();
  /// Marches the region boundary of every site inside the bounds with no node or boundary node.
  void probe_lonely_sites();
  /// True if the (a, b) arc leaving the crossing X along v seems to end at a known node.
  bool arc_reaches_known_node(Vec2 x, Vec2 v, double g0, std::size_t a, std::size_t b,
                              const std::vector<std::size_t>& ends);
  void certify();

  std::vector<Site> s_;
  SiteGrid grid_;
  Bounds b_;
  ElvdOptions opt_;
  std::size_t evals_ = 0;
  bool complete_ = true;
  std::vector<Node> nodes_;
  std::vector<BNode> bnodes_;
  std::vector<End> ends_;
  std::vector<std::vector<std::size_t>> node_ends_;  // ends of each node
  std::vector<char> ends_made_;                      // ends_made_[i]: node_ends_[i] is filled
  std::size_t ends_made_for_ = 0;    // nodes_[0 .. ends_made_for_) were passed to ensure_ends
  std::size_t bnodes_with_end_ = 0;  // bnodes_[0 .. bnodes_with_end_) have their end
  // Arc ends of each pair of sites (odd_pairs()): node index, or kBnodeFlag | boundary node index.
  // Sorted (pair key, end) entries.
  std::vector<std::pair<std::uint64_t, std::size_t>> ends_of_pair_;
  std::vector<std::pair<std::uint64_t, std::size_t>> ends_scratch_;  // odd_pairs()' sort buffer
  std::vector<std::size_t> ends_count_;                              // and its counts
  /// The ends of a pair recorded by the last odd_pairs() call.
  void ends_of(std::uint64_t key, std::vector<std::size_t>& out) const {
    out.clear();
    auto it = std::lower_bound(ends_of_pair_.begin(), ends_of_pair_.end(),
                               std::make_pair(key, std::size_t{0}));
    for (; it != ends_of_pair_.end() && it->first == key; ++it) out.push_back(it->second);
  }
  // Nodes hashed for the merge test (above kNodeHashMin nodes): cells a little over twice
  // merge_distance, so that a query within merge_distance meets at most 2 x 2 cells.
  NodeCellHash node_hash_{2.0 * (1.0 + 1e-6) * opt_.merge_distance};
  struct CloseSite {
    std::size_t l;
    double d;
  };
  std::vector<CloseSite> close_;  // sites near the tie distance at the last intruder() point
  double close_keep_ = 0.0;       // close_ holds every site l with d(l, p) <= close_keep_
  // Per triple: the newest of its solutions in solutions_ (linked by `next`), and whether it was
  // solved from its centroid.
  TripleTable triples_;
  struct Solution {
    Vec2 p;
    std::size_t next;
  };
  std::vector<Solution> solutions_;
  std::set<Triple> concurrent_tried_;  // triples probe_concurrent_crossings() solved again
  double seed_margin_ = 2.0;           // seeds farther outside the bounds than this are skipped
  /// Newton iterates farther outside the bounds than twice the seed margin are abandoned: a
  /// node must lie inside the bounds, and the solutions used to seed flips come from seeds
  /// within seed_margin_ of them (a diverging solve walks off at 2 m per iteration otherwise).
  bool inside_solve_box(Vec2 p) const {
    const double m = 8.0 * seed_margin_;
    return p.x >= b_.xmin - m && p.x <= b_.xmax + m && p.y >= b_.ymin - m && p.y <= b_.ymax + m;
  }
  struct Arc {
    Pair pair;
    std::size_t from_node, to_node;
    std::vector<Vec2> points;
  };
  std::vector<Arc> arcs_;
  // Reused buffers of trace() (one arc at a time).
  std::vector<char> scratch_tie_;
  std::vector<double> scratch_ga_, scratch_gb_;
  struct NearSite {
    std::size_t l;
    double gap, rate, curv;
  };
  std::vector<NearSite> scratch_near_;
};

}  // namespace tacit::elvd_detail
