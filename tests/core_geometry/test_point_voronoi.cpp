#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "geometry_test_util.hpp"
#include "tacit/core/point_voronoi.hpp"

using namespace tacit;
using Catch::Matchers::WithinAbs;
using tacit::test::has_point;
using Pair = std::array<std::size_t, 2>;

namespace {

const Bounds kBox{-5.0, -5.0, 5.0, 5.0};

bool on_boundary(Vec2 p, const Bounds& b, double tol = 1e-9) {
  const bool inside =
      p.x >= b.xmin - tol && p.x <= b.xmax + tol && p.y >= b.ymin - tol && p.y <= b.ymax + tol;
  const bool on = std::abs(p.x - b.xmin) <= tol || std::abs(p.x - b.xmax) <= tol ||
                  std::abs(p.y - b.ymin) <= tol || std::abs(p.y - b.ymax) <= tol;
  return inside && on;
}

/// Brute force O(n^4): circumcentres of all triples that no site is strictly nearer to.
std::vector<Vec2> brute_force_nodes(const std::vector<Vec2>& s, const Bounds& b) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      for (std::size_t k = j + 1; k < s.size(); ++k) {
        const Vec2 ab = s[j] - s[i], ac = s[k] - s[i];
        const double d = 2.0 * ab.cross(ac);
        if (std::abs(d) < 1e-12) continue;
        const Vec2 c = s[i] + Vec2{(ac.y * ab.squared_norm() - ab.y * ac.squared_norm()) / d,
                                   (ab.x * ac.squared_norm() - ac.x * ab.squared_norm()) / d};
        const double r = distance(c, s[i]);
        bool ok = b.strictly_contains(c);
        for (std::size_t l = 0; l < s.size() && ok; ++l) {
          if (distance(c, s[l]) < r - 1e-9) ok = false;
        }
        if (ok && !has_point(out, c, 1e-7)) out.push_back(c);
      }
    }
  }
  return out;
}

}  // namespace

TEST_CASE("point_voronoi: triangle has its circumcentre as the single node") {
  const std::vector<Vec2> sites{{0, 0}, {2, 0}, {0, 2}};
  const PointVoronoi v = point_voronoi(sites, kBox);
  REQUIRE(v.nodes.size() == 1);
  CHECK_THAT(v.nodes[0].x, WithinAbs(1.0, 1e-12));
  CHECK_THAT(v.nodes[0].y, WithinAbs(1.0, 1e-12));
  CHECK(v.node_sites[0] == std::vector<std::size_t>{0, 1, 2});
  CHECK(v.edges.empty());
  // Three rays leave the node away from the opposite site: x = 1 downwards, y = 1 to the left,
  // y = x towards the top-right corner.
  REQUIRE(v.boundary_nodes.size() == 3);
  CHECK(has_point(v.boundary_nodes, {1.0, -5.0}));
  CHECK(has_point(v.boundary_nodes, {-5.0, 1.0}));
  CHECK(has_point(v.boundary_nodes, {5.0, 5.0}));
  CHECK(v.delaunay_edges == std::vector<Pair>{{0, 1}, {0, 2}, {1, 2}});
}

TEST_CASE("point_voronoi: four cocircular sites give one node of degree four") {
  const std::vector<Vec2> sites{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  const PointVoronoi v = point_voronoi(sites, kBox);
  REQUIRE(v.nodes.size() == 1);
  CHECK(distance(v.nodes[0], {0, 0}) < 1e-12);
  CHECK(v.node_sites[0] == std::vector<std::size_t>{0, 1, 2, 3});
  REQUIRE(v.boundary_nodes.size() == 4);
  for (Vec2 q : {Vec2{0, 5}, Vec2{0, -5}, Vec2{5, 0}, Vec2{-5, 0}}) {
    CHECK(has_point(v.boundary_nodes, q));
  }
  // The Delaunay face is the square itself: no diagonal.
  CHECK(v.delaunay_edges == std::vector<Pair>{{0, 1}, {0, 3}, {1, 2}, {2, 3}});
}

TEST_CASE("point_voronoi: 0 / 1 and 2 sites") {
  CHECK(point_voronoi(std::vector<Vec2>{}, kBox).nodes.empty());
  const PointVoronoi one = point_voronoi(std::vector<Vec2>{{1, 2}}, kBox);
  CHECK(one.nodes.empty());
  CHECK(one.boundary_nodes.empty());
  CHECK(one.delaunay_edges.empty());

  const PointVoronoi two = point_voronoi(std::vector<Vec2>{{-1, 0}, {1, 0}}, kBox);
  CHECK(two.nodes.empty());
  CHECK(two.edges.empty());
  REQUIRE(two.boundary_nodes.size() == 2);
  CHECK(distance(two.boundary_nodes[0], {0, -5}) < 1e-12);
  CHECK(distance(two.boundary_nodes[1], {0, 5}) < 1e-12);
  CHECK(two.boundary_node_sites[0] == Pair{0, 1});
  CHECK(two.delaunay_edges == std::vector<Pair>{{0, 1}});

  // The bisector of two sites may miss the bounds entirely.
  const PointVoronoi away = point_voronoi(std::vector<Vec2>{{20, 0}, {22, 0}}, kBox);
  CHECK(away.boundary_nodes.empty());
  CHECK(away.delaunay_edges == std::vector<Pair>{{0, 1}});
}

TEST_CASE("point_voronoi: duplicates are merged into the lowest index") {
  const std::vector<Vec2> sites{{0, 0}, {2, 0}, {0, 0}, {0, 2}, {2, 0}};
  const PointVoronoi v = point_voronoi(sites, kBox);
  REQUIRE(v.nodes.size() == 1);
  CHECK(distance(v.nodes[0], {1, 1}) < 1e-12);
  CHECK(v.node_sites[0] == std::vector<std::size_t>{0, 1, 3});
  CHECK(v.delaunay_edges == std::vector<Pair>{{0, 1}, {0, 3}, {1, 3}});
  // Sites closer than the integer resolution are duplicates too.
  const std::vector<Vec2> near{{0, 0}, {2, 0}, {0, 2}, {1e-7, 0}};
  const PointVoronoi w = point_voronoi(near, kBox);
  REQUIRE(w.nodes.size() == 1);
  CHECK(w.node_sites[0] == std::vector<std::size_t>{0, 1, 2});
}

TEST_CASE("point_voronoi: collinear sites give parallel bisectors and no node") {
  const std::vector<Vec2> sites{{3, 0}, {0, 0}, {1, 0}};
  const PointVoronoi v = point_voronoi(sites, kBox);
  CHECK(v.nodes.empty());
  CHECK(v.edges.empty());
  REQUIRE(v.boundary_nodes.size() == 4);
  for (Vec2 q : {Vec2{0.5, -5}, Vec2{0.5, 5}, Vec2{2, -5}, Vec2{2, 5}}) {
    CHECK(has_point(v.boundary_nodes, q));
  }
  CHECK(v.delaunay_edges == std::vector<Pair>{{0, 2}, {1, 2}});
}

TEST_CASE("point_voronoi: sites outside the bounds shape the nodes inside") {
  const Bounds small{-1, -1, 1, 1};
  // Circumcentre of these three is the origin, inside the small bounds.
  const std::vector<Vec2> sites{{-10, 0}, {10, 0}, {0, 10}};
  const PointVoronoi v = point_voronoi(sites, small);
  REQUIRE(v.nodes.size() == 1);
  CHECK(distance(v.nodes[0], {0, 0}) < 1e-12);
  // Node outside the bounds: not reported, but its edges crossing the bounds are.
  const std::vector<Vec2> off{{10, 0}, {12, 0}, {11, 3}};
  const PointVoronoi w = point_voronoi(off, small);
  CHECK(w.nodes.empty());
  CHECK(w.boundary_nodes.empty());  // all bisectors stay far from the small box
}

TEST_CASE("point_voronoi: a node exactly on the boundary is a boundary node") {
  // Circumcentre (1, 1) lies on the top side of these bounds.
  const Bounds b{-5, -5, 5, 1};
  const std::vector<Vec2> sites{{0, 0}, {2, 0}, {0, 2}};
  const PointVoronoi v = point_voronoi(sites, b);
  CHECK(v.nodes.empty());
  CHECK(has_point(v.boundary_nodes, {1, 1}));
  for (Vec2 q : v.boundary_nodes) CHECK(on_boundary(q, b));
}

TEST_CASE("point_voronoi: invalid input throws std::invalid_argument") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(point_voronoi(std::vector<Vec2>{{0, 0}, {nan, 1}}, kBox), std::invalid_argument);
  CHECK_THROWS_AS(point_voronoi(std::vector<Vec2>{{inf, 0}}, kBox), std::invalid_argument);
  CHECK_THROWS_AS(point_voronoi(std::vector<Vec2>{{0, 0}, {2000, 0}}, kBox), std::invalid_argument);
  CHECK_THROWS_AS(point_voronoi(std::vector<Vec2>{{0, 0}}, Bounds{1, 0, 0, 1}),
                  std::invalid_argument);
  CHECK_THROWS_AS(point_voronoi(std::vector<Vec2>{{0, 0}}, Bounds{0, 0, nan, 1}),
                  std::invalid_argument);
  CHECK_THROWS_WITH(point_voronoi(std::vector<Vec2>{{0, 0}, {nan, 1}}, kBox),
                    Catch::Contains("site 1"));
}

TEST_CASE("point_voronoi: random sites match the brute-force diagram") {
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 3 + seed % 15;
    const std::vector<Vec2> sites = test::random_points(seed, n, field, 0.5);
    const PointVoronoi v = point_voronoi(sites, field);
    const std::vector<Vec2> ref = brute_force_nodes(sites, field);
    REQUIRE(v.nodes.size() == ref.size());
    for (Vec2 r : ref) CHECK(has_point(v.nodes, r, 1e-9));
    CHECK(std::is_sorted(v.nodes.begin(), v.nodes.end(),
                         [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }));
    // Every node is equidistant from its sites and no site is nearer.
    for (std::size_t i = 0; i < v.nodes.size(); ++i) {
      REQUIRE(v.node_sites[i].size() >= 3);
      const double r = distance(v.nodes[i], sites[v.node_sites[i][0]]);
      for (std::size_t s : v.node_sites[i])
        CHECK_THAT(distance(v.nodes[i], sites[s]), WithinAbs(r, 1e-9));
      for (Vec2 s : sites) CHECK(distance(v.nodes[i], s) >= r - 1e-9);
    }
    // Every edge joins two nodes sharing two sites; its midpoint is on their bisector and no
    // other site is nearer there.
    for (const auto& e : v.edges) {
      std::vector<std::size_t> common;
      std::set_intersection(v.node_sites[e[0]].begin(), v.node_sites[e[0]].end(),
                            v.node_sites[e[1]].begin(), v.node_sites[e[1]].end(),
                            std::back_inserter(common));
      REQUIRE(common.size() >= 2);
      const Vec2 mid = (v.nodes[e[0]] + v.nodes[e[1]]) * 0.5;
      const double r = distance(mid, sites[common[0]]);
      CHECK_THAT(distance(mid, sites[common[1]]), WithinAbs(r, 1e-9));
      for (Vec2 s : sites) CHECK(distance(mid, s) >= r - 1e-9);
    }
    // Boundary nodes are on the boundary, on their bisector, and no site is nearer.
    for (std::size_t i = 0; i < v.boundary_nodes.size(); ++i) {
      const Vec2 q = v.boundary_nodes[i];
      CHECK(on_boundary(q, field));
      const auto [a, b] = v.boundary_node_sites[i];
      const double r = distance(q, sites[a]);
      CHECK_THAT(distance(q, sites[b]), WithinAbs(r, 1e-9));
      for (Vec2 s : sites) CHECK(distance(q, s) >= r - 1e-9);
    }
    // Walking the boundary finely: every change of nearest site has a boundary node near it.
    const double step = 1e-3;
    const Vec2 c[4] = {{field.xmin, field.ymin},
                       {field.xmax, field.ymin},
                       {field.xmax, field.ymax},
                       {field.xmin, field.ymax}};
    auto nearest = [&](Vec2 p) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < sites.size(); ++k) {
        if (distance(p, sites[k]) < distance(p, sites[best])) best = k;
      }
      return best;
    };
    std::size_t changes = 0;
    for (int side = 0; side < 4; ++side) {
      const Vec2 p0 = c[side], p1 = c[(side + 1) % 4];
      const int steps = static_cast<int>(distance(p0, p1) / step);
      std::size_t prev = nearest(p0);
      for (int k = 1; k <= steps; ++k) {
        const Vec2 p = p0 + (p1 - p0) * (double(k) / steps);
        const std::size_t cur = nearest(p);
        if (cur != prev) {
          ++changes;
          CHECK(has_point(v.boundary_nodes, p, 2 * step));
        }
        prev = cur;
      }
    }
    CHECK(changes <= v.boundary_nodes.size());
  }
}
