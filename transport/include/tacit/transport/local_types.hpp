#pragma once
// Plain mirrors of the local (intra-robot, unshaped) DDS types of idl/tacit_local.idl, module
// tacit::local. No vendor type and no core header here: the daemon (services/) converts between
// these and core's PerceptionFrame / AgentOutput. Units: metres, radians, seconds; positions of
// observations are relative to the robot (x forward, y left), poses and targets are field
// coordinates (x toward the opponent goal, origin at the centre). Bounds are those of the IDL
// sequences; a message exceeding one is refused by publish() with
// TransportStatus::payload_too_large.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tacit::local {

inline constexpr std::size_t kMaxBalls = 4;
inline constexpr std::size_t kMaxObstacles = 16;
inline constexpr std::size_t kMaxLandmarks = 32;
inline constexpr std::size_t kMaxTeamMembers = 20;
inline constexpr std::size_t kMaxNameLength = 16;  ///< mode and backend names, characters
inline constexpr std::size_t kMaxCauses = 32;
inline constexpr std::size_t kMaxCauseLength = 32;

struct BallSeen {
  float x = 0.0F;  ///< m, robot frame
  float y = 0.0F;
};

struct ObstacleSeen {
  float x = 0.0F;  ///< m, robot frame
  float y = 0.0F;
  std::uint8_t kind = 0;  ///< tacit::ObstacleKind value (0 unknown, 1 opponent, 2 teammate)
  bool has_facing = false;
  float facing = 0.0F;  ///< rad, robot frame
};

struct LandmarkSeen {
  std::int16_t id = -1;  ///< index into tacit::field_landmarks()
  float range = 0.0F;    ///< m
  float bearing = 0.0F;  ///< rad, robot frame
};

/// Topic tacit_local_perception: one frame of a robot's own perception (the I of Ψ).
struct PerceptionInput {
  std::uint16_t robot = 0;              ///< the robot it belongs to; each daemon takes only its own
  std::int64_t stamp_ns = 0;            ///< sender's clock, informational
  double match_time = 0.0;              ///< s, non-decreasing per robot
  float odom_dx = 0.0F;                 ///< m forward since the previous frame
  float odom_dy = 0.0F;                 ///< m left
  float odom_dtheta = 0.0F;             ///< rad counter-clockwise
  std::vector<BallSeen> balls;          ///< <= kMaxBalls
  std::vector<ObstacleSeen> obstacles;  ///< <= kMaxObstacles
  std::vector<LandmarkSeen> landmarks;  ///< <= kMaxLandmarks
  bool has_field_of_view = false;
  float fov_centre = 0.0F;      ///< rad, head yaw
  float fov_half_angle = 0.0F;  ///< rad
  float fov_min_range = 0.0F;   ///< m
  float fov_max_range = 0.0F;   ///< m
  bool has_external_pose = false;
  float pose_x = 0.0F;  ///< m, field
  float pose_y = 0.0F;
  float pose_theta = 0.0F;
  float pose_confidence = 0.0F;  ///< [0, 1]
  bool fallen = false;
  bool penalized = false;
  std::uint8_t game_state = 3;          ///< tacit::GameState value (3 playing)
  std::int32_t team_packets_used = -1;  ///< as the GameController reports it; -1 unknown
};

struct TeamMemberRole {
  std::uint16_t robot = 0;
  std::int8_t role = -1;  ///< tacit::Role value, -1 none
};

/// Topic tacit_local_role: the role this robot assigned itself, after every tick.
struct RoleOutput {
  std::uint16_t robot = 0;
  std::int64_t stamp_ns = 0;
  double match_time = 0.0;
  std::int8_t role = -1;  ///< -1 none
  float target_x = 0.0F;  ///< m, field
  float target_y = 0.0F;
  std::vector<TeamMemberRole> team;  ///< the whole assignment as this robot computed it, <= 20
  std::string mode;                  ///< coordination mode name, <= kMaxNameLength
};

/// A counter by cause, e.g. {"packet.truncated", 3} or {"perception.non_finite", 1}.
struct CauseCount {
  std::string cause;  ///< <= kMaxCauseLength characters
  std::uint32_t count = 0;
};

struct TeammateHeard {
  std::uint16_t robot = 0;
  float age_s = -1.0F;  ///< s since its last event was heard, -1 never
};

/// Topic tacit_local_status: about once a second.
struct RobotStatus {
  std::uint16_t robot = 0;
  std::uint16_t team = 0;
  std::int64_t stamp_ns = 0;
  double match_time = 0.0;
  std::int8_t role = -1;
  std::uint8_t body = 0;  ///< 0 active, 1 fallen, 2 penalized: why a robot may hold no role
  float target_x = 0.0F;
  float target_y = 0.0F;
  std::uint32_t packets_sent = 0;         ///< by this robot
  std::uint32_t team_packets_used = 0;    ///< as far as this robot knows
  std::uint32_t budget_remaining = 0;     ///< team packets left as far as this robot knows
  std::vector<TeammateHeard> teammates;   ///< <= kMaxTeamMembers
  std::uint32_t assignment_digest = 0;    ///< assignment_digest() of RoleOutput::team
  std::uint32_t packets_rejected = 0;     ///< team packets rejected (all causes)
  std::uint32_t perception_rejected = 0;  ///< perception items rejected (all causes)
  std::uint32_t events_applied = 0;       ///< teammates' events applied to their models
  std::vector<CauseCount> rejects;        ///< by cause, <= kMaxCauses, only non-zero ones
  std::string backend;                    ///< transport backend name, <= kMaxNameLength
  /// The GameController link: 0 off (not configured), 1 waiting (no control data yet), 2 live
  /// (its game state, penalties and budget are used), 3 lost (none within the timeout).
  std::uint8_t game_controller = 0;
  std::int32_t gc_message_budget = -1;  ///< our team's messageBudget while live, -1 otherwise
};

/// RobotStatus::body by name: "active", "fallen", "penalized", or "unknown" for other values.
inline std::string_view body_name(std::uint8_t body) {
  switch (body) {
    case 0:
      return "active";
    case 1:
      return "fallen";
    case 2:
      return "penalized";
    default:
      return "unknown";
  }
}

/// RobotStatus::game_controller by name: "off", "waiting", "live", "lost", or "unknown".
inline std::string_view game_controller_name(std::uint8_t link) {
  switch (link) {
    case 0:
      return "off";
    case 1:
      return "waiting";
    case 2:
      return "live";
    case 3:
      return "lost";
    default:
      return "unknown";
  }
}

/// FNV-1a over (robot, role) pairs in the order given: tools compare digests to see agreement.
inline std::uint32_t assignment_digest(const std::vector<TeamMemberRole>& team) {
  std::uint32_t h = 2166136261U;
  auto mix = [&h](std::uint8_t b) {
    h ^= b;
    h *= 16777619U;
  };
  for (const auto& m : team) {
    mix(static_cast<std::uint8_t>(m.robot & 0xFF));
    mix(static_cast<std::uint8_t>(m.robot >> 8));
    mix(static_cast<std::uint8_t>(m.role));
  }
  return h;
}

}  // namespace tacit::local
