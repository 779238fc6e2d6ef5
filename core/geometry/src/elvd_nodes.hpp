#pragma once
// Internal to core/geometry: the ELVD builder's plain data of the diagram under construction:
// nodes, boundary nodes, the ends traced arcs start from and a traced arc.
#include <cstddef>
#include <vector>

#include "elvd_site.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit::elvd_detail {

struct Node {
  Vec2 p;
  std::vector<std::size_t> tie;  // internal site ids, sorted
  double d = 0.0;
};

struct BNode {
  Vec2 p;
  Pair pair{};
  Vec2 inward;  // inward normal of the side it lies on
};

/// Where a traced arc starts: a branch of a node or a boundary node.
struct End {
  Vec2 start;  // first point on the arc (slightly away from a node; the boundary node itself)
  Vec2 dir;    // unit tangent pointing along the arc
  Pair pair{};
  std::size_t node = kNone;   // node index, or kNone
  std::size_t bnode = kNone;  // boundary node index, or kNone
  bool done = false;
  bool failed = false;  // tracing from here failed (and the arc was not reached from elsewhere)
};

struct ArcResult {
  std::vector<Vec2> points;
  std::size_t to_node = kNone;
  std::size_t to_bnode = kNone;
  bool ok = false;
};

}  // namespace tacit::elvd_detail
