#include "tacit/core/roles.hpp"

namespace tacit {

std::string_view to_string(Role role) {
  switch (role) {
    case Role::goalie:
      return "goalie";
    case Role::striker:
      return "striker";
    case Role::defender1:
      return "defender1";
    case Role::jolly:
      return "jolly";
    case Role::defender2:
      return "defender2";
    case Role::libero:
      return "libero";
    case Role::supporter:
      return "supporter";
  }
  return "invalid";
}

std::optional<Role> role_from_string(std::string_view name) {
  for (Role r : kAllRoles) {
    if (to_string(r) == name) return r;
  }
  return std::nullopt;
}

}  // namespace tacit
