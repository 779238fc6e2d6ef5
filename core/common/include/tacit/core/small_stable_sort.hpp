#pragma once
// tacit::small_stable_sort: std::stable_sort without its temporary buffer for the short ranges
// the cognition tick sorts (a team, a few events, a few obstacles): insertion sort up to
// kSmallStableSortMax elements, std::stable_sort beyond. A stable sort's result is unique for a
// strict weak ordering, so both give the same order; the insertion sort allocates nothing
// (std::stable_sort asks the heap for a buffer on every call).
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <utility>

namespace tacit {

inline constexpr std::ptrdiff_t kSmallStableSortMax = 32;

/// Sorts [first, last) by `less` (a strict weak ordering), keeping equal elements in their order.
template <class RandomIt, class Less>
void small_stable_sort(RandomIt first, RandomIt last, Less less) {
  if (last - first > kSmallStableSortMax) {
    std::stable_sort(first, last, less);
    return;
  }
  for (RandomIt i = first; i != last; ++i) {
    if (i == first || !less(*i, *(i - 1))) continue;
    auto moving = std::move(*i);
    RandomIt j = i;
    do {
      *j = std::move(*(j - 1));
      --j;
    } while (j != first && less(moving, *(j - 1)));
    *j = std::move(moving);
  }
}

}  // namespace tacit
