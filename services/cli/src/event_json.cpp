#include "tacit/cli/event_json.hpp"

#include <array>
#include <limits>
#include <utility>

#include "tacit/cli/json_input.hpp"

namespace tacit::cli {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::array<std::pair<std::uint16_t, std::string_view>, 14> kReasonNames = {{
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
    {kReasonStriker, "striker"},
    {kReasonRepair, "repair"},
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
constexpr long long kU8Max = std::numeric_limits<std::uint8_t>::max();

ordered_json pose_to_json(const Pose2& p) {
  return {{"position", to_json(p.position)}, {"heading", p.heading}};
}

ordered_json record_to_json(const SharedRecord& r) {
  ordered_json j;
  j["origin"] = r.origin;
  j["counter"] = r.counter;
  j["stamp"] = r.stamp;
  j["pose"] = pose_to_json(r.pose);
  j["walk_target"] = to_json(r.walk_target);
  j["role"] = r.role;
  j["fallen"] = r.fallen;
  j["penalized"] = r.penalized;
  j["restart"] = r.restart;
  j["loss"] = r.loss;
  j["ball_valid"] = r.ball_valid;
  j["ball_position"] = to_json(r.ball_position);
  j["ball_velocity"] = to_json(r.ball_velocity);
  j["ball_confidence"] = r.ball_confidence;
  return j;
}

// {"position": [x, y], "heading": h}, both optional.
void read_pose(const json& v, const std::string& path, Pose2& out) {
  ObjectReader pose(v, path);
  if (const json* p = pose.optional("position")) {
    out.position = as_vec2(*p, pose.path_of("position"));
  }
  if (const json* h = pose.optional("heading")) {
    out.heading = as_number(*h, pose.path_of("heading"));
  }
  pose.finish();
}

std::uint8_t as_u8(const json& v, const std::string& path) {
  return static_cast<std::uint8_t>(as_integer(v, path, 0, kU8Max));
}

SharedRecord record_from_json(const json& v, const std::string& path) {
  ObjectReader r(v, path);
  SharedRecord out;
  auto number = [&](std::string_view key, double& dst) {
    if (const json* x = r.optional(key)) dst = as_number(*x, r.path_of(key));
  };
  auto point = [&](std::string_view key, Vec2& dst) {
    if (const json* x = r.optional(key)) dst = as_vec2(*x, r.path_of(key));
  };
  auto flag = [&](std::string_view key, bool& dst) {
    if (const json* x = r.optional(key)) dst = as_bool(*x, r.path_of(key));
  };
  if (const json* x = r.optional("origin")) {
    out.origin = static_cast<int>(as_integer(*x, r.path_of("origin"), kIntMin, kIntMax));
  }
  if (const json* x = r.optional("counter")) out.counter = as_u8(*x, r.path_of("counter"));
  number("stamp", out.stamp);
  if (const json* x = r.optional("pose")) read_pose(*x, r.path_of("pose"), out.pose);
  point("walk_target", out.walk_target);
  if (const json* x = r.optional("role")) {
    out.role = static_cast<int>(as_integer(*x, r.path_of("role"), kIntMin, kIntMax));
  }
  flag("fallen", out.fallen);
  flag("penalized", out.penalized);
  flag("restart", out.restart);
  number("loss", out.loss);
  flag("ball_valid", out.ball_valid);
  point("ball_position", out.ball_position);
  point("ball_velocity", out.ball_velocity);
  number("ball_confidence", out.ball_confidence);
  r.finish();
  return out;
}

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
  j["pose"] = pose_to_json(e.pose);
  j["pose_confidence"] = e.pose_confidence;
  j["velocity"] = to_json(e.velocity);
  j["walk_target"] = to_json(e.walk_target);
  j["role"] = e.role;
  j["fallen"] = e.fallen;
  j["penalized"] = e.penalized;
  j["restart"] = e.restart;
  j["loss"] = e.loss;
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
  j["counter"] = e.counter;
  ordered_json acks = ordered_json::array();
  for (std::uint8_t a : e.acks) acks.push_back(a);
  j["acks"] = std::move(acks);
  ordered_json relays = ordered_json::array();
  for (const SharedRecord& r : e.relays) relays.push_back(record_to_json(r));
  j["relays"] = std::move(relays);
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
  if (const json* x = r.optional("pose")) read_pose(*x, r.path_of("pose"), e.pose);
  number("pose_confidence", e.pose_confidence);
  point("velocity", e.velocity);
  point("walk_target", e.walk_target);
  if (const json* x = r.optional("role")) {
    e.role = static_cast<int>(as_integer(*x, r.path_of("role"), kIntMin, kIntMax));
  }
  flag("fallen", e.fallen);
  flag("penalized", e.penalized);
  flag("restart", e.restart);
  number("loss", e.loss);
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
  if (const json* x = r.optional("counter")) e.counter = as_u8(*x, r.path_of("counter"));
  if (const json* x = r.optional("acks")) {
    const std::string p = r.path_of("acks");
    const json& a = as_array(*x, p);
    for (std::size_t i = 0; i < a.size(); ++i) {
      e.acks.push_back(as_u8(a[i], p + "[" + std::to_string(i) + "]"));
    }
  }
  if (const json* x = r.optional("relays")) {
    const std::string p = r.path_of("relays");
    const json& a = as_array(*x, p);
    for (std::size_t i = 0; i < a.size(); ++i) {
      e.relays.push_back(record_from_json(a[i], p + "[" + std::to_string(i) + "]"));
    }
  }
  r.finish();
  return e;
}

}  // namespace tacit::cli
