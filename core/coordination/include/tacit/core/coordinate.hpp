#pragma once
// One coordination step for the whole team, as every agent runs it locally on its own DWM:
//
//   context ← ctx provider(DWM)                       (context.hpp)
//   tasks τ_1..τ_M ← role targets(DWM, context)       (tasks.hpp)
//   goalie: player `goalie_robot` if available, never auctioned (roles.hpp)
//   N field agents = available agents (active, not fallen, not penalised) except the goalie
//   filter N of M with V's nodes, refine targets      (utility_matrix.hpp)
//   UEM (N × N) + W correction along the paths        (utility_matrix.hpp)
//   Φ: priority greedy or Hungarian                   (assignment.hpp)
//
// Determinism: the result depends only on the arguments. Agents are processed in ascending
// robot id whatever the order of dwm.team, tasks in rank order, no hashing, stable sorts only —
// identical inputs give bit-identical outputs on every agent.
#include <optional>
#include <span>
#include <vector>

#include "tacit/core/assignment.hpp"
#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/context.hpp"
#include "tacit/core/field.hpp"
#include "tacit/core/roles.hpp"
#include "tacit/core/tasks.hpp"
#include "tacit/core/utility_matrix.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

enum class Method : int { greedy = 0, optimal = 1 };

/// "greedy" / "optimal".
std::string_view to_string(Method method);
/// Inverse of to_string; also accepts "hungarian" for optimal. std::nullopt otherwise.
std::optional<Method> method_from_string(std::string_view name);

/// Every parameter of the coordination step; one documented struct with defaults.
struct CoordinationParams {
  FieldDimensions field;
  RobotId goalie_robot = 1;  ///< the player that is always the goalie (SPL: player 1)
  ContextParams context;
  ContextProfiles profiles;
  TaskParams tasks;
  UtilityParams utility;
  FilterParams filter;
};

/// Throws std::invalid_argument if any part is invalid (see the validate() of each part).
void validate(const CoordinationParams& params);

/// Role an agent holds and since when (the persistence term of the UEM).
struct PersistenceEntry {
  RobotId robot = 0;
  Role role = Role::striker;
  double since = 0.0;  ///< match time the agent got this role (s)
  bool operator==(const PersistenceEntry&) const = default;
};

/// The roles of the last step; pass TeamAssignment::persistence back in on the next step.
struct PersistenceState {
  std::vector<PersistenceEntry> entries;  ///< ascending robot id, unique
  const PersistenceEntry* find(RobotId robot) const;
  bool operator==(const PersistenceState&) const = default;
};

/// What one agent should do.
struct AgentAssignment {
  RobotId robot = 0;
  bool available = false;    ///< active, not fallen, not penalised
  std::optional<Role> role;  ///< none when unavailable (or more agents than roles)
  Vec2 target;               ///< the (refined) task target; the agent's own position if no role
  int task = -1;             ///< index into TeamAssignment::tasks, -1 if no role
  bool operator==(const AgentAssignment&) const = default;
};

struct TeamAssignment {
  Context context = Context::attack;
  std::vector<Task> tasks;            ///< all M candidates, rank order (goalie first)
  std::vector<std::size_t> selected;  ///< indices into `tasks` of the UEM columns, in order
  std::vector<Task> columns;          ///< the UEM columns with refined targets
  std::vector<RobotId> rows;          ///< robot ids of the UEM rows (field agents, ascending)
  /// Filtered and refined, rows × columns, W-corrected in every cell Φ needed: all of them with
  /// Method::optimal; with Method::greedy only the cells that could still win their column
  /// (assign_priority_greedy with bounds: the cell without W bounds it), the others keep the
  /// utility without W. Φ's result is that of the fully corrected UEM either way.
  UtilityMatrix uem;
  Assignment assignment;                ///< Φ(uem): column per row
  std::vector<AgentAssignment> agents;  ///< one per DWM agent, ascending robot id
  PersistenceState persistence;         ///< roles now held, for the next step

  /// The entry of `robot`, or nullptr.
  const AgentAssignment* find(RobotId robot) const;
};

/// The whole coordination step (file comment). `nodes` are V's nodes (point Voronoi or ELVD,
/// may be empty: then the N highest-priority roles are used), `obstacles` the asymmetric sites
/// for W (may be empty: no correction). `previous` gives the persistence (roles held and since
/// when); `now` is match time. `striker`: a robot chosen to play the ball beforehand (mode tacit,
/// striker.hpp); if it is a UEM row and the first column is the striker's, Φ gives it that column
/// and auctions the others among the rest (Method::greedy only; ignored by Method::optimal).
/// Throws std::invalid_argument on invalid params, duplicate robot ids, a non-finite pose of an
/// available agent, a non-finite ball position, node or obstacle, or a non-finite `now`.
TeamAssignment coordinate(const DistributedWorldModel& dwm, std::span<const Vec2> nodes,
                          std::span<const AsymmetricSite> obstacles,
                          const CoordinationParams& params, const PersistenceState& previous,
                          double now, Method method, std::optional<RobotId> striker = std::nullopt);

/// Persistence state taken from the roles the DWM reports for each agent (AgentState::role as
/// RoleId), all with `since` = `since`. For the first step, or for an agent restarting.
PersistenceState persistence_from_reported(const DistributedWorldModel& dwm, double since);

}  // namespace tacit
