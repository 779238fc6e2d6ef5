#include "tacit/daemon/agent_config.hpp"

#include <algorithm>

namespace tacit {

AgentConfig to_agent_config(const DaemonConfig& config) {
  AgentConfig a;
  a.robot = config.robot;
  a.team = config.team;
  a.team_size = config.team_size;
  a.mode = config.mode;
  a.match_duration = config.match_duration;
  a.team_budget = config.team_budget;
  a.initial_pose = config.initial_pose;
  if (config.agent_params) a.params = *config.agent_params;
  if (!config.roles.empty())
    std::copy(config.roles.begin(), config.roles.end(),
              a.params.coordination.profiles.attack.field_priority.begin());
  return a;
}

void check_agent_config(const DaemonConfig& config) {
  to_agent_config(config).validate();
}

}  // namespace tacit
