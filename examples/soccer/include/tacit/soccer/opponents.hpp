#pragma once
// The scripted opponent team: the paper's asymmetric obstacles. Each opponent has an intent and
// a real area of interest - where it goes and where it kicks:
//  keeper         (player 1) on its goal line between ball and goal; clears the ball when it is
//                 in its penalty area and the keeper is the opponent nearest to it;
//  chaser         the upright field player nearest the ball (hysteresis chaser_hysteresis)
//                 goes to the ball and kicks towards our goal when within shoot_range of it,
//                 else clears it towards our half;
//  second chaser  (chasers = 2) the next nearest blocks second_chaser_gap goal-side of the ball;
//  defenders      the two players nearest their goal among the rest stand on the ball-goal line
//                 at defender_depth1 / defender_depth2 from their goal;
//  markers        the rest each mark one of our field robots (most advanced first), standing
//                 marking_gap from it towards the ball.
// Opponents see the true world (no perception model): they are scripted adversaries, not agents
// under test. Their heading is the direction of their intent (kick direction for the chaser,
// direction of motion while walking, else towards the ball). Deterministic: no randomness.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "tacit/soccer/sim_params.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit::soccer {

enum class OpponentRole : std::uint8_t { none, keeper, chaser, second_chaser, defender, marker };

const char* to_string(OpponentRole r);

struct OpponentIntent {
  OpponentRole role = OpponentRole::none;
  Vec2 target;           ///< where it goes (field frame)
  double heading = 0.0;  ///< direction of its area of interest (field frame, rad)
};

class OpponentTeam {
 public:
  /// Throws std::invalid_argument if params.validate() fails.
  explicit OpponentTeam(const SimParams& params);

  /// Fills `out` (one command per opponent, index = number - 1) for the current world state
  /// and updates intents(). Throws std::invalid_argument if out.size() differs from the
  /// opponent team size.
  void decide(const SoccerWorld& world, std::span<RobotCommand> out);

  /// Intent of every opponent after the last decide() (index = number - 1).
  std::span<const OpponentIntent> intents() const { return intents_; }

 private:
  /// Updates the chaser, fills order_ with the defenders / markers (nearest their goal first)
  /// and returns the second chaser (0: none).
  int select_roles(const SoccerWorld& world);

  SimParams params_;
  std::array<double, kMaxPlayers> dist_to_ball_{};  ///< scratch: opponent i's distance to the ball
  int chaser_ = 0;                                  ///< number of the current chaser, 0 = none
  std::vector<OpponentIntent> intents_;
  std::vector<int> order_;  ///< scratch
};

}  // namespace tacit::soccer
