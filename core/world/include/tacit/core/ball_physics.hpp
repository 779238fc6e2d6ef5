#pragma once
// Rolling-ball physics shared by Psi (the ball Kalman filter) and delta (teammate prediction):
// a constant rolling-friction deceleration opposite to the velocity. The ball slows down along a
// straight line and stops; the velocity never reverses.
//   moving:  p(t) = p0 + v0*t - a*t^2/2 * v0/|v0|,  v(t) = v0 * (1 - a*t/|v0|),  t < |v0|/a
//   stopped: p = p0 + v0 * |v0| / (2a),             v = 0,                        t >= |v0|/a
#include "tacit/core/vec2.hpp"

namespace tacit {

/// Default rolling-friction deceleration (m/s^2): a SPL ball on artificial turf loses roughly
/// 0.3-0.5 m/s per second; B-Human's ball model uses a friction of about -0.4 m/s^2.
inline constexpr double kDefaultBallDeceleration = 0.4;

struct BallMotion {
  Vec2 position;
  Vec2 velocity;
};

/// Ball state after rolling `dt` seconds from (position, velocity) under constant deceleration
/// `deceleration` (m/s^2; 0 = no friction, constant velocity). Exact (closed form), so one step
/// of 2 s equals twenty steps of 0.1 s up to rounding.
/// Preconditions: dt >= 0 and deceleration >= 0, all finite; otherwise throws
/// std::invalid_argument.
BallMotion roll_ball(Vec2 position, Vec2 velocity, double dt, double deceleration);

/// Time (s) until a ball rolling at `speed` stops; +inf if deceleration == 0 and speed > 0.
/// Preconditions: speed >= 0, deceleration >= 0 (throws std::invalid_argument otherwise).
double ball_stop_time(double speed, double deceleration);

/// Distance (m) a ball rolling at `speed` travels until it stops; +inf if deceleration == 0 and
/// speed > 0. Same preconditions as ball_stop_time().
double ball_stop_distance(double speed, double deceleration);

}  // namespace tacit
