#include "core_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tacit/core/codec.hpp"
#include "tacit/core/field_landmarks.hpp"

namespace tacit::bench {

namespace {

constexpr double kMinSeparation = 0.3;  // m between any two robots, and robot to ball
constexpr double kNoise = 0.02;         // m, observation noise
constexpr double kEventRadius = 3.0;    // m: a robot reports opponents this close

Vec2 noisy(Vec2 v, Rng& rng) {
  return {v.x + rng.normal(0.0, kNoise), v.y + rng.normal(0.0, kNoise)};
}

/// Indices of `points` sorted by distance to `from` (stable: ties keep index order).
std::vector<std::size_t> nearest_first(const std::vector<Vec2>& points, Vec2 from) {
  std::vector<std::size_t> idx(points.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return distance(points[a], from) < distance(points[b], from);
  });
  return idx;
}

std::vector<Vec2> opponent_positions(const Scene& scene) {
  std::vector<Vec2> p;
  p.reserve(scene.opponents.size());
  for (const Opponent& o : scene.opponents) p.push_back(o.position);
  return p;
}

}  // namespace

Scene make_scene(int agents, int opponents, std::uint64_t seed) {
  if (agents < 1 || opponents < 0)
    throw std::invalid_argument("make_scene: need agents >= 1 and opponents >= 0");
  Scene scene;
  Rng rng(seed);
  const double hx = scene.field.half_length() - 0.2;
  const double hy = scene.field.half_width() - 0.2;
  std::vector<Vec2> placed;
  auto place = [&](double xmin, double xmax) {
    Vec2 p;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      p = {rng.uniform(xmin, xmax), rng.uniform(-hy, hy)};
      const bool free = std::all_of(placed.begin(), placed.end(),
                                    [&](Vec2 q) { return distance(p, q) >= kMinSeparation; });
      if (free) break;
    }
    placed.push_back(p);
    return p;
  };
  scene.ball = place(-1.5, 1.5);
  for (int i = 0; i < agents; ++i) {
    const Vec2 p = i == 0 ? place(-3.0, -1.0) : place(-hx, hx);
    scene.team.push_back({p, rng.uniform(-M_PI, M_PI)});
  }
  for (int i = 0; i < opponents; ++i) {
    const Vec2 p = place(-hx, hx);
    scene.opponents.push_back({p, rng.uniform(-M_PI, M_PI)});
  }
  return scene;
}

PerceptionFrame observer_frame(const Scene& scene, double now, std::size_t max_obstacles,
                               Rng& rng) {
  const Pose2& self = scene.team.front();
  PerceptionFrame frame;
  frame.time = now;
  frame.balls.push_back({noisy(self.to_local(scene.ball), rng)});
  const std::vector<Vec2> opp = opponent_positions(scene);
  const std::vector<std::size_t> order = nearest_first(opp, self.position);
  for (std::size_t k = 0; k < order.size() && k < max_obstacles; ++k) {
    const Opponent& o = scene.opponents[order[k]];
    ObstacleObservation obs;
    obs.relative = noisy(self.to_local(o.position), rng);
    obs.kind = ObstacleKind::opponent;
    obs.facing = normalize_angle(o.heading - self.heading);
    frame.obstacles.push_back(obs);
  }
  const std::vector<Landmark> landmarks = field_landmarks(scene.field);
  std::vector<Vec2> lp;
  for (const Landmark& l : landmarks) lp.push_back(l.position);
  const std::vector<std::size_t> lorder = nearest_first(lp, self.position);
  for (std::size_t k = 0; k < lorder.size() && k < 4; ++k) {
    const Landmark& l = landmarks[lorder[k]];
    frame.landmarks.push_back(
        LandmarkObservation::from_relative(l.id, noisy(self.to_local(l.position), rng)));
  }
  return frame;
}

TeamEvent robot_event(const Scene& scene, RobotId robot, double now, Rng& rng) {
  if (robot < 1 || robot > static_cast<RobotId>(scene.team.size()))
    throw std::invalid_argument("robot_event: robot outside the team");
  const Pose2& pose = scene.team[static_cast<std::size_t>(robot - 1)];
  TeamEvent e;
  e.sender = robot;
  e.stamp = now;
  e.reasons = kReasonModelDrift;
  e.game_state = GameState::playing;
  e.pose = pose;
  e.pose_confidence = 0.9;
  e.walk_target = pose.position;
  e.ball_valid = true;
  e.ball_position = noisy(scene.ball, rng);
  e.ball_confidence = 0.8;
  e.ball_age = 0.2;
  const std::vector<Vec2> opp = opponent_positions(scene);
  for (std::size_t i : nearest_first(opp, pose.position)) {
    if (distance(opp[i], pose.position) > kEventRadius || e.obstacles.size() >= kCodecMaxObstacles)
      break;
    e.obstacles.push_back({noisy(opp[i], rng), scene.opponents[i].heading, 0.8});
  }
  return e;
}

}  // namespace tacit::bench
