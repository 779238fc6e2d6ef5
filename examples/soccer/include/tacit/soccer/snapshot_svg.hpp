#pragma once
// The field as one robot believes it, as an SVG picture in the style of the paper's Voronoi
// figures: field lines and goals, teammates with their role labels, opponents with their ELVD
// ellipse (both foci marked: F_i blue, F_i+1 cyan) and area of interest (a wedge along the
// heading), the ball, Voronoi / ELVD nodes (red dots) and edges (red polylines), Delaunay edges
// (thin black), task targets. Optionally the true positions as grey rings for comparison.
// Input is plain data, so the picture does not depend on TeamAgent internals.
#include <optional>
#include <string>
#include <vector>

#include "tacit/core/field.hpp"
#include "tacit/core/pose2.hpp"

namespace tacit::soccer {

struct SnapshotRobot {
  int number = 0;
  Pose2 pose;
  std::string label;  ///< e.g. the role name
  bool self = false;  ///< the robot whose belief this is
  bool active = true;
};

struct SnapshotOpponent {
  Vec2 position;
  double heading = 0.0;  ///< direction of its area of interest (rad)
  Vec2 focus1;           ///< F_i (on the obstacle)
  Vec2 focus2;           ///< F_i+1 (at the end of the area of interest)
  double confidence = 1.0;
};

struct SnapshotTarget {
  Vec2 position;
  std::string label;
};

struct SnapshotScene {
  FieldDimensions field;
  std::string title;
  std::vector<SnapshotRobot> teammates;
  std::vector<SnapshotOpponent> opponents;
  bool ball_valid = false;
  Vec2 ball;
  std::vector<Vec2> nodes;
  std::vector<std::vector<Vec2>> edges;           ///< Voronoi / ELVD edges as polylines
  std::vector<std::vector<Vec2>> delaunay_edges;  ///< optional, drawn thin black
  std::vector<SnapshotTarget> targets;
  /// Drawn as the confocal ellipse with semi-major axis |F1F2|/2 + ellipse_margin.
  double ellipse_margin = 0.3;
  /// Ground truth overlay (empty / nullopt: not drawn).
  std::vector<Pose2> true_robots;
  std::optional<Vec2> true_ball;
};

/// The SVG document (UTF-8 text). Scale 80 px per metre; the carpet border is included.
/// Non-finite coordinates are drawn at the origin rather than producing invalid SVG.
std::string snapshot_svg(const SnapshotScene& scene);

}  // namespace tacit::soccer
