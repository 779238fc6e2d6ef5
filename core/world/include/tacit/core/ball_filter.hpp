#pragma once
// Ball Kalman filter of Psi: state x = (px, py, vx, vy) in the field frame.
//
// Predict: the mean follows the rolling-friction physics exactly (roll_ball); the covariance is
// propagated with the constant-velocity Jacobian F = [[I, dt I], [0, I]] plus process noise
//   Q = q_a [[dt^3/3 I, dt^2/2 I], [dt^2/2 I, dt I]] + diag(q_p dt, q_p dt, 0, 0)
// (q_a: white-noise acceleration density, q_p: position random walk for unmodelled pushes and
// own-pose drift). The velocity standard deviation is then capped (scaling the velocity rows and
// columns, which keeps P positive semi-definite): at max_velocity_stddev while the ball rolls,
// at rest_velocity_stddev once the predicted ball is at rest ("a ball at rest stays at rest",
// friction). So an unseen ball keeps its position while its covariance grows.
//
// Update: z = ball position in the field frame (relative observation mapped with the own pose),
// R = (sigma_0 + k * distance)^2 I + extra (the caller adds the own-pose uncertainty).
// Innovations with squared Mahalanobis distance above the gate are rejected as outliers; after
// `reinit_after_outliers` consecutive outliers within `outlier_window` seconds (the ball was
// kicked or moved by hand) the filter re-initialises at the latest one, with the velocity
// estimated from the first and last outlier.
//
// Belief: position_variance = trace(P_pos)/2; confidence = s^2/(s^2 + variance) * 0.5^(age/h)
// (s = confidence_stddev, age = time since the last accepted observation, h = half-life);
// valid while the filter is initialised and position_variance <= max_valid_variance.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "tacit/core/ball_physics.hpp"
#include "tacit/core/vec2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

struct BallFilterParams {
  double rolling_deceleration = kDefaultBallDeceleration;  ///< m/s^2, see ball_physics.hpp
  double acceleration_noise = 0.1;  ///< q_a, (m/s^2)^2 s: unmodelled acceleration while rolling
  double position_process_noise = 0.02;        ///< q_p, m^2/s: position random walk
  double max_velocity_stddev = 2.0;            ///< m/s cap while the ball rolls
  double rest_velocity_stddev = 0.1;           ///< m/s cap once the predicted ball is at rest
  double initial_velocity_stddev = 1.0;        ///< m/s at (re-)initialisation
  double measurement_stddev_base = 0.05;       ///< m, sigma_0
  double measurement_stddev_per_metre = 0.04;  ///< m per m of observation distance, k
  double gate_mahalanobis2 = 13.8;  ///< chi^2(2 dof) 99.9 %: larger innovations are outliers
  int reinit_after_outliers = 3;    ///< consecutive outliers that re-initialise the filter
  double outlier_window = 1.0;      ///< s: outliers older than this (vs. the newest) are forgotten
  double max_speed = 8.0;           ///< m/s: cap of the velocity estimated at re-initialisation
  double max_valid_variance = 1.0;  ///< m^2: position_variance above this makes the ball invalid
  double confidence_stddev = 0.3;   ///< m, s of the confidence formula
  double confidence_half_life = 4.0;  ///< s, h of the confidence formula

  /// Throws std::invalid_argument naming the first bad field (non-finite, negative, gate or
  /// counts < 1, half-life <= 0).
  void validate() const;
};

/// What update() did with a measurement.
enum class BallUpdateResult : std::uint8_t {
  initialised,    ///< first measurement (or first after reset)
  fused,          ///< passed the gate, Kalman update applied
  gated,          ///< rejected as an outlier (counted towards re-initialisation)
  reinitialised,  ///< the last outlier completed a consistent series: filter restarted there
  rejected,       ///< measurement not finite or older than the filter: ignored
};

class BallFilter {
 public:
  /// Throws std::invalid_argument if params are invalid.
  explicit BallFilter(const BallFilterParams& params = {});

  /// Predicts the state to time `now` (s). Before the first measurement only the clock moves.
  /// `now` earlier than the filter time is ignored (returns false); true otherwise.
  bool predict(double now);

  /// Predicts to `now`, then fuses a ball position measured in the field frame at `distance`
  /// metres from the robot; `extra_variance` (m^2, >= 0) is added to R on both axes.
  /// Non-finite input or now earlier than the filter time returns `rejected` and changes nothing.
  BallUpdateResult update(Vec2 field_position, double distance, double now,
                          double extra_variance = 0.0);

  /// The belief at the filter's current time (call predict(now) first to get it at `now`).
  BallBelief belief() const;

  bool initialised() const { return initialised_; }
  double time() const { return time_; }
  const Eigen::Vector4d& state() const { return x_; }
  const Eigen::Matrix4d& covariance() const { return p_; }
  const BallFilterParams& params() const { return params_; }
  /// Forgets the ball (the next measurement initialises it again); keeps the time.
  void reset();

 private:
  struct Outlier {
    Vec2 position;
    double time;
    double variance;
  };
  void initialise(Vec2 position, Vec2 velocity, double position_variance, double now);
  void cap_velocity_stddev(double cap);

  BallFilterParams params_;
  bool initialised_ = false;
  double time_ = kNever;
  double last_seen_ = kNever;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d p_ = Eigen::Matrix4d::Identity();
  std::vector<Outlier> outliers_;
};

/// confidence = s^2 / (s^2 + variance) * 0.5^(age / half_life); age < 0 counts as 0, an infinite
/// age gives 0. Used by the ball filter and by delta to derive a variance from a received
/// confidence (see ball_variance_from_confidence). Preconditions: variance >= 0, s > 0,
/// half_life > 0 (not checked: callers pass validated params).
double ball_confidence(double variance, double age, double stddev, double half_life);

/// Inverse of the covariance part of ball_confidence: the variance s^2 (1/c - 1) for c in (0, 1];
/// c <= 0 or NaN gives +inf, c >= 1 gives 0.
double ball_variance_from_confidence(double confidence, double stddev);

}  // namespace tacit
