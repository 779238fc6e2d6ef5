#include "tacit/core/elvd.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "elvd_boundary_scan.hpp"
#include "elvd_builder.hpp"
#include "elvd_certificate.hpp"
#include "tacit/core/point_voronoi.hpp"

namespace tacit {
namespace elvd_detail {

Elvd Builder::run(std::span<const AsymmetricSite> input) {
  Elvd out;
  out.foci.reserve(input.size());
  for (const auto& site : input) out.foci.push_back(site_foci(site));
  if (s_.size() >= 2) {
    // About two nodes per site on the bench scenes: one allocation of each per-node list.
    nodes_.reserve(3 * s_.size());
    node_ends_.reserve(3 * s_.size());
    ends_made_.reserve(3 * s_.size());
    bnodes_.reserve(s_.size() + 8);  // boundary nodes: about one per site near the bounds
    if (s_.size() >= 3) seed_nodes();
    if (!BoundaryScan(s_, b_, opt_.boundary_tolerance, bnodes_).run()) complete_ = false;
    if (opt_.mode == ElvdMode::traced) {
      trace_all();
    } else if (opt_.mode == ElvdMode::certified) {
      Certificate(*this).run();
      arcs_.clear();  // a part of the arcs only: edges and polylines are for ElvdMode::traced
    }
  }

  // Nodes sorted by (x, y); remap.
  std::vector<std::size_t> order(nodes_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return less_xy(nodes_[x].p, nodes_[y].p); });
  std::vector<std::size_t> rank(nodes_.size());
  out.nodes.reserve(nodes_.size());
  out.node_sites.reserve(nodes_.size());
  out.node_distance.reserve(nodes_.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    Node& n = nodes_[order[i]];
    rank[order[i]] = i;
    out.nodes.push_back(n.p);
    // The node's own tie list becomes its output site list (input ids, sorted): the builder
    // is done with it, and one allocation per node is saved.
    std::vector<std::size_t> ids = std::move(n.tie);
    for (std::size_t& l : ids) l = s_[l].input;
    small_stable_sort(ids.begin(), ids.end(), std::less<>{});  // distinct input ids
    out.node_sites.push_back(std::move(ids));
    out.node_distance.push_back(n.d);
  }

  std::vector<std::size_t> border(bnodes_.size());
  for (std::size_t i = 0; i < border.size(); ++i) border[i] = i;
  std::sort(border.begin(), border.end(),
            [&](std::size_t x, std::size_t y) { return less_xy(bnodes_[x].p, bnodes_[y].p); });
  out.boundary_nodes.reserve(border.size());
  out.boundary_node_sites.reserve(border.size());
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

}  // namespace elvd_detail

namespace {

using elvd_detail::Builder;
using elvd_detail::len;
using elvd_detail::Site;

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
      // A coordinate difference above 2e-6 puts the foci farther apart than 1e-6 (rounding
      // included), so the square roots are needed only for near pairs.
      const Vec2 da = o.a - s.a;
      if (std::abs(da.x) > 2e-6 || std::abs(da.y) > 2e-6) continue;
      if (len(da) <= 1e-6 && len(o.b - s.b) <= 1e-6) duplicate = true;
    }
    if (!duplicate) internal.push_back(s);
  }
  Builder builder(std::move(internal), bounds, options);
  return builder.run(sites);
}

}  // namespace tacit