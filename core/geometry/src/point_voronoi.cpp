#include "tacit/core/point_voronoi.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <boost/polygon/voronoi.hpp>

#include "geometry_util.hpp"

namespace tacit {
namespace {

using IPoint = boost::polygon::point_data<std::int32_t>;
using Diagram = boost::polygon::voronoi_diagram<double>;
using geometry_detail::clip_to_bounds;
using geometry_detail::less_xy;

constexpr double kScale = 1.0 / kPointVoronoiResolution;  // integer units per metre

/// Circumcentre of a, b, c, or nullopt when they are (numerically) collinear.
std::optional<Vec2> circumcentre(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * ab.cross(ac);
  const double scale = ab.squared_norm() * ac.squared_norm();
  if (!(std::abs(d) > 1e-14 * std::sqrt(scale))) return std::nullopt;
  const double ab2 = ab.squared_norm(), ac2 = ac.squared_norm();
  const Vec2 o{(ac.y * ab2 - ab.y * ac2) / d, (ab.x * ac2 - ac.x * ab2) / d};
  const Vec2 r = a + o;
  if (!is_finite(r)) return std::nullopt;
  return r;
}

struct Unique {
  std::vector<IPoint> points;      // deduplicated integer sites (input to Boost)
  std::vector<std::size_t> index;  // points[k] is input site index[k] (lowest of duplicates)
};

Unique deduplicate(std::span<const Vec2> sites) {
  std::vector<std::pair<IPoint, std::size_t>> all;
  all.reserve(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const Vec2 s = sites[i];
    if (!is_finite(s)) {
      throw std::invalid_argument("point_voronoi: site " + std::to_string(i) +
                                  " is not finite (NaN or infinity)");
    }
    if (std::abs(s.x) > kPointVoronoiMaxCoordinate || std::abs(s.y) > kPointVoronoiMaxCoordinate) {
      throw std::invalid_argument("point_voronoi: site " + std::to_string(i) +
                                  " exceeds the coordinate limit of 1000 m");
    }
    all.emplace_back(IPoint(static_cast<std::int32_t>(std::llround(s.x * kScale)),
                            static_cast<std::int32_t>(std::llround(s.y * kScale))),
                     i);
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    if (a.first.x() != b.first.x()) return a.first.x() < b.first.x();
    if (a.first.y() != b.first.y()) return a.first.y() < b.first.y();
    return a.second < b.second;
  });
  Unique u;
  for (const auto& [p, i] : all) {
    if (!u.points.empty() && u.points.back() == p) continue;  // keeps the lowest index
    u.points.push_back(p);
    u.index.push_back(i);
  }
  return u;
}

struct BoundaryHit {
  Vec2 at;
  std::array<std::size_t, 2> sites;
};

std::array<std::size_t, 2> ordered(std::size_t a, std::size_t b) {
  return a < b ? std::array<std::size_t, 2>{a, b} : std::array<std::size_t, 2>{b, a};
}

}  // namespace

PointVoronoi point_voronoi(std::span<const Vec2> sites, const Bounds& bounds) {
  geometry_detail::require_valid_bounds(bounds, "point_voronoi");
  const Unique u = deduplicate(sites);
  PointVoronoi out;
  if (u.points.size() < 2) return out;

  Diagram vd;
  boost::polygon::construct_voronoi(u.points.begin(), u.points.end(), &vd);

  auto site_of = [&](const Diagram::cell_type* c) { return u.index[c->source_index()]; };
  auto pos_of = [&](const Diagram::cell_type* c) { return sites[site_of(c)]; };

  // Vertices: positions (recomputed from the unrounded sites) and their sites.
  const auto& verts = vd.vertices();
  std::vector<Vec2> vpos(verts.size());
  std::vector<std::vector<std::size_t>> vsites(verts.size());
  for (std::size_t k = 0; k < verts.size(); ++k) {
    const auto& v = verts[k];
    const Vec2 boost_pos{v.x() / kScale, v.y() / kScale};
    std::vector<std::size_t> ids;
    const auto* e = v.incident_edge();
    do {
      ids.push_back(site_of(e->cell()));
      e = e->rot_next();
    } while (e != v.incident_edge());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    Vec2 p = boost_pos;
    if (ids.size() >= 3) {
      const auto c = circumcentre(sites[ids[0]], sites[ids[1]], sites[ids[2]]);
      // Boost decided the topology on the rounded sites; keep its vertex if the exact
      // circumcentre of the original sites is unexpectedly far (ill-conditioned triple).
      if (c && distance(*c, boost_pos) < 1e-3) p = *c;
    }
    vpos[k] = p;
    vsites[k] = std::move(ids);
  }

  // Nodes strictly inside, sorted by (x, y).
  std::vector<std::size_t> inside;
  for (std::size_t k = 0; k < verts.size(); ++k) {
    if (bounds.strictly_contains(vpos[k])) inside.push_back(k);
  }
  std::sort(inside.begin(), inside.end(),
            [&](std::size_t a, std::size_t b) { return less_xy(vpos[a], vpos[b]); });
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> node_of(verts.size(), kNone);
  for (std::size_t i = 0; i < inside.size(); ++i) {
    node_of[inside[i]] = i;
    out.nodes.push_back(vpos[inside[i]]);
    out.node_sites.push_back(vsites[inside[i]]);
  }

  std::vector<BoundaryHit> hits;
  // Vertices exactly on the boundary.
  for (std::size_t k = 0; k < verts.size(); ++k) {
    if (bounds.contains(vpos[k]) && !bounds.strictly_contains(vpos[k]) && vsites[k].size() >= 2) {
      hits.push_back({vpos[k], {vsites[k][0], vsites[k][1]}});
    }
  }

  auto vertex_index = [&](const Diagram::vertex_type* v) {
    return static_cast<std::size_t>(v - verts.data());
  };
  const auto& edges = vd.edges();
  for (std::size_t k = 0; k + 1 < edges.size(); k += 2) {  // twins are stored side by side
    const auto& e = edges[k];
    const auto* c1 = e.cell();
    const auto* c2 = e.twin()->cell();
    const auto pair = ordered(site_of(c1), site_of(c2));
    out.delaunay_edges.push_back(pair);

    // The edge lies on the bisector of p1, p2: mid + t * dir (Boost's convention: vertex0 is on
    // the -dir side, vertex1 on the +dir side). Clipping is done on this exact line, with the
    // vertices projected onto it, so boundary nodes are exactly equidistant from p1 and p2.
    const Vec2 p1 = pos_of(c1), p2 = pos_of(c2);
    const Vec2 mid = (p1 + p2) * 0.5;
    const Vec2 d = Vec2{p1.y - p2.y, p2.x - p1.x}.normalized();
    const auto* v0 = e.vertex0();
    const auto* v1 = e.vertex1();
    if (v0 && v1 && node_of[vertex_index(v0)] != kNone && node_of[vertex_index(v1)] != kNone) {
      out.edges.push_back(ordered(node_of[vertex_index(v0)], node_of[vertex_index(v1)]));
      continue;  // both ends strictly inside: the edge never meets the boundary
    }
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const Vec2 origin = mid;
    const double tlo = v0 ? (vpos[vertex_index(v0)] - mid).dot(d) : -kInf;
    const double thi = v1 ? (vpos[vertex_index(v1)] - mid).dot(d) : kInf;
    if (!(tlo < thi)) continue;  // zero-length edge: nothing to clip
    const auto clip = clip_to_bounds(origin, d, tlo, thi, bounds);
    if (!clip) continue;
    const auto [t0, t1] = *clip;
    // An end of the clipped interval that is not an end of the edge is a boundary crossing
    // (a touching point gives t0 == t1 twice; duplicates are removed below).
    if (t0 > tlo) hits.push_back({origin + d * t0, pair});
    if (t1 < thi) hits.push_back({origin + d * t1, pair});
  }

  std::sort(hits.begin(), hits.end(), [](const BoundaryHit& a, const BoundaryHit& b) {
    if (a.at != b.at) return less_xy(a.at, b.at);
    return a.sites < b.sites;
  });
  for (const auto& h : hits) {
    if (!out.boundary_nodes.empty() && distance(out.boundary_nodes.back(), h.at) < 1e-12) continue;
    out.boundary_nodes.push_back(h.at);
    out.boundary_node_sites.push_back(h.sites);
  }

  std::sort(out.edges.begin(), out.edges.end());
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end()), out.edges.end());
  std::sort(out.delaunay_edges.begin(), out.delaunay_edges.end());
  out.delaunay_edges.erase(std::unique(out.delaunay_edges.begin(), out.delaunay_edges.end()),
                           out.delaunay_edges.end());
  return out;
}

}  // namespace tacit
