#pragma once
// Walk control shared by both teams: turn towards a target, walk (omnidirectionally when close),
// slow down near it, and the approach-and-kick manoeuvre. Pure functions of their arguments.
// The pose given is whatever the caller believes (truth for the scripted opponents, the
// robot's own estimate for our robots); the world clips the result to the walk limits.
#include <optional>

#include "tacit/core/pose2.hpp"
#include "tacit/soccer/sim_params.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit::soccer {

/// Walk from `pose` to `target` (field frame). Far from it (> behaviour.omni_radius) the robot
/// turns towards the target while walking (turning in place first if the bearing exceeds
/// turn_in_place_angle); close to it, it walks omnidirectionally and turns to `final_heading`
/// if given (else keeps its heading). Speed ramps down linearly inside slow_radius (floor
/// 0.03 m/s). Within arrive_tolerance and heading_tolerance it stands (zero command).
/// Preconditions: finite inputs (not checked here; the world rejects non-finite commands).
WalkCommand walk_to(const Pose2& pose, Vec2 target, std::optional<double> final_heading,
                    const SimParams& params);

/// Where a robot stands to kick a ball at `ball` in field direction `direction`: behind the ball,
/// body kick_spot_gap from its surface, facing `direction`.
Pose2 kick_spot(Vec2 ball, double direction, const SimParams& params);

/// Walks to the kick spot (with a side detour when the robot is on the wrong side of the ball)
/// and sets `kick` once the pose is within kick_distance_tolerance / kick_angle_tolerance of it.
RobotCommand approach_and_kick(const Pose2& pose, Vec2 ball, double direction,
                               const SimParams& params);

/// Dribbling: approaches the ball like approach_and_kick, and once at the kick spot walks on
/// through the ball in `direction` at skills.dribble_speed (the body pushes the ball ahead:
/// the world's ball-robot bounce) instead of kicking.
RobotCommand approach_and_dribble(const Pose2& pose, Vec2 ball, double direction,
                                  const SimParams& params);

}  // namespace tacit::soccer
