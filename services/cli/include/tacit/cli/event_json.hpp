#pragma once
// The JSON form of a TeamEvent (docs/cli.md): keys are TeamEvent's field names; points are
// [x, y] in metres; `pose` is {"position": [x, y], "heading": rad}; `reasons` is an array of
// reason names; `game_state` a state name.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "tacit/core/world_types.hpp"

namespace tacit::cli {

/// Name of one EventReason bit ("periodic", "ball_found", ...); nullopt for an unknown bit.
std::optional<std::string_view> reason_name(std::uint16_t bit);
/// Bit of a reason name; nullopt if unknown.
std::optional<std::uint16_t> reason_from_name(std::string_view name);

/// "initial", "ready", "set", "playing", "finished"; nullopt for a value outside GameState.
std::optional<std::string_view> game_state_name(GameState s);
std::optional<GameState> game_state_from_name(std::string_view name);

/// Every field, in TeamEvent's order. Reason bits without a name are written as their integer
/// value (the codec never produces them).
nlohmann::ordered_json event_to_json(const TeamEvent& e);

/// Reads an event object at JSON path `path`. Every key is optional (missing keys keep
/// TeamEvent's defaults); unknown keys, wrong types, non-finite numbers, unknown reason or game
/// state names and integers outside int range throw InputError naming the path.
TeamEvent event_from_json(const nlohmann::json& v, const std::string& path);

}  // namespace tacit::cli
