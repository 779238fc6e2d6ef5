#include "tacit/core/voronoi_nodes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tacit {

std::optional<std::size_t> nearest_node(Vec2 p, std::span<const Vec2> nodes) {
  if (!is_finite(p)) return std::nullopt;
  std::optional<std::size_t> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!is_finite(nodes[i])) continue;
    const double d2 = (nodes[i] - p).squared_norm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

Vec2 offset_toward(Vec2 p, Vec2 node, double max_step) {
  if (!is_finite(p) || !is_finite(node)) {
    throw std::invalid_argument("offset_toward: p and node must be finite");
  }
  if (!std::isfinite(max_step) || max_step < 0.0) {
    throw std::invalid_argument("offset_toward: max_step must be finite and >= 0");
  }
  const Vec2 d = node - p;
  const double len = std::sqrt(d.squared_norm());
  if (len <= max_step) return node;
  return p + d * (max_step / len);
}

}  // namespace tacit
