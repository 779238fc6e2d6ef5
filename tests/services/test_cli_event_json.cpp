// The JSON form of a TeamEvent (in-process): names of reasons and game states, and
// event_from_json(event_to_json(e)) == e for every field.
#include <catch2/catch.hpp>

#include "tacit/cli/event_json.hpp"
#include "tacit/cli/json_input.hpp"
#include "tacit/core/codec.hpp"

using namespace tacit;
using namespace tacit::cli;

TEST_CASE("reason and game-state names are a bijection with the enum values") {
  int named = 0;
  for (int bit = 0; bit < 16; ++bit) {
    const auto mask = static_cast<std::uint16_t>(1u << bit);
    const auto name = reason_name(mask);
    if (!name) {
      CHECK((mask & kCodecKnownReasons) == 0);
      continue;
    }
    ++named;
    CHECK(reason_from_name(*name) == mask);
  }
  CHECK(named == 12);
  CHECK(reason_name(kReasonModelDrift) == "model_drift");
  CHECK(!reason_from_name("nope"));
  for (int s = 0; s <= 4; ++s) {
    const auto gs = static_cast<GameState>(s);
    REQUIRE(game_state_name(gs));
    CHECK(game_state_from_name(*game_state_name(gs)) == gs);
  }
  CHECK(game_state_name(GameState::set) == "set");
  CHECK(!game_state_name(static_cast<GameState>(9)));
}

TEST_CASE("event_to_json then event_from_json gives the same event") {
  TeamEvent e;
  e.sender = 5;
  e.stamp = 61.25;
  e.reasons = kReasonFallen | kReasonRecovered | kReasonPeriodic;
  e.game_state = GameState::ready;
  e.pose = {{-3.5, 2.125}, -2.5};
  e.pose_confidence = 0.75;
  e.velocity = {0.1, -0.2};
  e.walk_target = {-4.0, 0.0};
  e.role = 0;
  e.fallen = true;
  e.penalized = true;
  e.ball_valid = false;
  e.ball_position = {1.0, 1.0};
  e.ball_velocity = {0.0, -0.3};
  e.ball_confidence = 0.125;
  e.ball_age = 12.5;
  e.obstacles = {{{1.5, -1.5}, 0.5, 0.9}, {{-2.0, 2.5}, -3.0, 0.1}};
  const nlohmann::json j = nlohmann::json::parse(event_to_json(e).dump());
  CHECK(j["reasons"] == nlohmann::json::parse(R"(["periodic", "fallen", "recovered"])"));
  CHECK(j["game_state"] == "ready");
  const TeamEvent d = event_from_json(j, "event");
  CHECK(d.sender == e.sender);
  CHECK(d.stamp == e.stamp);
  CHECK(d.reasons == e.reasons);
  CHECK(d.game_state == e.game_state);
  CHECK(d.pose == e.pose);
  CHECK(d.pose_confidence == e.pose_confidence);
  CHECK(d.velocity == e.velocity);
  CHECK(d.walk_target == e.walk_target);
  CHECK(d.role == e.role);
  CHECK(d.fallen == e.fallen);
  CHECK(d.penalized == e.penalized);
  CHECK(d.ball_valid == e.ball_valid);
  CHECK(d.ball_position == e.ball_position);
  CHECK(d.ball_velocity == e.ball_velocity);
  CHECK(d.ball_confidence == e.ball_confidence);
  CHECK(d.ball_age == e.ball_age);
  REQUIRE(d.obstacles.size() == 2);
  CHECK(d.obstacles[1].position == e.obstacles[1].position);
  CHECK(d.obstacles[1].heading == e.obstacles[1].heading);
  CHECK(d.obstacles[1].confidence == e.obstacles[1].confidence);
}

TEST_CASE("an empty object is the default TeamEvent - errors name the JSON path") {
  const TeamEvent d = event_from_json(nlohmann::json::object(), "event");
  CHECK(d.sender == 0);
  CHECK(d.role == kNoRole);
  CHECK(d.game_state == GameState::playing);
  CHECK(d.obstacles.empty());
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"obstacles": [{"heading": "n"}]})"), "event"),
      "event.obstacles[0].heading: expected a number, got string");
  CHECK_THROWS_AS(event_from_json(nlohmann::json::parse(R"({"role": 1.5})"), "event"), InputError);
  CHECK_THROWS_AS(event_from_json(nlohmann::json::parse("[]"), "event"), InputError);
}
