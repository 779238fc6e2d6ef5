#pragma once
// Self-localisation particle filter of Psi (Monte Carlo localisation).
//
// - Motion model: each particle applies the odometry (dx, dy, dtheta) in its own frame with
//   Gaussian noise proportional to the motion:
//     sigma_xy    = translation_noise * |(dx, dy)| + translation_per_rotation * |dtheta| + floor
//     sigma_theta = rotation_noise * |dtheta| + rotation_per_translation * |(dx, dy)| + floor
//   then is clamped to the carpet (field + border).
// - Observation model: for landmark observations (known id; range r, bearing b) a particle's
//   log weight changes by -1/2 sum [ ((r - r^)/sigma_r)^2 + (wrap(b - b^)/sigma_b)^2 ],
//   sigma_r = range_stddev_base + range_stddev_per_metre * r^ (r^, b^: expected from the pose).
// - Resampling: low-variance (systematic) resampling when the effective sample size
//   1 / sum(w^2) drops below resample_ess_fraction * N, followed by a small Gaussian
//   "roughening" jitter so identical copies spread again.
// - Sensor resetting: the per-observation likelihood of the frame (weighted mean over particles
//   of exp(-1/2 e / n_obs), e = the squared error sum above) is smoothed with an EMA; while it is
//   below injection_likelihood_threshold a fraction
//     max_injection_fraction * (1 - smoothed / threshold)
//   of the particles is replaced, at resampling, by pose hypotheses built from the current
//   landmark observations: from two landmarks the pose is fully determined; from one, the heading
//   is drawn uniformly and the position follows from range and bearing. This is what lets the
//   filter recover from a wrong start or a kidnapping.
// - Estimate: weighted mean position and circular mean heading. Confidence from the spread:
//     c = s_p^2 / (s_p^2 + var_p) * s_h^2 / (s_h^2 + var_h),
//   var_p = weighted positional variance (trace / 2), var_h = circular variance -2 ln R.
// - Cost (it runs every frame of every robot): Gaussian draws by the ziggurat (fast_normal.hpp);
//   each particle carries its heading's unit direction, turned by the small per-frame rotation
//   (Taylor sin/cos, renormalised) instead of a sin/cos per use; the bearing error of a landmark
//   is the angle between the observed and the expected direction (polynomial atan2, error
//   <= 2e-6 rad against bearing_stddev 0.06 rad); scratch buffers are reused (no allocation per
//   frame once warm); the particles are stored one array per field, and the motion update and
//   the per-observation errors run in SIMD lanes (omp simd) with the scalar code's values.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "tacit/core/field.hpp"
#include "tacit/core/field_landmarks.hpp"
#include "tacit/core/perception.hpp"
#include "tacit/core/pose2.hpp"
#include "tacit/core/rng.hpp"

namespace tacit {

struct SelfLocatorParams {
  std::size_t particle_count = 100;
  double translation_noise = 0.1;          ///< sigma per metre translated
  double rotation_noise = 0.1;             ///< sigma per radian turned
  double translation_per_rotation = 0.02;  ///< m of sigma per radian turned
  double rotation_per_translation = 0.05;  ///< rad of sigma per metre translated
  double min_translation_stddev = 0.002;   ///< m per frame (floor)
  double min_rotation_stddev = 0.002;      ///< rad per frame (floor)
  double range_stddev_base = 0.1;          ///< m
  double range_stddev_per_metre = 0.05;    ///< m per m of range
  double bearing_stddev = 0.06;            ///< rad
  double resample_ess_fraction = 0.5;
  double roughening_position_stddev = 0.01;  ///< m
  double roughening_heading_stddev = 0.01;   ///< rad
  double injection_likelihood_threshold = 0.3;
  double max_injection_fraction = 0.2;
  double likelihood_smoothing = 0.5;        ///< EMA factor of the frame likelihood, (0, 1]
  double template_position_stddev = 0.05;   ///< m, noise on injected hypotheses
  double template_heading_stddev = 0.03;    ///< rad
  double initial_position_stddev = 0.3;     ///< m, spread of initialise_around()
  double initial_heading_stddev = 0.2;      ///< rad
  double confidence_position_stddev = 0.3;  ///< m, s_p of the confidence formula
  double confidence_heading_stddev = 0.3;   ///< rad, s_h of the confidence formula
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

struct Particle {
  Pose2 pose;
  double weight = 0.0;
};

struct PoseEstimate {
  Pose2 pose;
  double position_variance = 0.0;  ///< m^2, weighted, trace / 2
  double heading_variance = 0.0;   ///< rad^2, circular variance -2 ln R
  double confidence = 0.0;         ///< [0, 1]
};

class SelfLocator {
 public:
  /// Starts with all particles around `initial` (see initialise_around). Throws
  /// std::invalid_argument if params or field are invalid.
  SelfLocator(const SelfLocatorParams& params, const FieldDimensions& field, const Pose2& initial,
              Rng& rng);

  /// Gaussian cloud around `pose` (initial_position_stddev / initial_heading_stddev).
  void initialise_around(const Pose2& pose, Rng& rng);
  /// Uniform over the own half (x in [-L/2, 0], y in [-W/2, W/2], any heading).
  void initialise_own_half(Rng& rng);

  /// Motion update with odometry in the robot frame (assumed finite; the estimator checks).
  void predict(const Odometry& odometry, Rng& rng);

  /// Measurement update with landmark observations (unknown ids and non-finite entries are
  /// skipped; the estimator rejects them before). Resamples and injects when needed. Returns the
  /// number of observations used.
  std::size_t update(std::span<const LandmarkObservation> observations, Rng& rng);

  /// Weighted mean pose, spread and confidence of the particle set.
  PoseEstimate estimate() const;

  /// The particle set (a copy, built from the filter's per-field arrays).
  std::vector<Particle> particles() const;
  std::span<const Landmark> landmarks() const { return landmarks_; }
  double smoothed_likelihood() const { return smoothed_likelihood_; }
  const SelfLocatorParams& params() const { return params_; }

 private:
  void clamp_to_carpet(Pose2& p) const {
    p.position.x = std::clamp(p.position.x, -carpet_x_, carpet_x_);
    p.position.y = std::clamp(p.position.y, -carpet_y_, carpet_y_);
    p.heading = wrap_heading(p.heading);
  }
  /// detail::wrap_angle (in-range angles stay bit-identical), here for inlining.
  static double wrap_heading(double a) {
    constexpr double kPi = 3.141592653589793;
    return (a > -kPi && a <= kPi) ? a : normalize_angle(a);
  }
  /// Particle i := pose (clamped to the carpet), its direction the exact (cos, sin) of its heading.
  void set_particle(std::size_t i, const Pose2& pose);
  void resize(std::size_t n);
  void resample(Rng& rng, std::span<const LandmarkObservation> used, double inject_fraction);
  bool make_hypothesis(std::span<const LandmarkObservation> used, Rng& rng, Pose2& out) const;

  SelfLocatorParams params_;
  FieldDimensions field_;
  double carpet_x_ = 0.0, carpet_y_ = 0.0;  ///< half extents of the carpet (field + border)
  std::vector<Landmark> landmarks_;
  // The particles, one array per field (structure of arrays, so that the per-particle loops run
  // in SIMD lanes): position (x_, y_), heading h_, weight w_, and the heading's unit direction
  // (c_, s_) = (cos h, sin h), carried along instead of a sin/cos per use.
  std::vector<double> x_, y_, h_, w_, c_, s_;
  double smoothed_likelihood_ = 1.0;
  // Scratch, reused across frames.
  std::vector<LandmarkObservation> used_;
  std::vector<Vec2> where_, seen_dir_;
  std::vector<double> step_x_, step_y_, turn_;  ///< predict(): per particle the noisy odometry
  std::vector<double> error_;                   ///< update(): per particle the squared error sum
  std::vector<double> next_x_, next_y_, next_h_, next_c_, next_s_;  ///< resample()
};

}  // namespace tacit
