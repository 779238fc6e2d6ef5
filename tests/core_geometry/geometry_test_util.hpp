#pragma once
// Shared helpers of the core/geometry tests: random site sets (fixed seeds) and brute-force
// references.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/field.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit::test {

inline Bounds spl_bounds() {
  return Bounds::of_field(FieldDimensions{});
}

/// n uniformly random points in [xmin - margin, xmax + margin] x [...].
inline std::vector<Vec2> random_points(std::uint32_t seed, std::size_t n, const Bounds& b,
                                       double margin = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(b.xmin - margin, b.xmax + margin);
  std::uniform_real_distribution<double> uy(b.ymin - margin, b.ymax + margin);
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = ux(rng);
    out.push_back({x, uy(rng)});
  }
  return out;
}

/// n random asymmetric sites: positions as random_points, a random heading, and f uniform in
/// [0, f_max] (exactly 0 with probability p_point).
inline std::vector<AsymmetricSite> random_sites(std::uint32_t seed, std::size_t n, const Bounds& b,
                                                double f_max, double p_point = 0.0,
                                                double margin = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(b.xmin - margin, b.xmax + margin);
  std::uniform_real_distribution<double> uy(b.ymin - margin, b.ymax + margin);
  std::uniform_real_distribution<double> ua(-3.141592653589793, 3.141592653589793);
  std::uniform_real_distribution<double> uf(0.0, f_max);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<AsymmetricSite> out;
  for (std::size_t i = 0; i < n; ++i) {
    AsymmetricSite s;
    s.at.x = ux(rng);
    s.at.y = uy(rng);
    s.dir = Vec2::from_polar(1.0 + u01(rng), ua(rng));  // not unit on purpose
    s.f = uf(rng);
    if (u01(rng) < p_point) s.f = 0.0;
    out.push_back(s);
  }
  return out;
}

inline std::vector<AsymmetricSite> as_point_sites(const std::vector<Vec2>& pts) {
  std::vector<AsymmetricSite> out;
  for (const Vec2 p : pts) out.push_back({p, {1.0, 0.0}, 0.0});
  return out;
}

/// Index of the nearest site under the ELVD distance (ties: lowest index).
inline std::size_t nearest_site(Vec2 p, const std::vector<SiteFoci>& foci) {
  std::size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < foci.size(); ++i) {
    const double d = confocal_ellipse_distance(p, foci[i].first, foci[i].second);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

inline std::vector<SiteFoci> foci_of(const std::vector<AsymmetricSite>& sites) {
  std::vector<SiteFoci> out;
  for (const auto& s : sites) out.push_back(site_foci(s));
  return out;
}

/// Minimum ELVD distance from p over all sites.
inline double min_distance(Vec2 p, const std::vector<SiteFoci>& foci) {
  double bd = std::numeric_limits<double>::infinity();
  for (const auto& f : foci) bd = std::min(bd, confocal_ellipse_distance(p, f.first, f.second));
  return bd;
}

/// True if some point of `pts` is within `tol` of `q`.
inline bool has_point(const std::vector<Vec2>& pts, Vec2 q, double tol = 1e-9) {
  return std::any_of(pts.begin(), pts.end(), [&](Vec2 p) { return distance(p, q) <= tol; });
}

/// ELVD options of the seeds-only mode: no tracing, no certificate.
inline ElvdOptions seeds_only_options() {
  ElvdOptions o;
  o.mode = ElvdMode::seeds;
  return o;
}

}  // namespace tacit::test
