#pragma once
// Every physical parameter of the soccer simulator in one plain struct (SimParams), grouped by
// concern. docs/simulator.md lists each value, its unit and where it comes from. The values are
// the same for every coordination mode: nothing here is tuned per mode.
//
// Frames: field frame as in tacit/core/field.hpp (centre at the origin, our goal at -x, the
// opponents' goal at +x). Robot frame: x forward, y left, angles counter-clockwise.
#include <cstdint>

#include "tacit/core/ball_physics.hpp"
#include "tacit/core/field.hpp"

namespace tacit::soccer {

struct BallParams {
  double radius = 0.05;  ///< m (SPL ball: 10 cm diameter)
  /// Rolling-friction deceleration (m/s^2): the same constant as core/world's ball model
  /// (tacit::roll_ball, kDefaultBallDeceleration), so Psi's predictions match the truth.
  double deceleration = kDefaultBallDeceleration;
  double robot_restitution = 0.3;  ///< normal restitution of a ball bouncing off a robot
  double max_speed = 8.0;          ///< m/s, hard cap after any impulse
};

/// NAO-like walk limits (commands beyond them are clipped by the world).
struct WalkParams {
  double forward_max = 0.25;   ///< m/s
  double backward_max = 0.15;  ///< m/s
  double sideways_max = 0.15;  ///< m/s
  double turn_max = 1.0;       ///< rad/s
  double robot_radius = 0.15;  ///< m, body footprint used for collisions and ball contact
};

struct KickParams {
  /// Largest gap (m) between robot body and ball surface at which a kick connects.
  double reach = 0.12;
  double cone_half_angle = 0.6;  ///< rad: ball must be within this bearing of the heading
  double duration_min = 1.0;     ///< s: standing time of one kick, drawn uniformly in [min, max]
  double duration_max = 2.0;
  double speed_mean = 2.0;            ///< m/s ball speed after a kick
  double speed_stddev = 0.3;          ///< m/s
  double direction_stddev = 0.14;     ///< rad (about 8 degrees)
  double max_direction_offset = 0.8;  ///< rad: kick directions are clamped to heading +- this
};

struct FallParams {
  double rate_per_min = 0.25;       ///< spontaneous falls per minute of walking
  double contact_rate_per_s = 0.1;  ///< extra fall hazard per second of robot-robot contact
  double down_min = 5.0;            ///< s on the ground, drawn uniformly in [min, max]
  double down_max = 10.0;
  double getup_position_stddev = 0.05;  ///< m: pose displacement by falling and getting up
  double getup_heading_stddev = 0.15;   ///< rad
};

struct PenaltyParams {
  bool enabled = true;
  double duration = 45.0;  ///< s out of play (SPL standard removal penalty)
  /// Pushing: hazard per second while a robot walks (faster than pushing_min_speed) into an
  /// opponent it touches.
  double pushing_rate_per_s = 0.05;
  double pushing_min_speed = 0.05;  ///< m/s of the approach speed along the contact normal
  double leave_field_margin = 0.3;  ///< m beyond a field line: "leaving the field"
};

struct GameParams {
  double half_minutes = 10.0;  ///< minutes of *playing* time per half
  int halves = 2;
  double ready_max_s = 30.0;         ///< s: ready ends when everyone is placed or after this long
  double placement_tolerance = 0.3;  ///< m: a robot this close to its kick-off spot is placed
  double set_s = 5.0;                ///< s in set before the whistle
  bool own_kickoff_first = true;     ///< who kicks off the first half (alternates)
  /// Teams change ends at half time (SPL rule; tacit-sim duel). false keeps every team on its
  /// end for the whole match (the paper's setting against the scripted opponents).
  bool swap_sides = false;
};

/// Camera and sensor model of an own robot (perception.hpp).
struct PerceptionParams {
  double camera_half_fov = 0.524;         ///< rad (~30 deg: NAO V6 camera ~56 deg horizontal)
  double head_scan_amplitude = 1.571;     ///< rad (+-90 deg head yaw sweep)
  double head_scan_period = 4.0;          ///< s for one full left-right-left sweep
  double head_max_speed = 4.0;            ///< rad/s of head yaw
  double head_track_ball_distance = 1.5;  ///< m: closer believed balls are looked at
  double min_range = 0.1;                 ///< m: nothing is seen closer than this (camera geometry)
  double ball_range = 4.5;                ///< m
  double obstacle_range = 3.0;            ///< m
  double landmark_range = 4.0;            ///< m (line features)
  double goal_post_range = 6.0;           ///< m (goal posts are large)
  double ball_detect_near = 0.95;         ///< detection probability at min_range (linear to far)
  double ball_detect_far = 0.6;           ///< ... at ball_range
  double obstacle_detect_near = 0.9;
  double obstacle_detect_far = 0.5;
  double landmark_detect = 0.5;              ///< per visible landmark and frame
  double ball_range_noise_base = 0.03;       ///< m
  double ball_range_noise_per_metre = 0.05;  ///< m per m of distance
  double ball_bearing_noise = 0.035;         ///< rad
  double obstacle_range_noise_base = 0.05;
  double obstacle_range_noise_per_metre = 0.08;
  double obstacle_bearing_noise = 0.05;
  double landmark_range_noise_base = 0.05;
  double landmark_range_noise_per_metre = 0.05;
  double landmark_bearing_noise = 0.03;
  double ball_false_positive_rate = 0.003;     ///< per frame: a ball where there is none
  double obstacle_false_positive_rate = 0.01;  ///< per frame: an obstacle where there is none
  double kind_range = 2.5;                  ///< m: jersey colour readable up to here, else unknown
  double kind_correct_probability = 0.85;   ///< jersey colour classified right (else unknown)
  double facing_range = 2.0;                ///< m: facing of a robot perceived up to here
  double facing_probability = 0.5;          ///< per detection within facing_range
  double facing_noise = 0.35;               ///< rad
  double odometry_translation_noise = 0.1;  ///< relative sigma of measured translation
  double odometry_rotation_noise = 0.1;     ///< relative sigma of measured rotation
  double odometry_floor = 0.001;            ///< m (and rad) per frame noise floor while moving
  /// After a referee placement (penalty re-entry, placement at the end of ready) the next frame
  /// carries the placement pose as an external pose with this confidence (the robot knows where
  /// the rules put it); 0 disables the hint.
  double placement_hint_confidence = 0.8;
};

/// The scripted opponent team (opponents.hpp).
struct OpponentParams {
  int chasers = 2;                 ///< 1 or 2 players go for the ball
  double chaser_hysteresis = 0.3;  ///< m a newcomer must be nearer to take over the chase
  double second_chaser_gap = 0.8;  ///< m: the second chaser blocks this far goal-side of the ball
  double marking_gap = 0.7;        ///< m from the marked robot towards the ball
  double defender_depth1 = 1.5;    ///< m from their goal on the ball-goal line
  double defender_depth2 = 2.6;
  double keeper_depth = 0.3;  ///< m in front of their goal line
  double shoot_range = 4.5;   ///< m: closer to our goal they shoot at it, else clear
};

/// Walk control and ball handling of every robot, own and opponent (walk_controller.hpp,
/// behaviour.hpp). Shared by both teams so neither walks or kicks better by construction.
struct BehaviourParams {
  double slow_radius = 0.5;          ///< m: the walk speed ramps down linearly inside it
  double omni_radius = 0.6;          ///< m: inside it walk omnidirectionally to the final heading
  double turn_gain = 2.0;            ///< rad/s per rad of heading error
  double turn_in_place_angle = 1.0;  ///< rad: beyond this bearing turn before walking
  double arrive_tolerance = 0.05;    ///< m: closer counts as arrived (stand)
  double heading_tolerance = 0.1;    ///< rad
  double ball_clearance = 0.5;       ///< m: non-strikers keep this far from the (believed) ball
  double kick_spot_gap = 0.03;       ///< m between body and ball at the kick spot
  double kick_distance_tolerance = 0.07;  ///< m from the kick spot to start a kick
  double kick_angle_tolerance = 0.2;      ///< rad of heading error to start a kick
  double approach_detour = 0.4;           ///< m: side step around the ball when on its wrong side
};

/// Ball skills of our robots (behaviour.hpp; docs/simulator.md "Skills"), the same for every
/// mode and both teams of a duel. The scripted opponents keep their script.
struct SkillParams {
  double shot_range = 4.5;  ///< m from the goal centre: shoot when a line to the goal is open
  double shot_speed = 2.6;  ///< m/s of a shot (a strong walk kick / long kick)
  /// m: a line (ball -> aim) is open when no believed obstacle centre is closer to it than this
  double line_clearance = 0.25;
  double aim_inset = 0.25;  ///< m inside a post for the corner aims (the centre is aimed too)
  double pass_min = 1.0;    ///< m: shortest pass (a walk kick of 1.0-4.0 m)
  double pass_max = 4.0;    ///< m: longest pass
  double pass_arrival_speed = 0.5;  ///< m/s the ball keeps at the receiver
  double pass_gain = 0.5;           ///< m: a pass must bring the ball this much nearer the goal
  double dribble_pressure = 1.0;  ///< m: an obstacle this near the ball, in front, is dribbled past
  double dribble_angle = 0.7;     ///< rad off the goal direction to pass it
  double dribble_speed = 0.2;     ///< m/s forward while pushing the ball
  double goalie_depth = 0.5;  ///< m from the goal centre towards the ball where the goalie stands
  /// s: a ball predicted to cross the goalie's line sooner than this is intercepted
  double goalie_intercept_horizon = 3.0;
};

struct SimParams {
  FieldDimensions field;
  int own_players = 7;       ///< 1..7
  int opponent_players = 7;  ///< 0..7
  double tick_hz = 30.0;     ///< perception / Psi / behaviour rate (dt = 1 / tick_hz)
  int substeps = 2;          ///< physics sub-steps per tick
  /// Cognition rate (Hz): how often every agent runs its full tick (delta, f, V, UEM/W/Phi, the
  /// event decision); in between it only integrates its perception frame (Psi) and keeps its
  /// role and target. Every cognition_every() ticks, in the same tick for all robots, for every
  /// mode alike. Must be in (0, tick_hz]; 10 Hz = every 3rd frame at 30 Hz.
  double cognition_hz = 10.0;
  BallParams ball;
  WalkParams walk;
  KickParams kick;
  FallParams fall;
  PenaltyParams penalty;
  GameParams game;
  PerceptionParams perception;
  OpponentParams opponents;
  BehaviourParams behaviour;
  SkillParams skills;

  double dt() const { return 1.0 / tick_hz; }
  /// Ticks per cognition step: round(tick_hz / cognition_hz), at least 1.
  int cognition_every() const;
  double match_playing_seconds() const { return game.half_minutes * 60.0 * game.halves; }
  /// Throws std::invalid_argument naming the first bad field ("SimParams.kick.reach: ...").
  void validate() const;
};

/// Maximum team size of the simulator (RoboCup SPL: 7 players).
inline constexpr int kMaxPlayers = 7;

}  // namespace tacit::soccer
