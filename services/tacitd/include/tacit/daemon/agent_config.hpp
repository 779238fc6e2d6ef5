#pragma once
// DaemonConfig → the TeamAgent's AgentConfig (kept apart from config.hpp: see the note on
// ShaperProfile there).
#include "tacit/core/team_agent.hpp"
#include "tacit/daemon/config.hpp"

namespace tacit {

/// The TeamAgent configuration the daemon runs: the AgentParams of `agent_params` (when given,
/// else the defaults); team, robot, team size, mode, match duration, budget and initial pose
/// from the config; `roles` (when given) as the attack context's field-role priority (over the
/// agent params). Does not validate (AgentConfig::validate does).
AgentConfig to_agent_config(const DaemonConfig& config);

}  // namespace tacit
