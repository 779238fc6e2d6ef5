#pragma once
// The coordination modes of the experiment: the paper's four configurations, the
// perfect-communication lower bound, and tacit's own best configuration.
#include <optional>
#include <string_view>
#include <vector>

#include "tacit/core/coordinate.hpp"

namespace tacit {

enum class CoordinationMode : int {
  fixed = 0,       ///< paper 1: fixed-rate sends, no Voronoi
  event = 1,       ///< paper 2: event-based sends, no Voronoi (the paper's baseline)
  event_vd = 2,    ///< paper 3: event-based + point Voronoi diagram
  event_elvd = 3,  ///< paper 4: event-based + ELVD with asymmetric obstacles
  perfect = 4,     ///< unlimited lossless communication, every tick (lower bound)
  tacit = 5,       ///< tacit's best: event-elvd + consistent inputs (see team_agent.hpp)
};

/// Which position generator V a mode uses.
enum class PositionGenerator : int { none = 0, point_voronoi = 1, elvd = 2 };

/// When a robot sends a team event.
enum class SendPolicy : int {
  fixed_rate = 0,  ///< FixedRatePolicy: every T seconds, T chosen so the budget lasts the match
  events = 1,      ///< EventPolicy + BudgetManager: when teammates would notice a change
  every_tick = 2,  ///< every cognition tick, no budget (perfect communication)
};

/// What a robot coordinates on (the inputs of its auction).
enum class CoordinationInputs : int {
  /// The paper's scheme: its own LM for itself, teammates predicted toward the targets this
  /// robot computes for them, its own persistence state. Robots solve different auctions.
  private_models = 0,
  /// Every robot as its teammates decode its events (self as seen, teammates predicted from
  /// their own events alone, persistence from reported roles): the same auction on every robot
  /// that heard the same events. A lost event is not repaired.
  shared_events = 1,
  /// As shared_events, but on the team table (team_table.hpp): each robot's newest record,
  /// direct or relayed by a teammate, so a lost event is repaired by the next packet that
  /// relays it. The records carry no obstacles: V and W do not enter the auction, they place
  /// the robot (local_targets).
  shared_records = 2,
};

/// What a mode switches on.
struct ModeTraits {
  SendPolicy send = SendPolicy::events;
  PositionGenerator generator = PositionGenerator::none;
  Method method = Method::greedy;  ///< Φ
  CoordinationInputs inputs = CoordinationInputs::private_models;
  /// With shared inputs: Φ on the shared inputs decides the role (so every robot computes the
  /// same assignment), but the robot walks to its task's target computed on its private DWM
  /// (its fresh LM merged with the teammates' models), refined toward V's nearest node of the
  /// private DWM: the shared state is as old as the last events, and a defender placed by a
  /// seconds-old ball stands in the wrong place.
  bool local_targets = false;
  /// The robot truly at the ball claims the striker role (striker.hpp); with shared inputs only.
  bool striker_claims = false;
  /// In defence the jolly blocks the shot line (TaskParams::defend_jolly_gap); without it the
  /// gap is 0: SPQR's forward jolly, the paper's roles.
  bool shot_line_jolly = false;

  bool shared() const { return inputs != CoordinationInputs::private_models; }
  bool budgeted() const { return send != SendPolicy::every_tick; }
};

/// "fixed", "event", "event-vd", "event-elvd", "perfect", "tacit".
std::string_view to_string(CoordinationMode mode);
/// Inverse of to_string; std::nullopt for any other text.
std::optional<CoordinationMode> mode_from_string(std::string_view name);
/// All modes in the order above.
const std::vector<CoordinationMode>& all_coordination_modes();
/// The traits of a mode (table in docs/architecture.md).
ModeTraits traits_of(CoordinationMode mode);

}  // namespace tacit
