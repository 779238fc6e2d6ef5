#pragma once
#include "tacit/core/vec2.hpp"

namespace tacit {

/// A robot pose on the field: position (m) and heading (rad, CCW from +x).
struct Pose2 {
  Vec2 position;
  double heading = 0.0;

  /// Maps a point from this pose's local frame to the field frame.
  Vec2 to_field(Vec2 local) const { return position + local.rotated(heading); }
  /// Maps a field point into this pose's local frame.
  Vec2 to_local(Vec2 field) const { return (field - position).rotated(-heading); }
  bool operator==(const Pose2&) const = default;
};

}  // namespace tacit
