// Brute-force verification of the ELVD on random site sets (fixed seeds): every reported node is a
// true 3-way equidistant nearest point, and no junction seen on a fine grid is missed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "geometry_test_util.hpp"
#include "tacit/core/elvd.hpp"

using namespace tacit;

namespace {

struct Stats {
  std::size_t nodes = 0, junction_cells = 0, refined_junctions = 0, boundary_changes = 0;
};

/// Distance from p to the axis-aligned cell [x0, x0 + h] x [y0, y0 + h].
double distance_to_cell(Vec2 p, double x0, double y0, double h) {
  const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + h)});
  const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + h)});
  return std::hypot(dx, dy);
}

Stats verify(const std::vector<AsymmetricSite>& sites, const Bounds& b, double h) {
  Stats st;
  const auto foci = test::foci_of(sites);
  auto dist = [&](Vec2 p, std::size_t i) {
    return confocal_ellipse_distance(p, foci[i].first, foci[i].second);
  };
  const Elvd e = elliptical_line_voronoi(sites, b);
  CHECK(e.complete);
  st.nodes = e.nodes.size();

  // 1. Every node: >= 3 listed sites whose distances agree to 1e-3 m, no other site nearer by more
  //    than 1e-3 m, and at least three distinct sites within 1e-3 m of the minimum.
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const Vec2 p = e.nodes[i];
    CAPTURE(p.x, p.y);
    REQUIRE(e.node_sites[i].size() >= 3);
    double lo = 1e300, hi = -1e300;
    for (std::size_t s : e.node_sites[i]) {
      lo = std::min(lo, dist(p, s));
      hi = std::max(hi, dist(p, s));
    }
    CHECK(hi - lo <= 1e-3);
    CHECK(test::min_distance(p, foci) >= lo - 1e-3);
    std::size_t near = 0;
    for (std::size_t s = 0; s < sites.size(); ++s) {
      if (dist(p, s) <= lo + 1e-3) ++near;
    }
    CHECK(near >= 3);
  }

  // 2. Grid: a cell whose corners see >= 3 different nearest sites is at a junction of three
  //    regions. The cell is refined (quadtree with a Lipschitz bound, down to 1e-4 m) to where
  //    three sites can tie for nearest inside it (this refinement never discards a true
  //    junction); a node must be reported within 1 mm of these points. If the regions do not
  //    meet inside the cell (a thin wedge near a node whose tip lies outside the cell), a node of
  //    three of the cell's sites must be reported within 0.25 m. Cells next to the bounds are
  //    skipped (their junction may lie just outside, where no node is reported).
  const int nx = static_cast<int>(std::round((b.xmax - b.xmin) / h));
  const int ny = static_cast<int>(std::round((b.ymax - b.ymin) / h));
  std::vector<std::size_t> label((nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      label[j * (nx + 1) + i] = test::nearest_site({b.xmin + i * h, b.ymin + j * h}, foci);
    }
  }
  for (int j = 2; j < ny - 2; ++j) {
    for (int i = 2; i < nx - 2; ++i) {
      std::size_t c[4] = {label[j * (nx + 1) + i], label[j * (nx + 1) + i + 1],
                          label[(j + 1) * (nx + 1) + i], label[(j + 1) * (nx + 1) + i + 1]};
      std::sort(c, c + 4);
      const auto distinct = std::unique(c, c + 4) - c;
      if (distinct < 3) continue;
      ++st.junction_cells;
      const double x0 = b.xmin + i * h, y0 = b.ymin + j * h;
      CAPTURE(x0, y0);
      struct Cell {
        double x, y, size;
      };
      std::vector<Cell> stack{{x0, y0, h}}, leaves;
      while (!stack.empty()) {
        const Cell cell = stack.back();
        stack.pop_back();
        // Each distance is 2-Lipschitz: a site can be among the nearest somewhere in the cell
        // only if its distance at the centre is within 4 x half-diagonal of the minimum there.
        const Vec2 centre{cell.x + cell.size / 2, cell.y + cell.size / 2};
        const double slack = 4.0 * cell.size * std::sqrt(0.5);
        const double dmin = test::min_distance(centre, foci);
        std::size_t candidates = 0;
        for (std::size_t k = 0; k < sites.size(); ++k)
          candidates += dist(centre, k) <= dmin + slack;
        if (candidates < 3) continue;
        if (cell.size <= 1e-4) {
          leaves.push_back(cell);
          continue;
        }
        const double hs = cell.size / 2;
        for (int q = 0; q < 4; ++q) {
          stack.push_back({cell.x + (q % 2) * hs, cell.y + (q / 2) * hs, hs});
        }
      }
      // Where the distances grow slowly apart, near-ties survive around a junction over more
      // than 1 mm; so: the closest surviving leaf is within 1 mm of a node, and all are within
      // one grid cell of one.
      double closest = 1e300, farthest = 0.0;
      for (const Cell& leaf : leaves) {
        const Vec2 centre{leaf.x + leaf.size / 2, leaf.y + leaf.size / 2};
        double best = 1e300;
        for (Vec2 p : e.nodes) best = std::min(best, distance(p, centre));
        closest = std::min(closest, best);
        farthest = std::max(farthest, best);
      }
      if (!leaves.empty()) {
        ++st.refined_junctions;
        CHECK(closest <= 1e-3);
        CHECK(farthest <= h);
      } else {
        bool found = false;
        for (std::size_t n = 0; n < e.nodes.size(); ++n) {
          std::size_t shared = 0;
          for (std::size_t k = 0; k < static_cast<std::size_t>(distinct); ++k) {
            shared += std::binary_search(e.node_sites[n].begin(), e.node_sites[n].end(), c[k]);
          }
          if (shared >= 3 && distance_to_cell(e.nodes[n], x0, y0, h) <= 0.25) found = true;
        }
        CHECK(found);
      }
    }
  }

  // 3. Boundary: every change of the nearest site along the sides has a boundary node within
  //    two steps, with the pair of sites seen there.
  const Vec2 corner[4] = {{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}};
  const double step = h / 4;
  for (int side = 0; side < 4; ++side) {
    const Vec2 p0 = corner[side], p1 = corner[(side + 1) % 4];
    const int steps = static_cast<int>(std::round(distance(p0, p1) / step));
    std::size_t prev = test::nearest_site(p0, foci);
    for (int k = 1; k <= steps; ++k) {
      const Vec2 p = p0 + (p1 - p0) * (double(k) / steps);
      const std::size_t cur = test::nearest_site(p, foci);
      if (cur == prev) continue;
      ++st.boundary_changes;
      bool found = false;
      for (std::size_t q = 0; q < e.boundary_nodes.size(); ++q) {
        const auto& bs = e.boundary_node_sites[q];
        const bool pair_matches = (bs[0] == std::min(prev, cur) && bs[1] == std::max(prev, cur));
        if (distance(e.boundary_nodes[q], p) <= 2 * step && pair_matches) found = true;
      }
      CAPTURE(p.x, p.y, prev, cur);
      CHECK(found);
      prev = cur;
    }
  }
  return st;
}

}  // namespace

TEST_CASE("elvd brute force: random obstacles on the SPL field") {
  const Bounds field = test::spl_bounds();
  Stats total;
  for (std::uint32_t seed = 1; seed <= 24; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 3 + seed % 9;
    const auto sites = test::random_sites(seed, n, field, 1.2, 0.25, 0.5);
    const Stats st = verify(sites, field, 0.02);
    total.nodes += st.nodes;
    total.junction_cells += st.junction_cells;
    total.refined_junctions += st.refined_junctions;
    total.boundary_changes += st.boundary_changes;
  }
  // The test is not vacuous.
  CHECK(total.nodes > 50);
  CHECK(total.junction_cells > 50);
  CHECK(total.refined_junctions > 50);
  CHECK(total.boundary_changes > 50);
}

TEST_CASE("elvd brute force: crowded obstacles with long / overlapping areas of interest") {
  const Bounds box{-2.0, -1.5, 2.0, 1.5};
  Stats total;
  for (std::uint32_t seed = 50; seed < 62; ++seed) {
    CAPTURE(seed);
    const std::size_t n = 4 + seed % 7;
    const auto sites = test::random_sites(seed, n, box, 2.0, 0.1, 0.3);
    const Stats st = verify(sites, box, 0.01);
    total.nodes += st.nodes;
    total.junction_cells += st.junction_cells;
  }
  CHECK(total.nodes > 30);
  CHECK(total.junction_cells > 30);
}

TEST_CASE("elvd brute force: a 7 v 7 like scene of obstacles walking and facing") {
  const Bounds field = test::spl_bounds();
  for (std::uint32_t seed = 900; seed < 910; ++seed) {
    CAPTURE(seed);
    auto sites = test::random_sites(seed, 7, field, 0.8, 0.0);
    (void)verify(sites, field, 0.02);
  }
}

TEST_CASE("elvd brute force: sites along the sides give every change of nearest site there") {
  // The boundary scan drops a stretch of a side when no other site can become nearest on it; the
  // test uses the slopes of the distances along the side (docs/geometry.md, ELVD step 3), which
  // matter most for sites close to the sides. Sites within 0.4 m of a side (inside or outside the
  // bounds), sampled every 1 mm along all four sides: every change of nearest site has a boundary
  // node with that pair within 2 mm, and every boundary node is such a change.
  const Bounds b = test::spl_bounds();
  const Vec2 corner[4] = {{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}};
  std::size_t changes = 0, bnodes = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    CAPTURE(seed);
    std::mt19937 rng(seed * 104729u + 7);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    auto sites = test::random_sites(seed + 3000, 6 + 3 * seed, b, seed % 2 == 0 ? 1.0 : 2.0,
                                    seed % 5 == 0 ? 0.3 : 0.0);
    for (auto& s : sites) {
      const int side = static_cast<int>(u01(rng) * 4.0) % 4;
      const double off = (u01(rng) - 0.5) * 0.8;  // signed distance from the side, inward > 0
      if (side == 0) s.at.y = b.ymin + off;
      if (side == 1) s.at.x = b.xmax - off;
      if (side == 2) s.at.y = b.ymax - off;
      if (side == 3) s.at.x = b.xmin + off;
    }
    const Elvd e = elliptical_line_voronoi(sites, b, test::seeds_only_options());
    const auto foci = test::foci_of(sites);
    std::vector<char> matched(e.boundary_nodes.size(), 0);
    constexpr double kStep = 1e-3;
    for (int side = 0; side < 4; ++side) {
      const Vec2 p0 = corner[side], p1 = corner[(side + 1) % 4];
      const int steps = static_cast<int>(std::round(std::hypot(p1.x - p0.x, p1.y - p0.y) / kStep));
      std::size_t prev = test::nearest_site(p0, foci);
      for (int k = 1; k <= steps; ++k) {
        const Vec2 p = p0 + (p1 - p0) * (double(k) / steps);
        const std::size_t cur = test::nearest_site(p, foci);
        if (cur == prev) continue;
        ++changes;
        bool found = false;
        for (std::size_t q = 0; q < e.boundary_nodes.size(); ++q) {
          const auto& bs = e.boundary_node_sites[q];
          const Vec2 w = e.boundary_nodes[q] - p;
          if (bs[0] == std::min(prev, cur) && bs[1] == std::max(prev, cur) &&
              std::sqrt(w.squared_norm()) <= 2 * kStep) {
            found = true;
            matched[q] = 1;
          }
        }
        CAPTURE(p.x, p.y, prev, cur);
        CHECK(found);
        prev = cur;
      }
    }
    // A boundary node no sample saw would be a region touching the side over less than 1 mm:
    // allowed in principle, but then its two sites must tie there.
    for (std::size_t q = 0; q < e.boundary_nodes.size(); ++q) {
      ++bnodes;
      if (matched[q]) continue;
      const Vec2 p = e.boundary_nodes[q];
      const auto& bs = e.boundary_node_sites[q];
      CAPTURE(p.x, p.y, bs[0], bs[1]);
      CHECK(std::abs(confocal_ellipse_distance(p, foci[bs[0]].first, foci[bs[0]].second) -
                     confocal_ellipse_distance(p, foci[bs[1]].first, foci[bs[1]].second)) < 1e-9);
    }
  }
  INFO("changes " << changes << ", boundary nodes " << bnodes);
  CHECK(changes > 100);  // not vacuous
}
