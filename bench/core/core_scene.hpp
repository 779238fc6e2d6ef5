#pragma once
// Seeded scenes for `tacit-bench core`: a team of `agents` robots and `opponents` opponents on
// the SPL field, a ball, and what the team's robots perceive and broadcast about them.
#include <cstdint>
#include <vector>

#include "tacit/core/field.hpp"
#include "tacit/core/perception.hpp"
#include "tacit/core/pose2.hpp"
#include "tacit/core/rng.hpp"
#include "tacit/core/vec2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit::bench {

struct Opponent {
  Vec2 position;
  double heading = 0.0;  ///< rad: direction of its area of interest
};

/// Ground truth of one scene. Robots do not move (odometry zero): every tick sees the same
/// world with fresh observation noise, so the cost per tick is stationary.
struct Scene {
  FieldDimensions field;
  std::vector<Pose2> team;  ///< team[i] is robot i + 1 (robot 1 is the observer under test)
  std::vector<Opponent> opponents;
  Vec2 ball;
};

/// Places `agents` teammates and `opponents` opponents uniformly on the field (inside the lines,
/// 0.2 m margin) with random headings, at least 0.3 m apart from each other and from the ball
/// (rejection sampling; after 1000 failed tries a robot is placed anyway). Robot 1 stands in its
/// own half so it sees the ball and some opponents at realistic ranges.
/// Preconditions: agents >= 1, opponents >= 0; otherwise throws std::invalid_argument.
Scene make_scene(int agents, int opponents, std::uint64_t seed);

/// Robot 1's perception frame at time `now`: the ball, the (at most) `max_obstacles` opponents
/// nearest to it and the 4 nearest field landmarks, each with 2 cm Gaussian noise from `rng`.
PerceptionFrame observer_frame(const Scene& scene, double now, std::size_t max_obstacles, Rng& rng);

/// The event robot `robot` (1-based, <= team size) would send at `now`: its pose, the ball
/// (2 cm noise) and the opponents within 3 m, nearest first, at most 15 (what fits 128 bytes).
/// Throws std::invalid_argument for a robot outside the team.
TeamEvent robot_event(const Scene& scene, RobotId robot, double now, Rng& rng);

}  // namespace tacit::bench
