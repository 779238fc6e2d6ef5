#pragma once
// Running many matches: one match per thread, `jobs` threads. Every match is self-contained
// (own world, bus, clock, agents), so the results do not depend on the number of threads.
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tacit/soccer/match.hpp"

namespace tacit::soccer {

/// Called after each finished match with (finished count, total, that match's result), from the
/// worker thread that ran it, serialised by a mutex.
using ProgressFn = std::function<void(std::size_t done, std::size_t total, const MatchResult&)>;

/// Runs every config with `factory` on min(jobs, configs) threads and returns the results in
/// the order of `configs`. jobs < 1 throws std::invalid_argument. If matches throw, the
/// remaining queued matches are skipped, the threads are joined, and the first exception (in
/// config order) is rethrown.
std::vector<MatchResult> run_matches(std::span<const MatchConfig> configs,
                                     const AgentFactory& factory, int jobs,
                                     const ProgressFn& progress = {});

}  // namespace tacit::soccer
