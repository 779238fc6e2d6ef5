#pragma once
// Elliptical Line Voronoi Diagram (ELVD) with asymmetric obstacles: the paper's second choice of
// the position generator V. Every obstacle is a site with two foci (see asymmetric_site.hpp) and
// proximity is the Confocal Ellipse-based Distance d(P, s) = |PF_i| + |PF_{i+1}| - |F_i F_{i+1}|.
// Nodes are the points that belong to at least three regions ("we grow the ellipses ... using the
// points that belong to at least three regions"). Algorithm, accuracy and limits:
// docs/geometry.md.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/field.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit {

/// How elliptical_line_voronoi() finds the nodes (docs/geometry.md "ELVD", steps 2, 4 and 5).
enum class ElvdMode {
  /// The seeds alone: Newton from the generators' Delaunay triangles, with local flips. The
  /// fastest mode (6-13x faster than traced), but it misses nodes: ~1-5 % on spread random
  /// scenes, 13 % on the tacit-bench core scenes and ~25 % in dense clusters of crossing areas
  /// of interest. No edges, no polylines.
  seeds,
  /// The seeds completed by the parity certificate. Every bisector arc has two ends, so every
  /// pair of sites must have an even number of nodes and boundary nodes listing both; the seeds'
  /// misses come in pairs of nodes of one triple, which that count cannot see, so first the four
  /// arcs leaving every crossing of two site segments and the boundary of every site with no
  /// node are marched, a triple whose three segments cross almost at one point is solved again
  /// from a grid of seeds, then the arcs of every odd pair are marched (then traced as in
  /// `traced`, then the whole diagram is traced, while pairs stay odd). Its own seeds
  /// skip the flips to triples solved before and the centroid retry, which the completion makes
  /// up for. Gives the traced diagram's nodes (not its edges or polylines) at 1.1-2.3x the
  /// seeds' time on the tacit-bench scenes (none of which falls back to tracing the whole
  /// diagram), but not all of them: about 1 in 1000 is missed on dense scenes (two nodes of one
  /// triple joined by a short arc). TeamAgent's mode.
  certified,
  /// The seeds, then every bisector traced from every known node and boundary node: fills
  /// `edges` and `bisector_polylines`, and discovers the nodes the seeds missed. The default.
  traced,
};

/// Tuning of elliptical_line_voronoi(). The defaults suit a 9 m x 6 m field; all lengths in m.
struct ElvdOptions {
  /// Nodes closer than this are one node (their site lists are merged). > 0.
  double merge_distance = 1e-4;
  /// Resolution of the boundary scan: a region touching the bounds over less than this may be
  /// missed. Boundary nodes themselves are then refined to ~1e-12 m. > 0.
  double boundary_tolerance = 1e-4;
  /// Which nodes are computed, and how (ElvdMode).
  ElvdMode mode = ElvdMode::traced;
  /// Largest tracing step, i.e. the largest spacing of polyline points (steps are shorter near
  /// nodes, sites and the bounds). > 0. For smooth pictures use e.g. 0.05.
  double max_step = 1.0;
  /// Budget in site-distance evaluations (protects against pathological input, e.g. a bisector
  /// running exactly along a side of the bounds). When exhausted, the result is returned with
  /// complete = false. > 0.
  std::size_t max_evaluations = 4'000'000;
};

/// One traced bisector arc between two ends (nodes or boundary nodes).
struct BisectorPolyline {
  std::array<std::size_t, 2> sites{};  ///< the two input sites it separates (sorted)
  std::vector<Vec2> points;            ///< from one end to the other, ends included
};

/// An arc of a bisector joining two nodes.
struct ElvdEdge {
  std::array<std::size_t, 2> nodes{};  ///< indices into Elvd::nodes, nodes[0] <= nodes[1]
  std::array<std::size_t, 2> sites{};  ///< the two input sites the arc separates (sorted)
};

/// Result of elliptical_line_voronoi(). Plain data.
struct Elvd {
  /// Points strictly inside the bounds equidistant (ELVD distance) from >= 3 sites that are the
  /// nearest sites there; sorted by (x, then y).
  std::vector<Vec2> nodes;
  /// node_sites[i]: input indices of the sites equidistant from nodes[i] (sorted, >= 3).
  std::vector<std::vector<std::size_t>> node_sites;
  /// node_distance[i]: the common ELVD distance of nodes[i] to its sites.
  std::vector<double> node_distance;
  /// Points on the boundary of the bounds where the nearest site changes, sorted by (x, then y).
  std::vector<Vec2> boundary_nodes;
  /// boundary_node_sites[i]: the two input sites meeting at boundary_nodes[i] (sorted).
  std::vector<std::array<std::size_t, 2>> boundary_node_sites;
  /// Node-to-node bisector arcs (only in ElvdMode::traced), sorted, unique.
  std::vector<ElvdEdge> edges;
  /// Every traced arc (node-node, node-boundary, boundary-boundary), for pictures (only in
  /// ElvdMode::traced). Closed bisector loops with no node on them (a region entirely
  /// enclosed by one other region) are not traced.
  std::vector<BisectorPolyline> bisector_polylines;
  /// foci[i]: F_i and F_{i+1} of input site i (for pictures).
  std::vector<SiteFoci> foci;
  /// False when the evaluation budget ran out or a bisector could not be followed; the nodes
  /// reported are still valid, but some may be missing.
  bool complete = true;
};

/// Computes the ELVD of `sites` clipped to `bounds`.
///
/// Every reported node P satisfies: its listed sites agree on d(P, .) to 1e-6 m and no other site
/// is nearer by more than 1e-7 m (both far inside the 1 mm accuracy asked of V). Sites with f == 0
/// or a zero dir are point sites (d = 2 x Euclidean), so with f == 0 everywhere the nodes equal
/// point_voronoi()'s.
///
/// Degenerate input (documented, never throws): 0 or 1 site gives an empty diagram (no nodes, no
/// boundary nodes). Sites whose two foci both coincide within 1e-6 m with an earlier site's are
/// duplicates and ignored (the lowest index represents them). Sites outside the bounds take part
/// in the diagram. Collinear point sites give no nodes, only boundary nodes.
///
/// Preconditions: every site has finite at and dir, finite f >= 0, and both foci within
/// kPointVoronoiMaxCoordinate (1000 m) of the origin in x and y; bounds finite with xmin < xmax,
/// ymin < ymax; options positive. Violations throw std::invalid_argument naming the problem.
/// Complexity: O(n log n) for the seeds, O(k) per node validation and per tracing step (k sites
/// near the point, found through a grid); no O(n^4) part.
Elvd elliptical_line_voronoi(std::span<const AsymmetricSite> sites, const Bounds& bounds,
                             const ElvdOptions& options = {});

}  // namespace tacit
