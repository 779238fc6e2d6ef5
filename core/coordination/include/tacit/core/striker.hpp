#pragma once
// Who plays the ball: the striker as every robot of mode tacit resolves it from the shared state
// (B-Human's "active agent" by time to reach the ball, with stay and become thresholds).
//
// For each candidate — an available field player of the shared DWM — toward the team's ball (the
// one f merges from the same shared state, so as fresh as its freshest sighting):
//   time_to_ball = |t − p| / walk_speed + |angle from its heading to the ball| / turn_speed
//                  + no_ball_penalty      if it reported no ball (it has to find it first)
//                  − stay_bonus           if it holds the striker role (its record says so) and
//                                         sees the ball (a striker that lost it is not kept)
//                  − bonus                (a caller's extra margin, see below)
// with t = the ball moved back by `behind` toward the own goal's side (the striker's kick pose:
// behind the ball, facing the opponent goal). The striker is the candidate with the least time;
// ties go to the lower robot id. Every robot evaluates this on the same records, so they all
// pick the same striker. A robot whose own, fresh view makes it (or no longer makes it) the best
// says so at once with a priority event (TeamAgent, kReasonStriker), so the shared state catches
// up with the ball; that test gives the striker the team will pick an extra `event_margin` as
// its bonus, so a robot does not claim and release on every twitch of its estimate.
#include <optional>
#include <span>

#include "tacit/core/pose2.hpp"
#include "tacit/core/vec2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

struct StrikerParams {
  double walk_speed = 0.25;      ///< m/s, the same for every robot (the shared rule's NAO)
  double turn_speed = 1.0;       ///< rad/s
  double behind = 0.25;          ///< m: the kick pose behind the ball (TaskParams::striker_behind)
  double stay_bonus = 4.0;       ///< s off the time of the robot that holds the role
  double no_ball_penalty = 3.0;  ///< s added for a robot that reports no ball
  double event_margin = 2.0;     ///< s: how much a claim or release must win by (file comment)
  /// Throws std::invalid_argument naming the first bad field (speeds > 0, the rest >= 0).
  void validate() const;
};

/// One robot as the striker rule sees it.
struct StrikerCandidate {
  RobotId robot = 0;
  Pose2 pose;
  bool sees_ball = false;  ///< it reported a valid ball (else no_ball_penalty)
  Vec2 ball;               ///< the ball it is timed to
  bool holds_striker = false;
  double bonus = 0.0;  ///< s off its time (>= 0; the claim test's margin)
};

/// The time of `c` (file comment) toward the opponent goal at `opponent_goal`.
/// Precondition: finite pose and ball (not checked), valid params.
double time_to_ball(const StrikerCandidate& c, Vec2 opponent_goal, const StrikerParams& params);

/// The striker among `candidates` (least time, ties lower id); std::nullopt when there is none.
/// Candidates with a non-finite pose, ball or bonus are skipped. Throws std::invalid_argument on
/// invalid params.
std::optional<RobotId> choose_striker(std::span<const StrikerCandidate> candidates,
                                      Vec2 opponent_goal, const StrikerParams& params);

}  // namespace tacit
