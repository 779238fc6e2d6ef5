#include "tacit/core/asymmetric_site.hpp"

#include <cmath>
#include <stdexcept>

namespace tacit {

SiteFoci site_foci(const AsymmetricSite& s) {
  if (!is_finite(s.at) || !is_finite(s.dir)) {
    throw std::invalid_argument("site_foci: site position and direction must be finite");
  }
  if (!std::isfinite(s.f) || s.f < 0.0) {
    throw std::invalid_argument("site_foci: area-of-interest length f must be finite and >= 0");
  }
  const double n = std::sqrt(s.dir.squared_norm());
  if (s.f == 0.0 || n == 0.0) return {s.at, s.at};
  return {s.at, s.at + s.dir * (s.f / n)};
}

double confocal_ellipse_distance(Vec2 p, Vec2 f1, Vec2 f2) {
  return std::sqrt((p - f1).squared_norm()) + std::sqrt((p - f2).squared_norm()) -
         std::sqrt((f2 - f1).squared_norm());
}

double site_distance(Vec2 p, const AsymmetricSite& s) {
  const SiteFoci foci = site_foci(s);
  return confocal_ellipse_distance(p, foci.first, foci.second);
}

}  // namespace tacit
