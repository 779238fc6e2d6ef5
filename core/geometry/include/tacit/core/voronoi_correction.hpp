#pragma once
// The paper's weighted UEM correction
//   W(v_i) = sum_{o_j in O} (1 + cos(theta_ij)) * e^(-alpha * distance(o_j, v_i))
// theta_ij: angle between obstacle j's main ellipse axis (from F_j, the obstacle, towards F_{j+1},
// i.e. its area-of-interest direction) and the vector from o_j to v_i. W is largest in front of
// obstacles (inside their area of interest) and vanishes right behind them.
#include <span>

#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit {

/// W(v) for the obstacles (o_j = obstacle.at, axis = obstacle.dir). Only the direction of dir is
/// used (f does not enter the formula). Conventions: a zero dir (no area of interest) and v == o_j
/// both take cos(theta) = 0, i.e. the isotropic weight e^(-alpha d). An empty obstacle list gives
/// 0. Returns a value in [0, 2 * obstacles.size()] for alpha >= 0. Preconditions: v finite, every
/// obstacle's at and dir finite, alpha finite and >= 0; otherwise throws std::invalid_argument.
double voronoi_correction(Vec2 v, std::span<const AsymmetricSite> obstacles, double alpha);

}  // namespace tacit
