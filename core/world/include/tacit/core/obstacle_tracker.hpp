#pragma once
// Obstacle tracks of Psi: the robots (opponents, unknown robots, teammates) this robot sees.
//
// - Association: greedy nearest neighbour. All (track, measurement) pairs inside the gate are
//   sorted confirmed tracks (hits >= min_hits) first, then by their squared Mahalanobis distance
//   d2 = y' S^-1 y (y = measurement - predicted position, S = P_pos + R; ties: lower track index,
//   then lower measurement index) and taken greedily, each track and each measurement at most
//   once. Confirmed-first keeps an uncertain (wide-gated) tentative track from stealing the
//   detections of an established one. Gate: d2 <= gate_mahalanobis2 and
//   |y| <= max_association_distance. Unassociated measurements start new tracks. After the
//   update, of two tracks closer than duplicate_distance the weaker one (lower confidence; ties:
//   newer) is deleted.
// - Each track is a constant-velocity Kalman filter (x = p, v in the field frame; white-noise
//   acceleration; H = [I 0]; R = (sigma_0 + k * distance)^2 + extra). The mean speed is clipped
//   to max_speed (robots do not run faster; a documented clamp, not a filter step).
// - Heading (the paper's "area of interest" direction): the direction of motion while the track
//   is moving, i.e. its speed exceeds both moving_speed_threshold and
//   moving_significance * (velocity standard deviation); otherwise the perceived facing if the
//   measurement has one; otherwise the last heading (initially default_heading, pi: opponents
//   face our goal at -x).
// - Confidence: a hit sets c += hit_gain * (1 - c) (new tracks start at initial_confidence).
//   A track that is not detected in a frame decays as c *= 0.5^(dt / h): h = miss_half_life if
//   a field of view is given and the track's predicted position is inside it (a missed
//   detection), else h = unseen_half_life (it may simply be out of sight).
//   Tracks below delete_below are deleted. At most max_tracks are kept (lowest confidence
//   dropped first, ties: newest track dropped).
// - Reported obstacles: tracks with at least min_hits detections (one-frame false positives die
//   out unreported) whose kind is not teammate. The kind is the majority of the non-unknown kind
//   labels of its detections (ties: opponent), unknown if there were none.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

#include "tacit/core/perception.hpp"
#include "tacit/core/pose2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

struct ObstacleTrackerParams {
  double gate_mahalanobis2 = 13.8;             ///< chi^2(2 dof) 99.9 %
  double max_association_distance = 1.0;       ///< m, hard cap of the gate
  double duplicate_distance = 0.3;             ///< m, closer tracks are duplicates
  double measurement_stddev_base = 0.08;       ///< m, sigma_0
  double measurement_stddev_per_metre = 0.05;  ///< m per m of distance, k
  double acceleration_noise = 0.02;            ///< (m/s^2)^2 s, white-noise acceleration
  double initial_velocity_stddev = 0.4;        ///< m/s
  double max_speed = 1.0;                      ///< m/s
  double moving_speed_threshold = 0.1;         ///< m/s
  double moving_significance = 2.0;            ///< speed must exceed this many velocity stddevs
  double default_heading = 3.141592653589793;  ///< rad, heading of a new track without facing
  double initial_confidence = 0.3;
  double hit_gain = 0.3;
  double miss_half_life = 0.3;    ///< s, decay when inside the field of view but not detected
  double unseen_half_life = 3.0;  ///< s, decay otherwise
  double delete_below = 0.1;
  int min_hits = 3;
  std::size_t max_tracks = 32;
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// One obstacle measurement in the field frame (the estimator maps relative observations).
struct ObstacleMeasurement {
  Vec2 position;          ///< field frame (m)
  double distance = 0.0;  ///< from the observing robot (m), scales the noise
  ObstacleKind kind = ObstacleKind::unknown;
  std::optional<double> facing;  ///< field frame (rad)
  double extra_variance = 0.0;   ///< m^2 added to R (own-pose uncertainty)
};

struct ObstacleTrack {
  int id = 0;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  ///< px, py, vx, vy
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  double heading = 0.0;
  double confidence = 0.0;
  int hits = 0;
  double last_seen = kNever;
  std::array<int, 3> kind_votes{};  ///< detections labelled unknown, opponent, teammate

  Vec2 position() const { return {x(0), x(1)}; }
  Vec2 velocity() const { return {x(2), x(3)}; }
  ObstacleKind kind() const;
};

class ObstacleTracker {
 public:
  /// Throws std::invalid_argument if params are invalid.
  explicit ObstacleTracker(const ObstacleTrackerParams& params = {});

  /// One frame: predicts every track to `now`, associates `measurements`, updates, decays the
  /// undetected tracks (using `fov` relative to `observer` if given), deletes weak tracks.
  /// `now` earlier than the previous frame, or non-finite, returns false and changes nothing;
  /// non-finite measurements are skipped (the estimator filters them before). True otherwise.
  bool update(double now, std::span<const ObstacleMeasurement> measurements, const Pose2& observer,
              const std::optional<FieldOfView>& fov);

  /// Confirmed non-teammate tracks as beliefs (track order = creation order).
  std::vector<ObstacleBelief> reported() const;
  /// The same into `out` (cleared first; its capacity is reused).
  void reported(std::vector<ObstacleBelief>& out) const;

  const std::vector<ObstacleTrack>& tracks() const { return tracks_; }
  const ObstacleTrackerParams& params() const { return params_; }
  double time() const { return time_; }
  void clear() { tracks_.clear(); }

 private:
  void predict_track(ObstacleTrack& t, double dt) const;
  void update_heading(ObstacleTrack& t, const std::optional<double>& facing) const;
  /// Observation variance of m (m²): the distance-dependent sensor noise plus m's own extra.
  double measurement_variance(const ObstacleMeasurement& m) const;
  /// usable_: the indices of the measurements with finite, non-negative values.
  void select_usable(std::span<const ObstacleMeasurement> measurements);
  /// Greedy nearest-neighbour association of the usable measurements to the tracks inside the
  /// gate (confirmed tracks choose first): fills meas_of_track_ and meas_used_.
  void associate(std::span<const ObstacleMeasurement> measurements);
  /// A track no measurement matched: its confidence decays (faster when it should have been
  /// seen, inside the field of view).
  void decay_unmatched(ObstacleTrack& t, double dt, const Pose2& observer,
                       const std::optional<FieldOfView>& fov) const;
  /// The Kalman correction of track t by its measurement m, with hit, vote and heading.
  void correct_track(ObstacleTrack& t, const ObstacleMeasurement& m, double now) const;
  /// A new track for every usable measurement left unmatched, in measurement order.
  void start_tracks(std::span<const ObstacleMeasurement> measurements, double now);
  /// Deletes weak tracks and duplicates, then keeps the max_tracks most confident ones.
  void prune_tracks();

  ObstacleTrackerParams params_;
  std::vector<ObstacleTrack> tracks_;
  double time_ = kNever;
  int next_id_ = 0;
  // Scratch of update(), reused across frames.
  std::vector<std::size_t> usable_;
  std::vector<std::tuple<bool, double, std::size_t, std::size_t>> pairs_;
  std::vector<int> meas_of_track_;
  std::vector<bool> meas_used_, drop_;
};

}  // namespace tacit
