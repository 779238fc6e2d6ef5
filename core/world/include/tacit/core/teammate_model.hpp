#pragma once
// delta: TLM_{j,t} = delta(TLM_{j,t-1}, e). update_teammate_model() is the function implementing
// delta: with an event e from teammate j it resets the model from e and predicts from the event
// stamp to now; without one it predicts the previous model forward:
// - the teammate walks straight toward hint.walk_target (the target of the role *this* robot
//   computes for it; without a hint its last known walk target) at max_walk_speed and stops
//   there; its heading turns toward the walking direction at most max_turn_rate (NAOs walk
//   omnidirectionally, so turning does not bend the path). Fallen or penalised teammates do not
//   move. The prediction is in closed form: one step of 2 s equals twenty of 0.1 s.
// - the ball follows the rolling-friction physics of Psi's filter (roll_ball); its variance
//   grows by ball_position_process_noise * dt and its confidence halves every
//   ball_confidence_half_life seconds; it becomes invalid when the variance exceeds
//   max_ball_variance or the confidence drops below min_ball_confidence.
// - obstacles stay where they were reported (events carry no obstacle velocity); their
//   confidence halves every obstacle_confidence_half_life seconds; below obstacle_drop_below
//   they are dropped.
// - model confidence = 0.5^(age / confidence_half_life), age = now - stamp of the last event
//   (0 if no event was ever received).
// - state.active = false while fallen or penalised, or when nothing was heard from or seen of
//   the teammate for inactive_timeout seconds (age since max(last event, hint.last_observed)),
//   or before the first event. The default timeout is long (30 s) on purpose: under a tiny radio
//   budget silence is normal, and a robot that is silent and unseen for 30 s is most likely
//   removed from play (the GameController's penalty info would also say so).
//
// The self-as-seen model (what teammates believe about this robot) is the same delta applied to
// this robot's own *sent* events; model_drift() measures how wrong it is against LM, which the
// event policy uses to decide when to send.
#include <cstdint>
#include <limits>

#include "tacit/core/ball_physics.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

struct TeammateModelParams {
  double max_walk_speed = 0.25;                         ///< m/s (NAO walking speed)
  double max_turn_rate = 1.0;                           ///< rad/s
  double ball_deceleration = kDefaultBallDeceleration;  ///< m/s^2, same physics as Psi
  double ball_position_process_noise = 0.02;            ///< m^2/s variance growth
  double ball_confidence_stddev = 0.3;     ///< m: variance of a received ball from its confidence
  double max_ball_variance = 1.0;          ///< m^2: beyond, the predicted ball is invalid
  double min_ball_confidence = 0.05;       ///< below, the predicted ball is invalid
  double ball_confidence_half_life = 4.0;  ///< s
  double obstacle_confidence_half_life = 3.0;  ///< s
  double obstacle_drop_below = 0.05;
  double confidence_half_life = 10.0;  ///< s, model confidence
  double inactive_timeout = 30.0;      ///< s
  /// s: an event stamped up to this far ahead of the receiver's clock (the robots' match clocks
  /// differ by milliseconds) starts its prediction at its stamp, so that every receiver, and the
  /// sender's self as seen, hold the same model whatever their clock offsets. Further ahead (a
  /// broken clock) it counts as stamped now, so that it cannot freeze the model as "fresh".
  double max_stamp_lead = 0.5;
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// What this robot knows about teammate j beyond j's own events.
struct TeammatePrediction {
  bool has_walk_target = false;
  Vec2 walk_target;               ///< target of the role this robot computes for j
  RoleId role = kNoRole;          ///< that role (kNoRole: keep the model's role)
  double last_observed = kNever;  ///< when this robot last saw j (keeps j active), if known
};

/// What update_teammate_model() did with the event argument.
enum class TeammateUpdate : std::uint8_t {
  predicted,      ///< no event given: prediction only
  event_applied,  ///< the model was reset from the event and predicted to now
  event_stale,    ///< event older than the last one applied: ignored, prediction only
  event_invalid,  ///< event with non-finite values, wrong sender or bad confidence: ignored
};

/// A model of teammate `robot` before any event: inactive, confidence 0, invalid ball.
TeammateModel make_teammate_model(RobotId robot);

/// delta. Returns the model of the teammate at time `now`.
/// - `prev`: the model at prev.time (make_teammate_model() initially).
/// - `event`: an event received from the teammate since then, or nullptr.
/// An event is applied if it is from prev.robot, all its numbers are finite, its confidences are
/// in [0, 1] and its stamp is not older than prev.last_event; otherwise it is ignored (see
/// `status`). An event stamped after `now` (clock offset) is applied with zero prediction time.
/// `now` earlier than prev.time predicts nothing (the model is returned with time unchanged).
/// Throws std::invalid_argument if `now` is not finite, the hint's target is not finite or the
/// params are invalid.
TeammateModel update_teammate_model(const TeammateModel& prev, const TeamEvent* event, double now,
                                    const TeammatePrediction& hint,
                                    const TeammateModelParams& params,
                                    TeammateUpdate* status = nullptr);

/// True if `event` can be applied to a model of `robot` (sender, finiteness, confidences).
bool is_applicable_event(const TeamEvent& event, RobotId robot);

/// How wrong a model of this robot (the self-as-seen model) is against the local model.
struct ModelDrift {
  double pose_error = std::numeric_limits<double>::infinity();     ///< m
  double heading_error = std::numeric_limits<double>::infinity();  ///< rad, in [0, pi]
  /// m between the balls if both are valid; 0 if both invalid; +inf if exactly one is valid.
  double ball_error = 0.0;
  bool ball_validity_mismatch = false;
  double walk_target_error = std::numeric_limits<double>::infinity();  ///< m
  bool role_mismatch = false;
  bool fallen_mismatch = false;
  bool penalized_mismatch = false;
};

/// Compares `as_seen` (normally predicted to truth.time) with `truth`. A model that never got
/// an event (last_event == kNever) has infinite pose, heading and walk-target errors.
ModelDrift model_drift(const TeammateModel& as_seen, const LocalModel& truth);

/// The model the teammates hold of this robot: delta applied to this robot's own sent events.
class SelfAsSeen {
 public:
  /// Throws std::invalid_argument on robot < 1 or invalid params.
  SelfAsSeen(RobotId robot, const TeammateModelParams& params = {});

  /// Records an event this robot has just sent (and the teammates will receive) at `now`.
  /// Returns how it was applied (event_invalid for a foreign sender or bad values).
  TeammateUpdate on_sent(const TeamEvent& event, double now, const TeammatePrediction& hint = {});
  /// Predicts the model to `now` (what the teammates believe now).
  const TeammateModel& predict(double now, const TeammatePrediction& hint = {});
  /// predict(truth.time, hint) and model_drift() against `truth`.
  ModelDrift drift(const LocalModel& truth, const TeammatePrediction& hint = {});

  const TeammateModel& model() const { return model_; }

 private:
  TeammateModelParams params_;
  TeammateModel model_;
};

}  // namespace tacit
