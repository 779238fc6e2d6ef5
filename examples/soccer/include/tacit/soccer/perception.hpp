#pragma once
// Perception model of one of our robots: from the true world to the robot-relative
// tacit::PerceptionFrame (tacit/core/perception.hpp) that its agent's Psi consumes.
//
//  - Camera: a sector of +-camera_half_fov around the head yaw. The head sweeps
//    head_scan_amplitude * sin(2 pi t / head_scan_period + phase) (phase differs per robot), or
//    looks at a requested bearing (e.g. the believed ball when it is near); the head yaw moves
//    at most head_max_speed. Objects nearer than min_range are not seen (feet); no occlusion.
//  - Ball (range ball_range), robots of both teams (obstacle_range, fallen ones too) and
//    landmarks (landmark_range, goal posts goal_post_range) inside the camera sector are
//    detected with a probability falling linearly from *_detect_near at min_range to
//    *_detect_far at the range limit (landmarks: landmark_detect flat).
//  - Noise: range + N(0, base + per_metre * range), bearing + N(0, bearing_noise).
//  - Robots carry a kind (opponent / teammate) when closer than kind_range and the jersey is
//    classified right (kind_correct_probability), else unknown; an upright robot's facing is
//    perceived (facing_probability, within facing_range) with N(0, facing_noise).
//  - False positives: per frame, ball_false_positive_rate a ball and obstacle_false_positive_rate
//    an unknown obstacle at a uniform point of the camera sector within range.
//  - Odometry: the true walking motion since the last frame (SoccerWorld's odometry_pose, which
//    excludes pushes, falls and referee placements) with noise N(0, rel * |motion| + floor)
//    per component while moving.
//  - Fallen or penalised: flags set, nothing observed, zero odometry.
//  - Referee placements (penalty re-entry, stragglers placed at the end of ready): the first
//    frame after one carries the placement pose as ExternalPose (confidence
//    placement_hint_confidence): the robot knows from the rules where it is put.
// Frames: everything in the frame is robot-relative (invariant under the team frame) except the
// landmark ids and the placement pose, which are the team frame's (SoccerWorld::to_team_frame):
// a robot of a team attacking -x sees the field turned by pi, its own goal at -x.
// One model per robot, each with its own random stream; the frame object is reused between
// calls (its vectors keep their capacity), so a tick allocates nothing once warmed up.
#include <cstdint>
#include <optional>
#include <vector>

#include "tacit/core/field_landmarks.hpp"
#include "tacit/core/perception.hpp"
#include "tacit/core/rng.hpp"
#include "tacit/soccer/sim_params.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit::soccer {

class PerceptionModel {
 public:
  /// Model for robot `number` of `side` (1..team size). `seed` seeds this robot's random
  /// stream. Throws std::invalid_argument if params are invalid or the number is out of range.
  PerceptionModel(const SimParams& params, int number, std::uint64_t seed, Side side = Side::own);

  /// The frame of this robot at world.time(). `head_target` is a requested head yaw (robot
  /// frame, clamped to +-head_scan_amplitude); std::nullopt scans. The reference stays valid
  /// until the next call.
  const PerceptionFrame& observe(const SoccerWorld& world, std::optional<double> head_target);

  /// Head yaw (robot frame) used by the last observe().
  double head_yaw() const { return head_yaw_; }
  /// True if a point at `relative` (robot frame) lies in the camera sector for `range`.
  bool in_view(Vec2 relative, double range) const;

 private:
  double detect_probability(double r, double range, double near, double far) const;
  Vec2 noisy(Vec2 relative, double base, double per_metre, double bearing_sigma);
  Vec2 random_in_view(double range);

  SimParams params_;
  int number_;
  Side side_;
  Rng rng_;
  std::vector<Landmark> landmarks_;
  PerceptionFrame frame_;
  bool has_last_ = false;
  Pose2 last_odometry_;
  double last_time_ = 0.0;
  int last_placements_ = 0;
  double head_yaw_ = 0.0;
  double head_cos_ = 1.0;
  double head_sin_ = 0.0;
  double cos_half_fov_ = 1.0;
  double scan_phase_ = 0.0;
};

}  // namespace tacit::soccer
