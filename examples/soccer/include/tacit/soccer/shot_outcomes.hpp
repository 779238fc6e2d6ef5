#pragma once
// What became of the opponents' shots on target (RobotBody::shots): after each one, the first of
//   goal                the ball entered our goal (nobody of ours touched it on the way)
//   stopped_by[r]       one of our robots touched it first; r = the role that robot held (its
//                       recorded role of the tick, index = tacit::Role value), kRoleCount = no
//                       role (a fallen robot, one without an assignment)
//   played_by_opponent  an opponent kicked it again first (a rebound, a second shot)
//   out                 the ball left the field (referee placement)
//   rolled_dead         it rolled to a stop (slower than kDeadBallSpeed) untouched
//   interrupted         play stopped otherwise (half time, a state change)
// Our robot that touched the ball is the one of ours nearest to it in the step in which
// `ball().last_touch` turns to our side.
#include <array>
#include <span>
#include <vector>

#include "tacit/core/roles.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit::soccer {

/// Below this speed (m/s) an untouched shot counts as rolled dead.
inline constexpr double kDeadBallSpeed = 0.05;

struct ShotOutcomes {
  int shots = 0;  ///< opponent shots on target followed (equals MatchResult::shots_against)
  int goal = 0;
  std::array<int, kRoleCount + 1> stopped_by{};  ///< index Role value; kRoleCount = no role
  int played_by_opponent = 0;
  int out = 0;
  int rolled_dead = 0;
  int interrupted = 0;
  /// Shots still pending when the match ended (0 or 1).
  int pending = 0;
};

/// Follows the opponents' shots of one match; call after_step() after every SoccerWorld::step().
class ShotTracker {
 public:
  /// `own_roles[i]`: the role robot i + 1 of our team held during the step (RoleId, kNoRole for
  /// none). Precondition: own_roles.size() == world.robots(Side::own).size().
  void after_step(const SoccerWorld& world, std::span<const RoleId> own_roles);
  /// The outcomes so far (pending = 1 while a shot is still rolling).
  ShotOutcomes outcomes() const;

 private:
  ShotOutcomes counts_;
  std::vector<int> shots_seen_;  ///< per opponent robot: its shots counter last step
  bool pending_ = false;
};

}  // namespace tacit::soccer
