#include "tacit/soccer/perception.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tacit::soccer {
namespace {
constexpr double kTwoPi = 6.283185307179586;
}

PerceptionModel::PerceptionModel(const SimParams& params, int number, std::uint64_t seed, Side side)
    : params_(params), number_(number), side_(side), rng_(seed) {
  params_.validate();
  const int team = side == Side::own ? params_.own_players : params_.opponent_players;
  if (number < 1 || number > team) {
    throw std::invalid_argument("PerceptionModel: no player " + std::to_string(number));
  }
  landmarks_ = field_landmarks(params_.field);
  scan_phase_ = kTwoPi * (number - 1) / kMaxPlayers;
  cos_half_fov_ = std::cos(params_.perception.camera_half_fov);
  frame_.balls.reserve(4);
  frame_.obstacles.reserve(2 * kMaxPlayers + 2);
  frame_.landmarks.reserve(landmarks_.size());
}

bool PerceptionModel::in_view(Vec2 relative, double range) const {
  // Cheap form of: min_range <= |rel| <= range and |angle(rel) - head_yaw| <= half_fov
  // (dot product with the view axis instead of atan2; no trigonometry per object).
  const double r2 = relative.squared_norm();
  const double lo = params_.perception.min_range;
  if (r2 < lo * lo || r2 > range * range) return false;
  if (r2 == 0.0) return true;
  return relative.x * head_cos_ + relative.y * head_sin_ >= cos_half_fov_ * std::sqrt(r2);
}

double PerceptionModel::detect_probability(double r, double range, double near, double far) const {
  const double lo = params_.perception.min_range;
  const double u = std::clamp((r - lo) / (range - lo), 0.0, 1.0);
  return near + (far - near) * u;
}

Vec2 PerceptionModel::noisy(Vec2 relative, double base, double per_metre, double bearing_sigma) {
  const double r = relative.norm();
  const double range = std::max(0.0, r + rng_.normal(0.0, base + per_metre * r));
  const double bearing = relative.angle() + rng_.normal(0.0, bearing_sigma);
  return Vec2::from_polar(range, bearing);
}

Vec2 PerceptionModel::random_in_view(double range) {
  const PerceptionParams& p = params_.perception;
  const double r = rng_.uniform(p.min_range, range);
  const double b = head_yaw_ + rng_.uniform(-p.camera_half_fov, p.camera_half_fov);
  return Vec2::from_polar(r, b);
}

const PerceptionFrame& PerceptionModel::observe(const SoccerWorld& world,
                                                std::optional<double> head_target) {
  const PerceptionParams& p = params_.perception;
  const RobotBody& me = world.robot(side_, number_);
  const bool flipped = world.attack_sign(side_) < 0.0;  // team frame = field frame turned by pi
  const double now = world.time();
  const bool first = !has_last_;
  const double dt = first ? 0.0 : std::max(0.0, now - last_time_);

  frame_.time = now;
  frame_.balls.clear();
  frame_.obstacles.clear();
  frame_.landmarks.clear();
  frame_.external_pose.reset();
  frame_.fallen = me.status == BodyStatus::fallen;
  frame_.penalized = me.status == BodyStatus::penalized;

  // Odometry from the executed walk since the last frame.
  frame_.odometry = {};
  if (!first) {
    const Vec2 d = last_odometry_.to_local(me.odometry_pose.position);
    const double dth = normalize_angle(me.odometry_pose.heading - last_odometry_.heading);
    const double moved = d.norm();
    if (moved > 0.0 || dth != 0.0) {
      const double st = p.odometry_translation_noise * moved + p.odometry_floor;
      const double sr = p.odometry_rotation_noise * std::abs(dth) + p.odometry_floor;
      frame_.odometry.dx = d.x + rng_.normal(0.0, st);
      frame_.odometry.dy = d.y + rng_.normal(0.0, st);
      frame_.odometry.dtheta = dth + rng_.normal(0.0, sr);
    }
  }
  has_last_ = true;
  last_odometry_ = me.odometry_pose;
  last_time_ = now;

  // Head.
  const double amp = p.head_scan_amplitude;
  const double desired = head_target
                             ? std::clamp(*head_target, -amp, amp)
                             : amp * std::sin(kTwoPi * now / p.head_scan_period + scan_phase_);
  if (first) {
    head_yaw_ = desired;
  } else {
    const double step = p.head_max_speed * dt;
    head_yaw_ += std::clamp(desired - head_yaw_, -step, step);
  }
  head_cos_ = std::cos(head_yaw_);
  head_sin_ = std::sin(head_yaw_);
  // The obstacle sector of the camera, so the tracker can tell a miss from "not looked at".
  frame_.field_of_view = FieldOfView{p.camera_half_fov, p.min_range, p.obstacle_range, head_yaw_};

  if (me.placements != last_placements_) {
    last_placements_ = me.placements;
    if (p.placement_hint_confidence > 0.0 && !frame_.penalized) {
      frame_.external_pose =
          ExternalPose{world.to_team_frame(side_, me.pose), p.placement_hint_confidence};
    }
  }
  if (frame_.fallen || frame_.penalized) return frame_;

  // Field -> robot frame with one sin/cos per frame.
  const double hc = std::cos(me.pose.heading), hs = std::sin(me.pose.heading);
  const Vec2 origin = me.pose.position;
  auto to_local = [&](Vec2 q) {
    const Vec2 d = q - origin;
    return Vec2{hc * d.x + hs * d.y, -hs * d.x + hc * d.y};
  };

  // Ball.
  const Vec2 ball_rel = to_local(world.ball().position);
  if (in_view(ball_rel, p.ball_range) &&
      rng_.uniform() < detect_probability(ball_rel.norm(), p.ball_range, p.ball_detect_near,
                                          p.ball_detect_far)) {
    frame_.balls.push_back({noisy(ball_rel, p.ball_range_noise_base, p.ball_range_noise_per_metre,
                                  p.ball_bearing_noise)});
  }
  if (rng_.uniform() < p.ball_false_positive_rate) {
    frame_.balls.push_back({random_in_view(p.ball_range)});
  }

  // Robots of both teams.
  for (Side s : {Side::own, Side::opponent}) {
    for (const RobotBody& r : world.robots(s)) {
      if (!r.on_field() || (s == side_ && r.number == number_)) continue;
      const Vec2 rel = to_local(r.pose.position);
      if (!in_view(rel, p.obstacle_range)) continue;
      const double range = rel.norm();
      if (rng_.uniform() >= detect_probability(range, p.obstacle_range, p.obstacle_detect_near,
                                               p.obstacle_detect_far)) {
        continue;
      }
      ObstacleObservation o;
      o.relative = noisy(rel, p.obstacle_range_noise_base, p.obstacle_range_noise_per_metre,
                         p.obstacle_bearing_noise);
      if (range <= p.kind_range && rng_.uniform() < p.kind_correct_probability) {
        o.kind = s == side_ ? ObstacleKind::teammate : ObstacleKind::opponent;
      }
      if (r.upright() && range <= p.facing_range && rng_.uniform() < p.facing_probability) {
        o.facing =
            normalize_angle(r.pose.heading - me.pose.heading + rng_.normal(0.0, p.facing_noise));
      }
      frame_.obstacles.push_back(o);
    }
  }
  if (rng_.uniform() < p.obstacle_false_positive_rate) {
    frame_.obstacles.push_back({random_in_view(p.obstacle_range), ObstacleKind::unknown, {}});
  }

  // Landmarks.
  for (const Landmark& l : landmarks_) {
    const Vec2 rel = to_local(flipped ? -l.position : l.position);
    const double range = l.kind == LandmarkKind::goal_post ? p.goal_post_range : p.landmark_range;
    if (!in_view(rel, range) || rng_.uniform() >= p.landmark_detect) continue;
    const Vec2 m = noisy(rel, p.landmark_range_noise_base, p.landmark_range_noise_per_metre,
                         p.landmark_bearing_noise);
    frame_.landmarks.push_back(LandmarkObservation::from_relative(l.id, m));
  }
  return frame_;
}

}  // namespace tacit::soccer
