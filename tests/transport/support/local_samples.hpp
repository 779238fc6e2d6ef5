#pragma once
// Sample builders and field-by-field comparisons of the local types, shared by the local
// transport tests and tacit-transport-peer. Every field gets a distinct value derived from `k`,
// and every sequence/string is at its full bound, so a lost, swapped or truncated field shows.
#include <cstdint>
#include <string>

#include "tacit/transport/local_types.hpp"

namespace tacit::test {

inline std::string text_of(std::size_t length, std::uint32_t k) {
  std::string s;
  for (std::size_t i = 0; i < length; ++i)
    s.push_back(static_cast<char>('a' + static_cast<char>((i + k) % 26)));
  return s;
}

inline local::PerceptionInput full_perception(std::uint16_t robot, std::uint32_t k) {
  local::PerceptionInput p;
  const float f = static_cast<float>(k);
  p.robot = robot;
  p.stamp_ns = 1'000'000'000'000LL + k;
  p.match_time = 12.5 + k;
  p.odom_dx = 0.01F + f;
  p.odom_dy = -0.02F - f;
  p.odom_dtheta = 0.03F;
  for (std::size_t i = 0; i < local::kMaxBalls; ++i)
    p.balls.push_back({static_cast<float>(i) + 0.5F, -static_cast<float>(i) - f});
  for (std::size_t i = 0; i < local::kMaxObstacles; ++i)
    p.obstacles.push_back({static_cast<float>(i) * 0.25F, f - static_cast<float>(i),
                           static_cast<std::uint8_t>(i % 3), i % 2 == 0,
                           0.1F * static_cast<float>(i)});
  for (std::size_t i = 0; i < local::kMaxLandmarks; ++i)
    p.landmarks.push_back({static_cast<std::int16_t>(i), 1.0F + static_cast<float>(i),
                           -0.05F * static_cast<float>(i)});
  p.has_field_of_view = true;
  p.fov_centre = 0.4F;
  p.fov_half_angle = 0.5F;
  p.fov_min_range = 0.2F;
  p.fov_max_range = 6.0F;
  p.has_external_pose = true;
  p.pose_x = -3.25F;
  p.pose_y = 1.75F;
  p.pose_theta = 2.5F;
  p.pose_confidence = 0.875F;
  p.fallen = true;
  p.penalized = true;
  p.game_state = 2;
  p.team_packets_used = 640 + static_cast<std::int32_t>(k);
  return p;
}

inline local::RoleOutput full_role(std::uint16_t robot, std::uint32_t k) {
  local::RoleOutput r;
  r.robot = robot;
  r.stamp_ns = 2'000'000'000'000LL + k;
  r.match_time = 33.25 + k;
  r.role = 4;
  r.target_x = 1.5F + static_cast<float>(k);
  r.target_y = -2.5F;
  for (std::size_t i = 0; i < local::kMaxTeamMembers; ++i)
    r.team.push_back({static_cast<std::uint16_t>(i + 1), static_cast<std::int8_t>(i % 7)});
  r.team.back().role = -1;
  r.mode = text_of(local::kMaxNameLength, k);
  return r;
}

inline local::RobotStatus full_status(std::uint16_t robot, std::uint32_t k) {
  local::RobotStatus s;
  s.robot = robot;
  s.team = 7;
  s.stamp_ns = 3'000'000'000'000LL + k;
  s.match_time = 301.5 + k;
  s.role = 2;
  s.body = static_cast<std::uint8_t>(1 + k % 2);
  s.target_x = 0.75F;
  s.target_y = -0.5F - static_cast<float>(k);
  s.packets_sent = 42 + k;
  s.team_packets_used = 300;
  s.budget_remaining = 900;
  for (std::size_t i = 0; i < local::kMaxTeamMembers; ++i)
    s.teammates.push_back({static_cast<std::uint16_t>(i + 1), 0.125F * static_cast<float>(i)});
  s.teammates.front().age_s = -1.0F;
  s.assignment_digest = 0xDEADBEEFU ^ k;
  s.packets_rejected = 5;
  s.perception_rejected = 6;
  s.events_applied = 70000;
  for (std::size_t i = 0; i < local::kMaxCauses; ++i)
    s.rejects.push_back({text_of(local::kMaxCauseLength, static_cast<std::uint32_t>(i) + k),
                         static_cast<std::uint32_t>(i) * 3 + 1});
  s.backend = text_of(local::kMaxNameLength, k + 1);
  s.game_controller = static_cast<std::uint8_t>(1 + k % 3);
  s.gc_message_budget = -1 - static_cast<std::int32_t>(k);
  return s;
}

// Exact equality, field by field (floats are copied bit for bit through CDR).
inline bool same(const local::PerceptionInput& a, const local::PerceptionInput& b) {
  if (a.balls.size() != b.balls.size() || a.obstacles.size() != b.obstacles.size() ||
      a.landmarks.size() != b.landmarks.size())
    return false;
  for (std::size_t i = 0; i < a.balls.size(); ++i)
    if (a.balls[i].x != b.balls[i].x || a.balls[i].y != b.balls[i].y) return false;
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const auto &x = a.obstacles[i], &y = b.obstacles[i];
    if (x.x != y.x || x.y != y.y || x.kind != y.kind || x.has_facing != y.has_facing ||
        x.facing != y.facing)
      return false;
  }
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    const auto &x = a.landmarks[i], &y = b.landmarks[i];
    if (x.id != y.id || x.range != y.range || x.bearing != y.bearing) return false;
  }
  return a.robot == b.robot && a.stamp_ns == b.stamp_ns && a.match_time == b.match_time &&
         a.odom_dx == b.odom_dx && a.odom_dy == b.odom_dy && a.odom_dtheta == b.odom_dtheta &&
         a.has_field_of_view == b.has_field_of_view && a.fov_centre == b.fov_centre &&
         a.fov_half_angle == b.fov_half_angle && a.fov_min_range == b.fov_min_range &&
         a.fov_max_range == b.fov_max_range && a.has_external_pose == b.has_external_pose &&
         a.pose_x == b.pose_x && a.pose_y == b.pose_y && a.pose_theta == b.pose_theta &&
         a.pose_confidence == b.pose_confidence && a.fallen == b.fallen &&
         a.penalized == b.penalized && a.game_state == b.game_state &&
         a.team_packets_used == b.team_packets_used;
}

inline bool same(const local::RoleOutput& a, const local::RoleOutput& b) {
  if (a.team.size() != b.team.size()) return false;
  for (std::size_t i = 0; i < a.team.size(); ++i)
    if (a.team[i].robot != b.team[i].robot || a.team[i].role != b.team[i].role) return false;
  return a.robot == b.robot && a.stamp_ns == b.stamp_ns && a.match_time == b.match_time &&
         a.role == b.role && a.target_x == b.target_x && a.target_y == b.target_y &&
         a.mode == b.mode;
}

inline bool same(const local::RobotStatus& a, const local::RobotStatus& b) {
  if (a.teammates.size() != b.teammates.size() || a.rejects.size() != b.rejects.size())
    return false;
  for (std::size_t i = 0; i < a.teammates.size(); ++i)
    if (a.teammates[i].robot != b.teammates[i].robot ||
        a.teammates[i].age_s != b.teammates[i].age_s)
      return false;
  for (std::size_t i = 0; i < a.rejects.size(); ++i)
    if (a.rejects[i].cause != b.rejects[i].cause || a.rejects[i].count != b.rejects[i].count)
      return false;
  return a.robot == b.robot && a.team == b.team && a.stamp_ns == b.stamp_ns &&
         a.match_time == b.match_time && a.role == b.role && a.body == b.body &&
         a.target_x == b.target_x && a.target_y == b.target_y && a.packets_sent == b.packets_sent &&
         a.team_packets_used == b.team_packets_used && a.budget_remaining == b.budget_remaining &&
         a.assignment_digest == b.assignment_digest && a.packets_rejected == b.packets_rejected &&
         a.perception_rejected == b.perception_rejected && a.events_applied == b.events_applied &&
         a.backend == b.backend && a.game_controller == b.game_controller &&
         a.gc_message_budget == b.gc_message_budget;
}

}  // namespace tacit::test
