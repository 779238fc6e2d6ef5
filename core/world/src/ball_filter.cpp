#include "tacit/core/ball_filter.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "param_check.hpp"
#include "symmetrize.hpp"

namespace tacit {

void BallFilterParams::validate() const {
  using namespace detail;
  const char* o = "BallFilterParams";
  require_non_negative(rolling_deceleration, o, "rolling_deceleration");
  require_non_negative(acceleration_noise, o, "acceleration_noise");
  require_non_negative(position_process_noise, o, "position_process_noise");
  require_positive(max_velocity_stddev, o, "max_velocity_stddev");
  require_positive(rest_velocity_stddev, o, "rest_velocity_stddev");
  require_positive(initial_velocity_stddev, o, "initial_velocity_stddev");
  require_positive(measurement_stddev_base, o, "measurement_stddev_base");
  require_non_negative(measurement_stddev_per_metre, o, "measurement_stddev_per_metre");
  require_positive(gate_mahalanobis2, o, "gate_mahalanobis2");
  require(reinit_after_outliers >= 1, o, "reinit_after_outliers", "must be >= 1");
  require_positive(outlier_window, o, "outlier_window");
  require_positive(max_speed, o, "max_speed");
  require_positive(max_valid_variance, o, "max_valid_variance");
  require_positive(confidence_stddev, o, "confidence_stddev");
  require_positive(confidence_half_life, o, "confidence_half_life");
}

double ball_confidence(double variance, double age, double stddev, double half_life) {
  if (!(variance >= 0.0) || std::isinf(variance)) return 0.0;
  if (std::isinf(age) && age > 0.0) return 0.0;
  const double s2 = stddev * stddev;
  const double cov_part = s2 / (s2 + variance);
  const double age_part = std::exp2(-std::max(0.0, age) / half_life);
  return cov_part * age_part;
}

double ball_variance_from_confidence(double confidence, double stddev) {
  if (!(confidence > 0.0)) return std::numeric_limits<double>::infinity();
  if (confidence >= 1.0) return 0.0;
  return stddev * stddev * (1.0 / confidence - 1.0);
}

BallFilter::BallFilter(const BallFilterParams& params) : params_(params) {
  params_.validate();
}

void BallFilter::reset() {
  initialised_ = false;
  last_seen_ = kNever;
  x_.setZero();
  p_.setIdentity();
  outliers_.clear();
}

void BallFilter::initialise(Vec2 position, Vec2 velocity, double position_variance, double now) {
  initialised_ = true;
  time_ = now;
  last_seen_ = now;
  x_ << position.x, position.y, velocity.x, velocity.y;
  const double vv = params_.initial_velocity_stddev * params_.initial_velocity_stddev;
  p_.setZero();
  p_.diagonal() << position_variance, position_variance, vv, vv;
  outliers_.clear();
}

void BallFilter::cap_velocity_stddev(double cap) {
  // Scale velocity rows/columns by s <= 1 per axis: P' = D P D stays positive semi-definite.
  for (int i = 2; i < 4; ++i) {
    const double var = p_(i, i);
    if (var > cap * cap) {
      const double s = cap / std::sqrt(var);
      p_.row(i) *= s;
      p_.col(i) *= s;
    }
  }
}

bool BallFilter::predict(double now) {
  if (!std::isfinite(now)) return false;
  if (time_ != kNever && now < time_) return false;
  if (!initialised_ || time_ == kNever) {
    time_ = now;
    return true;
  }
  const double dt = now - time_;
  time_ = now;
  if (dt == 0.0) return true;

  const BallMotion m = roll_ball({x_(0), x_(1)}, {x_(2), x_(3)}, dt, params_.rolling_deceleration);
  x_ << m.position.x, m.position.y, m.velocity.x, m.velocity.y;

  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = dt;
  f(1, 3) = dt;
  const double qa = params_.acceleration_noise;
  const double qpp = qa * dt * dt * dt / 3.0 + params_.position_process_noise * dt;
  const double qpv = qa * dt * dt / 2.0;
  const double qvv = qa * dt;
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  q(0, 0) = q(1, 1) = qpp;
  q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = qpv;
  q(2, 2) = q(3, 3) = qvv;
  p_ = f * p_ * f.transpose() + q;
  const bool at_rest = m.velocity.x == 0.0 && m.velocity.y == 0.0;
  cap_velocity_stddev(at_rest ? params_.rest_velocity_stddev : params_.max_velocity_stddev);
  detail::symmetrize(p_);
  return true;
}

BallUpdateResult BallFilter::update(Vec2 field_position, double distance, double now,
                                    double extra_variance) {
  if (!is_finite(field_position) || !std::isfinite(distance) || distance < 0.0 ||
      !std::isfinite(now) || !std::isfinite(extra_variance) || extra_variance < 0.0) {
    return BallUpdateResult::rejected;
  }
  if (time_ != kNever && now < time_) return BallUpdateResult::rejected;

  const double sigma =
      params_.measurement_stddev_base + params_.measurement_stddev_per_metre * distance;
  const double r = sigma * sigma + extra_variance;

  if (!initialised_) {
    initialise(field_position, Vec2{}, r, now);
    return BallUpdateResult::initialised;
  }
  predict(now);

  const Eigen::Vector2d z(field_position.x, field_position.y);
  const Eigen::Vector2d y = z - x_.head<2>();
  const Eigen::Matrix2d s = p_.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d s_inv = s.inverse();
  const double d2 = y.dot(s_inv * y);

  if (d2 > params_.gate_mahalanobis2) {
    // Outlier: remember it; a consistent series of them means the ball really moved.
    outliers_.erase(
        std::remove_if(outliers_.begin(), outliers_.end(),
                       [&](const Outlier& o) { return now - o.time > params_.outlier_window; }),
        outliers_.end());
    outliers_.push_back({field_position, now, r});
    if (static_cast<int>(outliers_.size()) >= params_.reinit_after_outliers) {
      const Outlier first = outliers_.front();
      const Outlier last = outliers_.back();
      Vec2 velocity;
      if (last.time > first.time) {
        velocity = (last.position - first.position) / (last.time - first.time);
        const double speed = velocity.norm();
        if (speed > params_.max_speed) velocity = velocity * (params_.max_speed / speed);
      }
      initialise(last.position, velocity, last.variance, now);
      return BallUpdateResult::reinitialised;
    }
    return BallUpdateResult::gated;
  }

  // Kalman update with H = [I 0].
  const Eigen::Matrix<double, 4, 2> k = p_.leftCols<2>() * s_inv;
  x_ += k * y;
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - k * h;
  // Joseph form: numerically keeps P symmetric positive semi-definite.
  p_ = i_kh * p_ * i_kh.transpose() + r * (k * k.transpose());
  detail::symmetrize(p_);
  last_seen_ = now;
  outliers_.clear();
  return BallUpdateResult::fused;
}

BallBelief BallFilter::belief() const {
  BallBelief b;
  if (!initialised_) return b;
  b.position = {x_(0), x_(1)};
  b.velocity = {x_(2), x_(3)};
  b.position_variance = 0.5 * (p_(0, 0) + p_(1, 1));
  b.last_seen = last_seen_;
  b.confidence = ball_confidence(b.position_variance, time_ - last_seen_, params_.confidence_stddev,
                                 params_.confidence_half_life);
  b.valid = b.position_variance <= params_.max_valid_variance;
  return b;
}

}  // namespace tacit
