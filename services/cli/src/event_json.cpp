#include "tacit/cli/event_json.hpp"

#include <array>
#include <limits>
#include <utility>

#include "tacit/cli/json_input.hpp"

namespace tacit::cli {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::array<std::pair<std::uint16_t, std::string_view>, 12> kReasonNames = {{
    {kReasonPeriodic, "periodic"},
    {kReasonBallFound, "ball_found"},
    {kReasonBallLost, "ball_lost"},
    {kReasonGameState, "game_state"},
    {kReasonRoleChange, "role_change"},
    {kReasonFallen, "fallen"},
    {kReasonPenalized, "penalized"},
    {kReasonModelDrift, "model_drift"},
    {kReasonBallMoved, "ball_moved"},
    {kReasonRecovered, "recovered"},
    {kReasonHello, "hello"},
    {kReasonAnswer, "answer"},
}};

constexpr std::array<std::pair<GameState, std::string_view>, 5> kGameStateNames = {{
    {GameState::initial, "initial"},
    {GameState::ready, "ready"},
    {GameState::set, "set"},
    {GameState::playing, "playing"},
    {GameState::finished, "finished"},
}};

constexpr long long kIntMin = std::numeric_limits<int>::min();
constexpr long long kIntMax = std::numeric_limits<int>::max();

}  // namespace

std::optional<std::string_view> reason_name(std::uint16_t bit) {
  for (const auto& [b, name] : kReasonNames) {
    if (b == bit) return name;
  }
  return std::nullopt;
}

std::optional<std::uint16_t> reason_from_name(std::string_view name) {
  for (const auto& [b, n] : kReasonNames) {
    if (n == name) return b;
  }
  return std::nullopt;
}

std::optional<std::string_view> game_state_name(GameState s) {
  for (const auto& [g, name] : kGameStateNames) {
    if (g == s) return name;
  }
  return std::nullopt;
}

std::optional<GameState> game_state_from_name(std::string_view name) {
  for (const auto& [g, n] : kGameStateNames) {
    if (n == name) return g;
  }
  return std::nullopt;
}

ordered_json event_to_json(const TeamEvent& e) {
  ordered_json reasons = ordered_json::array();
  for (int bit = 0; bit < 16; ++bit) {
    const auto mask = static_cast<std::uint16_t>(1u << bit);
    if ((e.reasons & mask) == 0) continue;
    if (const auto name = reason_name(mask)) {
      reasons.push_back(std::string(*name));
    } else {
      reasons.push_back(mask);
    }
  }
  ordered_json j;
  j["sender"] = e.sender;
  j["stamp"] = e.stamp;
  j["reasons"] = std::move(reasons);
  if (const auto name = game_state_name(e.game_state)) {
    j["game_state"] = std::string(*name);
  } else {
    j["game_state"] = static_cast<int>(e.game_state);
  }
  j["pose"] = {{"position", to_json(e.pose.position)}, {"heading", e.pose.heading}};
  j["pose_confidence"] = e.pose_confidence;
  j["velocity"] = to_json(e.velocity);
  j["walk_target"] = to_json(e.walk_target);
  j["role"] = e.role;
  j["fallen"] = e.fallen;
  j["penalized"] = e.penalized;
  j["ball_valid"] = e.ball_valid;
  j["ball_position"] = to_json(e.ball_position);
  j["ball_velocity"] = to_json(e.ball_velocity);
  j["ball_confidence"] = e.ball_confidence;
  j["ball_age"] = e.ball_age;
  ordered_json obstacles = ordered_json::array();
  for (const EventObstacle& o : e.obstacles) {
    obstacles.push_back(ordered_json{
        {"position", to_json(o.position)}, {"heading", o.heading}, {"confidence", o.confidence}});
  }
  j["obstacles"] = std::move(obstacles);
  return j;
}

TeamEvent event_from_json(const json& v, const std::string& path) {
  ObjectReader r(v, path);
  TeamEvent e;
  auto number = [&](std::string_view key, double& out) {
    if (const json* x = r.optional(key)) out = as_number(*x, r.path_of(key));
  };
  auto point = [&](std::string_view key, Vec2& out) {
    if (const json* x = r.optional(key)) out = as_vec2(*x, r.path_of(key));
  };
  auto flag = [&](std::string_view key, bool& out) {
    if (const json* x = r.optional(key)) out = as_bool(*x, r.path_of(key));
  };
  if (const json* x = r.optional("sender")) {
    e.sender = static_cast<int>(as_integer(*x, r.path_of("sender"), kIntMin, kIntMax));
  }
  number("stamp", e.stamp);
  if (const json* x = r.optional("reasons")) {
    const std::string p = r.path_of("reasons");
    const json& a = as_array(*x, p);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string item = p + "[" + std::to_string(i) + "]";
      const std::string name = as_string(a[i], item);
      const auto bit = reason_from_name(name);
      if (!bit) throw InputError(item + ": unknown reason '" + name + "'");
      e.reasons = static_cast<std::uint16_t>(e.reasons | *bit);
    }
  }
  if (const json* x = r.optional("game_state")) {
    const std::string p = r.path_of("game_state");
    const std::string name = as_string(*x, p);
    const auto gs = game_state_from_name(name);
    if (!gs) throw InputError(p + ": unknown game state '" + name + "'");
    e.game_state = *gs;
  }
  if (const json* x = r.optional("pose")) {
    ObjectReader pose(*x, r.path_of("pose"));
    if (const json* p = pose.optional("position")) {
      e.pose.position = as_vec2(*p, pose.path_of("position"));
    }
    if (const json* h = pose.optional("heading")) {
      e.pose.heading = as_number(*h, pose.path_of("heading"));
    }
    pose.finish();
  }
  number("pose_confidence", e.pose_confidence);
  point("velocity", e.velocity);
  point("walk_target", e.walk_target);
  if (const json* x = r.optional("role")) {
    e.role = static_cast<int>(as_integer(*x, r.path_of("role"), kIntMin, kIntMax));
  }
  flag("fallen", e.fallen);
  flag("penalized", e.penalized);
  flag("ball_valid", e.ball_valid);
  point("ball_position", e.ball_position);
  point("ball_velocity", e.ball_velocity);
  number("ball_confidence", e.ball_confidence);
  number("ball_age", e.ball_age);
  if (const json* x = r.optional("obstacles")) {
    const std::string p = r.path_of("obstacles");
    const json& a = as_array(*x, p);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ObjectReader o(a[i], p + "[" + std::to_string(i) + "]");
      EventObstacle ob;
      if (const json* y = o.optional("position")) ob.position = as_vec2(*y, o.path_of("position"));
      if (const json* y = o.optional("heading")) ob.heading = as_number(*y, o.path_of("heading"));
      if (const json* y = o.optional("confidence")) {
        ob.confidence = as_number(*y, o.path_of("confidence"));
      }
      o.finish();
      e.obstacles.push_back(ob);
    }
  }
  r.finish();
  return e;
}

}  // namespace tacit::cli
