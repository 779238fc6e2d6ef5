// Result files: statistics, results.json schema, results.md, overlap.svg.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "tacit/soccer/report.hpp"
#include "xml_check.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

MatchResult fake_result(double striker, double jolly, std::uint64_t packets, int gf, int ga,
                        double agreement) {
  MatchResult r;
  r.mode = "x";
  r.roles.overlap_s_per_min[static_cast<std::size_t>(Role::striker)] = striker;
  r.roles.overlap_s_per_min[static_cast<std::size_t>(Role::jolly)] = jolly;
  r.roles.overlap_total_s_per_min = striker + jolly;
  r.roles.agreement = agreement;
  r.roles.nearest_is_striker = agreement / 2.0;
  r.roles.team_silence = 1.0 - agreement;
  r.packets_sent = packets;
  r.goals_for = gf;
  r.goals_against = ga;
  r.shots_for = 3 * gf;
  r.shots_against = 2 * ga + 1;
  r.shots_against_outcomes.shots = r.shots_against;
  r.shots_against_outcomes.goal = ga;
  r.shots_against_outcomes.stopped_by[static_cast<std::size_t>(Role::striker)] = ga + 1;
  r.shots_against_outcomes.stopped_by[kRoleCount] = 1;
  return r;
}

std::vector<ModeSummary> two_modes() {
  const std::vector<MatchResult> a = {fake_result(1.0, 0.5, 1100, 1, 0, 0.9),
                                      fake_result(2.0, 0.5, 1200, 2, 1, 0.8),
                                      fake_result(3.0, 0.5, 1150, 0, 0, 0.7)};
  const std::vector<MatchResult> b = {fake_result(0.5, 0.2, 900, 0, 2, 1.0),
                                      fake_result(0.7, 0.4, 1000, 1, 1, 0.9)};
  return {summarize("event", a), summarize("event-elvd", b)};
}

}  // namespace

TEST_CASE("mean and Student-t 95 % half-width") {
  const std::vector<double> v = {1.0, 2.0, 3.0};
  const MeanCi c = mean_ci95(v);
  REQUIRE(c.mean == Approx(2.0));
  // s = 1, t(0.975, 2) = 4.302652729911275.
  REQUIRE(c.ci95 == Approx(4.302652729911275 / std::sqrt(3.0)).epsilon(1e-9));
  const std::vector<double> one = {5.0};
  REQUIRE(mean_ci95(one).mean == 5.0);
  REQUIRE(mean_ci95(one).ci95 == 0.0);
  REQUIRE(mean_ci95(std::vector<double>{}).mean == 0.0);
  const std::vector<double> bad = {1.0, std::nan("")};
  REQUIRE_THROWS_AS(mean_ci95(bad), std::invalid_argument);
  // Many samples: t approaches 1.96.
  std::vector<double> many;
  for (int i = 0; i < 10000; ++i) many.push_back(i % 2 ? 1.0 : -1.0);
  const MeanCi m = mean_ci95(many);
  REQUIRE(m.ci95 == Approx(1.96 * 1.0 / 100.0).epsilon(1e-3));
}

TEST_CASE("summaries aggregate the matches of a mode") {
  const auto s = two_modes();
  REQUIRE(s[0].matches == 3);
  REQUIRE(s[0].overlap[static_cast<std::size_t>(Role::striker)].mean == Approx(2.0));
  REQUIRE(s[0].overlap[static_cast<std::size_t>(Role::jolly)].ci95 == 0.0);
  REQUIRE(s[0].overlap_total.mean == Approx(2.5));
  REQUIRE(s[0].packets_mean == Approx(1150.0));
  REQUIRE(s[0].packets_max == 1200);
  REQUIRE(s[0].agreement == Approx(0.8));
  REQUIRE(s[0].nearest_is_striker == Approx(0.4));
  REQUIRE(s[0].team_silence == Approx(0.2));
  REQUIRE(s[0].goals_for == Approx(1.0));
  REQUIRE(s[0].goals_against == Approx(1.0 / 3.0));
  REQUIRE(s[0].shots_for == Approx(3.0));
  REQUIRE(s[0].shots_against == Approx(5.0 / 3.0));
  REQUIRE(s[0].shot_outcomes.goal == Approx(1.0 / 3.0));
  REQUIRE(s[0].shot_outcomes.stopped_by[static_cast<std::size_t>(Role::striker)] ==
          Approx(4.0 / 3.0));
  REQUIRE(s[0].shot_outcomes.stopped_by[kRoleCount] == Approx(1.0));
  REQUIRE(s[0].shot_outcomes.stopped_by[static_cast<std::size_t>(Role::goalie)] == 0.0);
  REQUIRE_THROWS_AS(summarize("none", std::vector<MatchResult>{}), std::invalid_argument);
}

TEST_CASE("results.json has exactly the documented schema and parses back") {
  const auto s = two_modes();
  const nlohmann::json config = {{"minutes", 20}, {"budget", 1200}};
  const std::string text = results_json(config, s).dump(2);
  const nlohmann::json doc = nlohmann::json::parse(text);
  REQUIRE(doc.size() == 2);
  REQUIRE(doc.at("config").at("budget") == 1200);
  const nlohmann::json& modes = doc.at("modes");
  REQUIRE(modes.size() == 2);
  for (const char* name : {"event", "event-elvd"}) {
    const nlohmann::json& m = modes.at(name);
    REQUIRE(m.size() == 16);
    for (const char* key : {"matches", "roles", "overlap_total_s_per_min", "packets_per_team",
                            "agreement", "nearest_is_striker", "strikers_not_one", "striker_split",
                            "split_windows", "team_silence", "inputs", "goals_for", "goals_against",
                            "shots_for", "shots_against", "shots_against_outcomes"}) {
      REQUIRE(m.contains(key));
    }
    REQUIRE(m.at("strikers_not_one").is_number());
    REQUIRE(m.at("striker_split").is_number());
    REQUIRE(m.at("split_windows").is_number());
    REQUIRE(m.at("team_silence").is_number());
    const nlohmann::json& so = m.at("shots_against_outcomes");
    REQUIRE(so.size() == 6);
    REQUIRE(so.at("stopped_by").size() == 8);  // the seven roles and no_role
    REQUIRE(so.at("stopped_by").contains("no_role"));
    REQUIRE(so.at("goal").is_number());
    REQUIRE(m.at("inputs").is_null());  // the test summaries report no inputs digests
    REQUIRE(m.at("packets_per_team").size() == 2);
    REQUIRE(m.at("packets_per_team").at("mean").is_number());
    REQUIRE(m.at("packets_per_team").at("max").is_number_integer());
    const nlohmann::json& roles = m.at("roles");
    REQUIRE(roles.size() == 7);
    for (const char* role :
         {"striker", "defender1", "jolly", "defender2", "libero", "supporter", "goalie"}) {
      REQUIRE(roles.at(role).size() == 2);
      REQUIRE(roles.at(role).at("overlap_s_per_min").is_number());
      REQUIRE(roles.at(role).at("ci95").is_number());
    }
  }
  REQUIRE(modes.at("event").at("matches") == 3);
  REQUIRE(modes.at("event").at("roles").at("striker").at("overlap_s_per_min").get<double>() ==
          Approx(2.0));
  REQUIRE(modes.at("event-elvd").at("packets_per_team").at("max") == 1000);
  // Order as written: modes as given, keys as in the schema.
  REQUIRE(text.find("\"event\"") < text.find("\"event-elvd\""));
  REQUIRE(text.find("\"matches\"") < text.find("\"goals_against\""));
  REQUIRE(text.find("\"striker\"") < text.find("\"goalie\""));
  std::vector<ModeSummary> dup = {s[0], s[0]};
  REQUIRE_THROWS_AS(results_json(config, dup), std::invalid_argument);
}

TEST_CASE("results.md has one row per role and one column per mode") {
  const std::string md = results_markdown(two_modes(), "Test");
  REQUIRE(md.find("| role | event | event-elvd |") != std::string::npos);
  REQUIRE(md.find("| striker | 2.000 ± 2.484 | 0.600 ± ") != std::string::npos);
  for (const char* role : {"defender1", "jolly", "defender2", "libero", "supporter", "goalie"}) {
    REQUIRE(md.find(std::string("| ") + role + " |") != std::string::npos);
  }
  REQUIRE(md.find("| packets per team (mean / max) | 1150.0 / 1200 | 950.0 / 1000 |") !=
          std::string::npos);
}

TEST_CASE("overlap.svg is well-formed with bars / error bars / axes and legend") {
  const auto s = two_modes();
  const std::string svg = overlap_svg(s, "Role overlap <test> & more");
  const auto tree = tacit::soccer::test::parse_xml(svg);
  REQUIRE(tree.count("svg") == 1);
  // Background + 7 roles x 2 modes bars + 2 legend swatches.
  REQUIRE(tacit::soccer::test::count_elements(tree, "rect") == 1 + 14 + 2);
  // The title is escaped, role labels and axis titles are present.
  REQUIRE(svg.find("Role overlap &lt;test&gt; &amp; more") != std::string::npos);
  REQUIRE(svg.find(">striker</text>") != std::string::npos);
  REQUIRE(svg.find("role overlap (s per minute of play)") != std::string::npos);
  REQUIRE(svg.find("event-elvd (K=2)") != std::string::npos);
  // Error bars only where ci95 > 0: striker and jolly of both modes -> 4 bars x 3 lines.
  const std::size_t lines = tacit::soccer::test::count_elements(tree, "line");
  REQUIRE(lines >= 12);
  REQUIRE_THROWS_AS(overlap_svg(std::vector<ModeSummary>{}, "x"), std::invalid_argument);
}

TEST_CASE("write_text_file reports failures") {
  const auto dir = std::filesystem::temp_directory_path() / "tacit_soccer_report_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "a.txt").string();
  write_text_file(path, "hello\n");
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "hello");
  REQUIRE_THROWS_WITH(write_text_file((dir / "missing" / "a.txt").string(), "x"),
                      Catch::Contains("cannot open"));
  std::filesystem::remove_all(dir);
}
