#pragma once
// Small helpers on the nodes of V used by the coordination module: "the filtering process for the
// N out of M tasks is done through the proximity of the tasks to the nodes" and "the refinement of
// the UEM is performed by an offset applied to the tasks in the direction of their nearest nodes".
#include <cstddef>
#include <optional>
#include <span>

#include "tacit/core/vec2.hpp"

namespace tacit {

/// Index of the node nearest to p (Euclidean; ties go to the lowest index). Non-finite nodes are
/// never returned. Returns nullopt when p is not finite or no node is finite (e.g. empty list).
std::optional<std::size_t> nearest_node(Vec2 p, std::span<const Vec2> nodes);

/// p moved toward node by at most max_step: node itself if |node - p| <= max_step, otherwise
/// p + max_step * (node - p) / |node - p|. Never overshoots; max_step == 0 returns p.
/// Preconditions: p, node finite; max_step finite and >= 0. Otherwise throws
/// std::invalid_argument.
Vec2 offset_toward(Vec2 p, Vec2 node, double max_step);

}  // namespace tacit
