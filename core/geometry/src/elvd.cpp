#include "tacit/core/elvd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <boost/polygon/voronoi.hpp>

#include "geometry_util.hpp"
#include "tacit/core/point_voronoi.hpp"

namespace tacit {
namespace {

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
Pair ordered(std::size_t a, std::size_t b) {
  return a < b ? Pair{a, b} : Pair{b, a};
}
/// Key of an (unordered) pair of internal site ids.
std::uint64_t pair_key(Pair p) {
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
std::optional<std::pair<Vec2, Vec2>> common_zero_set(const Site& A, const Site& B) {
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

Vec2 closest_on_segment(Vec2 p, Vec2 s0, Vec2 s1) {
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
  void build(const std::vector<Site>& s) {
    n_ = s.size();
    enabled_ = n_ > kGridMinSites;
    if (!enabled_) return;
    mid_.resize(n_);
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t i = 0; i < n_; ++i) {
      mid_[i] = (s[i].a + s[i].b) * 0.5;
      max_sep_ = std::max(max_sep_, s[i].sep);
      x0 = std::min(x0, mid_[i].x);
      x1 = std::max(x1, mid_[i].x);
      y0 = std::min(y0, mid_[i].y);
      y1 = std::max(y1, mid_[i].y);
    }
    origin_ = {x0, y0};
    cell_ = std::max({std::sqrt((x1 - x0) * (y1 - y0) / static_cast<double>(n_)), 1e-3,
                      (std::max(x1 - x0, y1 - y0)) / 256.0});
    nx_ = static_cast<int>((x1 - x0) / cell_) + 1;
    ny_ = static_cast<int>((y1 - y0) / cell_) + 1;
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (std::size_t i = 0; i < n_; ++i) ++start_[cell_of(mid_[i]) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(n_);
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n_; ++i) items_[fill[cell_of(mid_[i])]++] = i;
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
    auto clampi = [](double v, int hi) {
      return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(hi)));
    };
    const int ix0 = clampi((p.x - r - origin_.x) / cell_, nx_ - 1);
    const int ix1 = clampi((p.x + r - origin_.x) / cell_, nx_ - 1);
    const int iy0 = clampi((p.y - r - origin_.y) / cell_, ny_ - 1);
    const int iy1 = clampi((p.y + r - origin_.y) / cell_, ny_ - 1);
    const double r2 = r * r * (1.0 + 1e-12) + 1e-18;
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
        for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
          const std::size_t i = items_[k];
          if ((mid_[i] - p).squared_norm() <= r2) f(i);
        }
      }
    }
  }

  /// The three nearest sites at p, exactly as a scan of all sites in index order would find them
  /// (ties to the lowest index). Visits grid rings around p's cell and stops once no unvisited
  /// site can be nearer than the current third: after rings 0..r every unvisited midpoint M is at
  /// least r * cell from p (p's own cell, clamped, is ring 0), so by d(P, s) >= 2 |P - M| - |F F'|
  /// (triangle inequality: |PF| + |PF'| >= |2P - F - F'| = 2 |P - M|) its distance is at least
  /// 2 r cell - max |F F'|.
  template <class Dist, class Visit>
  void for_nearest(Vec2 p, Dist&& bound_reached, Visit&& f) const {
    auto clampi = [](double v, int hi) {
      return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(hi)));
    };
    const int cx = clampi((p.x - origin_.x) / cell_, nx_ - 1);
    const int cy = clampi((p.y - origin_.y) / cell_, ny_ - 1);
    const int rmax = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    for (int r = 0; r <= rmax; ++r) {
      for (int iy = std::max(cy - r, 0); iy <= std::min(cy + r, ny_ - 1); ++iy) {
        const bool edge_row = iy == cy - r || iy == cy + r;
        for (int ix = std::max(cx - r, 0); ix <= std::min(cx + r, nx_ - 1); ++ix) {
          if (!edge_row && ix != cx - r && ix != cx + r) {
            ix = cx + r - 1;  // interior of the ring: visited before; jump to its right edge
            continue;
          }
          const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
          for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
        }
      }
      // 1e-9 relative slack for the rounding of the cell index.
      if (bound_reached(2.0 * r * cell_ * (1.0 - 1e-9) - max_sep_ - 1e-12)) return;
    }
  }
  bool enabled() const { return enabled_; }

 private:
  std::size_t cell_of(Vec2 m) const {
    const int ix = std::clamp(static_cast<int>((m.x - origin_.x) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>((m.y - origin_.y) / cell_), 0, ny_ - 1);
    return static_cast<std::size_t>(iy) * nx_ + ix;
  }
  std::size_t n_ = 0;
  bool enabled_ = false;
  std::vector<Vec2> mid_;
  double max_sep_ = 0.0, cell_ = 1.0;
  Vec2 origin_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_, items_;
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
    auto visit = [&](std::size_t i) {
      // d(p, s) >= 2 |p - M| - |F F'|: a site whose bound exceeds the third distance cannot
      // enter (squared comparison, with slack for rounding).
      const Site& si = s_[i];
      const double reach = t.d3 + si.sep;
      if (4.0 * (p - si.mid).squared_norm() > reach * reach * (1.0 + 1e-9) + 1e-12) return;
      ++evals_;
      const double di = site_dist(si, p);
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
      for (std::size_t i = 0; i < s_.size(); ++i) visit(i);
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
  /// beyond 2 x radius are abandoned early).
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
  static std::uint64_t node_cell_key(long long ix, long long iy);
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
  bool correct_across(Vec2& p, Vec2 n, double h, std::size_t a, std::size_t b);
  ArcResult trace(const End& e);
  std::size_t arrive_boundary(Vec2 inside, Vec2 outside, std::size_t a, std::size_t b);
  void mark_arrival(std::size_t node, Pair pair, Vec2 from);
  /// Traces every arc not traced yet, from every node and boundary node (new nodes included);
  /// with `only`, just the arcs whose pair of sites is in it.
  void trace_all(const std::unordered_set<std::uint64_t>* only = nullptr);
  void ensure_ends(std::size_t node);

  // --- completeness certificate (certify_nodes) ------------------------------------------------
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
  /// Follows the (a, b) arc from one of its ends with a cheap march and adds the node it ends at.
  void probe_arc(Vec2 start, Vec2 dir, std::size_t a, std::size_t b, double h = 0.02);
  /// Newton on t from seed, re-solved with an intruder in place of t[2] (up to 3 times); adds the
  /// node if valid. True if a node was added or found.
  bool settle_node(Triple t, Vec2 seed);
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
  /// The ends of a pair recorded by the last odd_pairs() call.
  void ends_of(std::uint64_t key, std::vector<std::size_t>& out) const {
    out.clear();
    auto it = std::lower_bound(ends_of_pair_.begin(), ends_of_pair_.end(),
                               std::make_pair(key, std::size_t{0}));
    for (; it != ends_of_pair_.end() && it->first == key; ++it) out.push_back(it->second);
  }
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> node_cells_;  // merge_distance cells
  struct CloseSite {
    std::size_t l;
    double d;
  };
  std::vector<CloseSite> close_;  // sites near the tie distance at the last intruder() point
  // Solutions of each triple: tried_[key] is the newest in solutions_, linked by `next`.
  std::unordered_map<std::uint64_t, std::size_t> tried_;
  struct Solution {
    Vec2 p;
    std::size_t next;
  };
  std::vector<Solution> solutions_;
  double seed_margin_ = 2.0;  // seeds farther outside the bounds than this are skipped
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

// ------------------------------------------------------------------------------------------------
// Nodes: Newton on d_a = d_b = d_c.

std::optional<Vec2> Builder::solve_triple(const Triple& t, Vec2 seed, double radius) {
  const Site& A = s_[t[0]];
  const Site& B = s_[t[1]];
  const Site& C = s_[t[2]];
  Vec2 p = seed, ga, gb, gc;
  auto residual = [&](Vec2 q, double& r1, double& r2) {
    evals_ += 3;
    const double da = site_dist_grad(A, q, ga);
    r1 = da - site_dist_grad(B, q, gb);
    r2 = da - site_dist_grad(C, q, gc);
  };
  double r1, r2;
  residual(p, r1, r2);
  for (int it = 0; it < 60; ++it) {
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
    // Backtracking on the residual norm (the gradients of the accepted point are kept).
    double lambda = 1.0;
    double q1, q2;
    Vec2 q = p + step;
    residual(q, q1, q2);
    while (std::max(std::abs(q1), std::abs(q2)) >= norm && lambda > 1e-4) {
      lambda *= 0.5;
      q = p + step * lambda;
      residual(q, q1, q2);
    }
    if (lambda <= 1e-4) return std::nullopt;
    p = q;
    r1 = q1;
    r2 = q2;
    if (!is_finite(p) || !inside_solve_box(p) || len(p - seed) > 2.0 * radius) {
      return std::nullopt;
    }
  }
  if (std::max(std::abs(r1), std::abs(r2)) < 1e-9 && len(p - seed) <= radius) return p;
  return std::nullopt;
}

std::size_t Builder::intruder(Vec2 p, const Triple& t) {
  const double d0 = d(t[0], p), d1 = d(t[1], p), d2 = d(t[2], p);
  const double dt = (d0 + d1 + d2) / 3.0;
  // Every site within the tie tolerance of dt is kept for add_node(), which then needs no second
  // proximity query (the tie list of a node is {l : d(l, p) <= dist + kTieList}, dist = d0, and
  // |d0 - dt| < 1e-9 for a solved triple, so dt + 2 kTieList covers it).
  close_.clear();
  close_.push_back({t[0], d0});
  close_.push_back({t[1], d1});
  close_.push_back({t[2], d2});
  const double keep = dt + 2.0 * kTieList;
  std::size_t worst = kNone;
  double worst_d = dt - kTie;
  grid_.for_within(p, keep, [&](std::size_t l) {
    if (l == t[0] || l == t[1] || l == t[2]) return;
    // d(p, l) >= 2 |p - M_l| - |F F'|_l > keep: neither kept nor an intruder (worst_d < keep).
    const double reach = keep + s_[l].sep;
    if (4.0 * (p - s_[l].mid).squared_norm() > reach * reach * (1.0 + 1e-9) + 1e-12) return;
    const double dl = d(l, p);
    if (dl <= keep) close_.push_back({l, dl});
    if (dl < worst_d || (dl == worst_d && worst != kNone && l < worst)) {
      worst_d = dl;
      worst = l;
    }
  });
  return worst;
}

std::uint64_t Builder::node_cell_key(long long ix, long long iy) {
  return (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint64_t>(iy & 0xffffffffLL);
}

std::size_t Builder::find_node_within_merge(Vec2 p) const {
  if (nodes_.size() <= kNodeHashMin) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (len(nodes_[i].p - p) <= opt_.merge_distance) return i;
    }
    return kNone;
  }
  // Nodes are hashed by cells of merge_distance: a node within merge_distance of p lies in one of
  // the 3 x 3 cells around p's. The lowest index wins (as the scan above would find).
  const double c = opt_.merge_distance;
  const long long ix = static_cast<long long>(std::floor(p.x / c));
  const long long iy = static_cast<long long>(std::floor(p.y / c));
  std::size_t best = kNone;
  for (long long dy = -1; dy <= 1; ++dy) {
    for (long long dx = -1; dx <= 1; ++dx) {
      const auto it = node_cells_.find(node_cell_key(ix + dx, iy + dy));
      if (it == node_cells_.end()) continue;
      for (std::size_t i : it->second) {
        if (i < best && len(nodes_[i].p - p) <= opt_.merge_distance) best = i;
      }
    }
  }
  return best;
}

std::size_t Builder::add_node_after_intruder(Vec2 p, double dist) {
  if (find_node_within_merge(p) != kNone) return add_node(p, dist);
  Node n;
  n.p = p;
  n.d = dist;
  for (const CloseSite& c : close_) {
    if (c.d <= dist + kTieList) n.tie.push_back(c.l);
  }
  return push_node(std::move(n));
}

std::size_t Builder::push_node(Node n) {
  std::sort(n.tie.begin(), n.tie.end());
  nodes_.push_back(std::move(n));
  node_ends_.emplace_back();
  ends_made_.push_back(0);
  const double c = opt_.merge_distance;
  auto hash = [&](std::size_t i) {
    node_cells_[node_cell_key(static_cast<long long>(std::floor(nodes_[i].p.x / c)),
                              static_cast<long long>(std::floor(nodes_[i].p.y / c)))]
        .push_back(i);
  };
  if (nodes_.size() == kNodeHashMin + 1) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) hash(i);  // the hash starts here
  } else if (nodes_.size() > kNodeHashMin + 1) {
    hash(nodes_.size() - 1);
  }
  return nodes_.size() - 1;
}

std::size_t Builder::add_node(Vec2 p, double dist) {
  const double tol = kTieList;
  if (const std::size_t i = find_node_within_merge(p); i != kNone) {
    // Same node found again (e.g. from another triple of a >= 4-site node): merge site lists.
    Node& n = nodes_[i];
    grid_.for_within(p, n.d + tol, [&](std::size_t l) {
      if (std::abs(d(l, p) - n.d) <= tol && !std::binary_search(n.tie.begin(), n.tie.end(), l)) {
        n.tie.insert(std::upper_bound(n.tie.begin(), n.tie.end(), l), l);
      }
    });
    return i;
  }
  Node n;
  n.p = p;
  n.d = dist;
  grid_.for_within(p, dist + tol, [&](std::size_t l) {
    const double dl = d(l, p);
    if (dl <= dist + tol) n.tie.push_back(l);
  });
  return push_node(std::move(n));
}

void Builder::try_triple(Triple t, Vec2 seed, int depth) {
  std::sort(t.begin(), t.end());
  if (t[0] == t[1] || t[1] == t[2]) return;
  // Only a solution near its seed is a local repair of the seed diagram: one farther from the
  // seed than the triple's own extent (the farthest segment midpoint plus the longest segment)
  // belongs to another part of the diagram, where its own seeds find it; following it sends the
  // flips below wandering across the whole diagram.
  auto solve_near = [&](Vec2 from) {
    double reach = 0.0, sep = 0.0;
    for (std::size_t i : t) {
      reach = std::max(reach, len(from - s_[i].mid));
      sep = std::max(sep, s_[i].sep);
    }
    return solve_triple(t, from, reach + sep);
  };
  std::optional<Vec2> p = solve_near(seed);
  if (!p) {
    // Second chance from the centroid of the three segment midpoints.
    Vec2 c{};
    for (std::size_t i : t) c += (s_[i].a + s_[i].b) * 0.5;
    p = solve_near(c / 3.0);
    if (!p) return;
  }
  // A triple can have several equidistant points (e.g. a site whose region is squeezed between
  // two others has two nodes with them), so it is solved from every seed; a (triple, solution)
  // seen before is not processed again, which also ends flip cycles.
  const auto [head, fresh] = tried_.try_emplace(
      (static_cast<std::uint64_t>(t[0]) << 42) | (static_cast<std::uint64_t>(t[1]) << 21) | t[2],
      kNone);
  for (std::size_t k = head->second; k != kNone; k = solutions_[k].next) {
    if (len(solutions_[k].p - *p) < 1e-6) return;
  }
  solutions_.push_back({*p, head->second});
  head->second = solutions_.size() - 1;
  const std::size_t bad = intruder(*p, t);
  if (bad == kNone) {
    if (b_.strictly_contains(*p)) add_node_after_intruder(*p, d(t[0], *p));
    return;
  }
  // The triple's equidistant point is inside another site's region: the diagram is locally
  // different from the seed's ("flip"). Try the triples that include the intruder.
  if (depth >= 6) return;
  try_triple({bad, t[1], t[2]}, *p, depth + 1);
  try_triple({t[0], bad, t[2]}, *p, depth + 1);
  try_triple({t[0], t[1], bad}, *p, depth + 1);
}

void Builder::seed_triples(std::span<const std::size_t> labels, Vec2 seed) {
  const Vec2 lo{b_.xmin - seed_margin_, b_.ymin - seed_margin_};
  const Vec2 hi{b_.xmax + seed_margin_, b_.ymax + seed_margin_};
  if (seed.x < lo.x || seed.x > hi.x || seed.y < lo.y || seed.y > hi.y) return;
  const std::size_t m = std::min<std::size_t>(labels.size(), 6);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        try_triple({labels[i], labels[j], labels[k]}, seed, 0);
      }
    }
  }
}

void Builder::seed_nodes() {
  // Generators: the midpoint of every site's segment (the point itself for a point site; for a
  // segment longer than kGeneratorSpacing, the midpoints of its pieces of at most that length),
  // labelled with their site: far away, d(P, s) behaves like 2 |P - M| - f. The point Voronoi
  // vertices (Delaunay circumcentres) of the generators that touch >= 3 different sites give
  // seeds and triples for Newton. Seeds need not be complete: tracing (below) walks from every
  // node and boundary node and finds the rest.
  std::vector<Vec2> gen;
  std::vector<std::size_t> label;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    seed_margin_ = std::max(seed_margin_, 2.0 + s_[i].sep);
    const int k = s_[i].point ? 0 : static_cast<int>(std::ceil(s_[i].sep / kGeneratorSpacing));
    for (int j = 0; j < std::max(k, 1); ++j) {
      gen.push_back(s_[i].a + (s_[i].b - s_[i].a) * ((j + 0.5) / std::max(k, 1)));
      label.push_back(i);
    }
  }
  if (gen.size() <= kBruteForceDelaunay) {
    // Few generators (a typical match): empty-circumcircle test on all triples is cheaper than
    // building Boost's diagram.
    const std::size_t g = gen.size();
    for (std::size_t i = 0; i < g; ++i) {
      for (std::size_t j = i + 1; j < g; ++j) {
        if (label[j] == label[i]) continue;
        for (std::size_t k = j + 1; k < g; ++k) {
          if (label[k] == label[i] || label[k] == label[j]) continue;
          const Vec2 ab = gen[j] - gen[i], ac = gen[k] - gen[i];
          const double den = 2.0 * ab.cross(ac);
          if (std::abs(den) < 1e-12) continue;
          const double ab2 = ab.squared_norm(), ac2 = ac.squared_norm();
          const Vec2 c =
              gen[i] + Vec2{(ac.y * ab2 - ab.y * ac2) / den, (ab.x * ac2 - ac.x * ab2) / den};
          const double r2 = (c - gen[i]).squared_norm() * (1.0 - 1e-12);
          bool empty = true;
          for (std::size_t l = 0; l < g && empty; ++l) {
            if (l != i && l != j && l != k && (gen[l] - c).squared_norm() < r2) empty = false;
          }
          if (!empty) continue;
          std::size_t ids[3] = {label[i], label[j], label[k]};
          std::sort(ids, ids + 3);
          seed_triples(ids, c);
          if (!budget_left()) {
            complete_ = false;
            return;
          }
        }
      }
    }
    return;
  }

  using IPoint = boost::polygon::point_data<std::int32_t>;
  constexpr double kScale = 1.0 / kPointVoronoiResolution;
  std::vector<std::pair<IPoint, std::size_t>> ig;
  for (std::size_t i = 0; i < gen.size(); ++i) {
    ig.emplace_back(IPoint(static_cast<std::int32_t>(std::llround(gen[i].x * kScale)),
                           static_cast<std::int32_t>(std::llround(gen[i].y * kScale))),
                    label[i]);
  }
  std::sort(ig.begin(), ig.end(), [](const auto& x, const auto& y) {
    if (x.first.x() != y.first.x()) return x.first.x() < y.first.x();
    if (x.first.y() != y.first.y()) return x.first.y() < y.first.y();
    return x.second < y.second;
  });
  std::vector<IPoint> pts;
  std::vector<std::size_t> label_begin;  // labels of pts[k]: ig[label_begin[k] .. [k+1])
  for (std::size_t k = 0; k < ig.size(); ++k) {
    if (pts.empty() || !(pts.back() == ig[k].first)) {
      pts.push_back(ig[k].first);
      label_begin.push_back(k);
    }
  }
  label_begin.push_back(ig.size());
  if (pts.size() < 3) return;

  boost::polygon::voronoi_diagram<double> vd;
  boost::polygon::construct_voronoi(pts.begin(), pts.end(), &vd);
  std::vector<std::size_t> labels;
  for (const auto& v : vd.vertices()) {
    labels.clear();
    const auto* e = v.incident_edge();
    do {
      const std::size_t k = e->cell()->source_index();
      for (std::size_t q = label_begin[k]; q < label_begin[k + 1]; ++q) {
        labels.push_back(ig[q].second);
      }
      e = e->rot_next();
    } while (e != v.incident_edge());
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    if (labels.size() < 3) continue;
    seed_triples(labels, {v.x() / kScale, v.y() / kScale});
    if (!budget_left()) {
      complete_ = false;
      return;
    }
  }
}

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
        if ((it.n0.d2 - it.n0.d1) + (it.n1.d2 - it.n1.d1) > kLipschitz * l * 1.001) continue;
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

// ------------------------------------------------------------------------------------------------
// Tracing.

bool Builder::correct(Vec2& p, std::size_t a, std::size_t b) {
  const Site& A = s_[a];
  const Site& B = s_[b];
  Vec2 ga, gb;
  for (int it = 0; it < 12; ++it) {
    evals_ += 2;
    const double g = site_dist_grad(A, p, ga) - site_dist_grad(B, p, gb);
    if (std::abs(g) < kSolveTol) return true;
    const Vec2 gr = ga - gb;
    const double g2 = gr.squared_norm();
    if (!(g2 > 1e-20)) return false;
    p -= gr * (g / g2);
  }
  evals_ += 2;
  return std::abs(site_dist(A, p) - site_dist(B, p)) < 1e-9;
}

bool Builder::correct_across(Vec2& p, Vec2 n, double h, std::size_t a, std::size_t b) {
  // 1-D Newton on g(s) = d_a(p + s n) - d_b(p + s n). Unlike correct() it converges fast near a
  // crossing of the two segments too, where grad g vanishes and the bisector is singular.
  const Site& A = s_[a];
  const Site& B = s_[b];
  Vec2 ga, gb;
  double s = 0.0;
  for (int it = 0; it < 10; ++it) {
    evals_ += 2;
    const Vec2 q = p + n * s;
    const double g = site_dist_grad(A, q, ga) - site_dist_grad(B, q, gb);
    if (std::abs(g) < 1e-9) {  // a march point, not a result: 1e-9 m of distance is plenty
      p = q;
      return true;
    }
    const double slope = (ga - gb).dot(n);
    if (!(std::abs(slope) > 1e-12)) return false;
    s -= g / slope;
    if (!(std::abs(s) <= h)) return false;  // not near the predicted point
  }
  return false;
}

void Builder::make_node_ends(std::size_t ni) {
  const Node n = nodes_[ni];
  // Probe radius: small against the gaps of the sites not tied at the node (so no other site can
  // enter between the node and the probe), and against the distance to other nodes.
  constexpr double kMaxProbe = 0.02;
  double rho = kMaxProbe;
  grid_.for_within(n.p, n.d + kMaxProbe * kLipschitz / kStepSafety, [&](std::size_t l) {
    if (std::binary_search(n.tie.begin(), n.tie.end(), l)) return;
    rho = std::min(rho, kStepSafety * (d(l, n.p) - n.d) / kLipschitz);
  });
  for (std::size_t j = 0; j < nodes_.size(); ++j) {
    if (j != ni) rho = std::min(rho, 0.3 * len(nodes_[j].p - n.p));
  }
  rho = std::max(rho, 1e-8);
  for (std::size_t x = 0; x < n.tie.size(); ++x) {
    for (std::size_t y = x + 1; y < n.tie.size(); ++y) {
      const std::size_t a = n.tie[x], b = n.tie[y];
      const Vec2 g = site_grad(s_[a], n.p) - site_grad(s_[b], n.p);
      if (!(g.squared_norm() > 1e-16)) continue;
      const Vec2 t = unit_or_zero(perp(g));
      for (double sign : {1.0, -1.0}) {
        Vec2 q = n.p + t * (sign * rho);
        if (!correct(q, a, b)) continue;
        // The branch exists if a and b are the two nearest sites there.
        const double da = d(a, q);
        bool nearest_pair = true;
        grid_.for_within(q, da, [&](std::size_t l) {
          if (nearest_pair && l != a && l != b && d(l, q) <= da) nearest_pair = false;
        });
        if (!nearest_pair || !b_.strictly_contains(q)) continue;
        const Vec2 dir = unit_or_zero(q - n.p);
        bool dup = false;
        for (std::size_t e : node_ends_[ni]) {
          if (ends_[e].pair == Pair{a, b} && ends_[e].dir.dot(dir) > 0.9999) dup = true;
        }
        if (dup) continue;
        node_ends_[ni].push_back(ends_.size());
        ends_.push_back({q, dir, Pair{a, b}, ni, kNone, false, false});
      }
    }
  }
}

void Builder::make_bnode_end(std::size_t bi) {
  const BNode& bn = bnodes_[bi];
  const Vec2 g = site_grad(s_[bn.pair[0]], bn.p) - site_grad(s_[bn.pair[1]], bn.p);
  Vec2 t = unit_or_zero(perp(g));
  if (t.dot(bn.inward) < 0.0) t = -t;
  ends_.push_back({bn.p, t, bn.pair, kNone, bi, false, false});
}

std::size_t Builder::arrive_boundary(Vec2 inside, Vec2 outside, std::size_t a, std::size_t b) {
  // Exit point of the chord, then the exact crossing on that side by bisection.
  const Vec2 dv = outside - inside;
  const auto clip = clip_to_bounds(inside, dv, 0.0, 1.0, b_);
  Vec2 x = clip ? inside + dv * clip->second : inside;
  const Pair pair = ordered(a, b);
  const double h = len(dv);
  std::size_t best = kNone;
  double best_d = std::max(2.0 * h, 1e-3);
  for (std::size_t i = 0; i < bnodes_.size(); ++i) {
    if (bnodes_[i].pair != pair) continue;
    const double dd = len(bnodes_[i].p - x);
    if (dd < best_d) {
      best_d = dd;
      best = i;
    }
  }
  if (best != kNone) return best;
  // The scan did not see this crossing (a region touching the bounds over less than its
  // tolerance): add it. Side and its direction from the exit point.
  Vec2 inward{0, 1}, u{1, 0};
  const double dist_side[4] = {x.y - b_.ymin, b_.xmax - x.x, b_.ymax - x.y, x.x - b_.xmin};
  const int side = static_cast<int>(std::min_element(dist_side, dist_side + 4) - dist_side);
  const Vec2 inw[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
  inward = inw[side];
  u = perp(inward);
  auto clamp = [&](Vec2 p) {
    return Vec2{std::clamp(p.x, b_.xmin, b_.xmax), std::clamp(p.y, b_.ymin, b_.ymax)};
  };
  x = clamp(x);
  Vec2 lo = clamp(x - u * (2.0 * h)), hi = clamp(x + u * (2.0 * h));
  double glo = d(a, lo) - d(b, lo), ghi = d(a, hi) - d(b, hi);
  if ((glo <= 0.0) != (ghi <= 0.0)) {
    for (int k = 0; k < 60; ++k) {
      const Vec2 mid = (lo + hi) * 0.5;
      const double gm = d(a, mid) - d(b, mid);
      if ((gm <= 0.0) == (glo <= 0.0)) {
        lo = mid;
        glo = gm;
      } else {
        hi = mid;
      }
    }
    x = (lo + hi) * 0.5;
  }
  bnodes_.push_back({x, pair, inward});
  return bnodes_.size() - 1;
}

ArcResult Builder::trace(const End& e) {
  ArcResult r;
  const std::size_t a = e.pair[0], b = e.pair[1];
  const std::size_t n = s_.size();
  const Vec2 origin = e.node != kNone ? nodes_[e.node].p : bnodes_[e.bnode].p;
  std::vector<char>& start_tie = scratch_tie_;
  start_tie.assign(n, 0);
  if (e.node != kNone) {
    for (std::size_t l : nodes_[e.node].tie) start_tie[l] = 1;
  }
  r.points.reserve(32);
  r.points.push_back(origin);
  Vec2 p = e.start, t = e.dir;
  if (e.node != kNone) r.points.push_back(p);
  const auto singular = common_zero_set(s_[a], s_[b]);

  // The sites that can limit a step: those with gap_l = d_l - d_a < refresh (found through the
  // grid), with exact gap, its rate of change along the tangent and a curvature bound for the
  // quadratic step rule below. Any other site has gap >= refresh and allows steps up to
  // 0.2 x refresh; refresh follows the step length, so steps can grow by at most that factor.
  double refresh = 12.0 * opt_.max_step;
  std::vector<NearSite>& near = scratch_near_;
  double curv_a = 0.0, curv_b = 0.0;
  double gmin = 0.0;        // gap of the returned site
  double near_bound = 0.0;  // every site not in `near` has a gap >= this
  auto update = [&](Vec2 q, Vec2 tq) {
    near_bound = refresh;
    Vec2 ga_q, gb_q, gl;
    evals_ += 2;
    const double da = site_dist_grad_curv(s_[a], q, ga_q, curv_a);
    site_dist_grad_curv(s_[b], q, gb_q, curv_b);
    std::size_t m = kNone;
    gmin = std::numeric_limits<double>::infinity();
    near.clear();
    grid_.for_within(q, da + refresh, [&](std::size_t l) {
      if (l == a || l == b) return;
      ++evals_;
      double cl;
      const double v = site_dist_grad_curv(s_[l], q, gl, cl) - da;
      if (!(v < refresh)) return;
      near.push_back({l, v, (gl - ga_q).dot(tq), cl});
      if (v < gmin) {
        gmin = v;
        m = l;
      }
    });
    return m;
  };
  // Gaps at q into out (for the rare certifications): exact below cap, cap (a lower bound) for
  // the sites the grid rules out; returns the argmin.
  auto full_gaps = [&](Vec2 q, std::vector<double>& out, double cap) {
    out.assign(n, cap);
    const double da = d(a, q);
    std::size_t m = kNone;
    grid_.for_within(q, da + cap, [&](std::size_t l) {
      if (l == a || l == b) return;
      out[l] = std::min(cap, d(l, q) - da);
      if (m == kNone || out[l] < out[m]) m = l;
    });
    return m;
  };
  // Finishes the arc at node (a, b, m) solved from q; true on success.
  auto finish_at_node = [&](std::size_t m, Vec2 q) {
    const auto x = solve_triple({a, b, m}, q);
    if (!x || !b_.strictly_contains(*x)) return false;
    if (intruder(*x, {a, b, m}) != kNone) return false;
    const std::size_t ni = add_node(*x, d(a, *x));
    r.points.push_back(nodes_[ni].p);
    r.to_node = ni;
    r.ok = true;
    return true;
  };

  auto focus_scale = [&](Vec2 q) {
    double r = std::numeric_limits<double>::infinity();
    for (const Site* st : {&s_[a], &s_[b]}) {
      if (!st->point) r = std::min({r, len(q - st->a), len(q - st->b)});
    }
    return r;
  };
  std::size_t m = update(p, t);
  double kappa = 0.0;  // curvature of the arc, estimated from the last step
  std::size_t prev_m = kNone;
  double prev_gm = 0.0, last_moved = 0.0;
  std::size_t last_try_site = kNone;
  double last_try_gap = 0.0;
  std::vector<double>& ga = scratch_ga_;  // scratch for certifications
  std::vector<double>& gb = scratch_gb_;
  const Vec2 out_normal[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  // A bisector arc inside the bounds is far shorter than this; longer means the trace is lost
  // (e.g. circling a closed loop).
  const double max_length = 50.0 * ((b_.xmax - b_.xmin) + (b_.ymax - b_.ymin));
  double length = 0.0;
  for (int step = 0; step < 1000000; ++step) {
    if (!budget_left() || length > max_length) return r;
    // Step length: no site may enter within it (Lipschitz), except the sites tied at the start
    // node, which move away from the start at first (allowed to grow geometrically).
    //   Rigorous: gap_l is 4-Lipschitz, so h <= gap_l / 4 is always safe.
    //   Quadratic: along the arc gap_l(s) >= gap_l - r s - K s^2 / 2 with r its current rate of
    //   decrease and K a bound of its second derivative (site Hessians, doubled for the change
    //   over the step, plus 4 x the arc curvature); h stays below that model's first zero. This
    //   is what lets the steps grow away from nodes and shrink quickly towards them.
    const double traveled = len(p - origin);
    const double kappa_term = 6.0 * kappa;
    double h = opt_.max_step;
    h = std::min(h, kStepSafety * near_bound / kLipschitz);  // the sites not in `near`
    for (const NearSite& ns : near) {
      const double g = std::max(ns.gap, 0.0);
      const double r_dec = std::max(0.0, -ns.rate);
      const double k = 2.0 * (ns.curv + std::max(curv_a, curv_b)) + kappa_term;
      const double disc = r_dec * r_dec + 2.0 * k * g;
      const double quad =
          std::isfinite(disc) && disc > 0.0 ? 2.0 * g / (r_dec + std::sqrt(disc)) : 0.0;
      // K holds while every focus involved stays at more than half its distance (0.5 / curv is
      // at most half the distance to the nearest focus).
      const double valid = 0.5 / std::max({ns.curv, curv_a, curv_b});
      double hl = std::max(kStepSafety * g / kLipschitz, kStepSafety * std::min(quad, valid));
      if (start_tie[ns.l]) hl = std::max(hl, 0.5 * traveled);
      h = std::min(h, hl);
    }
    // The bisector itself bends on the scale of the distance to the foci of a segment site a or b
    // (the bisector of two point sites is straight); a step much longer than that could let the
    // corrector land on another branch.
    h = std::min(h, std::max(0.5 * focus_scale(p), 1e-4));
    // The arc cannot leave the bounds within the distance to their boundary: without this a long
    // step could cut across a small cap of the arc outside the bounds and miss the exit. Sides
    // the arc clearly heads away from do not limit the step.
    const double to_side[4] = {p.y - b_.ymin, b_.xmax - p.x, b_.ymax - p.y, p.x - b_.xmin};
    for (int k = 0; k < 4; ++k) {
      if (t.dot(out_normal[k]) > -0.5) {
        h = std::min(h, std::max(kStepSafety * to_side[k], opt_.boundary_tolerance));
      }
    }
    h = std::max(h, 1e-9);

    // A node ahead (the gap of site m shrinks and would vanish within two steps): try to reach it
    // directly (Newton on the triple), certified below.
    const bool approaching = m != kNone && m == prev_m && gmin >= 0.0 && gmin < prev_gm &&
                             last_moved > 0.0 &&
                             gmin / ((prev_gm - gmin) / last_moved) < 2.0 * opt_.max_step;
    if (approaching && h < opt_.max_step && !start_tie[m] &&
        (m != last_try_site || gmin < 0.5 * last_try_gap)) {
      last_try_site = m;
      last_try_gap = gmin;
      const auto x = solve_triple({a, b, m}, p);
      if (x && (*x - p).dot(t) > 0.0 && len(*x - p) < 2.0 && b_.strictly_contains(*x) &&
          intruder(*x, {a, b, m}) == kNone) {
        // Certify the chord p -> x: sample it, put the samples on the bisector and check that no
        // site other than m can come nearer than a, b in between (Lipschitz on each piece).
        const double chord = len(*x - p);
        const int pieces = std::max(2, static_cast<int>(std::ceil(chord / opt_.max_step)));
        std::vector<Vec2> fill;
        const double cap = 10.0 * chord + 1e-9;  // >= 4 x any piece
        full_gaps(p, ga, cap);
        bool ok = true;
        Vec2 prev = p;
        for (int k = 1; k <= pieces && ok; ++k) {
          const Vec2 lin = p + (*x - p) * (double(k) / pieces);
          Vec2 q = lin;
          if (k < pieces && (!correct(q, a, b) || len(q - lin) > 0.3 * chord)) {
            ok = false;
            break;
          }
          full_gaps(q, gb, cap);
          const double piece = len(q - prev) * 1.2;
          for (std::size_t l = 0; l < n && ok; ++l) {
            if (l == a || l == b) continue;
            if (l == m) {
              if (k < pieces && gb[l] <= 0.0) ok = false;
              continue;
            }
            if (ga[l] + gb[l] < kLipschitz * piece) ok = false;
          }
          ga.swap(gb);
          prev = q;
          if (k < pieces) fill.push_back(q);
        }
        if (ok) {
          r.points.insert(r.points.end(), fill.begin(), fill.end());
          const std::size_t ni = add_node(*x, d(a, *x));
          r.points.push_back(nodes_[ni].p);
          r.to_node = ni;
          r.ok = true;
          return r;
        }
      }
    }

    // Singular point ahead (the two site segments cross there and so do two branches of the
    // bisector): approach it with halving steps, then jump across it by reflection, which keeps
    // the arc on its own branch (the branches are straight lines through it, to first order).
    Vec2 q, tn;
    bool stepped = false;
    bool jumped = false;
    if (singular) {
      const Vec2 x = closest_on_segment(p, singular->first, singular->second);
      const double delta = len(p - x);
      if ((x - p).dot(t) > 0.0 && delta <= 1.5 * h) {
        if (delta > kSingularJump) {
          h = std::min(h, 0.5 * delta);
        } else {
          // Reflected point, put back on the bisector by a 1-D search across the straight
          // continuation (a free Newton correction this close to the singular point could slide
          // onto the other branch).
          const Vec2 dir = delta > 1e-9 ? (x - p) / delta : t;
          const double r0 = std::max(delta, 0.5 * kSingularJump);
          const Vec2 c0 = x + dir * r0, nrm = perp(dir);
          auto g_at = [&](double u) {
            const Vec2 y = c0 + nrm * u;
            return d(a, y) - d(b, y);
          };
          double lo = -0.5 * r0, hi = 0.5 * r0;
          double glo = g_at(lo), ghi = g_at(hi);
          if ((glo < 0.0) != (ghi < 0.0)) {
            for (int k = 0; k < 60 && hi - lo > 1e-13; ++k) {
              const double mid = 0.5 * (lo + hi);
              const double gm = g_at(mid);
              if ((gm < 0.0) == (glo < 0.0)) {
                lo = mid;
                glo = gm;
              } else {
                hi = mid;
              }
            }
            q = c0 + nrm * (0.5 * (lo + hi));
            tn = unit_or_zero(perp(site_grad(s_[a], q) - site_grad(s_[b], q)));
            if (tn.dot(dir) < 0.0) tn = -tn;
            stepped = jumped = tn.dot(dir) > 0.7;
          }
        }
      }
    }
    // Predictor-corrector step. The step is accepted when the corrected point continues the arc
    // smoothly (chord and new tangent close to the current tangent); otherwise shorter steps are
    // tried, then longer ones.
    const double h0 = h;
    double shrink = 1.0, grow = 1.0;
    for (int tries = 0; tries < 44 && !stepped; ++tries) {
      if (tries < 34) {
        h = h0 * shrink;
        shrink *= 0.5;
      } else {
        grow *= 2.0;
        h = h0 * grow;
      }
      if (h < 1e-10 || h > std::min(std::max(4.0 * h0, 1e-3), opt_.max_step)) continue;
      q = p + t * h;
      if (!correct(q, a, b)) continue;
      const Vec2 chord = q - p;
      const double cl = len(chord);
      if (!(cl > 0.0) || chord.dot(t) < 0.9 * cl || cl > 2.0 * h) continue;
      tn = unit_or_zero(perp(site_grad(s_[a], q) - site_grad(s_[b], q)));
      if (tn.dot(t) < 0.0) tn = -tn;
      if (tn.dot(t) < 0.7) continue;
      stepped = true;
    }
    if (!stepped) return r;  // cannot follow the bisector

    if (!b_.contains(q)) {
      const std::size_t bi = arrive_boundary(p, q, a, b);
      r.points.push_back(bnodes_[bi].p);
      r.to_bnode = bi;
      r.ok = true;
      return r;
    }
    const double moved = len(q - p);
    prev_m = m;
    prev_gm = m != kNone ? gmin : 0.0;
    std::size_t mq = update(q, tn);
    if (mq != kNone && gmin < 0.0) {
      // A site came nearer within the step: bisect the step length to the entry point.
      double lo = 0.0, hi = h;
      Vec2 x = q;
      for (int k = 0; k < 50 && hi - lo > 1e-12 && !jumped; ++k) {
        const double mid = 0.5 * (lo + hi);
        Vec2 y = p + t * mid;
        if (!correct(y, a, b)) break;
        const std::size_t my = full_gaps(y, ga, near_bound);
        if (my != kNone && ga[my] < 0.0) {
          hi = mid;
          x = y;
          mq = my;
        } else {
          lo = mid;
        }
      }
      mq = full_gaps(x, ga, near_bound);
      if (finish_at_node(mq, x)) return r;
      // The entering site may be one whose equidistant point is just before x.
      for (std::size_t l = 0; l < n; ++l) {
        if (l != a && l != b && l != mq && std::abs(ga[l]) < 1e-6 && finish_at_node(l, x)) {
          return r;
        }
      }
      return r;  // could not resolve the junction
    }
    length += moved;
    last_moved = moved;
    refresh = std::min(12.0 * opt_.max_step, std::max(8.0 * moved, 0.3));
    // Turning angle from the tangent change: |t - tn| = 2 sin(angle / 2) ~ angle (<= 45 deg).
    kappa = jumped ? 0.0 : len(tn - t) * 1.1 / std::max(moved, 1e-12);
    p = q;
    t = tn;
    m = mq;
    r.points.push_back(p);
  }
  return r;
}

void Builder::mark_arrival(std::size_t ni, Pair pair, Vec2 from) {
  const Vec2 dir = unit_or_zero(from - nodes_[ni].p);
  std::size_t best = kNone;
  double best_dot = -2.0;
  for (std::size_t e : node_ends_[ni]) {
    if ((ends_[e].done && !ends_[e].failed) || ends_[e].pair != pair) continue;
    const double dot = ends_[e].dir.dot(dir);
    if (dot > best_dot) {
      best_dot = dot;
      best = e;
    }
  }
  if (best != kNone) {
    ends_[best].done = true;
    ends_[best].failed = false;  // the arc is known from its other end
  }
}

void Builder::ensure_ends(std::size_t ni) {
  if (ends_made_[ni]) return;
  ends_made_[ni] = 1;
  make_node_ends(ni);
}

void Builder::trace_all(const std::unordered_set<std::uint64_t>* only) {
  auto wanted = [&](Pair p) { return only == nullptr || only->count(pair_key(p)) != 0; };
  while (bnodes_with_end_ < bnodes_.size()) make_bnode_end(bnodes_with_end_++);
  auto make_pending_ends = [&]() {
    while (ends_made_for_ < nodes_.size()) ensure_ends(ends_made_for_++);
  };
  make_pending_ends();
  for (std::size_t ei = 0; ei < ends_.size(); ++ei) {
    if (ends_[ei].done || !wanted(ends_[ei].pair)) continue;
    if (!budget_left()) {
      complete_ = false;
      return;
    }
    ends_[ei].done = true;
    const End e = ends_[ei];
    ArcResult r = trace(e);
    if (!r.ok) {
      ends_[ei].failed = true;  // the arc may still be traced from its other end
      continue;
    }
    if (r.to_node != kNone) {
      make_pending_ends();  // a node discovered by this trace gets its ends first
      const Vec2 from = r.points.size() >= 2 ? r.points[r.points.size() - 2] : e.start;
      mark_arrival(r.to_node, e.pair, from);
    } else if (r.to_bnode != kNone) {
      if (r.to_bnode >= bnodes_with_end_) {
        // A new boundary node found by this trace: its (only) end is this arc.
        while (bnodes_with_end_ < bnodes_.size()) make_bnode_end(bnodes_with_end_++);
      }
      for (auto& other : ends_) {
        if (other.bnode == r.to_bnode) {
          other.done = true;
          other.failed = false;
        }
      }
    }
    const std::size_t from_node = e.node;
    arcs_.push_back({e.pair, from_node, r.to_node, std::move(r.points)});
  }
  for (const End& e : ends_) {
    if (e.failed) complete_ = false;  // an arc that could be followed from neither end
  }
}

// ------------------------------------------------------------------------------------------------
// Completeness certificate of the seeds (certify_nodes): every bisector arc of the diagram has two
// ends, each a node or a boundary node listing its two sites (a closed loop has none; where the
// two site segments cross, the singular point is the end of four arcs). So for every pair of sites
// the ends found must be even in number. A missing node (a, b, c) makes the pairs (a, b), (a, c)
// and (b, c) odd, unless other missing nodes make them even again (see docs/geometry.md); an odd
// pair is repaired by following its arcs from their known ends.

void Builder::odd_pairs(std::vector<std::uint64_t>& odd) {
  ends_of_pair_.clear();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const std::vector<std::size_t>& tie = nodes_[i].tie;
    if (tie.size() == 3) {
      // A node of three sites: three arcs, one of each pair.
      ends_of_pair_.emplace_back(pair_key({tie[0], tie[1]}), i);
      ends_of_pair_.emplace_back(pair_key({tie[0], tie[2]}), i);
      ends_of_pair_.emplace_back(pair_key({tie[1], tie[2]}), i);
    } else {
      // Four or more sites: only the pairs adjacent around the node have an arc; the branches
      // found by probing (make_node_ends) say which.
      ensure_ends(i);
      for (std::size_t e : node_ends_[i]) ends_of_pair_.emplace_back(pair_key(ends_[e].pair), i);
    }
  }
  for (std::size_t j = 0; j < bnodes_.size(); ++j) {
    ends_of_pair_.emplace_back(pair_key(bnodes_[j].pair), kBnodeFlag | j);
  }
  std::sort(ends_of_pair_.begin(), ends_of_pair_.end());
  odd.clear();
  for (std::size_t k = 0; k < ends_of_pair_.size();) {
    std::size_t e = k + 1;
    while (e < ends_of_pair_.size() && ends_of_pair_[e].first == ends_of_pair_[k].first) ++e;
    if ((e - k) % 2 != 0) odd.push_back(ends_of_pair_[k].first);
    k = e;
  }
}

Builder::ArcNeighbours Builder::arc_neighbours(Vec2 q, std::size_t a, std::size_t b, double cap) {
  ArcNeighbours r;
  r.g = cap;
  const double dab = std::max(d(a, q), d(b, q));
  const double keep = dab + cap;
  double best = std::numeric_limits<double>::infinity();
  grid_.for_within(q, keep, [&](std::size_t l) {
    if (l == a || l == b) return;
    // d(q, l) >= 2 |q - M_l| - |F F'|_l >= keep: neither nearer than a, b nor within the cap.
    const double reach = keep + s_[l].sep;
    if (4.0 * (q - s_[l].mid).squared_norm() > reach * reach * (1.0 + 1e-9) + 1e-12) return;
    const double dl = d(l, q);
    if (dl < dab) {
      if (dl < best || (dl == best && l < r.intruder)) {
        best = dl;
        r.intruder = l;
      }
    } else if (dl - dab < r.g || (dl - dab == r.g && r.m != kNone && l < r.m)) {
      r.g = dl - dab;
      r.m = l;
    }
  });
  return r;
}

bool Builder::settle_node(Triple t, Vec2 seed) {
  for (int k = 0; k < 3; ++k) {
    const auto x = solve_triple(t, seed, 2.0);
    if (!x) return false;
    const std::size_t bad = intruder(*x, t);
    if (bad == kNone) {
      if (!b_.strictly_contains(*x)) return false;
      add_node_after_intruder(*x, d(t[0], *x));
      return true;
    }
    // Another site is nearer there: the (a, b) arc ends at its node instead.
    t[2] = bad;
    seed = *x;
  }
  return false;
}

void Builder::probe_arc(Vec2 start, Vec2 dir, std::size_t a, std::size_t b, double h) {
  // March along the bisector d_a = d_b (tangent step, Newton back onto it) while a and b stay the
  // two nearest sites. With g the gap of the third-nearest site m and r its rate of decrease per
  // metre of arc (from the last step), the step is the larger of g / 4 (g is 4-Lipschitz, so no
  // site can overtake within it) and 0.7 g / r (where the linear trend of g reaches 30 % of it),
  // at least 2 mm, at most twice the last step and 0.5 m. When m's gap would vanish within
  // the next step, Newton on (a, b, m) is tried for the node ahead. Nothing here is a proof: a node
  // it adds is validated (a true node), and the parity count decides what is left to do.
  Vec2 p = start, t = dir;
  std::size_t prev_m = kNone;
  double prev_g = std::numeric_limits<double>::infinity();
  int newton_tries = 0;
  for (int step = 0; step < 80 && budget_left(); ++step) {
    // A step is accepted when it continues the arc smoothly (chord within ~25 deg and new
    // tangent within 45 deg of the current tangent), otherwise halved: the march must not turn
    // back or jump to another branch (near a focus the bisector bends on the focus' scale).
    Vec2 q = p + t * h;
    Vec2 tn;
    bool ok = correct_across(q, perp(t), h, a, b);
    if (ok) {
      const double cl = len(q - p);
      tn = unit_or_zero(perp(site_grad(s_[a], q) - site_grad(s_[b], q)));
      if (tn.dot(t) < 0.0) tn = -tn;
      ok = cl > 0.0 && (q - p).dot(t) >= 0.9 * cl && cl <= 2.0 * h && tn.dot(t) >= 0.7;
    }
    if (!ok) {
      h *= 0.5;
      if (h < 1e-5) return;  // cannot follow it cheaply (left to the parity count)
      continue;
    }
    if (!b_.contains(q)) return;  // the arc ends on the boundary (the scan's boundary node)
    // The sites nearer than a and b, and the nearest other site m with its gap g, exactly when
    // g < cap (cap >= 8 h, so a capped gap still allows the next step of at most 2 h).
    const double cap = std::max(8.0 * h, 0.1);
    const ArcNeighbours nb = arc_neighbours(q, a, b, cap);
    if (nb.intruder != kNone) {
      // A third site came nearer within the step: the arc ends at its node, between p and q.
      settle_node({a, b, nb.intruder}, (p + q) * 0.5);
      return;
    }
    const std::size_t m = nb.m;
    const double g = nb.g;
    const double moved = len(q - p);
    const double rate = m != kNone && m == prev_m && prev_g > g ? (prev_g - g) / moved : 0.0;
    double next = std::max(0.25 * g, rate > 0.0 ? 0.7 * g / rate : 2.0 * h);
    next = std::clamp(std::min(next, 2.0 * h), 2e-3, 0.5);
    if (rate > 0.0 && g < 1.5 * rate * next && newton_tries < 2) {
      // m's gap would vanish within the step: its node is near.
      ++newton_tries;
      const auto x = solve_triple({a, b, m}, q, 2.0 * next + 0.05);
      if (x && (*x - q).dot(t) > 0.0 && b_.strictly_contains(*x)) {
        const Triple tr{a, b, m};
        if (intruder(*x, tr) == kNone) {
          add_node_after_intruder(*x, d(a, *x));
          return;
        }
      }
    }
    prev_m = m;
    prev_g = g;
    p = q;
    t = tn;
    h = next;
  }
}

bool Builder::arc_reaches_known_node(Vec2 x, Vec2 v, double g0, std::size_t a, std::size_t b,
                                     const std::vector<std::size_t>& ends) {
  // The known node N of (a, b) nearest to X roughly ahead along v (within ~45 deg) is accepted as
  // the arc's end when the bisector points at 1/4, 1/2 and 3/4 of the chord X -> N have a and b as
  // their two nearest sites. A heuristic like the march it replaces (a site entering and leaving
  // between two samples is not seen).
  std::size_t best = kNone;
  double best_l = std::numeric_limits<double>::infinity();
  auto at = [&](std::size_t code) {
    return (code & kBnodeFlag) != 0 ? bnodes_[code & ~kBnodeFlag].p : nodes_[code].p;
  };
  for (const std::size_t code : ends) {
    const Vec2 w = at(code) - x;
    const double l = len(w);
    if (l > 0.0 && w.dot(v) >= 0.7 * l && l < best_l) {
      best_l = l;
      best = code;
    }
  }
  if (best == kNone || !(g0 > 0.0)) return false;  // no candidate, or a third site tied at X
  const Vec2 n = at(best);
  for (const double f : {0.25, 0.5, 0.75}) {
    const Vec2 lin = x + (n - x) * f;
    Vec2 q = lin;
    if (!correct_across(q, unit_or_zero(perp(n - x)), 0.3 * best_l, a, b) ||
        (q - x).dot(v) <= 0.0) {
      return false;
    }
    if (arc_neighbours(q, a, b, 0.0).intruder != kNone) return false;
  }
  return true;
}

void Builder::probe_crossings() {
  // Where two site segments cross, both distances vanish and four arcs of their bisector leave
  // the crossing point X (two branches cross there): X is an end of four arcs that no node lists,
  // and the nodes at their other ends come in pairs of the same triple (a third site c on both
  // sides of the crossing), which the parity count cannot see. Each of the four arcs is marched
  // from X. Near X, d_a ~ alpha_a (n_a . v)^2 (alpha = (1/u + 1/(f - u)) / 2, u and f - u the
  // distances from X to the foci along the segment), so the branches are the lines
  // sqrt(alpha_a) |n_a . v| = sqrt(alpha_b) |n_b . v|.
  std::vector<std::size_t> known;
  for (std::size_t a = 0; a < s_.size(); ++a) {
    const Site& A = s_[a];
    if (A.point) continue;
    grid_.for_within(A.mid, A.sep, [&](std::size_t b) {
      if (b <= a || s_[b].point) return;
      const Site& B = s_[b];
      const auto z = common_zero_set(A, B);
      if (!z || len(z->first - z->second) > 0.0) return;  // no crossing, or collinear overlap
      const Vec2 x = z->first;
      if (!b_.strictly_contains(x)) return;
      double focus = std::numeric_limits<double>::infinity();  // distance to the nearest focus
      auto alpha = [&](const Site& S) {
        const double u = len(x - S.a), w = len(x - S.b);
        focus = std::min({focus, u, w});
        return (u > 1e-9 && w > 1e-9) ? 0.5 * (1.0 / u + 1.0 / w) : 0.0;
      };
      const double ka = std::sqrt(alpha(A)), kb = std::sqrt(alpha(B));
      if (!(ka > 0.0 && kb > 0.0)) return;  // crossing at a focus: no simple branch structure
      const Vec2 na = unit_or_zero(perp(A.b - A.a)), nb = unit_or_zero(perp(B.b - B.a));
      // Gap of the third-nearest site at X (d_a = d_b = 0 there): no site can enter the arcs
      // within g0 / 4 of X (4-Lipschitz).
      const ArcNeighbours at_x = arc_neighbours(x, a, b, 0.5);
      const double g0 = at_x.intruder == kNone ? at_x.g : 0.0;  // 0.5 if no site within 0.5
      ends_of(pair_key({a, b}), known);
      for (const double sign : {1.0, -1.0}) {
        const Vec2 dir = unit_or_zero(perp(na * ka - nb * (sign * kb)));
        for (const double orient : {1.0, -1.0}) {
          if (!budget_left()) return;
          const Vec2 v = dir * orient;
          if (arc_reaches_known_node(x, v, g0, a, b, known)) continue;
          // First step: a quarter of g0 (at least 2 cm), but well inside the scale on which the
          // bisector bends near a focus.
          probe_arc(x, v, a, b, std::max(1e-4, std::min(std::max(0.25 * g0, 0.02), 0.25 * focus)));
        }
      }
    });
  }
}

void Builder::probe_lonely_sites() {
  // A site whose region lies inside the bounds but has no known node nor boundary node: its
  // region is a lens between two others (the two nodes of one triple, which parity cannot see)
  // or enclosed by one other region (a closed loop, no node). From the segment's midpoint M
  // (d = 0 there) towards the nearest other site's midpoint, the region's boundary is found by
  // bisection; the arc there is marched both ways.
  std::vector<char> has_end(s_.size(), 0);
  for (const Node& n : nodes_) {
    for (const std::size_t l : n.tie) has_end[l] = 1;
  }
  for (const BNode& bn : bnodes_) has_end[bn.pair[0]] = has_end[bn.pair[1]] = 1;
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const Site& si = s_[i];
    if (has_end[i] || !b_.strictly_contains(si.mid) || !budget_left()) continue;
    const Top3 at_m = nearest3(si.mid);
    if (at_m.i1 != i) continue;  // M on another site's segment: no region to search from here
    const std::size_t l0 = at_m.i2;
    if (l0 == kNone) continue;
    Vec2 lo = si.mid, hi = s_[l0].mid;
    std::size_t other = l0;
    for (int k = 0; k < 40 && len(hi - lo) > 1e-9; ++k) {
      const Vec2 mid = (lo + hi) * 0.5;
      const Top3 t = nearest3(mid);
      if (t.i1 == i) {
        lo = mid;
      } else {
        hi = mid;
        other = t.i1;
      }
    }
    Vec2 p = (lo + hi) * 0.5;
    if (!correct(p, i, other) || !b_.strictly_contains(p)) continue;
    const Vec2 dir = unit_or_zero(perp(site_grad(si, p) - site_grad(s_[other], p)));
    for (const double sign : {1.0, -1.0}) probe_arc(p, dir * sign, i, other);
  }
}

void Builder::certify() {
  std::vector<std::uint64_t> odd;
  odd_pairs(odd);  // the ends known of each pair, for probe_crossings()
  probe_crossings();
  probe_lonely_sites();
  // 1. Cheap marches from the known ends of every odd pair, while they find nodes.
  std::set<std::pair<std::size_t, std::uint64_t>> probed;  // (end, pair) marched from
  std::vector<std::size_t> ends;
  for (int round = 0; round < 32; ++round) {
    odd_pairs(odd);
    if (odd.empty()) return;
    const std::size_t before = nodes_.size();
    for (const std::uint64_t key : odd) {
      const std::size_t a = static_cast<std::size_t>(key >> 32);
      const std::size_t b = static_cast<std::size_t>(key & 0xffffffffULL);
      ends_of(key, ends);
      for (const std::size_t code : ends) {
        const bool bnode = (code & kBnodeFlag) != 0;
        const std::size_t idx = code & ~kBnodeFlag;
        if (!probed.emplace(code, key).second) continue;
        if (!budget_left()) {
          complete_ = false;
          return;
        }
        if (bnode) {
          const BNode& bn = bnodes_[idx];
          Vec2 dir = unit_or_zero(perp(site_grad(s_[a], bn.p) - site_grad(s_[b], bn.p)));
          if (dir.dot(bn.inward) < 0.0) dir = -dir;
          probe_arc(bn.p, dir, a, b);
          continue;
        }
        const Node& n = nodes_[idx];
        if (n.tie.size() == 3) {
          // The (a, b) arc leaves the node where the third site c falls behind:
          // (grad d_c - grad d_a) . dir > 0.
          const std::size_t c = n.tie[0] != a && n.tie[0] != b   ? n.tie[0]
                                : n.tie[1] != a && n.tie[1] != b ? n.tie[1]
                                                                 : n.tie[2];
          const Vec2 ga = site_grad(s_[a], n.p);
          Vec2 dir = unit_or_zero(perp(ga - site_grad(s_[b], n.p)));
          if ((site_grad(s_[c], n.p) - ga).dot(dir) < 0.0) dir = -dir;
          probe_arc(n.p, dir, a, b);
        } else {
          for (const std::size_t e : node_ends_[idx]) {
            if (pair_key(ends_[e].pair) == key) probe_arc(ends_[e].start, ends_[e].dir, a, b);
          }
        }
      }
    }
    if (nodes_.size() == before) break;
  }
  // 2. The certified tracer on the arcs of the pairs still odd (and of the pairs the nodes it
  //    finds make odd).
  std::unordered_set<std::uint64_t> active;
  for (int round = 0; round < 32; ++round) {
    odd_pairs(odd);
    if (odd.empty()) return;
    const std::size_t before_active = active.size(), before_nodes = nodes_.size();
    active.insert(odd.begin(), odd.end());
    trace_all(&active);
    if (!budget_left()) {
      complete_ = false;
      return;
    }
    if (active.size() == before_active && nodes_.size() == before_nodes) break;
  }
  // 3. Still odd (e.g. an arc the tracer could not follow): trace everything.
  odd_pairs(odd);
  if (!odd.empty()) trace_all();
}

Elvd Builder::run(std::span<const AsymmetricSite> input) {
  Elvd out;
  out.foci.reserve(input.size());
  for (const auto& site : input) out.foci.push_back(site_foci(site));
  if (s_.size() >= 2) {
    if (s_.size() >= 3) seed_nodes();
    scan_boundary();
    if (opt_.trace_bisectors) {
      trace_all();
    } else if (opt_.certify_nodes) {
      certify();
      arcs_.clear();  // a part of the arcs only: edges and polylines are for trace_bisectors
    }
  }

  // Nodes sorted by (x, y); remap.
  std::vector<std::size_t> order(nodes_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return less_xy(nodes_[x].p, nodes_[y].p); });
  std::vector<std::size_t> rank(nodes_.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Node& n = nodes_[order[i]];
    rank[order[i]] = i;
    out.nodes.push_back(n.p);
    std::vector<std::size_t> ids;
    for (std::size_t l : n.tie) ids.push_back(s_[l].input);
    std::sort(ids.begin(), ids.end());
    out.node_sites.push_back(std::move(ids));
    out.node_distance.push_back(n.d);
  }

  std::vector<std::size_t> border(bnodes_.size());
  for (std::size_t i = 0; i < border.size(); ++i) border[i] = i;
  std::sort(border.begin(), border.end(),
            [&](std::size_t x, std::size_t y) { return less_xy(bnodes_[x].p, bnodes_[y].p); });
  for (std::size_t i : border) {
    out.boundary_nodes.push_back(bnodes_[i].p);
    out.boundary_node_sites.push_back(
        ordered(s_[bnodes_[i].pair[0]].input, s_[bnodes_[i].pair[1]].input));
  }

  for (auto& arc : arcs_) {
    const Pair sites = ordered(s_[arc.pair[0]].input, s_[arc.pair[1]].input);
    if (arc.from_node != kNone && arc.to_node != kNone && arc.from_node != arc.to_node) {
      const std::size_t x = rank[arc.from_node], y = rank[arc.to_node];
      out.edges.push_back({ordered(x, y), sites});
    }
    out.bisector_polylines.push_back({sites, std::move(arc.points)});
  }
  std::sort(out.edges.begin(), out.edges.end(), [](const ElvdEdge& x, const ElvdEdge& y) {
    return std::tie(x.nodes, x.sites) < std::tie(y.nodes, y.sites);
  });
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end(),
                              [](const ElvdEdge& x, const ElvdEdge& y) {
                                return x.nodes == y.nodes && x.sites == y.sites;
                              }),
                  out.edges.end());
  out.complete = complete_;
  return out;
}

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string("elliptical_line_voronoi: option ") + name +
                                " must be finite and > 0");
  }
}

}  // namespace

Elvd elliptical_line_voronoi(std::span<const AsymmetricSite> sites, const Bounds& bounds,
                             const ElvdOptions& options) {
  geometry_detail::require_valid_bounds(bounds, "elliptical_line_voronoi");
  require_positive(options.merge_distance, "merge_distance");
  require_positive(options.boundary_tolerance, "boundary_tolerance");
  require_positive(options.max_step, "max_step");
  if (options.max_evaluations == 0) {
    throw std::invalid_argument("elliptical_line_voronoi: option max_evaluations must be > 0");
  }
  std::vector<Site> internal;
  internal.reserve(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) {
    SiteFoci foci;
    try {
      foci = site_foci(sites[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("elliptical_line_voronoi: site " + std::to_string(i) + ": " +
                                  e.what());
    }
    for (const Vec2 p : {foci.first, foci.second}) {
      if (std::abs(p.x) > kPointVoronoiMaxCoordinate ||
          std::abs(p.y) > kPointVoronoiMaxCoordinate) {
        throw std::invalid_argument("elliptical_line_voronoi: site " + std::to_string(i) +
                                    " has a focus beyond the coordinate limit of 1000 m");
      }
    }
    Site s;
    s.a = foci.first;
    s.b = foci.second;
    s.sep = len(s.b - s.a);
    s.point = s.sep == 0.0;
    if (s.point) s.b = s.a;
    s.mid = (s.a + s.b) * 0.5;
    s.input = i;
    bool duplicate = false;
    for (const Site& o : internal) {
      if (len(o.a - s.a) <= 1e-6 && len(o.b - s.b) <= 1e-6) duplicate = true;
    }
    if (!duplicate) internal.push_back(s);
  }
  Builder builder(std::move(internal), bounds, options);
  return builder.run(sites);
}

}  // namespace tacit
