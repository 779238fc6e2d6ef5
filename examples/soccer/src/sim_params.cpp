#include "tacit/soccer/sim_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tacit/core/field_landmarks.hpp"

namespace tacit::soccer {
namespace {

void fail(const std::string& field, const char* what) {
  throw std::invalid_argument("SimParams." + field + ": " + what);
}
void non_negative(double v, const std::string& field) {
  if (!std::isfinite(v) || v < 0.0) fail(field, "must be finite and >= 0");
}
void positive(double v, const std::string& field) {
  if (!std::isfinite(v) || v <= 0.0) fail(field, "must be finite and > 0");
}
void unit(double v, const std::string& field) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0) fail(field, "must be in [0, 1]");
}
void ordered(double lo, double hi, const std::string& field) {
  if (lo > hi) fail(field, "min must not exceed max");
}

void validate_perception(const PerceptionParams& p) {
  positive(p.camera_half_fov, "perception.camera_half_fov");
  if (p.camera_half_fov > 3.15) fail("perception.camera_half_fov", "must be <= pi");
  non_negative(p.head_scan_amplitude, "perception.head_scan_amplitude");
  positive(p.head_scan_period, "perception.head_scan_period");
  positive(p.head_max_speed, "perception.head_max_speed");
  non_negative(p.head_track_ball_distance, "perception.head_track_ball_distance");
  non_negative(p.min_range, "perception.min_range");
  positive(p.ball_range, "perception.ball_range");
  positive(p.obstacle_range, "perception.obstacle_range");
  positive(p.landmark_range, "perception.landmark_range");
  positive(p.goal_post_range, "perception.goal_post_range");
  if (p.min_range >= p.ball_range || p.min_range >= p.obstacle_range ||
      p.min_range >= p.landmark_range) {
    fail("perception.min_range", "must be below every detection range");
  }
  unit(p.ball_detect_near, "perception.ball_detect_near");
  unit(p.ball_detect_far, "perception.ball_detect_far");
  unit(p.obstacle_detect_near, "perception.obstacle_detect_near");
  unit(p.obstacle_detect_far, "perception.obstacle_detect_far");
  unit(p.landmark_detect, "perception.landmark_detect");
  non_negative(p.ball_range_noise_base, "perception.ball_range_noise_base");
  non_negative(p.ball_range_noise_per_metre, "perception.ball_range_noise_per_metre");
  non_negative(p.ball_bearing_noise, "perception.ball_bearing_noise");
  non_negative(p.obstacle_range_noise_base, "perception.obstacle_range_noise_base");
  non_negative(p.obstacle_range_noise_per_metre, "perception.obstacle_range_noise_per_metre");
  non_negative(p.obstacle_bearing_noise, "perception.obstacle_bearing_noise");
  non_negative(p.landmark_range_noise_base, "perception.landmark_range_noise_base");
  non_negative(p.landmark_range_noise_per_metre, "perception.landmark_range_noise_per_metre");
  non_negative(p.landmark_bearing_noise, "perception.landmark_bearing_noise");
  unit(p.ball_false_positive_rate, "perception.ball_false_positive_rate");
  unit(p.obstacle_false_positive_rate, "perception.obstacle_false_positive_rate");
  non_negative(p.kind_range, "perception.kind_range");
  unit(p.kind_correct_probability, "perception.kind_correct_probability");
  non_negative(p.facing_range, "perception.facing_range");
  unit(p.facing_probability, "perception.facing_probability");
  non_negative(p.facing_noise, "perception.facing_noise");
  non_negative(p.odometry_translation_noise, "perception.odometry_translation_noise");
  non_negative(p.odometry_rotation_noise, "perception.odometry_rotation_noise");
  non_negative(p.odometry_floor, "perception.odometry_floor");
  unit(p.placement_hint_confidence, "perception.placement_hint_confidence");
}

void validate_skills(const SkillParams& s) {
  non_negative(s.shot_range, "skills.shot_range");
  positive(s.shot_speed, "skills.shot_speed");
  non_negative(s.line_clearance, "skills.line_clearance");
  non_negative(s.aim_inset, "skills.aim_inset");
  non_negative(s.pass_min, "skills.pass_min");
  non_negative(s.pass_max, "skills.pass_max");
  ordered(s.pass_min, s.pass_max, "skills.pass_min");
  non_negative(s.pass_arrival_speed, "skills.pass_arrival_speed");
  non_negative(s.pass_gain, "skills.pass_gain");
  non_negative(s.dribble_pressure, "skills.dribble_pressure");
  non_negative(s.dribble_angle, "skills.dribble_angle");
  positive(s.dribble_speed, "skills.dribble_speed");
  non_negative(s.goalie_depth, "skills.goalie_depth");
  non_negative(s.goalie_intercept_horizon, "skills.goalie_intercept_horizon");
}

}  // namespace

int SimParams::cognition_every() const {
  const double ratio = tick_hz / cognition_hz;
  if (!(ratio >= 1.0) || !std::isfinite(ratio)) return 1;
  return static_cast<int>(std::lround(ratio));
}

void SimParams::validate() const {
  try {
    validate_field(field);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("SimParams.field: ") + e.what());
  }
  if (own_players < 1 || own_players > kMaxPlayers) fail("own_players", "must be in 1..7");
  if (opponent_players < 0 || opponent_players > kMaxPlayers) {
    fail("opponent_players", "must be in 0..7");
  }
  positive(tick_hz, "tick_hz");
  if (tick_hz > 1000.0) fail("tick_hz", "must be <= 1000");
  if (substeps < 1 || substeps > 100) fail("substeps", "must be in 1..100");
  positive(cognition_hz, "cognition_hz");
  if (cognition_hz > tick_hz) fail("cognition_hz", "must be <= tick_hz");

  positive(ball.radius, "ball.radius");
  non_negative(ball.deceleration, "ball.deceleration");
  unit(ball.robot_restitution, "ball.robot_restitution");
  positive(ball.max_speed, "ball.max_speed");

  positive(walk.forward_max, "walk.forward_max");
  positive(walk.backward_max, "walk.backward_max");
  positive(walk.sideways_max, "walk.sideways_max");
  positive(walk.turn_max, "walk.turn_max");
  positive(walk.robot_radius, "walk.robot_radius");

  non_negative(kick.reach, "kick.reach");
  positive(kick.cone_half_angle, "kick.cone_half_angle");
  positive(kick.duration_min, "kick.duration_min");
  positive(kick.duration_max, "kick.duration_max");
  ordered(kick.duration_min, kick.duration_max, "kick.duration_min");
  positive(kick.speed_mean, "kick.speed_mean");
  non_negative(kick.speed_stddev, "kick.speed_stddev");
  non_negative(kick.direction_stddev, "kick.direction_stddev");
  non_negative(kick.max_direction_offset, "kick.max_direction_offset");

  non_negative(fall.rate_per_min, "fall.rate_per_min");
  non_negative(fall.contact_rate_per_s, "fall.contact_rate_per_s");
  positive(fall.down_min, "fall.down_min");
  positive(fall.down_max, "fall.down_max");
  ordered(fall.down_min, fall.down_max, "fall.down_min");
  non_negative(fall.getup_position_stddev, "fall.getup_position_stddev");
  non_negative(fall.getup_heading_stddev, "fall.getup_heading_stddev");

  positive(penalty.duration, "penalty.duration");
  non_negative(penalty.pushing_rate_per_s, "penalty.pushing_rate_per_s");
  non_negative(penalty.pushing_min_speed, "penalty.pushing_min_speed");
  non_negative(penalty.leave_field_margin, "penalty.leave_field_margin");
  if (penalty.leave_field_margin >= field.border) {
    fail("penalty.leave_field_margin", "must be smaller than field.border");
  }

  positive(game.half_minutes, "game.half_minutes");
  if (game.halves < 1 || game.halves > 10) fail("game.halves", "must be in 1..10");
  non_negative(game.ready_max_s, "game.ready_max_s");
  non_negative(game.placement_tolerance, "game.placement_tolerance");
  non_negative(game.set_s, "game.set_s");

  validate_perception(perception);

  const OpponentParams& o = opponents;
  if (o.chasers < 1 || o.chasers > 2) fail("opponents.chasers", "must be 1 or 2");
  non_negative(o.chaser_hysteresis, "opponents.chaser_hysteresis");
  non_negative(o.second_chaser_gap, "opponents.second_chaser_gap");
  non_negative(o.marking_gap, "opponents.marking_gap");
  non_negative(o.defender_depth1, "opponents.defender_depth1");
  non_negative(o.defender_depth2, "opponents.defender_depth2");
  non_negative(o.keeper_depth, "opponents.keeper_depth");
  non_negative(o.shoot_range, "opponents.shoot_range");

  const BehaviourParams& b = behaviour;
  positive(b.slow_radius, "behaviour.slow_radius");
  non_negative(b.omni_radius, "behaviour.omni_radius");
  positive(b.turn_gain, "behaviour.turn_gain");
  positive(b.turn_in_place_angle, "behaviour.turn_in_place_angle");
  non_negative(b.arrive_tolerance, "behaviour.arrive_tolerance");
  non_negative(b.heading_tolerance, "behaviour.heading_tolerance");
  non_negative(b.ball_clearance, "behaviour.ball_clearance");
  non_negative(b.kick_spot_gap, "behaviour.kick_spot_gap");
  positive(b.kick_distance_tolerance, "behaviour.kick_distance_tolerance");
  positive(b.kick_angle_tolerance, "behaviour.kick_angle_tolerance");
  non_negative(b.approach_detour, "behaviour.approach_detour");
  validate_skills(skills);
  if (skills.aim_inset > field.goal_width / 2.0) {
    fail("skills.aim_inset", "must be at most half the goal width");
  }
  if (b.kick_spot_gap + b.kick_distance_tolerance > kick.reach) {
    fail("behaviour.kick_spot_gap",
         "kick_spot_gap + kick_distance_tolerance must be <= kick.reach");
  }
}

}  // namespace tacit::soccer
