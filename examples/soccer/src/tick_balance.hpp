#pragma once
// Internal to run_match: the split schedule of a cognition tick (tick_pool.hpp). With 7 robots on
// 2 threads whole steps split 4 : 3, so a cognition tick lasts four robots' steps while the other
// thread idles for one. Split into the first half (perception and Ψ) and the second (δ, f, V, Φ,
// the event decision and the behaviour), the load can be evened out: every robot's second half
// stays on its stride thread (i mod T: the agent's coordination state stays in that core's
// cache), and first halves move from the most to the least loaded thread while that lowers the
// larger load, by the costs measured on earlier ticks. A moved first half goes to the front of its
// new thread's list, so the second half waiting for it on the old thread rarely waits. The
// schedule decides only which thread runs what, never the results (tick_pool.hpp).
#include <cstddef>
#include <span>
#include <vector>

#include "tick_pool.hpp"

namespace tacit::soccer::detail {

/// cost_first[i] and cost_second[i]: the estimated costs (any unit) of robot i's two halves;
/// both spans have one entry per robot. threads >= 1.
inline TickSchedule balanced_schedule(std::span<const double> cost_first,
                                      std::span<const double> cost_second, std::size_t threads) {
  const std::size_t n = cost_first.size();
  std::vector<double> load(threads, 0.0);
  std::vector<std::size_t> owner(n);
  for (std::size_t i = 0; i < n; ++i) {
    owner[i] = i % threads;
    load[owner[i]] += cost_first[i] + cost_second[i];
  }
  std::vector<std::size_t> moved;  // in the order moved
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t hi = 0, lo = 0;
    for (std::size_t t = 1; t < threads; ++t) {
      if (load[t] > load[hi]) hi = t;
      if (load[t] < load[lo]) lo = t;
    }
    // The first half on `hi` whose move leaves the smaller of the two new maxima.
    std::size_t pick = n;
    double best = load[hi];
    for (std::size_t i = 0; i < n; ++i) {
      if (owner[i] != hi) continue;
      const double c = cost_first[i];
      const double peak = load[hi] - c > load[lo] + c ? load[hi] - c : load[lo] + c;
      if (peak < best) best = peak, pick = i;
    }
    if (pick == n) break;
    owner[pick] = lo;
    load[hi] -= cost_first[pick];
    load[lo] += cost_first[pick];
    moved.push_back(pick);
  }
  TickSchedule s;
  s.first_part = Part::first;
  s.first.resize(threads);
  s.second.resize(threads);
  std::vector<char> listed(n, 0);
  for (std::size_t i : moved) {  // moved in (possibly more than once): first
    if (owner[i] != i % threads && !listed[i]) s.first[owner[i]].push_back(i), listed[i] = 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!listed[i]) s.first[owner[i]].push_back(i);
    s.second[i % threads].push_back(i);
  }
  return s;
}

}  // namespace tacit::soccer::detail
