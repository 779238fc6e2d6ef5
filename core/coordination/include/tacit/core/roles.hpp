#pragma once
// Soccer roles of the SPQR coordinator, in priority order.
//
// The goalie is fixed to one player (player 1 by default, CoordinationParams::goalie_robot) and is
// never auctioned: it is not a column of the UEM. The six field roles are auctioned in the
// priority order of the active context (ContextProfile::field_priority); the canonical order
// below is the attack order of the paper's team.
//
// RoleId (world_types.hpp) carries a Role on the wire and in AgentState: RoleId = the enum value
// below (its index in the canonical priority order), kNoRole (-1) for none. This value does not
// depend on the context, so a role reported in an event keeps its meaning when contexts differ.
#include <array>
#include <optional>
#include <string_view>

#include "tacit/core/world_types.hpp"

namespace tacit {

enum class Role : int {
  goalie = 0,
  striker = 1,
  defender1 = 2,
  jolly = 3,
  defender2 = 4,
  libero = 5,
  supporter = 6,
};

inline constexpr std::size_t kRoleCount = 7;

/// All roles in canonical priority order (goalie first).
inline constexpr std::array<Role, kRoleCount> kAllRoles = {
    Role::goalie,    Role::striker, Role::defender1, Role::jolly,
    Role::defender2, Role::libero,  Role::supporter};

/// Lower-case key of a role: "goalie", "striker", "defender1", "jolly", "defender2", "libero",
/// "supporter". Never fails for a valid enumerator; an out-of-range value gives "invalid".
std::string_view to_string(Role role);

/// Inverse of to_string (exact, case-sensitive match). Returns std::nullopt for any other text.
std::optional<Role> role_from_string(std::string_view name);

/// RoleId of a role (its canonical index).
constexpr RoleId to_role_id(Role role) {
  return static_cast<RoleId>(role);
}
/// RoleId of an optional role: kNoRole when empty.
constexpr RoleId to_role_id(std::optional<Role> role) {
  return role ? static_cast<RoleId>(*role) : kNoRole;
}
/// Role of a RoleId; std::nullopt for kNoRole or any value outside 0..6.
constexpr std::optional<Role> role_from_id(RoleId id) {
  if (id < 0 || id >= static_cast<RoleId>(kRoleCount)) return std::nullopt;
  return static_cast<Role>(id);
}

}  // namespace tacit
