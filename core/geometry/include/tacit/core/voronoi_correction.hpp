#pragma once
// The paper's weighted UEM correction
//   W(v_i) = sum_{o_j in O} (1 + cos(theta_ij)) * e^(-alpha * distance(o_j, v_i))
// theta_ij: angle between obstacle j's main ellipse axis (from F_j, the obstacle, towards F_{j+1},
// i.e. its area-of-interest direction) and the vector from o_j to v_i. W is largest in front of
// obstacles (inside their area of interest) and vanishes right behind them.
//
// Cost: W is evaluated at K points of every agent–task path of every coordination step (see
// utility_matrix.hpp), so the obstacles can be prepared once (VoronoiSites: positions, axes and
// the axis lengths |dir|, checked once) and W evaluated at many points without re-checking or
// re-measuring them. Both forms compute the same floating-point operations in the same order and
// return bit-identical values (tests/core_geometry/test_voronoi_correction.cpp).
#include <span>
#include <vector>

#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit {

/// W(v) for the obstacles (o_j = obstacle.at, axis = obstacle.dir). Only the direction of dir is
/// used (f does not enter the formula). Conventions: a zero dir (no area of interest) and v == o_j
/// both take cos(theta) = 0, i.e. the isotropic weight e^(-alpha d). An empty obstacle list gives
/// 0. Returns a value in [0, 2 * obstacles.size()] for alpha >= 0. Preconditions: v finite, every
/// obstacle's at and dir finite, alpha finite and >= 0; otherwise throws std::invalid_argument.
double voronoi_correction(Vec2 v, std::span<const AsymmetricSite> obstacles, double alpha);

/// The obstacles of W, prepared for many evaluations: o_j, the axis dir_j and |dir_j| (structure
/// of arrays, same order as the input). Reuse one object to avoid allocations.
struct VoronoiSites {
  std::vector<Vec2> at;
  std::vector<Vec2> dir;
  std::vector<double> axis;  ///< |dir_j|
  std::size_t size() const { return at.size(); }
  bool empty() const { return at.empty(); }
};

/// Fills `out` from `obstacles`. Throws std::invalid_argument (naming the obstacle) if an at or
/// dir is not finite; `out` is then unspecified.
void prepare_voronoi_sites(std::span<const AsymmetricSite> obstacles, VoronoiSites& out);

/// W(v) over prepared sites; bit-identical to voronoi_correction(v, obstacles, alpha) for the
/// obstacles `sites` was prepared from. Preconditions (not checked: the hot path): v finite, alpha
/// finite and >= 0.
double voronoi_correction(Vec2 v, const VoronoiSites& sites, double alpha);

}  // namespace tacit
