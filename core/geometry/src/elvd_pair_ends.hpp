#pragma once
// Internal to core/geometry: the parity count of ELVD step 5 (docs/geometry.md "ELVD"): the arc
// ends known of every pair of sites, sorted by pair, and the pairs with an odd number of them.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace tacit::elvd_detail {

/// Arc ends recorded per pair of sites (pair_key()): an end is a node index, or kBnodeFlag | a
/// boundary node index. Every bisector arc has two ends, so a pair with an odd count has an arc
/// end not found yet.
class PairEnds {
 public:
  /// Forgets every end (before a new count).
  void clear() { ends_.clear(); }
  /// Records an end of pair `key`. Ends must be added in increasing end order.
  void add(std::uint64_t key, std::size_t end) { ends_.emplace_back(key, end); }
  /// Sorts the ends by (pair key, end) for sites 0 .. site_count - 1 and writes the pairs with an
  /// odd number of ends to `odd`, sorted.
  void odd_pairs(std::size_t site_count, std::vector<std::uint64_t>& odd) {
    // The entries were appended in increasing end order, so two stable counting passes over the
    // site ids (by the larger id of the pair, then by the smaller) give std::sort's order; they
    // cost a fraction of it (a sort would be a third of the parity count's instructions at 100
    // sites).
    scratch_.resize(ends_.size());
    counting_pass(ends_, scratch_, 0, site_count);
    counting_pass(scratch_, ends_, 32, site_count);
    odd.clear();
    for (std::size_t k = 0; k < ends_.size();) {
      std::size_t e = k + 1;
      while (e < ends_.size() && ends_[e].first == ends_[k].first) ++e;
      if ((e - k) % 2 != 0) odd.push_back(ends_[k].first);
      k = e;
    }
  }
  /// The ends of pair `key` recorded by the last odd_pairs() call, in increasing order.
  void ends_of(std::uint64_t key, std::vector<std::size_t>& out) const {
    out.clear();
    auto it = std::lower_bound(ends_.begin(), ends_.end(), std::make_pair(key, std::size_t{0}));
    for (; it != ends_.end() && it->first == key; ++it) out.push_back(it->second);
  }

 private:
  using Entry = std::pair<std::uint64_t, std::size_t>;
  /// One stable counting sort of `from` into `to` by the site id at bit `shift` of the key.
  void counting_pass(const std::vector<Entry>& from, std::vector<Entry>& to, int shift,
                     std::size_t n) {
    count_.assign(n + 1, 0);
    auto id = [shift](std::uint64_t key) {
      return static_cast<std::size_t>((key >> shift) & 0xffffffffULL);
    };
    for (const auto& e : from) ++count_[id(e.first) + 1];
    for (std::size_t k = 1; k <= n; ++k) count_[k] += count_[k - 1];
    for (const auto& e : from) to[count_[id(e.first)]++] = e;
  }

  std::vector<Entry> ends_;     // sorted by (pair key, end) after odd_pairs()
  std::vector<Entry> scratch_;  // the counting sort's buffer
  std::vector<std::size_t> count_;
};

}  // namespace tacit::elvd_detail
