#pragma once
// Internal to core/geometry: the spatial hash of the ELVD builder's nodes, for the merge test of
// add_node() (docs/geometry.md "ELVD", step 2).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "tacit/core/vec2.hpp"

namespace tacit::elvd_detail {

/// Node indices bucketed by square cells of side `cell`, for "every node within r of p" queries
/// with r <= cell / 2, so that a query meets at most 2 x 2 cells. Nodes are only added. Open
/// addressing with linear probing in a power-of-two table: no allocation per cell (an
/// unordered_map of cells costs 1-2 % of the certified ELVD at 100 sites); each cell keeps its
/// newest node, linked to the older ones.
class NodeCellHash {
 public:
  explicit NodeCellHash(double cell) : cell_(cell) {}

  void insert(std::size_t node, Vec2 p) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    if (next_.size() <= node) next_.resize(std::max(node + 1, 2 * next_.size()), kEmpty);
    Slot& s = slot_of(cell_coord(p.x), cell_coord(p.y));
    if (s.head == kEmpty) ++used_;
    next_[node] = s.head;
    s.head = node;
  }

  /// Calls f(i) for every node i whose cell meets the square p +- r (a superset of the nodes
  /// within r of p). Cells are visited in a fixed order; callers must not depend on it.
  template <class F>
  void for_near(Vec2 p, double r, F&& f) const {
    if (slots_.empty()) return;
    const long long x0 = cell_coord(p.x - r), x1 = cell_coord(p.x + r);
    const long long y0 = cell_coord(p.y - r), y1 = cell_coord(p.y + r);
    for (long long y = y0; y <= y1; ++y) {
      for (long long x = x0; x <= x1; ++x) {
        const Slot* s = find(x, y);
        if (s == nullptr) continue;
        for (std::size_t i = s->head; i != kEmpty; i = next_[i]) f(i);
      }
    }
  }

 private:
  static constexpr std::size_t kEmpty = std::numeric_limits<std::size_t>::max();
  struct Slot {
    long long x = 0, y = 0;
    std::size_t head = kEmpty;
  };

  long long cell_coord(double v) const { return static_cast<long long>(std::floor(v / cell_)); }
  std::size_t bucket(long long x, long long y) const {
    const std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^
                            static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL;
    return static_cast<std::size_t>(h ^ (h >> 29)) & (slots_.size() - 1);
  }
  const Slot* find(long long x, long long y) const {
    for (std::size_t k = bucket(x, y);; k = (k + 1) & (slots_.size() - 1)) {
      const Slot& s = slots_[k];
      if (s.head == kEmpty) return nullptr;
      if (s.x == x && s.y == y) return &s;
    }
  }
  /// The slot of cell (x, y), claimed if the cell is new (the table is never full).
  Slot& slot_of(long long x, long long y) {
    for (std::size_t k = bucket(x, y);; k = (k + 1) & (slots_.size() - 1)) {
      Slot& s = slots_[k];
      if (s.head == kEmpty) {
        s.x = x;
        s.y = y;
        return s;
      }
      if (s.x == x && s.y == y) return s;
    }
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Slot{});
    for (const Slot& s : old) {
      if (s.head != kEmpty) slot_of(s.x, s.y) = s;
    }
  }

  double cell_;
  std::vector<Slot> slots_;        // power-of-two size, at most half used
  std::size_t used_ = 0;           // cells in use
  std::vector<std::size_t> next_;  // per node: the next older node of its cell, or kEmpty
};

}  // namespace tacit::elvd_detail
