#pragma once
// The perception input I of Psi (LM_t = Psi(LM_{t-1}, I)): what a robot's own sensors report in
// one frame, plus the bookkeeping of rejected (non-finite or absurd) input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "tacit/core/pose2.hpp"
#include "tacit/core/vec2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

/// Motion since the previous frame, in the robot frame of the previous frame: forward dx (m),
/// left dy (m), counter-clockwise dtheta (rad).
struct Odometry {
  double dx = 0.0;
  double dy = 0.0;
  double dtheta = 0.0;
};

struct BallObservation {
  Vec2 relative;  ///< ball position in the robot frame (m)
};

struct ObstacleObservation {
  Vec2 relative;  ///< obstacle (robot) position in the robot frame (m)
  ObstacleKind kind = ObstacleKind::unknown;
  std::optional<double> facing;  ///< its facing direction in the robot frame (rad), if perceived
};

/// A known landmark (id from field_landmarks()) seen at range (m) and bearing (rad, robot frame).
struct LandmarkObservation {
  int id = -1;
  double range = 0.0;
  double bearing = 0.0;
  /// Builds the observation from a relative position in the robot frame.
  static LandmarkObservation from_relative(int id, Vec2 relative) {
    return {id, relative.norm(), relative.angle()};
  }
};

/// A pose from an external localiser (e.g. the robot's own), used instead of the particle filter.
struct ExternalPose {
  Pose2 pose;
  double confidence = 1.0;  ///< [0, 1]
};

/// The camera's field of view in the robot frame: a sector |bearing - centre| <= half_angle with
/// min_range <= range <= max_range. When given, obstacle tracks inside it that are not detected
/// lose confidence quickly (a missed detection); tracks outside only decay with time.
struct FieldOfView {
  double half_angle = 0.5;  ///< rad (NAO lower+upper camera, head straight: about +-30 degrees)
  double min_range = 0.0;   ///< m
  double max_range = 5.0;   ///< m
  double centre = 0.0;      ///< rad, bearing of the sector's axis in the robot frame (head yaw)
  bool contains(Vec2 relative) const {
    const double r = relative.norm();
    if (r < min_range || r > max_range) return false;
    return r == 0.0 || std::abs(normalize_angle(relative.angle() - centre)) <= half_angle;
  }
};

/// Everything Psi consumes in one frame.
struct PerceptionFrame {
  double time = 0.0;  ///< match time (s); must not go backwards
  Odometry odometry;  ///< since the previous frame
  std::vector<BallObservation> balls;
  std::vector<ObstacleObservation> obstacles;
  std::vector<LandmarkObservation> landmarks;
  std::optional<ExternalPose> external_pose;
  std::optional<FieldOfView> field_of_view;
  bool fallen = false;
  bool penalized = false;
};

/// Sanity limits: input outside them is "absurd" and rejected (never propagated).
struct PerceptionLimits {
  double max_observation_range = 12.0;    ///< m: longer relative observations are absurd
  double max_off_field = 1.5;             ///< m beyond the lines (the carpet border is 0.7 m)
  double max_odometry_translation = 0.5;  ///< m per frame
  double max_odometry_rotation = 1.6;     ///< rad per frame
  /// Throws std::invalid_argument naming the first non-finite or non-positive field.
  void validate() const;
};

/// Which part of a frame was rejected.
enum class PerceptionItem : std::uint8_t {
  frame,          ///< the whole frame (bad time): nothing of it was used
  odometry,       ///< odometry ignored (treated as zero motion)
  ball,           ///< one ball observation
  obstacle,       ///< one obstacle observation
  landmark,       ///< one landmark observation
  external_pose,  ///< the external pose (the particle filter is used instead)
};

enum class RejectReason : std::uint8_t {
  non_finite,           ///< NaN or infinity somewhere in the item
  time_went_backwards,  ///< frame time earlier than the previous frame
  out_of_range,         ///< relative distance or odometry step beyond PerceptionLimits
  off_field,            ///< mapped field position farther off the field than max_off_field
  unknown_landmark,     ///< landmark id not in the field's landmark list
  bad_confidence,       ///< confidence outside [0, 1]
};

struct PerceptionReject {
  PerceptionItem item = PerceptionItem::frame;
  RejectReason reason = RejectReason::non_finite;
  std::size_t index = 0;  ///< index within its vector (0 for frame/odometry/external pose)
};

/// Cumulative counters of rejected input, one per item kind.
struct PerceptionRejects {
  std::size_t frames = 0;
  std::size_t odometry = 0;
  std::size_t balls = 0;
  std::size_t obstacles = 0;
  std::size_t landmarks = 0;
  std::size_t external_poses = 0;
  std::size_t total() const {
    return frames + odometry + balls + obstacles + landmarks + external_poses;
  }
  void count(PerceptionItem item);
};

const char* to_string(PerceptionItem item);
const char* to_string(RejectReason reason);

}  // namespace tacit
