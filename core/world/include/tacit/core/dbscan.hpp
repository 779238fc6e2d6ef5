#pragma once
// DBSCAN (Ester et al. 1996) on 2-D points: the clustering step of the paper's merge function f
// ("local obstacles are merged with global obstacles by clustering them using DBSCAN").
#include <cstddef>
#include <span>
#include <vector>

#include "tacit/core/vec2.hpp"

namespace tacit {

/// Label of a point that belongs to no cluster.
inline constexpr int kDbscanNoise = -1;

/// Clusters `points` with DBSCAN and returns one label per point (same order as the input):
/// kDbscanNoise (-1) for noise, otherwise a cluster number.
///
/// Conventions (all deterministic; the result depends only on the input order):
/// - neighbourhood N(p) = { q : |q - p| <= eps } (closed ball, Euclidean), and p counts itself,
///   so min_pts = 1 makes every point a core point and every point is clustered;
/// - p is a core point iff |N(p)| >= min_pts;
/// - the standard algorithm order: points are visited in input order; an unvisited core point
///   starts a new cluster, which is expanded breadth-first, neighbours queued in input order;
///   a border point (non-core, within eps of a core point) joins the first cluster whose
///   expansion reaches it in that order and is never moved afterwards;
/// - clusters are finally renumbered 0, 1, 2, ... in order of first appearance in the input:
///   the cluster containing the lowest-indexed clustered point is 0, and so on.
/// Complexity O(n^2) distance tests (fine for the tens to hundreds of obstacles of a team).
///
/// Preconditions: eps finite and >= 0, min_pts >= 1, every point finite. Violations throw
/// std::invalid_argument (nothing is returned). An empty input returns an empty vector.
std::vector<int> dbscan(std::span<const Vec2> points, double eps, std::size_t min_pts);

/// Number of clusters in a label vector from dbscan() (max label + 1; 0 if all noise / empty).
std::size_t dbscan_cluster_count(std::span<const int> labels);

}  // namespace tacit
