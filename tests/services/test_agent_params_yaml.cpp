// AgentParams from / to YAML (services/agent_params): the writer's output reads back to the same
// values, absent keys keep the base, and every bad file is an AgentParamsError naming the key.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "../support/temp_dir.hpp"
#include "tacit/services/agent_params_yaml.hpp"

using tacit::agent_params_from_yaml;
using tacit::agent_params_yaml;
using tacit::AgentParams;
using tacit::AgentParamsError;
using tacit::load_agent_params_file;

namespace {

/// Every field the file supports, by its key, as a pointer into `p`.
std::vector<std::pair<std::string, double*>> fields(AgentParams& p) {
  auto& s = p.striker;
  auto& t = p.coordination.tasks;
  auto& c = p.coordination.context;
  return {{"area_of_interest", &p.area_of_interest},
          {"min_site_confidence", &p.min_site_confidence},
          {"striker_min_interval", &p.striker_min_interval},
          {"records_pose_drift", &p.records_pose_drift},
          {"records_ball_drift", &p.records_ball_drift},
          {"max_record_age", &p.max_record_age},
          {"repair_after", &p.repair_after},
          {"repair_stagger", &p.repair_stagger},
          {"urgent_repair", &p.urgent_repair},
          {"urgent_relay", &p.urgent_relay},
          {"commit_delay", &p.commit_delay},
          {"commit_delay_per_loss", &p.commit_delay_per_loss},
          {"assumed_loss", &p.assumed_loss},
          {"striker_commit_delay", &p.striker_commit_delay},
          {"striker_commit_delay_per_loss", &p.striker_commit_delay_per_loss},
          {"striker_commit_delay_per_loss_squared", &p.striker_commit_delay_per_loss_squared},
          {"striker_out_delay", &p.striker_out_delay},
          {"striker.walk_speed", &s.walk_speed},
          {"striker.turn_speed", &s.turn_speed},
          {"striker.behind", &s.behind},
          {"striker.stay_bonus", &s.stay_bonus},
          {"striker.no_ball_penalty", &s.no_ball_penalty},
          {"striker.event_margin", &s.event_margin},
          {"tasks.field_margin", &t.field_margin},
          {"tasks.goalie_radius", &t.goalie_radius},
          {"tasks.striker_behind", &t.striker_behind},
          {"tasks.defender1_depth", &t.defender1_depth},
          {"tasks.defender2_depth", &t.defender2_depth},
          {"tasks.defender_min_depth", &t.defender_min_depth},
          {"tasks.defender_ball_gap", &t.defender_ball_gap},
          {"tasks.defender2_lateral", &t.defender2_lateral},
          {"tasks.jolly_ahead", &t.jolly_ahead},
          {"tasks.jolly_y", &t.jolly_y},
          {"tasks.libero_gap", &t.libero_gap},
          {"tasks.supporter_behind", &t.supporter_behind},
          {"tasks.supporter_lateral", &t.supporter_lateral},
          {"tasks.second_forward_ahead", &t.second_forward_ahead},
          {"tasks.second_forward_y", &t.second_forward_y},
          {"tasks.defend_depth_scale", &t.defend_depth_scale},
          {"tasks.defend_forward_scale", &t.defend_forward_scale},
          {"tasks.defend_jolly_gap", &t.defend_jolly_gap},
          {"context.min_ball_confidence", &c.min_ball_confidence},
          {"context.defend_x", &c.defend_x},
          {"context.contest_x", &c.contest_x},
          {"context.possession_margin", &c.possession_margin},
          {"context.min_obstacle_confidence", &c.min_obstacle_confidence}};
}

void check_equal(AgentParams a, AgentParams b) {
  const auto fa = fields(a);
  const auto fb = fields(b);
  REQUIRE(fa.size() == fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    INFO(fa[i].first);
    CHECK(*fa[i].second == *fb[i].second);
  }
}

/// Parses `text` and requires an AgentParamsError; returns its message.
std::string error_of(const std::string& text) {
  try {
    agent_params_from_yaml(text, "file.yaml");
  } catch (const AgentParamsError& e) {
    return e.what();
  }
  FAIL("no AgentParamsError for:\n" << text);
  return "";
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

}  // namespace

TEST_CASE("the defaults written out read back to the same values") {
  const std::string text = agent_params_yaml(AgentParams{});
  const AgentParams back = agent_params_from_yaml(text, "defaults.yaml");
  check_equal(back, AgentParams{});
  // Every supported key is written, each group once with a comment above it.
  AgentParams p;
  for (const auto& [key, ptr] : fields(p)) {
    const std::string leaf = key.substr(key.find('.') + 1);
    INFO(key);
    CHECK(contains(text, leaf + ": "));
  }
  for (const char* group : {"\nstriker:\n", "\ntasks:\n", "\ncontext:\n"}) {
    INFO(group);
    CHECK(contains(text, group));
    const std::size_t at = text.find(group);
    CHECK(text.rfind("\n#", at) != std::string::npos);
  }
}

TEST_CASE("changed values written out read back exactly") {
  AgentParams p;
  double v = 0.1;
  for (auto& [key, ptr] : fields(p)) {
    // Distinct values that keep every constraint (field_margin leaves the field).
    *ptr = (key == "min_site_confidence" || key == "context.min_ball_confidence") ? 0.3
           : key == "urgent_repair"                                               ? 0.0  // 0 or 1
           : key == "urgent_relay"                                                ? 0.0  // 0 or 1
                                                                                  : v;
    v += 0.0123456789;
  }
  const AgentParams back = agent_params_from_yaml(agent_params_yaml(p), "changed.yaml");
  check_equal(back, p);
  CHECK(agent_params_yaml(back) == agent_params_yaml(p));
}

TEST_CASE("a partial file changes only its keys and keeps the base for the others") {
  AgentParams base;
  base.commit_delay = 1.5;
  base.coordination.tasks.jolly_y = 1.0;
  const AgentParams p = agent_params_from_yaml(
      "striker_min_interval: 2\nstriker:\n  stay_bonus: 6.5\n"
      "context:\n  defend_x: -2.0\n",
      "partial.yaml", base);
  AgentParams expected = base;
  expected.striker_min_interval = 2.0;
  expected.striker.stay_bonus = 6.5;
  expected.coordination.context.defend_x = -2.0;
  check_equal(p, expected);
  // Fields outside the file's subset are the base's too.
  CHECK(p.elvd_mode == base.elvd_mode);
  CHECK(p.events.pose_drift_threshold == base.events.pose_drift_threshold);
  // An empty document is the base; no base: the defaults.
  check_equal(agent_params_from_yaml("", "empty.yaml", base), base);
  check_equal(agent_params_from_yaml("# nothing\n", "empty.yaml"), AgentParams{});
  check_equal(agent_params_from_yaml("striker: {}\n", "empty.yaml"), AgentParams{});
}

TEST_CASE("an unknown key or group is named with the known ones") {
  const std::string top = error_of("commit_delay: 1\nno_such_key: 2\n");
  CHECK(contains(top, "agent params file.yaml: no_such_key: unknown key"));
  CHECK(contains(top, "commit_delay"));
  CHECK(contains(top, "striker"));
  const std::string group = error_of("strikers:\n  stay_bonus: 1\n");
  CHECK(contains(group, "agent params file.yaml: strikers: unknown key"));
  const std::string inner = error_of("striker:\n  stay_bonuss: 1\n");
  CHECK(contains(inner, "agent params file.yaml: striker.stay_bonuss: unknown key"));
  CHECK(contains(inner, "stay_bonus"));
  // A group's key at the top level, a top-level key inside a group, a group inside a group.
  CHECK(contains(error_of("stay_bonus: 1\n"), ": stay_bonus: unknown key"));
  CHECK(contains(error_of("tasks:\n  commit_delay: 1\n"), ": tasks.commit_delay: unknown key"));
  CHECK(contains(error_of("tasks:\n  context: {}\n"), ": tasks.context: unknown key"));
  CHECK(contains(error_of("striker:\n  behind: 1\n  behind: 2\n"),
                 ": striker.behind: duplicate key"));
}

TEST_CASE("wrong types are refused with the key") {
  CHECK(contains(error_of("commit_delay: fast\n"),
                 "agent params file.yaml: commit_delay: expected a finite number, got 'fast'"));
  CHECK(contains(error_of("striker:\n  stay_bonus: true\n"),
                 ": striker.stay_bonus: expected a finite number, got 'true'"));
  CHECK(contains(error_of("tasks:\n  jolly_y: [1, 2]\n"), ": tasks.jolly_y: expected a number"));
  CHECK(
      contains(error_of("context:\n  defend_x: .nan\n"), ": context.defend_x: expected a finite"));
  CHECK(contains(error_of("striker: 3\n"), ": striker: expected a mapping"));
  CHECK(contains(error_of("- 1\n- 2\n"), ": <params>: expected a mapping"));
  CHECK(contains(error_of("striker: [\n"), ": <params>: YAML syntax"));
}

TEST_CASE("values the validate functions refuse are named by their key") {
  CHECK(contains(error_of("striker:\n  stay_bonus: -1\n"),
                 "agent params file.yaml: striker.stay_bonus: must be finite and >= 0"));
  CHECK(contains(error_of("commit_delay: -0.5\n"),
                 "agent params file.yaml: commit_delay: must be finite and >= 0"));
  CHECK(contains(error_of("max_record_age: 0\n"), ": max_record_age: must be finite and > 0"));
  CHECK(contains(error_of("urgent_repair: 0.5\n"), ": urgent_repair: must be 0 or 1"));
  CHECK(contains(error_of("urgent_relay: 2\n"), ": urgent_relay: must be 0 or 1"));
  CHECK(contains(error_of("assumed_loss: 1.5\n"), ": assumed_loss: must be in [0, 1]"));
  CHECK(contains(error_of("striker:\n  walk_speed: 0\n"), ": striker.walk_speed: must be"));
  // TaskParams' message names no field: the key the file set that alone fails is named.
  CHECK(contains(error_of("tasks:\n  jolly_ahead: 1\n  jolly_y: -1\n"), ": tasks.jolly_y: "));
  CHECK(contains(error_of("tasks:\n  field_margin: 10\n"), ": tasks.field_margin: "));
  CHECK(contains(error_of("context:\n  min_obstacle_confidence: -0.1\n"),
                 ": context.min_obstacle_confidence: "));
  CHECK(contains(error_of("context:\n  possession_margin: -1\n"),
                 ": context.possession_margin: must be >= 0"));
  CHECK(contains(error_of("min_site_confidence: 1.5\n"), ": min_site_confidence: must be in"));
  // The error carries the key on its own too.
  try {
    agent_params_from_yaml("striker:\n  stay_bonus: -1\n", "file.yaml");
    FAIL("accepted a negative stay_bonus");
  } catch (const AgentParamsError& e) {
    CHECK(e.key() == "striker.stay_bonus");
  }
}

TEST_CASE("the shipped agent_spqr_jolly.yaml turns the shot-line jolly off, nothing else") {
  const AgentParams p =
      load_agent_params_file(std::string(TACIT_EXAMPLE_PARAMS_DIR) + "/agent_spqr_jolly.yaml");
  CHECK(p.coordination.tasks.defend_jolly_gap == 0.0);
  AgentParams expected;
  expected.coordination.tasks.defend_jolly_gap = 0.0;
  check_equal(p, expected);
}

TEST_CASE("files: a written file loads, a missing one is an AgentParamsError") {
  const tacit::test::TempDir dir("agent-params");
  const std::string path = (dir.path / "agent.yaml").string();
  {
    std::ofstream out(path);
    out << "repair_after: 2.5\ntasks:\n  libero_gap: 0.7\n";
  }
  const AgentParams p = load_agent_params_file(path);
  CHECK(p.repair_after == 2.5);
  CHECK(p.coordination.tasks.libero_gap == 0.7);
  CHECK(p.commit_delay == AgentParams{}.commit_delay);

  const std::string missing = (dir.path / "missing.yaml").string();
  try {
    load_agent_params_file(missing);
    FAIL("loaded a missing file");
  } catch (const AgentParamsError& e) {
    CHECK(contains(e.what(), "agent params " + missing + ": <params>: cannot open"));
  }
  {
    std::ofstream out(path);
    out << "striker:\n  event_margin: -2\n";
  }
  try {
    load_agent_params_file(path);
    FAIL("loaded a bad file");
  } catch (const AgentParamsError& e) {
    CHECK(contains(e.what(), "agent params " + path + ": striker.event_margin: "));
  }
}
