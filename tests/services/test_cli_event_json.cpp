// The JSON form of a TeamEvent (in-process): names of reasons and game states, and
// event_from_json(event_to_json(e)) == e for every field (counter, acks and relays included).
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
  CHECK(named == 14);
  CHECK(reason_name(kReasonModelDrift) == "model_drift");
  CHECK(reason_name(kReasonStriker) == "striker");
  CHECK(reason_from_name("repair") == kReasonRepair);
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
  e.restart = true;
  e.loss = 0.3125;
  e.ball_valid = false;
  e.ball_position = {1.0, 1.0};
  e.ball_velocity = {0.0, -0.3};
  e.ball_confidence = 0.125;
  e.ball_age = 12.5;
  e.obstacles = {{{1.5, -1.5}, 0.5, 0.9}, {{-2.0, 2.5}, -3.0, 0.1}};
  e.counter = 9;
  e.acks = {3, kNoRecord, 9, 0};
  SharedRecord r;
  r.origin = 4;
  r.counter = 14;
  r.stamp = 60.5;
  r.pose = {{2.5, -1.25}, 3.0};
  r.walk_target = {1.0, -0.5};
  r.role = 3;
  r.fallen = true;
  r.penalized = false;
  r.restart = true;
  r.loss = 0.75;
  r.ball_valid = true;
  r.ball_position = {0.25, 0.75};
  r.ball_velocity = {-0.5, 0.125};
  r.ball_confidence = 0.625;
  e.relays = {r, SharedRecord{}};
  e.relays[1].origin = 1;
  e.relays[1].penalized = true;
  const nlohmann::json j = nlohmann::json::parse(event_to_json(e).dump());
  CHECK(j["reasons"] == nlohmann::json::parse(R"(["periodic", "fallen", "recovered"])"));
  CHECK(j["game_state"] == "ready");
  CHECK(j["acks"] == nlohmann::json::parse("[3, 15, 9, 0]"));
  CHECK(j["relays"][0] == nlohmann::json::parse(R"({"origin": 4, "counter": 14, "stamp": 60.5,
      "pose": {"position": [2.5, -1.25], "heading": 3.0}, "walk_target": [1.0, -0.5],
      "role": 3, "fallen": true, "penalized": false, "restart": true, "loss": 0.75,
      "ball_valid": true, "ball_position": [0.25, 0.75], "ball_velocity": [-0.5, 0.125],
      "ball_confidence": 0.625})"));
  CHECK(j["loss"] == 0.3125);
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
  CHECK(d.restart == e.restart);
  CHECK(d.loss == e.loss);
  CHECK(d.ball_valid == e.ball_valid);
  CHECK(d.ball_position == e.ball_position);
  CHECK(d.ball_velocity == e.ball_velocity);
  CHECK(d.ball_confidence == e.ball_confidence);
  CHECK(d.ball_age == e.ball_age);
  REQUIRE(d.obstacles.size() == 2);
  CHECK(d.obstacles[1].position == e.obstacles[1].position);
  CHECK(d.obstacles[1].heading == e.obstacles[1].heading);
  CHECK(d.obstacles[1].confidence == e.obstacles[1].confidence);
  CHECK(d.counter == e.counter);
  CHECK(d.acks == e.acks);
  CHECK(d.relays == e.relays);
  // Keys are written in TeamEvent's order.
  std::vector<std::string> keys;
  const nlohmann::ordered_json written = event_to_json(e);
  for (const auto& [key, value] : written.items()) keys.push_back(key);
  std::string joined;
  for (const std::string& key : keys) joined += key + " ";
  CHECK(joined ==
        "sender stamp reasons game_state pose pose_confidence velocity walk_target role fallen "
        "penalized restart loss ball_valid ball_position ball_velocity ball_confidence ball_age "
        "obstacles counter acks relays ");
  // A relay's keys, in SharedRecord's order.
  keys.clear();
  for (const auto& [key, value] : written["relays"][0].items()) keys.push_back(key);
  CHECK(keys == std::vector<std::string>{"origin", "counter", "stamp", "pose", "walk_target",
                                         "role", "fallen", "penalized", "restart", "loss",
                                         "ball_valid", "ball_position", "ball_velocity",
                                         "ball_confidence"});
}

TEST_CASE("an empty object is the default TeamEvent - errors name the JSON path") {
  const TeamEvent d = event_from_json(nlohmann::json::object(), "event");
  CHECK(d.sender == 0);
  CHECK(d.role == kNoRole);
  CHECK(d.game_state == GameState::playing);
  CHECK(d.obstacles.empty());
  CHECK(d.counter == 0);
  CHECK(d.acks.empty());
  CHECK(d.relays.empty());
  CHECK(event_from_json(nlohmann::json::parse(R"({"relays": [{}]})"), "event").relays.at(0) ==
        SharedRecord{});
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"relays": [{"origin": 2, "orign": 1}]})"), "event"),
      "event.relays[0]: unknown key 'orign'");
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"relays": [{"pose": {"heading": "x"}}]})"),
                      "event"),
      "event.relays[0].pose.heading: expected a number, got string");
  // loss is read like every other number: a string, a bool or null is refused, naming the path.
  CHECK(event_from_json(nlohmann::json::parse(R"({"loss": 0.5})"), "event").loss == 0.5);
  CHECK(event_from_json(nlohmann::json::parse(R"({"loss": 2})"), "event").loss == 2.0);
  CHECK(event_from_json(nlohmann::json::parse(R"({"relays": [{"loss": -1}]})"), "event")
            .relays.at(0)
            .loss == -1.0);
  CHECK_THROWS_WITH(event_from_json(nlohmann::json::parse(R"({"loss": "high"})"), "event"),
                    "event.loss: expected a number, got string");
  CHECK_THROWS_WITH(event_from_json(nlohmann::json::parse(R"({"loss": null})"), "event"),
                    Catch::Contains("event.loss: expected a number"));
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"relays": [{"loss": true}]})"), "event"),
      Catch::Contains("event.relays[0].loss: expected a number"));
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"relays": [{"ball_valid": 1}]})"), "event"),
      Catch::Contains("event.relays[0].ball_valid"));
  CHECK_THROWS_WITH(event_from_json(nlohmann::json::parse(R"({"acks": [1, 256]})"), "event"),
                    Catch::Contains("event.acks[1]: 256 is not in [0, 255]"));
  CHECK_THROWS_WITH(event_from_json(nlohmann::json::parse(R"({"acks": [1.5]})"), "event"),
                    Catch::Contains("event.acks[0]"));
  CHECK_THROWS_WITH(event_from_json(nlohmann::json::parse(R"({"counter": -1})"), "event"),
                    Catch::Contains("event.counter: -1 is not in [0, 255]"));
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"relays": [{"counter": 300}]})"), "event"),
      Catch::Contains("event.relays[0].counter"));
  CHECK_THROWS_AS(event_from_json(nlohmann::json::parse(R"({"relays": {}})"), "event"), InputError);
  CHECK_THROWS_AS(event_from_json(nlohmann::json::parse(R"({"acks": 3})"), "event"), InputError);
  CHECK_THROWS_WITH(
      event_from_json(nlohmann::json::parse(R"({"obstacles": [{"heading": "n"}]})"), "event"),
      "event.obstacles[0].heading: expected a number, got string");
  CHECK_THROWS_AS(event_from_json(nlohmann::json::parse(R"({"role": 1.5})"), "event"), InputError);
  CHECK_THROWS_AS(event_from_json(nlohmann::json::parse("[]"), "event"), InputError);
}
