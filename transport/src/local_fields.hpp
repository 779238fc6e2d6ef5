#pragma once
// The fields of the local-topic types (tacit/transport/local_types.hpp, idl/tacit_local.idl), one
// table per type, for the backends' conversions between the plain structs and each vendor's
// generated types. Each table is an X-macro: X(field) for every field that is copied as it is
// (numbers and booleans, the same name in the plain struct and the IDL). Sequences and strings
// are converted by hand in each backend, because the vendors represent them differently (Fast
// DDS: std::vector and fixed_string; Cyclone: dds_sequence_t and char arrays). A field added to
// a type goes into local_types.hpp, the IDL and the table here; the round trip of every field is
// tested for both vendors (tests/transport/test_local_dds.cpp).

// Elements of the sequences.
#define TACIT_LOCAL_BALL_FIELDS(X) X(x) X(y)
#define TACIT_LOCAL_OBSTACLE_FIELDS(X) X(x) X(y) X(kind) X(has_facing) X(facing)
#define TACIT_LOCAL_LANDMARK_FIELDS(X) X(id) X(range) X(bearing)
#define TACIT_LOCAL_TEAM_MEMBER_FIELDS(X) X(robot) X(role)
#define TACIT_LOCAL_TEAMMATE_HEARD_FIELDS(X) X(robot) X(age_s)

// PerceptionInput without balls, obstacles, landmarks.
#define TACIT_LOCAL_PERCEPTION_FIELDS(X)                                                     \
  X(robot)                                                                                   \
  X(stamp_ns) X(match_time) X(odom_dx) X(odom_dy) X(odom_dtheta) X(has_field_of_view)        \
      X(fov_centre) X(fov_half_angle) X(fov_min_range) X(fov_max_range) X(has_external_pose) \
          X(pose_x) X(pose_y) X(pose_theta) X(pose_confidence) X(fallen) X(penalized)        \
              X(game_state) X(team_packets_used)

// RoleOutput without team and mode.
#define TACIT_LOCAL_ROLE_FIELDS(X) \
  X(robot) X(stamp_ns) X(match_time) X(role) X(target_x) X(target_y)

// RobotStatus without teammates, rejects and backend.
// clang-format off
#define TACIT_LOCAL_STATUS_FIELDS(X)                                                        \
  X(robot) X(team) X(stamp_ns) X(match_time) X(role) X(body) X(target_x) X(target_y)        \
  X(packets_sent) X(team_packets_used) X(budget_remaining) X(assignment_digest)             \
  X(packets_rejected) X(perception_rejected) X(events_applied) X(game_controller)           \
  X(gc_message_budget)
// clang-format on
