#include "tacit/core/coordination_mode.hpp"

#include <array>

namespace tacit {

namespace {
constexpr std::array<std::string_view, 6> kNames = {"fixed",      "event",   "event-vd",
                                                    "event-elvd", "perfect", "tacit"};
}

std::string_view to_string(CoordinationMode mode) {
  const auto i = static_cast<std::size_t>(mode);
  return i < kNames.size() ? kNames[i] : "invalid";
}

std::optional<CoordinationMode> mode_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) return static_cast<CoordinationMode>(i);
  return std::nullopt;
}

const std::vector<CoordinationMode>& all_coordination_modes() {
  static const std::vector<CoordinationMode> modes = {
      CoordinationMode::fixed,      CoordinationMode::event,   CoordinationMode::event_vd,
      CoordinationMode::event_elvd, CoordinationMode::perfect, CoordinationMode::tacit};
  return modes;
}

ModeTraits traits_of(CoordinationMode mode) {
  ModeTraits t;
  switch (mode) {
    case CoordinationMode::fixed:
      t.send = SendPolicy::fixed_rate;
      break;
    case CoordinationMode::event:
      break;
    case CoordinationMode::event_vd:
      t.generator = PositionGenerator::point_voronoi;
      break;
    case CoordinationMode::event_elvd:
      t.generator = PositionGenerator::elvd;
      break;
    case CoordinationMode::perfect:
      t.send = SendPolicy::every_tick;
      t.generator = PositionGenerator::elvd;
      t.inputs = CoordinationInputs::shared_events;  // every state shared: coordinate on it
      break;
    case CoordinationMode::tacit:
      t.generator = PositionGenerator::elvd;
      t.inputs = CoordinationInputs::shared_records;
      t.local_targets = true;
      t.striker_claims = true;
      t.shot_line_jolly = true;
      break;
  }
  return t;
}

}  // namespace tacit
