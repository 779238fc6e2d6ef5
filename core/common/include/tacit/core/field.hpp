#pragma once
// Field geometry. Defaults are the RoboCup SPL field (rule book 2023): 9 m x 6 m playing area.
// Own goal is at -x, the opponents' goal at +x; the centre is the origin.
#include "tacit/core/vec2.hpp"

namespace tacit {

struct FieldDimensions {
  double length = 9.0;              ///< touch line to touch line along x (m)
  double width = 6.0;               ///< along y (m)
  double border = 0.7;              ///< carpet beyond the lines (m)
  double goal_width = 1.5;          ///< inner distance between posts (m)
  double goal_area_length = 0.6;    ///< goal box depth (m)
  double goal_area_width = 2.2;     ///< goal box width (m)
  double penalty_area_length = 1.65;
  double penalty_area_width = 4.0;
  double penalty_mark_distance = 1.3;  ///< from the goal line
  double centre_circle_radius = 0.75;

  double half_length() const { return length / 2.0; }
  double half_width() const { return width / 2.0; }
  Vec2 own_goal() const { return {-half_length(), 0.0}; }
  Vec2 opponent_goal() const { return {half_length(), 0.0}; }
  bool inside(Vec2 p, double margin = 0.0) const {
    return p.x >= -half_length() - margin && p.x <= half_length() + margin &&
           p.y >= -half_width() - margin && p.y <= half_width() + margin;
  }
};

/// Axis-aligned rectangle (used as the clipping bounds of the position generator).
struct Bounds {
  double xmin = 0.0, ymin = 0.0, xmax = 0.0, ymax = 0.0;
  bool contains(Vec2 p) const { return p.x >= xmin && p.x <= xmax && p.y >= ymin && p.y <= ymax; }
  bool strictly_contains(Vec2 p) const {
    return p.x > xmin && p.x < xmax && p.y > ymin && p.y < ymax;
  }
  static Bounds of_field(const FieldDimensions& f) {
    return {-f.half_length(), -f.half_width(), f.half_length(), f.half_width()};
  }
};

}  // namespace tacit
