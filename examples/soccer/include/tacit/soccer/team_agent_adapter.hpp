#pragma once
// The real coordination agent in the match runner: tacit::TeamAgent behind MatchAgent.
// This header does not include tacit/core/team_agent.hpp (whose names would collide with
// netem's in translation units that use both; see docs/simulator.md).
#include <string>

#include "tacit/soccer/match.hpp"

namespace tacit {
struct AgentParams;
class TeamAgent;
enum class BudgetSharing : int;
}  // namespace tacit

namespace tacit::soccer {

/// A factory of TeamAgents with default AgentParams and per-robot budget sharing.
AgentFactory team_agent_factory();

/// As team_agent_factory(), with the ELVD bisectors traced (AgentParams::trace_bisectors) so
/// snapshot pictures can draw the ELVD edges; the assignment does not depend on it.
AgentFactory team_agent_factory_for_pictures();

/// A factory of TeamAgents. Each agent gets `params` with the field of the match filled in
/// (local, coordination), the mode parsed from AgentSetup::mode (tacit::mode_from_string),
/// `sharing` for the budget. The factory throws std::invalid_argument for an unknown mode and
/// whatever TeamAgent's constructor throws for an invalid configuration.
AgentFactory team_agent_factory(const AgentParams& params, BudgetSharing sharing);

/// True for modes that run without a packet budget (perfect communication). Throws
/// std::invalid_argument for an unknown mode name.
bool mode_has_unlimited_budget(const std::string& mode);

/// The TeamAgent inside a MatchAgent made by team_agent_factory(), or nullptr for any other
/// agent (for pictures and tools).
const TeamAgent* as_team_agent(const MatchAgent& agent);

}  // namespace tacit::soccer
