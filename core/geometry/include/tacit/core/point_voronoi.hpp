#pragma once
// Point Voronoi diagram (the paper's "Point Voronoi Diagram", one choice of the position generator
// V): Voronoi nodes of the obstacle positions, clipped to a rectangle, plus the dual Delaunay
// edges for pictures. Built with Boost.Polygon's voronoi builder on integer coordinates.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "tacit/core/field.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit {

/// Result of point_voronoi(). Plain data; all indices refer to the vectors named in the comment.
struct PointVoronoi {
  /// Voronoi vertices strictly inside the bounds, sorted by (x, then y). A vertex shared by k >= 3
  /// cocircular sites appears once.
  std::vector<Vec2> nodes;
  /// node_sites[i]: the input site indices equidistant from nodes[i] (sorted ascending, >= 3).
  /// For duplicated input sites only the lowest index of the duplicates is listed.
  std::vector<std::vector<std::size_t>> node_sites;
  /// Finite Voronoi edges with both end nodes in `nodes`: pairs (i, j) into `nodes`, i < j,
  /// sorted, unique.
  std::vector<std::array<std::size_t, 2>> edges;
  /// Points where Voronoi edges (finite edges, rays or full lines) meet the boundary of the
  /// bounds rectangle, sorted by (x, then y), exact duplicates removed. A Voronoi vertex lying
  /// exactly on the boundary is reported here (once), not in `nodes`.
  std::vector<Vec2> boundary_nodes;
  /// boundary_node_sites[i]: the two input sites whose bisector crosses at boundary_nodes[i]
  /// (sorted). For a Voronoi vertex exactly on the boundary: the first two of its sites.
  std::vector<std::array<std::size_t, 2>> boundary_node_sites;
  /// Dual (Delaunay) edges: pairs of input site indices (i < j) whose Voronoi cells share an
  /// edge, sorted, unique. Four cocircular sites give a quadrilateral face (no diagonal).
  std::vector<std::array<std::size_t, 2>> delaunay_edges;
};

/// Largest |coordinate| (m) accepted by point_voronoi(): input is scaled to integer micrometres
/// for Boost.Polygon, which needs 32-bit integers.
inline constexpr double kPointVoronoiMaxCoordinate = 1000.0;
/// Grid of the integer input (m). Sites closer than this are treated as one site.
inline constexpr double kPointVoronoiResolution = 1e-6;

/// Computes the point Voronoi diagram of `sites` (metres) and clips it to `bounds`.
///
/// Behaviour on degenerate input (all documented, none throws):
/// - 0 or 1 site: empty result. 2 sites: no nodes; the bisector line gives 0 or 2 boundary nodes
///   and one Delaunay edge.
/// - Duplicates (sites equal after rounding to kPointVoronoiResolution) are merged into the
///   lowest index; the other indices never appear in the result.
/// - Collinear sites: no nodes; parallel bisector lines give boundary nodes; Delaunay edges join
///   neighbours along the line.
/// - Sites outside the bounds take part in the diagram (they shape the nodes inside); only the
///   output is clipped.
/// Node positions are recomputed in double precision as circumcentres of the original
/// (unrounded) sites, so they are exact to floating-point accuracy; Boost decides the topology.
///
/// Preconditions: every site finite with |x|, |y| <= kPointVoronoiMaxCoordinate; bounds finite
/// with xmin < xmax and ymin < ymax. Violations throw std::invalid_argument (message names the
/// offending site index or the bounds).
/// Complexity O(n log n).
PointVoronoi point_voronoi(std::span<const Vec2> sites, const Bounds& bounds);

}  // namespace tacit
