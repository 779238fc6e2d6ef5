#pragma once
// Internal to core/geometry: the ELVD builder's tolerances and limits, shared by its parts
// (docs/geometry.md "ELVD").
#include <cstddef>

namespace tacit::elvd_detail {

/// Marks a boundary node index among node indices (ends of a pair in the certificate).
constexpr std::size_t kBnodeFlag = std::size_t{1} << 62;
/// Two distances closer than this are a tie (m of ELVD distance).
constexpr double kTie = 1e-7;
/// A site within this of a node's distance is listed among the node's sites.
constexpr double kTieList = 10.0 * kTie;
/// Newton tolerance on the distance equations.
constexpr double kSolveTol = 1e-11;
/// Longest piece of a site segment represented by one seed generator.
constexpr double kGeneratorSpacing = 1.0;
/// Above this many sites, proximity queries use a grid (SiteGrid).
constexpr std::size_t kGridMinSites = 24;
/// Above this many nodes, the merge test of add_node() uses a hash of node positions.
constexpr std::size_t kNodeHashMin = 32;
/// Up to this many seed generators the Delaunay triangles are found by brute force.
constexpr std::size_t kBruteForceDelaunay = 16;
/// The ELVD distance is 2-Lipschitz in P, so the difference of two distances is 4-Lipschitz.
constexpr double kLipschitz = 4.0;
/// Safety factor on Lipschitz steps (the traced arc is slightly longer than its chord).
constexpr double kStepSafety = 0.8;
/// Newton's backtracking (solve_triple) halves a step at most this many times (a solve that
/// converges rarely needs more than two halvings; see elvd_seeds.cpp).
constexpr int kNewtonHalvings = 8;
/// Distance from a singular point of a bisector at which the trace jumps across it.
constexpr double kSingularJump = 1e-4;

}  // namespace tacit::elvd_detail
