#include "tacit/soccer/parallel.hpp"

#include "tacit/soccer/parallel_runner.hpp"

namespace tacit::soccer {

std::vector<MatchResult> run_matches(std::span<const MatchConfig> configs,
                                     const AgentFactory& factory, int jobs,
                                     const ProgressFn& progress) {
  return run_in_parallel<MatchResult>(
      configs, jobs, "run_matches",
      [&factory](const MatchConfig& c) { return run_match(c, factory); }, progress);
}

}  // namespace tacit::soccer
