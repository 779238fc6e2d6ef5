#pragma once
// An asymmetric obstacle as a site of the Elliptical Line Voronoi Diagram (ELVD), and the
// Confocal Ellipse-based Distance of the paper:
//   d(P, s) = d(P, F_i) + d(P, F_{i+1}) - d(F_i, F_{i+1})  (= 2(a - f) in the paper's notation)
// F_i is the obstacle itself, F_{i+1} lies at distance f along the obstacle's area-of-interest
// direction (its heading or its motion).
//
// Note on f: the paper writes "f represents half the distance between F_0 and F_1" in the ellipse
// definition and then "f denotes the length of the area of interest". We follow the second
// reading, as specified for tacit: |F_i F_{i+1}| = f.
#include "tacit/core/vec2.hpp"

namespace tacit {

/// An obstacle with an area of interest. dir need not be unit length; a zero dir or f == 0 makes
/// it a point site (both foci on the obstacle).
struct AsymmetricSite {
  Vec2 at;         ///< F_i: the obstacle position (m, field frame)
  Vec2 dir;        ///< direction of the area of interest (any length; zero = none)
  double f = 0.0;  ///< length of the area of interest (m), >= 0
};

/// The two foci of a site: first = F_i = at, second = F_{i+1} = at + f * dir / |dir|
/// (second == first for a point site).
struct SiteFoci {
  Vec2 first;
  Vec2 second;
};

/// Foci of `s`. Preconditions: at and dir finite, f finite and >= 0; otherwise throws
/// std::invalid_argument.
SiteFoci site_foci(const AsymmetricSite& s);

/// Confocal ellipse distance |PF1| + |PF2| - |F1F2|: 0 on the segment F1F2, growing with the
/// confocal ellipse through P. With F1 == F2 it is 2|PF1|, i.e. twice the Euclidean distance; the
/// factor 2 is common to every point site, so for f == 0 everywhere the ELVD equals the point
/// Voronoi diagram. Pure math: non-finite input gives a non-finite result (no exception, it is an
/// inner-loop function).
double confocal_ellipse_distance(Vec2 p, Vec2 f1, Vec2 f2);

/// Distance of p to site s in the ELVD metric: confocal_ellipse_distance(p, F_i, F_{i+1}).
/// Same preconditions as site_foci (throws std::invalid_argument).
double site_distance(Vec2 p, const AsymmetricSite& s);

}  // namespace tacit
