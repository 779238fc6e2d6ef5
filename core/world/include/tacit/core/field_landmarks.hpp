#pragma once
// Known field landmarks for the self-localisation particle filter of Psi.
//
// Documented simplification: every landmark has a unique id, i.e. perception is assumed to tell
// which goal post / corner / junction it sees (real SPL perception cannot: the field is
// symmetric, and a real localiser must solve the data association). Landmarks are points:
// goal posts sit on the goal line at +-goal_width/2 (post radius neglected).
#include <cstdint>
#include <span>
#include <vector>

#include "tacit/core/field.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit {

enum class LandmarkKind : std::uint8_t {
  centre_spot,
  goal_post,
  corner,  ///< outer corner of the field (an L junction of the field lines)
  penalty_mark,
  t_junction,  ///< a line ending on another line (halfway/touch, goal and penalty area lines)
  l_junction,  ///< inner corners of the goal and penalty areas
  x_junction,  ///< centre circle crossing the halfway line
};

struct Landmark {
  int id = -1;
  LandmarkKind kind = LandmarkKind::centre_spot;
  Vec2 position;
};

/// The landmarks of `field`, ids 0..n-1 equal to their index, in this fixed order:
///  0      centre spot (0, 0)
///  1- 4   goal posts: own left (-L/2, +G/2), own right (-L/2, -G/2), opponent left (+L/2, +G/2),
///         opponent right (+L/2, -G/2)
///  5- 8   field corners (-L/2, +W/2), (-L/2, -W/2), (+L/2, +W/2), (+L/2, -W/2)
///  9-10   penalty marks (-L/2 + d, 0), (+L/2 - d, 0)
/// 11-12   halfway line T junctions (0, +W/2), (0, -W/2)
/// 13-16   goal area T junctions on the goal lines: (-L/2, +ga_w/2), (-L/2, -ga_w/2), then +L/2
/// 17-20   penalty area T junctions on the goal lines: (-L/2, +pa_w/2), (-L/2, -pa_w/2), then +L/2
/// 21-24   goal area L corners (-L/2 + ga_l, +ga_w/2), (-L/2 + ga_l, -ga_w/2), then mirrored
/// 25-28   penalty area L corners (-L/2 + pa_l, +pa_w/2), (-L/2 + pa_l, -pa_w/2), then mirrored
/// 29-30   centre circle X junctions (0, +r), (0, -r)
/// ("left" = +y as seen from the own goal looking at the opponents' goal.)
/// Throws std::invalid_argument if the dimensions are not finite, positive and nested (goal area
/// inside penalty area inside the field, goal narrower than the goal area, penalty mark and
/// centre circle inside the field).
std::vector<Landmark> field_landmarks(const FieldDimensions& field);

/// Throws std::invalid_argument naming the first inconsistent field of `field`.
void validate_field(const FieldDimensions& field);

/// The landmark with `id` in `landmarks`, or nullptr if there is none.
const Landmark* find_landmark(std::span<const Landmark> landmarks, int id);

}  // namespace tacit
