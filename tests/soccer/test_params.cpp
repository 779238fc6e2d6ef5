// SimParams from YAML (sim_params_yaml.hpp): the defaults round-trip, values are set, and every
// bad file is refused with FILE:LINE:COLUMN, the key and the reason.
#include <catch2/catch.hpp>
#include <string>

#include "tacit/soccer/sim_params_yaml.hpp"

using namespace tacit::soccer;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_sim_params(text, "p.yaml");
  } catch (const SimParamsError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the defaults written out read back to the same parameters") {
  const std::string text = sim_params_yaml(SimParams{});
  const SimParams back = parse_sim_params(text, "defaults.yaml");
  REQUIRE(sim_params_yaml(back) == text);
  REQUIRE(text.find("skills:\n  shot_range: 4.5\n") != std::string::npos);
  REQUIRE(text.find("perception:\n  camera_half_fov: 0.524\n") != std::string::npos);
  // An empty file is the defaults.
  REQUIRE(sim_params_yaml(parse_sim_params("", "empty.yaml")) == text);
}

TEST_CASE("a params file sets fields of every kind and keeps the rest") {
  const SimParams p = parse_sim_params(
      "own_players: 5\nperception:\n  camera_half_fov: 3.14159\n  obstacle_range: 11\n"
      "penalty:\n  enabled: false\nskills:\n  shot_speed: 3.25\n",
      "p.yaml");
  REQUIRE(p.own_players == 5);
  REQUIRE(p.perception.camera_half_fov == 3.14159);
  REQUIRE(p.perception.obstacle_range == 11.0);
  REQUIRE_FALSE(p.penalty.enabled);
  REQUIRE(p.skills.shot_speed == 3.25);
  REQUIRE(p.perception.ball_range == SimParams{}.perception.ball_range);
  // A changed value is written out exactly.
  REQUIRE(sim_params_yaml(p).find("  obstacle_range: 11.0\n") != std::string::npos);
}

TEST_CASE("bad params files are refused with file, line, column, key and reason") {
  REQUIRE(error_of("ball:\n  radius: 0.05\n  bogus: 1\n") ==
          "p.yaml:3:3: ball.bogus: unknown key (known: radius, deceleration, "
          "robot_restitution, max_speed)");
  REQUIRE(error_of("nonsense: 1\n").rfind("p.yaml:1:1: nonsense: unknown key", 0) == 0);
  REQUIRE(error_of("kick:\n  reach: 0.1\n  reach: 0.2\n") ==
          "p.yaml:3:3: kick.reach: duplicate key");
  REQUIRE(error_of("own_players: 7.5\n") ==
          "p.yaml:1:14: own_players: expected an integer, got '7.5'");
  REQUIRE(error_of("penalty:\n  enabled: yes\n") ==
          "p.yaml:2:12: penalty.enabled: expected true or false, got 'yes'");
  REQUIRE(error_of("ball:\n  radius: .nan\n") ==
          "p.yaml:2:11: ball.radius: expected a finite number, got '.nan'");
  REQUIRE(error_of("ball: 3\n") == "p.yaml:1:7: ball: expected a mapping");
  REQUIRE(error_of("- 1\n") == "p.yaml:1:1: <params>: expected a mapping");
  // Values SimParams::validate() refuses point at the key that set them.
  REQUIRE(error_of("kick:\n  reach: -1\n") ==
          "p.yaml:2:3: SimParams.kick.reach: must be finite and >= 0");
  REQUIRE(error_of("kick: [1\n").rfind("p.yaml:2:1: ", 0) == 0);
  REQUIRE_THROWS_AS(load_sim_params("/nonexistent/p.yaml"), SimParamsError);
}
