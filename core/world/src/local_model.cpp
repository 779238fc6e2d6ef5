#include "tacit/core/local_model.hpp"

#include <algorithm>
#include <cmath>

#include "angles.hpp"
#include "param_check.hpp"

namespace tacit {

void LocalModelParams::validate() const {
  validate_field(field);
  ball.validate();
  obstacles.validate();
  localisation.validate();
  limits.validate();
  detail::require_non_negative(max_pose_variance_for_noise, "LocalModelParams",
                               "max_pose_variance_for_noise");
}

namespace {

const LocalModelParams& validated(const LocalModelParams& p) {
  p.validate();
  return p;
}

}  // namespace

LocalModelEstimator::LocalModelEstimator(RobotId robot, const LocalModelParams& params,
                                         const Pose2& initial_pose, Rng& rng)
    : robot_(robot),
      params_(validated(params)),
      locator_(params_.localisation, params_.field, initial_pose, rng),
      ball_(params_.ball),
      obstacles_(params_.obstacles) {
  if (robot < 1) throw std::invalid_argument("LocalModelEstimator: robot id must be >= 1");
  model_.self.robot = robot_;
  model_.self.pose = initial_pose;
  model_.self.active = true;
}

void LocalModelEstimator::set_intent(RoleId role, Vec2 walk_target) {
  if (!is_finite(walk_target)) {
    throw std::invalid_argument("LocalModelEstimator::set_intent: walk target must be finite");
  }
  role_ = role;
  walk_target_ = walk_target;
  model_.self.role = role;
  model_.self.walk_target = walk_target;
}

void LocalModelEstimator::reset_pose(const Pose2& pose, Rng& rng) {
  if (!is_finite(pose.position) || !std::isfinite(pose.heading)) {
    throw std::invalid_argument("LocalModelEstimator::reset_pose: pose must be finite");
  }
  locator_.initialise_around(pose, rng);
  model_.self.pose = pose;
}

void LocalModelEstimator::reset_pose_own_half(Rng& rng) {
  locator_.initialise_own_half(rng);
  model_.self.pose = locator_.estimate().pose;
}

void LocalModelEstimator::reject(PerceptionItem item, RejectReason reason, std::size_t index) {
  rejects_.count(item);
  last_rejects_.push_back({item, reason, index});
}

bool LocalModelEstimator::check_relative(Vec2 rel, PerceptionItem item, std::size_t index) {
  if (!is_finite(rel)) {
    reject(item, RejectReason::non_finite, index);
    return false;
  }
  if (rel.norm() > params_.limits.max_observation_range) {
    reject(item, RejectReason::out_of_range, index);
    return false;
  }
  return true;
}

const LocalModel& LocalModelEstimator::update(const PerceptionFrame& frame, Rng& rng) {
  last_rejects_.clear();
  const std::optional<double> dt = accept_frame_time(frame.time);
  if (!dt) return model_;
  const Odometry odo = checked_odometry(frame.odometry);
  const std::optional<ExternalPose> external = checked_external_pose(frame.external_pose);
  check_landmarks(frame.landmarks);
  const double previous_heading = model_.self.pose.heading;
  const SelfPoseEstimate self = estimate_self_pose(odo, external, rng);
  update_ball(frame, self);
  update_obstacles(frame, self);
  assemble(frame, self.pose, self.confidence, *dt, odo, previous_heading);
  return model_;
}

std::optional<double> LocalModelEstimator::accept_frame_time(double time) {
  if (!std::isfinite(time)) {
    reject(PerceptionItem::frame, RejectReason::non_finite, 0);
    return std::nullopt;
  }
  if (last_time_ != kNever && time < last_time_) {
    reject(PerceptionItem::frame, RejectReason::time_went_backwards, 0);
    return std::nullopt;
  }
  const double dt = last_time_ == kNever ? 0.0 : time - last_time_;
  last_time_ = time;
  return dt;
}

Odometry LocalModelEstimator::checked_odometry(const Odometry& odo) {
  const PerceptionLimits& lim = params_.limits;
  if (!std::isfinite(odo.dx) || !std::isfinite(odo.dy) || !std::isfinite(odo.dtheta)) {
    reject(PerceptionItem::odometry, RejectReason::non_finite, 0);
    return {};
  }
  if (std::hypot(odo.dx, odo.dy) > lim.max_odometry_translation ||
      std::abs(odo.dtheta) > lim.max_odometry_rotation) {
    reject(PerceptionItem::odometry, RejectReason::out_of_range, 0);
    return {};
  }
  return odo;
}

std::optional<ExternalPose> LocalModelEstimator::checked_external_pose(
    const std::optional<ExternalPose>& external) {
  if (!external) return std::nullopt;
  if (!is_finite(external->pose.position) || !std::isfinite(external->pose.heading) ||
      !std::isfinite(external->confidence)) {
    reject(PerceptionItem::external_pose, RejectReason::non_finite, 0);
    return std::nullopt;
  }
  if (external->confidence < 0.0 || external->confidence > 1.0) {
    reject(PerceptionItem::external_pose, RejectReason::bad_confidence, 0);
    return std::nullopt;
  }
  if (!params_.field.inside(external->pose.position, params_.limits.max_off_field)) {
    reject(PerceptionItem::external_pose, RejectReason::off_field, 0);
    return std::nullopt;
  }
  return external;
}

void LocalModelEstimator::check_landmarks(std::span<const LandmarkObservation> observed) {
  const PerceptionLimits& lim = params_.limits;
  landmarks_.clear();
  for (std::size_t i = 0; i < observed.size(); ++i) {
    const LandmarkObservation& l = observed[i];
    if (!std::isfinite(l.range) || !std::isfinite(l.bearing)) {
      reject(PerceptionItem::landmark, RejectReason::non_finite, i);
    } else if (!find_landmark(locator_.landmarks(), l.id)) {
      reject(PerceptionItem::landmark, RejectReason::unknown_landmark, i);
    } else if (l.range < 0.0 || l.range > lim.max_observation_range) {
      reject(PerceptionItem::landmark, RejectReason::out_of_range, i);
    } else {
      landmarks_.push_back(l);
    }
  }
}

LocalModelEstimator::SelfPoseEstimate LocalModelEstimator::estimate_self_pose(
    const Odometry& odo, const std::optional<ExternalPose>& external, Rng& rng) {
  locator_.predict(odo, rng);
  SelfPoseEstimate e;
  if (external) {
    locator_.initialise_around(external->pose, rng);
    e.pose = external->pose;
    e.pose.heading = detail::wrap_angle(e.pose.heading);
    e.confidence = external->confidence;
    const double sp = params_.localisation.confidence_position_stddev;
    e.position_variance = ball_variance_from_confidence(e.confidence, sp);
  } else {
    locator_.update(landmarks_, rng);
    const PoseEstimate est = locator_.estimate();
    e.pose = est.pose;
    e.confidence = est.confidence;
    e.position_variance = est.position_variance;
    e.heading_variance = est.heading_variance;
  }
  e.position_variance = std::min(e.position_variance, params_.max_pose_variance_for_noise);
  e.heading_variance = std::min(e.heading_variance, 1.0);
  return e;
}

void LocalModelEstimator::update_ball(const PerceptionFrame& frame, const SelfPoseEstimate& self) {
  ball_.predict(frame.time);
  for (std::size_t i = 0; i < frame.balls.size(); ++i) {
    const Vec2 rel = frame.balls[i].relative;
    if (!check_relative(rel, PerceptionItem::ball, i)) continue;
    const Vec2 p = self.pose.to_field(rel);
    if (!params_.field.inside(p, params_.limits.max_off_field)) {
      reject(PerceptionItem::ball, RejectReason::off_field, i);
      continue;
    }
    const double d = rel.norm();
    ball_.update(p, d, frame.time, self.extra_variance(d));
  }
}

void LocalModelEstimator::update_obstacles(const PerceptionFrame& frame,
                                           const SelfPoseEstimate& self) {
  std::vector<ObstacleMeasurement>& measurements = measurements_;
  measurements.clear();
  for (std::size_t i = 0; i < frame.obstacles.size(); ++i) {
    const ObstacleObservation& o = frame.obstacles[i];
    if (!check_relative(o.relative, PerceptionItem::obstacle, i)) continue;
    if (o.facing && !std::isfinite(*o.facing)) {
      reject(PerceptionItem::obstacle, RejectReason::non_finite, i);
      continue;
    }
    const Vec2 p = self.pose.to_field(o.relative);
    if (!params_.field.inside(p, params_.limits.max_off_field)) {
      reject(PerceptionItem::obstacle, RejectReason::off_field, i);
      continue;
    }
    ObstacleMeasurement m;
    m.position = p;
    m.distance = o.relative.norm();
    m.kind = o.kind;
    if (o.facing) m.facing = detail::wrap_angle(*o.facing + self.pose.heading);
    m.extra_variance = self.extra_variance(m.distance);
    measurements.push_back(m);
  }
  std::optional<FieldOfView> fov = frame.field_of_view;
  if (fov && (!std::isfinite(fov->half_angle) || !std::isfinite(fov->min_range) ||
              !std::isfinite(fov->max_range))) {
    fov.reset();  // an unusable field of view only disables the missed-detection decay
  }
  obstacles_.update(frame.time, measurements, self.pose, fov);
}

void LocalModelEstimator::assemble(const PerceptionFrame& frame, const Pose2& pose,
                                   double pose_confidence, double dt, const Odometry& odo,
                                   double previous_heading) {
  model_.time = frame.time;
  AgentState& self = model_.self;
  self.robot = robot_;
  self.pose = pose;
  self.pose_confidence = pose_confidence;
  self.velocity = dt > 0.0 ? Vec2{odo.dx, odo.dy}.rotated(previous_heading) / dt : Vec2{};
  self.walk_target = walk_target_;
  self.role = role_;
  self.fallen = frame.fallen;
  self.penalized = frame.penalized;
  self.active = !frame.fallen && !frame.penalized;
  self.stamp = frame.time;
  model_.ball = ball_.belief();
  obstacles_.reported(model_.obstacles);
}

}  // namespace tacit
