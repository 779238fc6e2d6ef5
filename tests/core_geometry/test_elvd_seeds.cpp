// The seeds-only ELVD (ElvdMode::seeds, TeamAgent's and tacit-bench's V stage) against
// the exhaustive references: the point Voronoi diagram for f = 0 and the traced ELVD (itself
// checked against brute force in test_elvd_bruteforce) for asymmetric sites, on random scenes
// with fixed seeds, including dense clusters and site counts above the grid threshold (24).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "geometry_test_util.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/point_voronoi.hpp"

using namespace tacit;
using tacit::test::has_point;
using tacit::test::seeds_only_options;

namespace {

/// Shrinks the sites towards the origin: a dense cluster (about 4 sites per m^2 at n = 100).
std::vector<AsymmetricSite> clustered(std::vector<AsymmetricSite> s, double scale) {
  for (auto& x : s) x.at = x.at * scale;
  return s;
}

}  // namespace

TEST_CASE("elvd seeds: the midpoint lower bound of the distance holds on random points") {
  // The grid queries and the pruning of nearest-site scans rely on
  // d(P, s) = |PF| + |PF'| - |FF'| >= 2 |P - M| - |FF'| with M = (F + F') / 2
  // (triangle inequality: |PF| + |PF'| >= |2P - F - F'|), with equality on the segment's axis
  // outside the segment and, for a point site, everywhere.
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  std::uniform_real_distribution<double> uf(0.0, 3.0);
  for (int k = 0; k < 20000; ++k) {
    const Vec2 f0{u(rng), u(rng)};
    const double f = k % 5 == 0 ? 0.0 : uf(rng);
    const Vec2 f1 = f0 + Vec2::from_polar(f, u(rng));
    const Vec2 m = (f0 + f1) * 0.5;
    const Vec2 p = k % 7 == 0 ? m + (f1 - f0) * (0.5 + uf(rng)) : Vec2{u(rng), u(rng)};
    const double d = confocal_ellipse_distance(p, f0, f1);
    const double bound = 2.0 * distance(p, m) - distance(f0, f1);
    REQUIRE(d >= bound - 1e-12);
    if (f == 0.0 || k % 7 == 0) CHECK(d == Approx(bound).margin(1e-9));
  }
}

TEST_CASE("elvd seeds: f = 0 without tracing equals the point Voronoi diagram up to 100 sites") {
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 300; seed < 340; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 3 + (seed * 7) % 98;  // 3 .. 100: the grid is on above 24 sites
    auto pts = test::random_points(seed, n, field, 0.5);
    if (seed % 4 == 3) {
      for (auto& p : pts) p = p * 0.3;  // dense cluster
    }
    const PointVoronoi pv = point_voronoi(pts, field);
    const Elvd e = elliptical_line_voronoi(test::as_point_sites(pts), field, seeds_only_options());
    CHECK(e.complete);
    // Nodes closer than merge_distance (1e-4 m) are one ELVD node (dense clusters have a few);
    // otherwise the node lists are equal.
    bool close_pair = false;
    for (std::size_t i = 0; i + 1 < pv.nodes.size(); ++i) {
      for (std::size_t j = i + 1; j < pv.nodes.size(); ++j) {
        if (distance(pv.nodes[i], pv.nodes[j]) <= 1e-4) close_pair = true;
      }
    }
    for (Vec2 q : pv.nodes) CHECK(has_point(e.nodes, q, 1e-4 + 1e-6));
    for (Vec2 p : e.nodes) CHECK(has_point(pv.nodes, p, 1e-6));
    if (!close_pair) {
      REQUIRE(e.nodes.size() == pv.nodes.size());
      for (std::size_t i = 0; i < pv.nodes.size(); ++i) {
        CHECK(distance(e.nodes[i], pv.nodes[i]) < 1e-6);
        CHECK(e.node_sites[i] == pv.node_sites[i]);
      }
    }
    REQUIRE(e.boundary_nodes.size() == pv.boundary_nodes.size());
    for (std::size_t i = 0; i < pv.boundary_nodes.size(); ++i) {
      CHECK(distance(e.boundary_nodes[i], pv.boundary_nodes[i]) < 1e-6);
      CHECK(e.boundary_node_sites[i] == pv.boundary_node_sites[i]);
    }
  }
}

TEST_CASE("elvd seeds: asymmetric sites - every seed node is a traced node and most are found") {
  // Seeds alone are an approximation: a node the generators' Delaunay triangles and their flips
  // do not lead to is missed (tracing finds it). What must hold exactly: every node reported is
  // a node by the definition and one of the reference (within 1 mm), and the boundary
  // nodes are the reference's. The share of missed nodes is bounded by what was measured on
  // these scenes (see docs/geometry.md), so a regression of the seeds shows here.
  const Bounds field = test::spl_bounds();
  std::size_t found = 0, reference = 0, found_dense = 0, reference_dense = 0;
  std::size_t incomplete_references = 0;
  for (std::uint32_t seed = 400; seed < 460; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 7 + (seed * 13) % 94;  // 7 .. 100
    const double f_max = seed % 3 == 0 ? 2.5 : 1.0;
    const double p_point = seed % 5 == 0 ? 0.3 : 0.0;
    auto sites = test::random_sites(seed, n, field, f_max, p_point);
    const bool dense = seed % 4 == 3;
    if (dense) sites = clustered(sites, 0.4);
    const Elvd ref = elliptical_line_voronoi(sites, field);
    const Elvd fast = elliptical_line_voronoi(sites, field, seeds_only_options());
    CHECK(fast.complete);
    // The traced reference gives up on one of these scenes (seed 455, dense, f up to 2.5 m: an
    // arc it cannot follow); it is then no reference.
    if (!ref.complete) {
      ++incomplete_references;
      continue;
    }
    const auto foci = test::foci_of(sites);
    for (std::size_t i = 0; i < fast.nodes.size(); ++i) {
      const Vec2 p = fast.nodes[i];
      const auto it = std::find_if(ref.nodes.begin(), ref.nodes.end(),
                                   [&](Vec2 q) { return distance(p, q) <= 1e-3; });
      // Within 1 mm: near-concurrent crossings of three segments make clusters of nodes a
      // fraction of a millimetre apart, of which the two paths may report different members.
      CHECK(it != ref.nodes.end());
      const double dmin = test::min_distance(p, foci);
      for (std::size_t s : fast.node_sites[i]) {
        CHECK(confocal_ellipse_distance(p, foci[s].first, foci[s].second) <= dmin + 1e-6);
      }
    }
    for (Vec2 q : fast.boundary_nodes) CHECK(has_point(ref.boundary_nodes, q, 1e-9));
    std::size_t hit = 0;
    for (Vec2 q : ref.nodes) hit += has_point(fast.nodes, q, 1e-3) ? 1 : 0;
    (dense ? found_dense : found) += hit;
    (dense ? reference_dense : reference) += ref.nodes.size();
  }
  INFO("spread: " << found << " of " << reference << ", dense: " << found_dense << " of "
                  << reference_dense);
  CHECK(reference > 2000);
  CHECK(reference_dense > 500);
  CHECK(incomplete_references <= 1);
  // Measured: 3518 of 3697 (95.2 %) spread, 1666 of 2216 (75.2 %) in the dense clusters.
  CHECK(found >= reference * 93 / 100);
  CHECK(found_dense >= reference_dense * 70 / 100);
}
