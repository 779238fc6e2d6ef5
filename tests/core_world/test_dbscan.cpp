#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "tacit/core/dbscan.hpp"
#include "tacit/core/rng.hpp"

using tacit::dbscan;
using tacit::Vec2;

TEST_CASE("dbscan: two clusters and noise / exact labels") {
  const std::vector<Vec2> pts = {
      {0.0, 0.0},   {0.1, 0.0}, {0.0, 0.1},  // cluster A
      {5.0, 5.0},                            // noise
      {3.0, 3.0},   {3.1, 3.0}, {3.0, 3.1},  // cluster B
      {0.05, 0.05},                          // A again
  };
  const auto labels = dbscan(pts, 0.2, 3);
  CHECK(labels == std::vector<int>{0, 0, 0, -1, 1, 1, 1, 0});
  CHECK(tacit::dbscan_cluster_count(labels) == 2);
}

TEST_CASE("dbscan: min_pts = 1 makes every point a core point") {
  const std::vector<Vec2> pts = {{0, 0}, {10, 0}, {0.5, 0}, {20, 0}, {10.4, 0}};
  CHECK(dbscan(pts, 0.5, 1) == std::vector<int>{0, 1, 0, 2, 1});
  // eps = 0: only identical points share a cluster.
  const std::vector<Vec2> dup = {{1, 1}, {2, 2}, {1, 1}};
  CHECK(dbscan(dup, 0.0, 1) == std::vector<int>{0, 1, 0});
}

TEST_CASE("dbscan: a point counts itself and the neighbourhood is closed (distance <= eps)") {
  const std::vector<Vec2> pair = {{0, 0}, {1, 0}};
  CHECK(dbscan(pair, 1.0, 2) == std::vector<int>{0, 0});  // exactly eps apart: neighbours
  CHECK(dbscan(pair, 0.999, 2) == std::vector<int>{-1, -1});
  CHECK(dbscan(pair, 1.0, 3) == std::vector<int>{-1, -1});  // 2 < 3: no core point
}

TEST_CASE("dbscan: chain expansion through core points / border points are not expanded") {
  // 0, 0.3, 0.6, 0.9 are core points (4 neighbours each with eps 1, min_pts 4); 1.8 is a border
  // point (3 neighbours: 0.9, 1.8, 2.7) reached from 0.9; 2.7 is only reachable through the
  // border point 1.8, which is not expanded, so 2.7 is noise.
  const std::vector<Vec2> pts = {{0, 0}, {0.3, 0}, {0.6, 0}, {0.9, 0}, {1.8, 0}, {2.7, 0}};
  CHECK(dbscan(pts, 1.0, 4) == std::vector<int>{0, 0, 0, 0, 0, -1});
  // A chain of core points links far ends: spacing 1, eps 1, min_pts 3 -> one cluster.
  const std::vector<Vec2> chain = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}};
  CHECK(dbscan(chain, 1.0, 3) == std::vector<int>{0, 0, 0, 0, 0});
}

TEST_CASE(
    "dbscan: border point goes to the first cluster reaching it, numbering by first "
    "appearance") {
  // Point 0 (x=0) is a border point between two clusters: left core at x=-1 (points 3,4,5 at
  // x=-1,-1.5,-2) and right core at x=+1 (points 1,2 at x=1, 1.5 ... plus 6 at 2).
  //   index: 0      1       2        3        4         5        6
  const std::vector<Vec2> pts = {{0, 0}, {1, 0}, {1.5, 0}, {-1, 0}, {-1.5, 0}, {-2, 0}, {2, 0}};
  // eps 1, min_pts 3: point 0 has neighbours {0, 1, 3}: 3 points -> core! Make it non-core with
  // min_pts 4: N(0) = {0,1,3} (3 < 4) noise at first; N(1) = {0,1,2,6}? |1-2| = 1 -> yes: core.
  // The standard order visits 0 (noise), then 1 starts cluster "A" which absorbs 0 as border.
  const auto labels = dbscan(pts, 1.0, 4);
  // N(3) = {0,3,4,5}: core too, but 0 already belongs to A (first to reach it).
  CHECK(labels == std::vector<int>{0, 0, 0, 1, 1, 1, 0});

  // Renumbering by first appearance: here the cluster containing point 0 (a border point found
  // by the cluster started at point 2) must be number 0 although point 1 started a cluster first.
  //   0: border of the right group; 1: core of a far group; 2..4: right group cores.
  const std::vector<Vec2> q = {{0, 0}, {10, 0}, {1, 0}, {1.5, 0}, {2, 0}, {10.2, 0}, {10.4, 0}};
  // eps 1, min_pts 3: N(0) = {0,2} -> noise; N(1) = {1,5,6} -> core, cluster created first;
  // N(2) = {0,2,3,4} -> core, second cluster, absorbs 0.
  CHECK(dbscan(q, 1.0, 3) == std::vector<int>{0, 1, 0, 0, 0, 1, 1});
}

TEST_CASE("dbscan: empty input / all noise / bad arguments") {
  CHECK(dbscan({}, 1.0, 1).empty());
  const std::vector<Vec2> far = {{0, 0}, {5, 0}, {10, 0}};
  CHECK(dbscan(far, 1.0, 2) == std::vector<int>{-1, -1, -1});
  CHECK(tacit::dbscan_cluster_count(dbscan(far, 1.0, 2)) == 0);
  CHECK_THROWS_AS(dbscan(far, -1.0, 1), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(far, NAN, 1), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(far, 1.0, 0), std::invalid_argument);
  const std::vector<Vec2> bad = {{0, 0}, {NAN, 1}};
  CHECK_THROWS_AS(dbscan(bad, 1.0, 1), std::invalid_argument);
}

TEST_CASE("dbscan: three Gaussian blobs are recovered exactly (fixed seed)") {
  tacit::Rng rng(2024);
  const std::vector<Vec2> centres = {{-3, -2}, {0, 2}, {3, -1}};
  std::vector<Vec2> pts;
  std::vector<int> truth;
  for (int i = 0; i < 90; ++i) {
    const int c = i % 3;  // interleaved: first appearance order is 0, 1, 2
    pts.push_back({rng.normal(centres[c].x, 0.2), rng.normal(centres[c].y, 0.2)});
    truth.push_back(c);
  }
  CHECK(dbscan(pts, 0.5, 4) == truth);
}
