#include "tacit/core/voronoi_correction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tacit {
namespace {

/// One obstacle's term of W: (1 + cos theta) e^(-alpha d). The single definition both forms use,
/// so they stay bit-identical.
inline double w_term(Vec2 v, Vec2 at, Vec2 dir, double axis, double alpha) {
  const Vec2 r = v - at;  // from o_j to v
  const double dist = std::sqrt(r.squared_norm());
  // cos(theta_ij); 0 (isotropic) when the axis or the offset is the zero vector.
  const double cos_theta = (dist > 0.0 && axis > 0.0) ? dir.dot(r) / (axis * dist) : 0.0;
  return (1.0 + cos_theta) * std::exp(-alpha * dist);
}

void check_site(const AsymmetricSite& o, std::size_t j, const char* who) {
  if (!is_finite(o.at) || !is_finite(o.dir)) {
    throw std::invalid_argument(std::string(who) + ": obstacle " + std::to_string(j) +
                                " has a non-finite position or direction");
  }
}

}  // namespace

double voronoi_correction(Vec2 v, std::span<const AsymmetricSite> obstacles, double alpha) {
  if (!is_finite(v)) throw std::invalid_argument("voronoi_correction: v must be finite");
  if (!std::isfinite(alpha) || alpha < 0.0) {
    throw std::invalid_argument("voronoi_correction: alpha must be finite and >= 0");
  }
  double w = 0.0;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const AsymmetricSite& o = obstacles[j];
    check_site(o, j, "voronoi_correction");
    w += w_term(v, o.at, o.dir, std::sqrt(o.dir.squared_norm()), alpha);
  }
  return w;
}

void prepare_voronoi_sites(std::span<const AsymmetricSite> obstacles, VoronoiSites& out) {
  out.at.clear();
  out.dir.clear();
  out.axis.clear();
  out.at.reserve(obstacles.size());
  out.dir.reserve(obstacles.size());
  out.axis.reserve(obstacles.size());
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const AsymmetricSite& o = obstacles[j];
    check_site(o, j, "prepare_voronoi_sites");
    out.at.push_back(o.at);
    out.dir.push_back(o.dir);
    out.axis.push_back(std::sqrt(o.dir.squared_norm()));
  }
}

double voronoi_correction(Vec2 v, const VoronoiSites& sites, double alpha) {
  double w = 0.0;
  const std::size_t n = sites.size();
  for (std::size_t j = 0; j < n; ++j) {
    w += w_term(v, sites.at[j], sites.dir[j], sites.axis[j], alpha);
  }
  return w;
}

}  // namespace tacit
