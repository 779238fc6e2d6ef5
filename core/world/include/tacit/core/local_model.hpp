#pragma once
// Psi: LM_t = Psi(LM_{t-1}, I). LocalModelEstimator::update() is the function implementing Psi:
// it folds one PerceptionFrame I into the robot's own local model LM (self pose from the particle
// filter or an external localiser, ball from the ball Kalman filter, obstacles from the obstacle
// tracker). Between frames the same predictive models extend the previous estimate.
#include <optional>
#include <span>
#include <vector>

#include "tacit/core/ball_filter.hpp"
#include "tacit/core/field.hpp"
#include "tacit/core/obstacle_tracker.hpp"
#include "tacit/core/perception.hpp"
#include "tacit/core/rng.hpp"
#include "tacit/core/self_locator.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

/// All parameters of Psi in one plain struct (defaults: SPL field, NAO-like sensing).
struct LocalModelParams {
  FieldDimensions field;
  BallFilterParams ball;
  ObstacleTrackerParams obstacles;
  SelfLocatorParams localisation;
  PerceptionLimits limits;
  /// Maximum own-pose position variance (m^2) added to observation noise (caps the influence of
  /// a lost localisation on R).
  double max_pose_variance_for_noise = 1.0;
  /// Throws std::invalid_argument naming the first bad field of any member.
  void validate() const;
};

class LocalModelEstimator {
 public:
  /// `robot` >= 1; the particle filter starts around `initial_pose`. Throws
  /// std::invalid_argument on a bad id, bad params or a non-finite pose.
  LocalModelEstimator(RobotId robot, const LocalModelParams& params, const Pose2& initial_pose,
                      Rng& rng);

  /// Psi. Folds `frame` into the local model and returns it (also available as model()).
  /// Order: validate the frame; particle-filter motion update with the odometry; landmark update
  /// (or the external pose, which then replaces the estimate and re-centres the particles);
  /// ball filter predict + update with every ball observation; obstacle tracker update.
  /// Rejected input (see PerceptionReject) is counted in rejects() and listed in last_rejects();
  /// it never reaches the model. A frame with a non-finite time or a time earlier than the
  /// previous frame is rejected as a whole and returns the unchanged model.
  /// Observations are used as given regardless of the fallen/penalized flags, which are copied
  /// into the self state (self.active = !fallen && !penalized).
  /// The reference stays valid until the next call that changes the estimator (as model()).
  const LocalModel& update(const PerceptionFrame& frame, Rng& rng);

  const LocalModel& model() const { return model_; }

  /// The role and walk target this robot holds (decided by coordination); copied into the self
  /// state of subsequent models. Non-finite targets throw std::invalid_argument.
  void set_intent(RoleId role, Vec2 walk_target);

  /// Re-initialises the particle filter around `pose` (e.g. placed by the referee).
  void reset_pose(const Pose2& pose, Rng& rng);
  /// Re-initialises the particle filter uniformly over the own half.
  void reset_pose_own_half(Rng& rng);

  const PerceptionRejects& rejects() const { return rejects_; }
  const std::vector<PerceptionReject>& last_rejects() const { return last_rejects_; }

  const BallFilter& ball_filter() const { return ball_; }
  const ObstacleTracker& obstacle_tracker() const { return obstacles_; }
  const SelfLocator& self_locator() const { return locator_; }
  const LocalModelParams& params() const { return params_; }

 private:
  void reject(PerceptionItem item, RejectReason reason, std::size_t index);
  /// Checks a relative observation: finite and within range. Returns false (and records) if bad.
  bool check_relative(Vec2 rel, PerceptionItem item, std::size_t index);
  /// The own pose of this frame with its uncertainty (variances capped for the noise model).
  struct SelfPoseEstimate {
    Pose2 pose;
    double confidence = 0.0;
    double position_variance = 0.0;  // m^2
    double heading_variance = 0.0;   // rad^2
    /// Extra observation noise from the own-pose uncertainty at distance d (m^2).
    double extra_variance(double d) const { return position_variance + d * d * heading_variance; }
  };
  /// The frame's dt (0 for the first frame), or nullopt (recorded) for a bad time.
  std::optional<double> accept_frame_time(double time);
  /// The odometry, or zero motion (recorded) if it is not finite or out of range.
  Odometry checked_odometry(const Odometry& odo);
  /// The external pose if it is usable, else nullopt (recorded).
  std::optional<ExternalPose> checked_external_pose(const std::optional<ExternalPose>& external);
  /// landmarks_: the usable landmark observations (the others recorded).
  void check_landmarks(std::span<const LandmarkObservation> observed);
  /// The self-localisation step: predict by odometry, then the external pose or the landmarks.
  SelfPoseEstimate estimate_self_pose(const Odometry& odo,
                                      const std::optional<ExternalPose>& external, Rng& rng);
  /// The ball filter's predict and its updates by the frame's usable ball observations.
  void update_ball(const PerceptionFrame& frame, const SelfPoseEstimate& self);
  /// The obstacle tracker's update by the frame's usable obstacle observations.
  void update_obstacles(const PerceptionFrame& frame, const SelfPoseEstimate& self);
  /// LM_t from the estimates of this frame.
  void assemble(const PerceptionFrame& frame, const Pose2& pose, double pose_confidence, double dt,
                const Odometry& odo, double previous_heading);

  RobotId robot_;
  LocalModelParams params_;
  SelfLocator locator_;
  BallFilter ball_;
  ObstacleTracker obstacles_;
  LocalModel model_;
  double last_time_ = kNever;
  RoleId role_ = kNoRole;
  Vec2 walk_target_;
  PerceptionRejects rejects_;
  std::vector<PerceptionReject> last_rejects_;
  // Scratch, reused across frames (no allocation per frame once warm).
  std::vector<LandmarkObservation> landmarks_;
  std::vector<ObstacleMeasurement> measurements_;
};

}  // namespace tacit
