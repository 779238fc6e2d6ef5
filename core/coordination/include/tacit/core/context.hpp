#pragma once
// The context provider of the paper's architecture (Fig. 1, "ctx provider"): from the DWM it picks
// the situation the team is in, and with it the active role priority order, the shape of the
// role targets (see tasks.hpp) and the UEM weights. "The computation of UEM is also influenced by
// the context selected from the context provider."
//
// Rule (stateless, so every agent with the same DWM picks the same context):
//   ball_lost  if !ball.valid or ball.confidence < min_ball_confidence;
//   defend     if ball.x < defend_x, or an opponent is nearer to the ball than our nearest
//              available agent (by more than possession_margin) while ball.x < contest_x;
//   attack     otherwise.
// "Available" agents are active, not fallen, not penalised. Opponents are DWM obstacles of kind
// opponent or unknown with confidence >= min_obstacle_confidence.
#include <array>
#include <string_view>

#include "tacit/core/roles.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

enum class Context : int { attack = 0, defend = 1, ball_lost = 2 };

/// "attack", "defend", "ball_lost"; "invalid" for an out-of-range value.
std::string_view to_string(Context context);

struct ContextParams {
  double min_ball_confidence = 0.1;      ///< below it the ball counts as lost
  double defend_x = -1.5;                ///< ball behind this x (m) → defend
  double contest_x = 1.5;                ///< opponent nearer the ball and ball.x below → defend
  double possession_margin = 0.3;        ///< we count as nearer if d_us <= d_them + margin (m)
  double min_obstacle_confidence = 0.2;  ///< weaker obstacles are ignored
};

/// Weights of the three UEM terms (see utility_matrix.hpp for the formula).
struct UtilityWeights {
  double distance = 1.0;     ///< w_d: walking-distance term
  double heading = 0.2;      ///< w_a: heading-alignment term
  double persistence = 0.4;  ///< w_p: bonus for the role an agent already holds
};

/// What a context switches: field-role priority order (UEM column order) and UEM weights.
struct ContextProfile {
  std::array<Role, kRoleCount - 1> field_priority;  ///< a permutation of the six field roles
  UtilityWeights weights;
};

/// The profile of each context. Defaults: attack = SPQR's order (striker, defender1, jolly,
/// defender2, libero, supporter); defend moves defender2 and libero before jolly; ball_lost keeps
/// the attack order but weighs persistence higher (stay put while information is poor).
struct ContextProfiles {
  ContextProfile attack{
      {Role::striker, Role::defender1, Role::jolly, Role::defender2, Role::libero, Role::supporter},
      {1.0, 0.2, 0.4}};
  ContextProfile defend{
      {Role::striker, Role::defender1, Role::defender2, Role::libero, Role::jolly, Role::supporter},
      {1.0, 0.1, 0.3}};
  ContextProfile ball_lost{
      {Role::striker, Role::defender1, Role::jolly, Role::defender2, Role::libero, Role::supporter},
      {0.6, 0.1, 0.8}};

  const ContextProfile& of(Context context) const;
};

/// Throws std::invalid_argument if a threshold is not finite or a margin/confidence is negative.
void validate(const ContextParams& params);
/// Throws std::invalid_argument if field_priority is not a permutation of the six field roles or
/// a weight is negative or not finite.
void validate(const ContextProfile& profile);

/// The context of the team for this DWM (rule in the file comment). Never fails; a DWM without
/// available agents counts "our nearest" as infinitely far.
Context select_context(const DistributedWorldModel& dwm, const ContextParams& params);

}  // namespace tacit
