#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "geometry_test_util.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/point_voronoi.hpp"

using namespace tacit;
using Catch::Matchers::WithinAbs;
using tacit::test::has_point;
using Pair = std::array<std::size_t, 2>;

namespace {

const Bounds kBox{-5.0, -3.0, 5.0, 3.0};

/// x where a polyline crosses y = y0 (first crossing), or NaN.
double crossing_x(const std::vector<Vec2>& pl, double y0) {
  for (std::size_t i = 0; i + 1 < pl.size(); ++i) {
    const double a = pl[i].y - y0, b = pl[i + 1].y - y0;
    if (a == 0.0) return pl[i].x;
    if ((a < 0.0) != (b < 0.0)) {
      const double t = a / (a - b);
      return pl[i].x + (pl[i + 1].x - pl[i].x) * t;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Checks the invariants of a diagram against the definition (brute force over all sites).
void check_invariants(const Elvd& e, const std::vector<AsymmetricSite>& sites, const Bounds& b) {
  const auto foci = test::foci_of(sites);
  auto dist = [&](Vec2 p, std::size_t i) {
    return confocal_ellipse_distance(p, foci[i].first, foci[i].second);
  };
  REQUIRE(e.node_sites.size() == e.nodes.size());
  REQUIRE(e.node_distance.size() == e.nodes.size());
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const Vec2 p = e.nodes[i];
    CHECK(b.strictly_contains(p));
    REQUIRE(e.node_sites[i].size() >= 3);
    const double dmin = test::min_distance(p, foci);
    for (std::size_t s : e.node_sites[i]) CHECK(dist(p, s) <= dmin + 1e-6);
    CHECK_THAT(e.node_distance[i], WithinAbs(dmin, 1e-6));
  }
  for (std::size_t i = 0; i + 1 < e.nodes.size(); ++i) {
    CHECK(distance(e.nodes[i], e.nodes[i + 1]) > 1e-4);  // merged below the merge distance
  }
  REQUIRE(e.boundary_node_sites.size() == e.boundary_nodes.size());
  for (std::size_t i = 0; i < e.boundary_nodes.size(); ++i) {
    const Vec2 q = e.boundary_nodes[i];
    CHECK(b.contains(q));
    CHECK(std::min({q.x - b.xmin, b.xmax - q.x, q.y - b.ymin, b.ymax - q.y}) < 1e-9);
    const auto [s0, s1] = e.boundary_node_sites[i];
    const double dmin = test::min_distance(q, foci);
    CHECK(dist(q, s0) <= dmin + 1e-6);
    CHECK(dist(q, s1) <= dmin + 1e-6);
  }
  for (const auto& pl : e.bisector_polylines) {
    REQUIRE(pl.points.size() >= 2);
    for (Vec2 p : pl.points) {
      const double dmin = test::min_distance(p, foci);
      CHECK(dist(p, pl.sites[0]) <= dmin + 1e-6);
      CHECK(dist(p, pl.sites[1]) <= dmin + 1e-6);
    }
  }
  for (const auto& edge : e.edges) {
    for (std::size_t n : edge.nodes) {
      REQUIRE(n < e.nodes.size());
      const auto& ns = e.node_sites[n];
      CHECK(std::binary_search(ns.begin(), ns.end(), edge.sites[0]));
      CHECK(std::binary_search(ns.begin(), ns.end(), edge.sites[1]));
    }
  }
}

}  // namespace

TEST_CASE("elvd: 0 and 1 sites give an empty diagram") {
  const Elvd none = elliptical_line_voronoi(std::vector<AsymmetricSite>{}, kBox);
  CHECK(none.nodes.empty());
  CHECK(none.boundary_nodes.empty());
  CHECK(none.bisector_polylines.empty());
  CHECK(none.complete);
  const Elvd one =
      elliptical_line_voronoi(std::vector<AsymmetricSite>{{{1, 1}, {1, 0}, 1.0}}, kBox);
  CHECK(one.nodes.empty());
  CHECK(one.boundary_nodes.empty());
  CHECK(one.bisector_polylines.empty());
  REQUIRE(one.foci.size() == 1);
  CHECK(distance(one.foci[0].second, {2, 1}) < 1e-15);
}

TEST_CASE("elvd: two point sites give their straight bisector") {
  const std::vector<AsymmetricSite> sites{{{-1, 0}, {1, 0}, 0.0}, {{1, 0}, {0, 0}, 2.0}};
  const Elvd e = elliptical_line_voronoi(sites, kBox);
  CHECK(e.nodes.empty());
  REQUIRE(e.boundary_nodes.size() == 2);
  CHECK(distance(e.boundary_nodes[0], {0, -3}) < 1e-9);
  CHECK(distance(e.boundary_nodes[1], {0, 3}) < 1e-9);
  CHECK(e.boundary_node_sites[0] == Pair{0, 1});
  REQUIRE(e.bisector_polylines.size() == 1);
  for (Vec2 p : e.bisector_polylines[0].points) CHECK(std::abs(p.x) < 1e-9);
  CHECK(e.complete);
  check_invariants(e, sites, kBox);
}

TEST_CASE("elvd: f = 0 equals the point Voronoi diagram on hand cases") {
  const std::vector<std::vector<Vec2>> cases{
      {{0, 0}, {2, 0}, {0, 2}},
      {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}},  // degree-4 node
      {{3, 0}, {0, 0}, {1, 0}},              // collinear: no node
      {{-3, -2}, {3, -2}, {0, 2.5}, {0, -0.5}, {-4, 2}, {4, 2}},
  };
  for (const auto& pts : cases) {
    const auto sites = test::as_point_sites(pts);
    const PointVoronoi pv = point_voronoi(pts, kBox);
    const Elvd e = elliptical_line_voronoi(sites, kBox);
    REQUIRE(e.nodes.size() == pv.nodes.size());
    for (std::size_t i = 0; i < pv.nodes.size(); ++i) {
      CHECK(distance(e.nodes[i], pv.nodes[i]) < 1e-9);
      CHECK(e.node_sites[i] == pv.node_sites[i]);
    }
    REQUIRE(e.boundary_nodes.size() == pv.boundary_nodes.size());
    for (Vec2 q : pv.boundary_nodes) CHECK(has_point(e.boundary_nodes, q, 1e-9));
    CHECK(e.complete);
    check_invariants(e, sites, kBox);
  }
}

TEST_CASE("elvd: f = 0 equals the point Voronoi diagram on random sites") {
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 100; seed < 140; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 3 + seed % 12;
    const auto pts = test::random_points(seed, n, field, 0.5);
    // Mixed conventions for a point site: f == 0 with some dir, or a zero dir with f > 0.
    auto sites = test::as_point_sites(pts);
    for (std::size_t i = 0; i < sites.size(); i += 2) sites[i] = {pts[i], {0, 0}, 0.7};
    const PointVoronoi pv = point_voronoi(pts, field);
    const Elvd e = elliptical_line_voronoi(sites, field);
    CHECK(e.complete);
    REQUIRE(e.nodes.size() == pv.nodes.size());
    for (std::size_t i = 0; i < pv.nodes.size(); ++i) {
      CHECK(distance(e.nodes[i], pv.nodes[i]) < 1e-6);
      CHECK(e.node_sites[i] == pv.node_sites[i]);
    }
    REQUIRE(e.boundary_nodes.size() == pv.boundary_nodes.size());
    for (std::size_t i = 0; i < pv.boundary_nodes.size(); ++i) {
      CHECK(distance(e.boundary_nodes[i], pv.boundary_nodes[i]) < 1e-6);
      CHECK(e.boundary_node_sites[i] == pv.boundary_node_sites[i]);
    }
    // The traced node-to-node arcs are exactly the finite Voronoi edges.
    std::vector<Pair> edges;
    for (const auto& ed : e.edges) edges.push_back(ed.nodes);
    std::sort(edges.begin(), edges.end());
    CHECK(edges == pv.edges);
    check_invariants(e, sites, field);
  }
}

TEST_CASE("elvd: an area of interest pushes the bisector away from the obstacle") {
  // A at the origin looking at B = (4, 0) with f = 1: on the axis, d_A = 2(x - 1) and
  // d_B = 2(4 - x), so the bisector crosses the axis at x = 2.5 instead of 2.
  const AsymmetricSite b_site{{4, 0}, {0, 0}, 0.0};
  for (const auto& [dir, expected] :
       std::vector<std::pair<Vec2, double>>{{{1, 0}, 2.5}, {{0, 0}, 2.0}, {{-1, 0}, 2.0}}) {
    const std::vector<AsymmetricSite> sites{{{0, 0}, dir, 1.0}, b_site};
    ElvdOptions fine;  // dense polylines, as for pictures
    fine.max_step = 0.05;
    const Elvd e = elliptical_line_voronoi(sites, kBox, fine);
    CHECK(e.nodes.empty());
    REQUIRE(e.bisector_polylines.size() == 1);
    const double x = crossing_x(e.bisector_polylines[0].points, 0.0);
    CHECK_THAT(x, WithinAbs(expected, 1e-3));
    // Exactly: the crossing is where the two distances are equal on the axis.
    CHECK_THAT(site_distance({expected, 0}, sites[0]),
               WithinAbs(site_distance({expected, 0}, sites[1]), 1e-12));
    check_invariants(e, sites, kBox);
  }
  // Sideways interest: the bisector bends towards B on A's side of interest (+y) only.
  const std::vector<AsymmetricSite> side{{{0, 0}, {0, 1}, 1.5}, b_site};
  const Elvd e = elliptical_line_voronoi(side, kBox);
  REQUIRE(e.bisector_polylines.size() == 1);
  const auto& pl = e.bisector_polylines[0].points;
  const double x_up = crossing_x(pl, 1.5), x_down = crossing_x(pl, -1.5);
  CHECK(x_up > x_down + 0.1);
  check_invariants(e, side, kBox);
}

TEST_CASE("elvd: a node moves away from the obstacle looking at it") {
  const std::vector<Vec2> pts{{-2, -1.5}, {2, -1.5}, {0, 2}};
  const Elvd flat = elliptical_line_voronoi(test::as_point_sites(pts), kBox);
  REQUIRE(flat.nodes.size() == 1);
  auto sites = test::as_point_sites(pts);
  sites[2] = {{0, 2}, {0, -1}, 1.0};  // the top obstacle looks down at the node
  const Elvd e = elliptical_line_voronoi(sites, kBox);
  REQUIRE(e.nodes.size() == 1);
  CHECK_THAT(e.nodes[0].x, WithinAbs(0.0, 1e-9));  // symmetry
  CHECK(e.nodes[0].y < flat.nodes[0].y - 0.1);
  check_invariants(e, sites, kBox);
}

TEST_CASE("elvd: duplicates are ignored - result in input indices") {
  const std::vector<AsymmetricSite> sites{{{0, 0}, {1, 0}, 0.5},
                                          {{2, 0}, {0, 0}, 0.0},
                                          {{0, 0}, {2, 0}, 0.5},  // same foci as site 0
                                          {{0, 2}, {0, 0}, 0.0}};
  const Elvd e = elliptical_line_voronoi(sites, kBox);
  REQUIRE(e.nodes.size() == 1);
  CHECK(e.node_sites[0] == std::vector<std::size_t>{0, 1, 3});
  for (const auto& bs : e.boundary_node_sites) CHECK((bs[0] != 2 && bs[1] != 2));
  REQUIRE(e.foci.size() == 4);
  check_invariants(e, sites, kBox);
}

TEST_CASE("elvd: crossing and overlapping areas of interest") {
  // Two obstacles facing each other (segments overlap) and two crossing in an X, plus others.
  const std::vector<AsymmetricSite> sites{{{-1, 0}, {1, 0}, 1.5},  {{1, 0}, {-1, 0}, 1.5},
                                          {{0, -2}, {0, 1}, 1.0},  {{-3, 1}, {1, -1}, 1.2},
                                          {{-3, -1}, {1, 1}, 1.2}, {{3, 2}, {0, 0}, 0.0}};
  const Elvd e = elliptical_line_voronoi(sites, kBox);
  CHECK(e.complete);
  CHECK(!e.nodes.empty());
  check_invariants(e, sites, kBox);
}

TEST_CASE("elvd: point sites inside a long area of interest form an enclosed cluster") {
  // The long site's region surrounds the two point sites near its midpoint; their two nodes are
  // not connected to the bounds by any bisector.
  const std::vector<AsymmetricSite> sites{
      {{-2, 0}, {1, 0}, 4.0}, {{-0.15, 1.0}, {0, 0}, 0.0}, {{0.15, 1.0}, {0, 0}, 0.0}};
  const Elvd e = elliptical_line_voronoi(sites, kBox);
  CHECK(e.complete);
  REQUIRE(e.nodes.size() == 2);
  for (const auto& ns : e.node_sites) CHECK(ns == std::vector<std::size_t>{0, 1, 2});
  CHECK(e.boundary_nodes.empty());
  REQUIRE(e.edges.size() >= 1);
  check_invariants(e, sites, kBox);
}

TEST_CASE("elvd: without tracing / seeds alone give a subset of the nodes") {
  // Tracing walks the diagram from every known node and boundary node and so finds nodes the
  // seeds miss; without it the nodes are still valid, only possibly fewer.
  const Bounds field = test::spl_bounds();
  std::size_t seeded = 0, traced = 0;
  for (std::uint32_t seed = 200; seed < 240; ++seed) {
    CAPTURE(seed);
    const auto sites = test::random_sites(seed, 7, field, 1.0, 0.2);
    const Elvd full = elliptical_line_voronoi(sites, field);
    ElvdOptions opt;
    opt.mode = ElvdMode::seeds;
    const Elvd fast = elliptical_line_voronoi(sites, field, opt);
    CHECK(fast.bisector_polylines.empty());
    CHECK(fast.edges.empty());
    CHECK(fast.boundary_nodes.size() == full.boundary_nodes.size());
    for (Vec2 p : fast.nodes) CHECK(has_point(full.nodes, p, 1e-6));
    check_invariants(fast, sites, field);
    seeded += fast.nodes.size();
    traced += full.nodes.size();
  }
  CHECK(seeded <= traced);
  CHECK(seeded >= traced * 9 / 10);  // the seeds find the vast majority
}

TEST_CASE("elvd: traced arcs are consistent on random asymmetric sites") {
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 300; seed < 330; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 3 + seed % 10;
    const auto sites = test::random_sites(seed, n, field, 1.2, 0.2, 0.5);
    const Elvd e = elliptical_line_voronoi(sites, field);
    CHECK(e.complete);
    check_invariants(e, sites, field);
    // Every node has at least three arcs (degree >= 3 in the traced graph) and every boundary
    // node exactly one.
    std::vector<int> degree(e.nodes.size(), 0);
    std::vector<int> bdegree(e.boundary_nodes.size(), 0);
    for (const auto& pl : e.bisector_polylines) {
      for (Vec2 end : {pl.points.front(), pl.points.back()}) {
        for (std::size_t i = 0; i < e.nodes.size(); ++i) {
          if (distance(end, e.nodes[i]) < 1e-9) ++degree[i];
        }
        for (std::size_t i = 0; i < e.boundary_nodes.size(); ++i) {
          if (distance(end, e.boundary_nodes[i]) < 1e-9) ++bdegree[i];
        }
      }
    }
    for (int dg : degree) CHECK(dg >= 3);
    for (int dg : bdegree) CHECK(dg == 1);
  }
}

TEST_CASE("elvd: polyline points are at most about max_step apart") {
  const Bounds field = test::spl_bounds();
  for (double step : {0.05, 0.3}) {
    CAPTURE(step);
    ElvdOptions opt;
    opt.max_step = step;
    for (std::uint32_t seed = 400; seed < 405; ++seed) {
      const auto sites = test::random_sites(seed, 8, field, 1.0, 0.2);
      const Elvd e = elliptical_line_voronoi(sites, field, opt);
      CHECK(e.complete);
      for (const auto& pl : e.bisector_polylines) {
        for (std::size_t i = 0; i + 1 < pl.points.size(); ++i) {
          CHECK(distance(pl.points[i], pl.points[i + 1]) <= 1.3 * step + 1e-9);
        }
      }
      check_invariants(e, sites, field);
    }
  }
}

TEST_CASE("elvd: invalid input throws std::invalid_argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto run = [](std::vector<AsymmetricSite> s, Bounds b = kBox, ElvdOptions o = {}) {
    return elliptical_line_voronoi(s, b, o);
  };
  CHECK_THROWS_AS(run({{{0, 0}, {1, 0}, 1}, {{nan, 0}, {1, 0}, 1}}), std::invalid_argument);
  CHECK_THROWS_WITH(run({{{0, 0}, {1, 0}, 1}, {{nan, 0}, {1, 0}, 1}}), Catch::Contains("site 1"));
  CHECK_THROWS_AS(run({{{0, 0}, {inf, 0}, 1}}), std::invalid_argument);
  CHECK_THROWS_AS(run({{{0, 0}, {1, 0}, -1}}), std::invalid_argument);
  CHECK_THROWS_AS(run({{{0, 0}, {1, 0}, nan}}), std::invalid_argument);
  CHECK_THROWS_AS(run({{{999, 0}, {1, 0}, 5}}), std::invalid_argument);  // focus beyond 1000 m
  CHECK_THROWS_AS(run({}, Bounds{0, 0, 0, 1}), std::invalid_argument);
  ElvdOptions bad;
  bad.max_step = 0.0;
  CHECK_THROWS_AS(run({}, kBox, bad), std::invalid_argument);
  bad = {};
  bad.merge_distance = nan;
  CHECK_THROWS_AS(run({}, kBox, bad), std::invalid_argument);
  bad = {};
  bad.max_evaluations = 0;
  CHECK_THROWS_AS(run({}, kBox, bad), std::invalid_argument);
}

TEST_CASE("elvd: an exhausted budget is reported / never a crash") {
  const auto sites = test::random_sites(7, 8, test::spl_bounds(), 1.0);
  ElvdOptions opt;
  opt.max_evaluations = 500;
  const Elvd e = elliptical_line_voronoi(sites, test::spl_bounds(), opt);
  CHECK_FALSE(e.complete);
  check_invariants(e, sites, test::spl_bounds());
}
