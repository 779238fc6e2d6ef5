#pragma once
// When a robot sends a team event.
//
//  - FixedRatePolicy: the paper's baseline ("fixed-rate coordination"): every robot sends every
//    T seconds, T chosen so the team budget lasts the match: T = match_duration·N / budget.
//  - EventPolicy: sends when something teammates need to know happened (the paper's events, and
//    B-Human's "send when a teammate would notice a change"). detect_events() turns two
//    consecutive snapshots into EventReason bits; EventPolicy latches them until they are sent
//    and debounces normal-priority reasons (minimum interval between own sends, B-Human: 1 s).
//
// Reason priorities (priority_of):
//   priority: game state change (whistle), fallen, penalised, recovered, ball found after being
//             lost for at least T, hello, answer, striker claim/release — they change what the
//             team should do, so they bypass the debounce and may use the budget's priority
//             reserve (budget.hpp);
//   normal:   periodic, ball lost, own role change / teammates' role for me wrong, model drift
//             (pose), ball prediction drift, repair (teammates lack records this robot holds).
// Whether the budget allows the send is the BudgetManager's decision (budget.hpp), not this one.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "tacit/core/world_types.hpp"

namespace tacit {

enum class Priority : int { normal = 0, priority = 1 };

/// "normal" / "priority".
std::string_view to_string(Priority p);

/// Priority of one reason bit (list in the file comment). kReasonNone and unknown bits: normal.
Priority priority_of(EventReason reason);
/// priority if any bit of `reasons` is a priority reason, else normal.
Priority priority_of_mask(std::uint16_t reasons);
/// Lower-case name of one reason bit ("ball_found", "model_drift", ...); "none" for kReasonNone,
/// "unknown" for any other value.
std::string_view to_string(EventReason reason);
/// Names of the set bits joined by '|', in bit order ("none" when empty).
std::string describe_reasons(std::uint16_t reasons);

/// Thresholds of the event policy.
struct EventParams {
  double min_interval = 1.0;           ///< s between own sends for normal reasons (B-Human 1 s)
  double priority_min_interval = 0.0;  ///< s between sends for priority reasons (0: no debounce)
  double ball_found_after = 3.0;       ///< T (s): the ball must have been lost this long
  double pose_drift_threshold = 0.3;   ///< m: teammates' model of my pose off by more (B-Human)
  double ball_drift_threshold = 0.5;   ///< m: teammates' ball prediction off by more
  /// Reasons detect_events() results are not latched for (EventReason bits; raise() still
  /// latches them): a mode that learns of these changes another way, or does not need them.
  std::uint16_t ignored_reasons = kReasonNone;
};

/// Throws std::invalid_argument for negative or non-finite values.
void validate(const EventParams& params);

/// What the policy looks at in one tick. The drift numbers come from comparing the LM with the
/// model teammates hold of this robot (δ applied to its own sent events; core/world).
struct EventSnapshot {
  double time = 0.0;  ///< match time (s)
  GameState game_state = GameState::initial;
  RoleId role = kNoRole;  ///< role this robot holds now
  bool fallen = false;
  bool penalized = false;
  bool ball_valid = false;     ///< LM ball valid
  double pose_drift = 0.0;     ///< m: |self-as-seen pose − LM pose|
  double ball_drift = 0.0;     ///< m: |self-as-seen ball − LM ball| (used only if ball_valid)
  bool role_mismatch = false;  ///< teammates believe I hold another role
};

/// Snapshot from the LM plus the inputs the LM does not hold.
EventSnapshot make_snapshot(const LocalModel& lm, GameState game_state, RoleId role,
                            double pose_drift, double ball_drift, bool role_mismatch);

/// Reasons that hold at `now` given the previous snapshot (nullptr on the first tick: only the
/// level conditions — drifts, role mismatch — can hold then). `ball_lost_since` is the time the
/// ball became invalid (kNever if unknown: then "ball found" does not fire).
///   game state differs                         → kReasonGameState
///   role differs, or role_mismatch             → kReasonRoleChange
///   fallen false→true / penalised false→true   → kReasonFallen / kReasonPenalized
///   fallen or penalised true→false             → kReasonRecovered
///   ball valid→invalid                         → kReasonBallLost
///   ball invalid→valid and now − ball_lost_since >= ball_found_after → kReasonBallFound
///   pose_drift > pose_drift_threshold          → kReasonModelDrift
///   ball_valid and ball_drift > ball_drift_threshold → kReasonBallMoved
/// NaN drifts count as "not above the threshold".
std::uint16_t detect_events(const EventSnapshot* previous, const EventSnapshot& now,
                            double ball_lost_since, const EventParams& params);

struct EventDecision {
  std::uint16_t reasons = kReasonNone;   ///< latched reasons since the last send
  Priority priority = Priority::normal;  ///< priority_of_mask(reasons)
  bool send = false;                     ///< reasons != 0 and the debounce allows a send now
};

/// Stateful event policy of one robot: keeps the previous snapshot, the time the ball was lost,
/// the latched reasons and the time of the last own send.
class EventPolicy {
 public:
  /// Throws std::invalid_argument if params are invalid.
  explicit EventPolicy(const EventParams& params = {});

  /// Feeds the snapshot of this tick. Precondition: finite time, not earlier than the previous
  /// snapshot's (throws std::invalid_argument otherwise, state unchanged).
  EventDecision update(const EventSnapshot& now);

  /// The event went out at `now`: clears the latched reasons and restarts the debounce.
  void on_sent(double now);

  /// Latches `reasons` raised outside the snapshot (kReasonHello on the first tick after a
  /// start, kReasonAnswer when a teammate's hello arrives); sent with the next decision.
  void raise(std::uint16_t reasons) { pending_ |= reasons; }

  std::uint16_t pending() const { return pending_; }
  double last_sent() const { return last_sent_; }
  double ball_lost_since() const { return ball_lost_since_; }
  const EventParams& params() const { return params_; }

 private:
  EventParams params_;
  std::optional<EventSnapshot> previous_;
  std::uint16_t pending_ = kReasonNone;
  double last_sent_ = kNever;
  double ball_lost_since_ = kNever;
};

/// The fixed-rate baseline: sends at phase + k·period, k = 0, 1, …, at most max_sends times.
/// A late send (tick granularity, or time spent penalised) does not cause a burst: missed slots
/// are skipped.
class FixedRatePolicy {
 public:
  /// Throws std::invalid_argument unless period > 0, phase >= 0 (both finite), max_sends >= 0.
  FixedRatePolicy(double period, double phase, int max_sends);

  /// The baseline for robot `robot_index` (0..team_size−1) of a team sharing `team_budget`
  /// packets over `match_duration` seconds: period T = match_duration·team_size/team_budget,
  /// phase = T·robot_index/team_size (sends spread evenly over the team), max_sends = the robot's
  /// integer share ⌊B/N⌋ + (robot_index < B mod N) — the shares sum to exactly B, so the team
  /// never exceeds the budget. Throws std::invalid_argument on non-positive duration, size or
  /// budget, or an index out of range.
  static FixedRatePolicy for_budget(double match_duration, int team_size, int team_budget,
                                    int robot_index);

  /// True if a send is due at `now` (and the share is not used up).
  bool due(double now) const;
  /// Records a send at `now`; the next slot is the first one after `now`.
  void on_sent(double now);

  double period() const { return period_; }
  double phase() const { return phase_; }
  int max_sends() const { return max_sends_; }
  int sent() const { return sent_; }
  /// Time of the next slot (+inf once max_sends are used).
  double next_due() const;

 private:
  double period_;
  double phase_;
  int max_sends_;
  int sent_ = 0;
  long long next_slot_ = 0;
};

}  // namespace tacit
