#include "tacit/core/voronoi_correction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tacit {

double voronoi_correction(Vec2 v, std::span<const AsymmetricSite> obstacles, double alpha) {
  if (!is_finite(v)) throw std::invalid_argument("voronoi_correction: v must be finite");
  if (!std::isfinite(alpha) || alpha < 0.0) {
    throw std::invalid_argument("voronoi_correction: alpha must be finite and >= 0");
  }
  double w = 0.0;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const AsymmetricSite& o = obstacles[j];
    if (!is_finite(o.at) || !is_finite(o.dir)) {
      throw std::invalid_argument("voronoi_correction: obstacle " + std::to_string(j) +
                                  " has a non-finite position or direction");
    }
    const Vec2 r = v - o.at;  // from o_j to v
    const double dist = std::sqrt(r.squared_norm());
    const double axis = std::sqrt(o.dir.squared_norm());
    // cos(theta_ij); 0 (isotropic) when the axis or the offset is the zero vector.
    const double cos_theta = (dist > 0.0 && axis > 0.0) ? o.dir.dot(r) / (axis * dist) : 0.0;
    w += (1.0 + cos_theta) * std::exp(-alpha * dist);
  }
  return w;
}

}  // namespace tacit
