#pragma once
// Tasks τ_1..τ_M: candidate positions, each with a target, a priority rank and the role it would
// be. There are more tasks than agents (M > N): every field role has a primary task plus
// alternatives (wing / ball-side spots, a second forward), and the filter (utility_matrix.hpp)
// keeps N of them, at most one per role.
//
// Targets are functions of the DWM ball and the context; the ball position is first clamped into
// the field, and every target is clamped to the field shrunk by `field_margin`. Own goal at −x.
// Notation below: b = ball, G = own goal centre, T = opponent goal centre, s = side of the ball
// (+1 if b.y >= 0 else −1), u = unit(b − G), k = unit(T − b) ((1,0) if b == T), h = half length.
//
//   goalie            G + u·goalie_radius, then x ∈ [−h + 0.1, −h + goal_area_length],
//                     |y| ≤ goal_width/2                          (fixed to player 1)
//   striker           b − k·striker_behind              (behind the ball, facing the goal)
//   defender1         G + u·d1, d1 = clamp(|b − G| − defender_ball_gap, defender_min_depth,
//                     defender1_depth·ds)                (on the shot line, ball side)
//   defender2         G + u·d2 + (0, −s·defender2_lateral), d2 = defender2_depth·ds
//                                                        (deeper, other side)
//   defender2_ball_side   same with +s
//   jolly             (b.x + jolly_ahead·fs, −s·jolly_y) (forward support, other side);
//                     in the defend context with defend_jolly_gap > 0 instead G + u·dj,
//                     dj = min(d1 + defend_jolly_gap, max(d1, |b − G| − defender_ball_gap/2))
//                     (a second body on the shot line, between defender1 and the ball)
//   jolly_centre      (b.x + (jolly_ahead + 0.5)·fs, 0)
//   libero            (−h + penalty_area_length + libero_gap, clamp(0.25·b.y, ±goal_width/2))
//   libero_ball_side  (−h + penalty_area_length + libero_gap, s·(penalty_area_width/2 − 0.5))
//   supporter         striker − k·supporter_behind + (0, −s·supporter_lateral)  (behind striker)
//   second_forward    (b.x + second_forward_ahead·fs, s·second_forward_y)
// where ds = defend_depth_scale and fs = defend_forward_scale in the defend context, 1 otherwise.
#include <span>
#include <string>
#include <vector>

#include "tacit/core/context.hpp"
#include "tacit/core/field.hpp"
#include "tacit/core/roles.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

/// Shape of the role targets (metres). Defaults fit the SPL field (9 m × 6 m).
struct TaskParams {
  double field_margin = 0.2;  ///< targets stay this far inside the field lines
  double goalie_radius = 0.5;
  double striker_behind = 0.25;
  double defender1_depth = 2.2;
  double defender2_depth = 1.6;
  double defender_min_depth = 1.0;
  double defender_ball_gap = 0.8;  ///< defender1 stays this far on the goal side of the ball
  double defender2_lateral = 0.8;
  double jolly_ahead = 1.5;
  double jolly_y = 1.8;
  double libero_gap = 0.5;  ///< in front of the own penalty area
  double supporter_behind = 1.2;
  double supporter_lateral = 0.5;
  double second_forward_ahead = 2.0;
  double second_forward_y = 1.2;
  double defend_depth_scale = 0.8;    ///< ds: defenders closer to the own goal when defending
  double defend_forward_scale = 0.4;  ///< fs: forward offsets shrink when defending
  /// In the defend context the jolly stands on the ball–goal line this far in front of
  /// defender1 (never nearer the ball than defender_ball_gap/2) instead of forward; 0: SPQR's
  /// forward jolly in every context. Only modes with ModeTraits::shot_line_jolly (mode tacit)
  /// use it; the paper's modes keep SPQR's roles.
  double defend_jolly_gap = 0.7;
};

/// Throws std::invalid_argument if a value is not finite or a length is negative, or if the
/// margin leaves no field (2·field_margin >= width or length).
void validate(const TaskParams& params, const FieldDimensions& field);

struct Task {
  std::string name;  ///< e.g. "jolly_centre"; the primary task of a role has the role's name
  Role role = Role::striker;
  int rank = 0;     ///< priority rank; 0 = highest. make_tasks returns tasks sorted by rank
  int variant = 0;  ///< 0 = the role's primary task, 1.. = alternatives
  Vec2 target;
};

/// Primary target of `role` (formulas in the file comment). Precondition: ball position finite
/// (checked: throws std::invalid_argument otherwise).
Vec2 role_target(Role role, Vec2 ball, Context context, const FieldDimensions& field,
                 const TaskParams& params);

/// All M candidate tasks in rank order: the goalie task first (rank 0), then for each field role
/// in the profile's priority order its variants (primary first). Ranks are 0..M−1 = positions.
/// Uses dwm.ball.position whether or not the ball is valid (the last belief). Throws
/// std::invalid_argument if the ball position is not finite.
std::vector<Task> make_tasks(const DistributedWorldModel& dwm, Context context,
                             const ContextProfile& profile, const FieldDimensions& field,
                             const TaskParams& params);

/// Clamps p into the field shrunk by `margin` on every side.
Vec2 clamp_to_field(Vec2 p, const FieldDimensions& field, double margin);

}  // namespace tacit
