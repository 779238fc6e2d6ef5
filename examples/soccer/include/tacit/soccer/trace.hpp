#pragma once
// Per-match trace: one JSON object per line (JSON Lines), one line per traced tick:
//   {"t":12.033,"state":"playing","ball":[x,y],"robots":[{"n":1,"role":"goalie",
//    "pose":[x,y,heading],"target":[x,y],"status":"active","pose_err":0.084,"heading_err":0.021,
//    "ball_err":0.31},...]}
// pose: the robot's true pose (m, rad; field frame of its team).
// pose_err: |believed - true position| (m); heading_err: |wrapped believed - true heading| (rad);
// ball_err: |believed - true ball| (m), null when the robot has no valid ball belief. Numbers have
// 3 decimals (mm / mrad). Role names as tacit::to_string(Role), "none" for no role.
#include <cstddef>
#include <fstream>
#include <optional>
#include <span>
#include <string>

#include "tacit/core/world_types.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit::soccer {

struct TraceRobot {
  int number = 0;
  RoleId role = kNoRole;
  Pose2 pose;  ///< true pose
  Vec2 target;
  BodyStatus status = BodyStatus::active;
  double pose_error = 0.0;
  double heading_error = 0.0;
  std::optional<double> ball_error;
};

class TraceWriter {
 public:
  /// Opens (truncates) `path`. Throws std::runtime_error naming the path if it cannot.
  explicit TraceWriter(const std::string& path);

  /// Appends one line. Throws std::runtime_error if the write fails.
  void write(double time, GameState state, Vec2 true_ball, std::span<const TraceRobot> robots);
  /// Flushes and closes; throws std::runtime_error if the flush fails. Idempotent.
  void close();
  std::size_t lines() const { return lines_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::string line_;
  std::size_t lines_ = 0;
};

/// Lower-case name of a game state ("initial", "ready", "set", "playing", "finished").
const char* to_string(GameState state);

}  // namespace tacit::soccer
