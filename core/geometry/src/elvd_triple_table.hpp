#pragma once
// Internal to core/geometry: what the ELVD builder's seeds have done with each triple of sites
// (docs/geometry.md "ELVD", step 2).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace tacit::elvd_detail {

/// Per triple of sites, keyed by its packed ids (any key but the all-ones one): the newest of its
/// solutions (an index into the builder's list of solutions, or none) and whether it was solved
/// from its centroid. Open addressing with linear probing in a power-of-two table, at most half
/// full: no allocation per triple (node-based hash containers allocate for every triple, about
/// 1 % of the certified ELVD at 100 sites).
class TripleTable {
 public:
  static constexpr std::size_t kNoSolution = std::numeric_limits<std::size_t>::max();
  struct Entry {
    std::uint64_t key = kFree;
    std::size_t newest = kNoSolution;
    bool centroid_tried = false;
  };

  /// The entry of `key`, created (no solution, centroid not tried) if new. Valid until the next
  /// call.
  Entry& operator[](std::uint64_t key) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    Entry& e = slot(key);
    if (e.key == kFree) {
      e.key = key;
      ++used_;
    }
    return e;
  }

 private:
  static constexpr std::uint64_t kFree = std::numeric_limits<std::uint64_t>::max();

  Entry& slot(std::uint64_t key) {
    std::uint64_t h = key * 0x9E3779B97F4A7C15ULL;
    h ^= h >> 29;
    for (std::size_t k = static_cast<std::size_t>(h) & (slots_.size() - 1);;
         k = (k + 1) & (slots_.size() - 1)) {
      if (slots_[k].key == key || slots_[k].key == kFree) return slots_[k];
    }
  }
  void grow() {
    std::vector<Entry> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Entry{});
    for (const Entry& e : old) {
      if (e.key != kFree) slot(e.key) = e;
    }
  }

  std::vector<Entry> slots_;  // power-of-two size
  std::size_t used_ = 0;
};

}  // namespace tacit::elvd_detail
