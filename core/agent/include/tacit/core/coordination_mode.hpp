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

/// What a mode switches on.
struct ModeTraits {
  bool fixed_rate = false;  ///< FixedRatePolicy instead of EventPolicy
  bool every_tick = false;  ///< send every tick, no budget (perfect)
  PositionGenerator generator = PositionGenerator::none;
  Method method = Method::greedy;  ///< Φ
  /// Coordinate on the inputs every teammate has: own state as teammates model it (self-as-seen)
  /// instead of the private LM, and persistence from the roles reported in events.
  bool consistent_inputs = false;
  /// With consistent inputs: Φ on the shared inputs decides the role (so every robot computes
  /// the same assignment), but the robot walks to its task's target computed on its private
  /// DWM (its fresh LM merged with the teammates' models): the shared state is as old as the
  /// last events, and a defender placed by a seconds-old ball stands in the wrong place.
  bool local_targets = false;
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
