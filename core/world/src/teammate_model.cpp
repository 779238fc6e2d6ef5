#include "tacit/core/teammate_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "angles.hpp"
#include "param_check.hpp"
#include "tacit/core/ball_filter.hpp"

namespace tacit {

void TeammateModelParams::validate() const {
  using namespace detail;
  const char* o = "TeammateModelParams";
  require_non_negative(max_walk_speed, o, "max_walk_speed");
  require_non_negative(max_turn_rate, o, "max_turn_rate");
  require_non_negative(ball_deceleration, o, "ball_deceleration");
  require_non_negative(ball_position_process_noise, o, "ball_position_process_noise");
  require_positive(ball_confidence_stddev, o, "ball_confidence_stddev");
  require_positive(max_ball_variance, o, "max_ball_variance");
  require_unit(min_ball_confidence, o, "min_ball_confidence");
  require_positive(ball_confidence_half_life, o, "ball_confidence_half_life");
  require_positive(obstacle_confidence_half_life, o, "obstacle_confidence_half_life");
  require_unit(obstacle_drop_below, o, "obstacle_drop_below");
  require_positive(confidence_half_life, o, "confidence_half_life");
  require_positive(inactive_timeout, o, "inactive_timeout");
  require_non_negative(max_stamp_lead, o, "max_stamp_lead");
}

TeammateModel make_teammate_model(RobotId robot) {
  TeammateModel m;
  m.robot = robot;
  m.time = kNever;
  m.last_event = kNever;
  m.confidence = 0.0;
  m.state.robot = robot;
  m.state.active = false;
  return m;
}

namespace {

bool unit(double c) {
  return std::isfinite(c) && c >= 0.0 && c <= 1.0;
}

// Prediction of an initialised model over [m.time, now] (closed form).
void predict(TeammateModel& m, double now, const TeammatePrediction& hint,
             const TeammateModelParams& p) {
  const double dt = (m.time == kNever || now <= m.time) ? 0.0 : now - m.time;
  if (hint.has_walk_target) m.state.walk_target = hint.walk_target;
  if (hint.role != kNoRole) m.state.role = hint.role;
  if (m.time == kNever || now > m.time) m.time = now;

  if (m.last_event == kNever) {  // nothing known yet
    m.confidence = 0.0;
    m.state.active = false;
    return;
  }

  AgentState& s = m.state;
  if (s.fallen || s.penalized) {
    s.velocity = Vec2{};
  } else {
    const Vec2 to = s.walk_target - s.pose.position;
    const double dist = to.norm();
    if (dist > 0.0 && p.max_walk_speed > 0.0) {
      const Vec2 dir = to / dist;
      const double walk_time = dist / p.max_walk_speed;
      const double moving = std::min(dt, walk_time);
      if (dt >= walk_time) {
        s.pose.position = s.walk_target;  // arrived: exactly on the target
        s.velocity = Vec2{};
      } else {
        s.pose.position += dir * (p.max_walk_speed * dt);
        s.velocity = dir * p.max_walk_speed;
      }
      // Turn toward the walking direction, only while walking (keeps step-size independence).
      const double err = detail::wrap_angle(dir.angle() - s.pose.heading);
      const double max_turn = p.max_turn_rate * moving;
      s.pose.heading = detail::wrap_angle(s.pose.heading + std::clamp(err, -max_turn, max_turn));
    } else {
      s.velocity = Vec2{};
    }
  }

  BallBelief& b = m.ball;
  if (b.valid && dt > 0.0) {
    const BallMotion bm = roll_ball(b.position, b.velocity, dt, p.ball_deceleration);
    b.position = bm.position;
    b.velocity = bm.velocity;
    b.position_variance += p.ball_position_process_noise * dt;
    b.confidence *= std::exp2(-dt / p.ball_confidence_half_life);
  }
  if (b.valid &&
      (b.position_variance > p.max_ball_variance || b.confidence < p.min_ball_confidence)) {
    b.valid = false;
  }

  if (dt > 0.0) {
    const double decay = std::exp2(-dt / p.obstacle_confidence_half_life);
    for (ObstacleBelief& o : m.obstacles) o.confidence *= decay;
  }
  std::erase_if(m.obstacles,
                [&](const ObstacleBelief& o) { return o.confidence < p.obstacle_drop_below; });

  const double age = std::max(0.0, m.time - m.last_event);
  m.confidence = std::exp2(-age / p.confidence_half_life);
  const double heard_or_seen = std::max(m.last_event, hint.last_observed);
  s.active = !s.fallen && !s.penalized && (m.time - heard_or_seen) <= p.inactive_timeout;
}

void apply_event(TeammateModel& m, const TeamEvent& e, double now, const TeammateModelParams& p) {
  m.robot = e.sender;
  m.last_event = e.stamp;
  AgentState& s = m.state;
  s.robot = e.sender;
  s.pose = {e.pose.position, detail::wrap_angle(e.pose.heading)};
  s.pose_confidence = e.pose_confidence;
  s.velocity = e.velocity;
  s.walk_target = e.walk_target;
  s.role = e.role;
  s.fallen = e.fallen;
  s.penalized = e.penalized;
  s.active = !e.fallen && !e.penalized;
  s.stamp = e.stamp;

  BallBelief& b = m.ball;
  b = BallBelief{};
  if (e.ball_valid) {
    b.valid = true;
    b.position = e.ball_position;
    b.velocity = e.ball_velocity;
    b.confidence = e.ball_confidence;
    b.position_variance =
        ball_variance_from_confidence(e.ball_confidence, p.ball_confidence_stddev);
    b.last_seen = e.stamp - e.ball_age;
  }

  m.obstacles.clear();
  m.obstacles.reserve(e.obstacles.size());
  for (const EventObstacle& o : e.obstacles) {
    ObstacleBelief ob;
    ob.position = o.position;
    ob.heading = detail::wrap_angle(o.heading);
    ob.confidence = o.confidence;
    ob.kind = ObstacleKind::opponent;
    ob.track_id = -1;
    ob.last_seen = e.stamp;
    m.obstacles.push_back(ob);
  }
  // Start the prediction at the stamp, also slightly ahead of our clock (the stamp is the same
  // for every receiver, their clocks are not); an event from far in the future counts as now.
  m.time = e.stamp <= now + p.max_stamp_lead ? e.stamp : now;
}

}  // namespace

bool is_applicable_event(const TeamEvent& e, RobotId robot) {
  if (e.sender != robot) return false;
  if (!std::isfinite(e.stamp) || !is_finite(e.pose.position) || !std::isfinite(e.pose.heading) ||
      !is_finite(e.velocity) || !is_finite(e.walk_target) || !is_finite(e.ball_position) ||
      !is_finite(e.ball_velocity) || !std::isfinite(e.ball_age) || e.ball_age < 0.0) {
    return false;
  }
  if (!unit(e.pose_confidence) || !unit(e.ball_confidence)) return false;
  for (const EventObstacle& o : e.obstacles) {
    if (!is_finite(o.position) || !std::isfinite(o.heading) || !unit(o.confidence)) return false;
  }
  return true;
}

TeammateModel update_teammate_model(const TeammateModel& prev, const TeamEvent* event, double now,
                                    const TeammatePrediction& hint,
                                    const TeammateModelParams& params, TeammateUpdate* status) {
  if (!std::isfinite(now)) throw std::invalid_argument("update_teammate_model: now not finite");
  params.validate();
  if (hint.has_walk_target && !is_finite(hint.walk_target)) {
    throw std::invalid_argument("update_teammate_model: hint walk target not finite");
  }
  TeammateModel m = prev;
  TeammateUpdate result = TeammateUpdate::predicted;
  if (event) {
    if (!is_applicable_event(*event, prev.robot)) {
      result = TeammateUpdate::event_invalid;
    } else if (prev.last_event != kNever && event->stamp < prev.last_event) {
      result = TeammateUpdate::event_stale;
    } else {
      apply_event(m, *event, now, params);
      result = TeammateUpdate::event_applied;
    }
  }
  predict(m, now, hint, params);
  if (status) *status = result;
  return m;
}

ModelDrift model_drift(const TeammateModel& as_seen, const LocalModel& truth) {
  ModelDrift d;
  const bool seen_valid = as_seen.last_event != kNever && as_seen.ball.valid;
  const bool true_valid = truth.ball.valid;
  if (seen_valid && true_valid) {
    d.ball_error = distance(as_seen.ball.position, truth.ball.position);
  } else if (seen_valid != true_valid) {
    d.ball_error = std::numeric_limits<double>::infinity();
    d.ball_validity_mismatch = true;
  }
  if (as_seen.last_event == kNever) {
    d.role_mismatch = truth.self.role != kNoRole;
    d.fallen_mismatch = truth.self.fallen;
    d.penalized_mismatch = truth.self.penalized;
    return d;
  }
  const AgentState& s = as_seen.state;
  d.pose_error = distance(s.pose.position, truth.self.pose.position);
  d.heading_error = std::abs(detail::wrap_angle(s.pose.heading - truth.self.pose.heading));
  d.walk_target_error = distance(s.walk_target, truth.self.walk_target);
  d.role_mismatch = s.role != truth.self.role;
  d.fallen_mismatch = s.fallen != truth.self.fallen;
  d.penalized_mismatch = s.penalized != truth.self.penalized;
  return d;
}

SelfAsSeen::SelfAsSeen(RobotId robot, const TeammateModelParams& params)
    : params_(params), model_(make_teammate_model(robot)) {
  if (robot < 1) throw std::invalid_argument("SelfAsSeen: robot id must be >= 1");
  params_.validate();
}

TeammateUpdate SelfAsSeen::on_sent(const TeamEvent& event, double now,
                                   const TeammatePrediction& hint) {
  TeammateUpdate st = TeammateUpdate::predicted;
  model_ = update_teammate_model(model_, &event, now, hint, params_, &st);
  return st;
}

const TeammateModel& SelfAsSeen::predict(double now, const TeammatePrediction& hint) {
  model_ = update_teammate_model(model_, nullptr, now, hint, params_);
  return model_;
}

ModelDrift SelfAsSeen::drift(const LocalModel& truth, const TeammatePrediction& hint) {
  return model_drift(predict(truth.time, hint), truth);
}

}  // namespace tacit
