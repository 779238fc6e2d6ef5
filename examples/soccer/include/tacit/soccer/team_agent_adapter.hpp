#pragma once
// The real coordination agent in the match runner: tacit::TeamAgent behind its packet path
// (services/packet_path), as a tacitd runs it.
#include "tacit/core/team_agent.hpp"
#include "tacit/soccer/match.hpp"

namespace tacit::soccer {

/// A factory of TeamAgents with default AgentParams and per-robot budget sharing.
AgentFactory team_agent_factory();

/// A factory of TeamAgents. Each agent gets `params` with the field of the match filled in
/// (local, coordination) and `sharing` for the budget. The factory throws whatever TeamAgent's
/// constructor throws for an invalid configuration.
AgentFactory team_agent_factory(const AgentParams& params, BudgetSharing sharing);

/// The TeamAgent inside a MatchAgent made by team_agent_factory(), or nullptr for any other
/// agent (for pictures and tools).
const TeamAgent* as_team_agent(const MatchAgent& agent);

}  // namespace tacit::soccer
