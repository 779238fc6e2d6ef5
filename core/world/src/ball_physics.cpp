#include "tacit/core/ball_physics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tacit {
namespace {

void check(double speed, double deceleration) {
  if (!(speed >= 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("ball physics: speed must be finite and >= 0");
  }
  if (!(deceleration >= 0.0) || !std::isfinite(deceleration)) {
    throw std::invalid_argument("ball physics: deceleration must be finite and >= 0");
  }
}

}  // namespace

double ball_stop_time(double speed, double deceleration) {
  check(speed, deceleration);
  if (speed == 0.0) return 0.0;
  if (deceleration == 0.0) return std::numeric_limits<double>::infinity();
  return speed / deceleration;
}

double ball_stop_distance(double speed, double deceleration) {
  check(speed, deceleration);
  if (speed == 0.0) return 0.0;
  if (deceleration == 0.0) return std::numeric_limits<double>::infinity();
  return speed * speed / (2.0 * deceleration);
}

BallMotion roll_ball(Vec2 position, Vec2 velocity, double dt, double deceleration) {
  if (!is_finite(position) || !is_finite(velocity)) {
    throw std::invalid_argument("roll_ball: position and velocity must be finite");
  }
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("roll_ball: dt must be finite and >= 0");
  }
  const double speed = velocity.norm();
  check(speed, deceleration);
  if (speed == 0.0 || dt == 0.0) return {position, velocity};
  const double t_stop = ball_stop_time(speed, deceleration);
  if (dt >= t_stop) {
    // Stopped: travelled |v0|^2 / (2a) along the direction of motion.
    return {position + velocity * (speed / (2.0 * deceleration)), Vec2{}};
  }
  const double new_speed = speed - deceleration * dt;
  const double travelled = (speed + new_speed) * 0.5 * dt;  // = v0*dt - a*dt^2/2
  const Vec2 dir = velocity / speed;
  return {position + dir * travelled, dir * new_speed};
}

}  // namespace tacit
