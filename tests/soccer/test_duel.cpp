// Duels and the league: mirroring of the team frame, seed pairing, the CI and table arithmetic,
// the schema of duel.json / league.json / league.svg, and the budgets and payload bounds of
// both teams in a real duel (TeamAgents behind their packet paths).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "tacit/core/codec.hpp"
#include "tacit/soccer/duel.hpp"
#include "tacit/soccer/league.hpp"
#include "tacit/soccer/perception.hpp"
#include "tacit/soccer/team_agent_adapter.hpp"
#include "xml_check.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

constexpr double kPi = 3.141592653589793;

SimParams swapping(double half_seconds = 60.0) {
  SimParams p;
  p.game.swap_sides = true;
  p.game.half_minutes = half_seconds / 60.0;
  return p;
}

/// Steps the world until the second half has started playing.
void play_into_second_half(SoccerWorld& w) {
  const std::vector<RobotCommand> own(7), opp(7);
  while (w.half() == 0 && !w.finished()) w.step(own, opp);
  w.start_playing();
}

DuelResult fake(int index, const std::string& home, int hg, const std::string& away, int ag) {
  DuelResult r;
  r.index = index;
  r.pair = index / 2;
  r.teams[0].mode = home;
  r.teams[0].goals = hg;
  r.teams[1].mode = away;
  r.teams[1].goals = ag;
  return r;
}

}  // namespace

TEST_CASE("the team frame round-trips and turns the field by pi for the side attacking -x") {
  SoccerWorld w(swapping(), 3);
  const Pose2 p{{1.5, -0.75}, 0.4};
  for (Side s : {Side::own, Side::opponent}) {
    const Pose2 back = w.to_team_frame(s, w.to_team_frame(s, p));
    REQUIRE(back.position.x == Approx(p.position.x));
    REQUIRE(back.position.y == Approx(p.position.y));
    REQUIRE(back.heading == Approx(p.heading));
    REQUIRE(w.to_team_frame(s, w.to_team_frame(s, Vec2{-2.0, 1.0})).x == Approx(-2.0));
    REQUIRE(w.to_team_frame(s, w.to_team_frame(s, 2.0)) == Approx(2.0));
  }
  REQUIRE(w.attack_sign(Side::own) == 1.0);
  REQUIRE(w.attack_sign(Side::opponent) == -1.0);
  const Pose2 q = w.to_team_frame(Side::opponent, p);
  REQUIRE(q.position.x == Approx(-1.5));
  REQUIRE(q.position.y == Approx(0.75));
  REQUIRE(q.heading == Approx(0.4 - kPi));
  // Each team's kick-off spots, in its own frame, are the same formation (own goal at -x).
  for (int n = 1; n <= 6; ++n) {
    const Pose2 a = w.to_team_frame(Side::own, w.kickoff_pose(Side::own, n));
    const Pose2 b = w.to_team_frame(Side::opponent, w.kickoff_pose(Side::opponent, n));
    REQUIRE(a.position.x == Approx(b.position.x).margin(1e-12));
    REQUIRE(a.position.y == Approx(b.position.y).margin(1e-12));
    REQUIRE(std::cos(a.heading - b.heading) == Approx(1.0));
    REQUIRE(a.position.x < 0.0);
  }
}

TEST_CASE("at half time the sides swap: every robot keeps its pose in its team frame") {
  SoccerWorld w(swapping(1.0), 5);
  std::vector<Pose2> before;
  const std::vector<RobotCommand> own(7), opp(7);
  while (w.half() == 0) {
    before.clear();
    for (Side s : {Side::own, Side::opponent}) {
      for (const RobotBody& r : w.robots(s)) before.push_back(w.to_team_frame(s, r.pose));
    }
    w.step(own, opp);
  }
  REQUIRE(w.sides_swapped());
  REQUIRE(w.attack_sign(Side::own) == -1.0);
  std::size_t i = 0;
  for (Side s : {Side::own, Side::opponent}) {
    for (const RobotBody& r : w.robots(s)) {
      const Pose2 now = w.to_team_frame(s, r.pose);
      REQUIRE(now.position.x == Approx(before[i].position.x).margin(1e-9));
      REQUIRE(now.position.y == Approx(before[i].position.y).margin(1e-9));
      ++i;
    }
  }
  // The second half's kick-off spots: the home team now stands in the +x half.
  REQUIRE(w.kickoff_pose(Side::own, 1).position.x > 0.0);
  REQUIRE(w.kickoff_pose(Side::opponent, 1).position.x < 0.0);
}

TEST_CASE("both teams' goals are scored at the right end, before and after the swap") {
  const double hl = FieldDimensions{}.half_length();
  SoccerWorld w(swapping(60.0), 9);
  const std::vector<RobotCommand> own(7), opp(7);
  w.start_playing();
  w.set_ball({hl + 0.2, 0.0}, {});  // into the +x goal: the home team's target in half 1
  w.step(own, opp);
  REQUIRE(w.score(Side::own) == 1);
  REQUIRE(w.score(Side::opponent) == 0);
  w.start_playing();
  w.set_ball({-hl - 0.2, 0.1}, {});
  w.step(own, opp);
  REQUIRE(w.score(Side::opponent) == 1);

  SoccerWorld s(swapping(1.0), 9);
  play_into_second_half(s);
  s.set_ball({hl + 0.2, 0.0}, {});  // +x is now the home team's own goal
  s.step(own, opp);
  REQUIRE(s.score(Side::opponent) == 1);
  REQUIRE(s.score(Side::own) == 0);
  s.start_playing();
  s.set_ball({-hl - 0.2, 0.0}, {});
  s.step(own, opp);
  REQUIRE(s.score(Side::own) == 1);
}

TEST_CASE("a robot of the side attacking -x perceives the field in its team frame") {
  SimParams p = swapping();
  p.perception.placement_hint_confidence = 0.8;
  SoccerWorld w(p, 4);
  PerceptionModel away(p, 2, 11, Side::opponent);
  PerceptionModel home(p, 2, 11, Side::own);
  // The same robot-relative view: the same number of landmark candidates seen over a scan.
  std::size_t seen_away = 0, seen_home = 0;
  const std::vector<RobotCommand> own(7), opp(7);
  const auto landmarks = field_landmarks(p.field);
  for (int t = 0; t < 120; ++t) {
    const PerceptionFrame& fa = away.observe(w, std::nullopt);
    // Every landmark the away robot sees lies where its team frame puts it.
    const Pose2 me = w.to_team_frame(Side::opponent, w.robot(Side::opponent, 2).pose);
    for (const LandmarkObservation& o : fa.landmarks) {
      const Vec2 truth = me.to_local(landmarks[static_cast<std::size_t>(o.id)].position);
      const Vec2 seen = Vec2::from_polar(o.range, o.bearing);
      REQUIRE(distance(truth, seen) < 0.25 + 0.2 * truth.norm());
    }
    seen_away += fa.landmarks.size();
    seen_home += home.observe(w, std::nullopt).landmarks.size();
    w.step(own, opp);
  }
  REQUIRE(seen_away > 20);
  REQUIRE(seen_home > 20);
}

TEST_CASE("duel seeds pair: each seed is played twice with home and away exchanged") {
  DuelConfig base;
  const auto s = duel_schedule(base, CoordinationMode::tacit, CoordinationMode::event, 6, 42);
  REQUIRE(s.size() == 6);
  for (int k = 0; k < 6; ++k) {
    const DuelConfig& c = s[static_cast<std::size_t>(k)];
    REQUIRE(c.index == k);
    REQUIRE(c.pair == k / 2);
    REQUIRE(c.seed == derive_seed(42, static_cast<std::uint64_t>(k / 2)));
    REQUIRE(c.modes[0] == (k % 2 == 0 ? CoordinationMode::tacit : CoordinationMode::event));
    REQUIRE(c.modes[1] == (k % 2 == 0 ? CoordinationMode::event : CoordinationMode::tacit));
  }
  REQUIRE(s[0].seed != s[2].seed);
  REQUIRE_THROWS_AS(duel_schedule(base, CoordinationMode::tacit, CoordinationMode::event, 5, 1),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(duel_schedule(base, CoordinationMode::tacit, CoordinationMode::event, 0, 1),
                    std::invalid_argument);
}

TEST_CASE("duel summary: goal difference with Student-t CI, wins, draws and losses") {
  // a = tacit; goal differences from tacit's side: +2, -1, 0, +3.
  const std::vector<DuelResult> r = {
      fake(0, "tacit", 2, "event", 0), fake(1, "event", 1, "tacit", 0),
      fake(2, "tacit", 1, "event", 1), fake(3, "event", 0, "tacit", 3)};
  const DuelSummary s = summarize_duels("tacit", "event", r);
  REQUIRE(s.matches == 4);
  REQUIRE(s.wins == 2);
  REQUIRE(s.draws == 1);
  REQUIRE(s.losses == 1);
  REQUIRE(s.goals_for == Approx(6.0 / 4));
  REQUIRE(s.goals_against == Approx(2.0 / 4));
  REQUIRE(s.goal_difference.mean == Approx(1.0));
  // s = sqrt(((1)^2 + (2)^2 + 1 + 2^2) / 3) = sqrt(10 / 3); t(0.975, 3) = 3.182446305
  REQUIRE(s.goal_difference.ci95 ==
          Approx(3.182446305 * std::sqrt(10.0 / 3.0) / 2.0).epsilon(1e-6));
  // A mode against itself: the first mode is home in even matches, away in odd ones.
  const std::vector<DuelResult> same = {fake(0, "event", 2, "event", 0),
                                        fake(1, "event", 2, "event", 0)};
  const DuelSummary e = summarize_duels("event", "event", same);
  REQUIRE(e.goal_difference.mean == Approx(0.0));
  REQUIRE(e.wins == 1);
  REQUIRE(e.losses == 1);
  REQUIRE_THROWS_AS(summarize_duels("tacit", "fixed", r), std::invalid_argument);
}

TEST_CASE("league table: points, goals and goal difference per mode") {
  std::vector<LeaguePair> pairs(3);
  pairs[0] = {"a", "b", {fake(0, "a", 2, "b", 0), fake(1, "b", 1, "a", 1)}, {}};
  pairs[1] = {"a", "c", {fake(0, "a", 0, "c", 1), fake(1, "c", 0, "a", 0)}, {}};
  pairs[2] = {"b", "c", {fake(0, "b", 3, "c", 0), fake(1, "c", 0, "b", 1)}, {}};
  for (LeaguePair& p : pairs) p.summary = summarize_duels(p.a, p.b, p.results);
  const std::vector<std::string> modes = {"a", "b", "c"};
  const auto t = league_table(modes, pairs);
  REQUIRE(t.size() == 3);
  // b: L(0:2) D(1:1) W(3:0) W(1:0) = 7 points, 5:3; a: W D L D = 5 points, 3:2; c: W D L L = 4.
  REQUIRE(t[0].mode == "b");
  REQUIRE(t[0].points == 7);
  REQUIRE(t[0].won == 2);
  REQUIRE(t[0].drawn == 1);
  REQUIRE(t[0].lost == 1);
  REQUIRE(t[0].goals_for == 5);
  REQUIRE(t[0].goals_against == 3);
  REQUIRE(t[0].goal_difference.mean == Approx(0.5));
  REQUIRE(t[1].mode == "a");
  REQUIRE(t[1].points == 5);
  REQUIRE(t[1].goals_for == 3);
  REQUIRE(t[1].goals_against == 2);
  REQUIRE(t[2].mode == "c");
  REQUIRE(t[2].points == 4);
  REQUIRE(t[2].played == 4);
  int won = 0, lost = 0;
  for (const LeagueRow& row : t) won += row.won, lost += row.lost;
  REQUIRE(won == lost);

  const auto j = league_json(nlohmann::json::object(), t, pairs, 1200);
  REQUIRE(j.size() == 3);
  REQUIRE(j.contains("config"));
  REQUIRE(j["table"].size() == 3);
  const std::vector<std::string> keys = {"mode",  "played",    "won",           "drawn",
                                         "lost",  "goals_for", "goals_against", "goal_difference",
                                         "points"};
  std::vector<std::string> got;
  for (const auto& [k, v] : j["table"][0].items()) got.push_back(k);
  REQUIRE(got == keys);
  REQUIRE(j["table"][0]["goal_difference"]["total"] == 2);
  REQUIRE(j["pairs"].size() == 3);
  REQUIRE(j["pairs"][0]["matches"].size() == 2);
  REQUIRE(j["pairs"][0]["summary"]["wins"] == 1);

  const std::string md = league_markdown(modes, t, pairs, "League");
  REQUIRE(md.find("| 1 | b | 4 | 2 | 1 | 1 | 5:3 | +0.50") != std::string::npos);
  const std::string svg = league_svg(modes, pairs, "League");
  const auto tree = test::parse_xml(svg);
  REQUIRE(test::count_elements(tree, "rect") >= 9);
}

TEST_CASE("a real duel: both budgets and payload bounds hold, results do not depend on threads") {
  DuelConfig c;
  c.sim.game.half_minutes = 0.5;
  c.modes = {CoordinationMode::tacit, CoordinationMode::event};
  c.team_budget = 40;
  c.seed = 17;
  const DuelResult a = run_duel(c, team_agent_factory());
  c.agent_threads = 3;
  const DuelResult b = run_duel(c, team_agent_factory());
  REQUIRE(duel_match_json(a, 40).dump() == duel_match_json(b, 40).dump());
  REQUIRE(a.playing_seconds == Approx(60.0).margin(1e-6));
  for (const DuelTeamResult& t : a.teams) {
    REQUIRE(t.budgeted);
    REQUIRE(t.packets_sent > 0);
    REQUIRE(t.packets_sent <= 40);
    REQUIRE(t.max_payload_bytes > 0);
    REQUIRE(t.max_payload_bytes <= kEventMaxBytes);
    REQUIRE(t.packets_delivered > 0);
    REQUIRE(t.possession >= 0.0);
    REQUIRE(t.roles.playing_seconds == Approx(60.0).margin(1e-6));
  }
  REQUIRE(a.teams[0].team != a.teams[1].team);
  REQUIRE(a.teams[0].possession + a.teams[1].possession == Approx(1.0).margin(1e-9));
  const auto j = duel_match_json(a, 40);
  const std::vector<std::string> keys = {"mode",
                                         "team",
                                         "goals",
                                         "shots",
                                         "kicks",
                                         "kicks_connected",
                                         "possession",
                                         "overlap_total_s_per_min",
                                         "striker_overlap_s_per_min",
                                         "agreement",
                                         "packets_sent",
                                         "packets_refused",
                                         "packets_delivered",
                                         "max_payload_bytes",
                                         "budget",
                                         "falls",
                                         "penalties"};
  std::vector<std::string> got;
  for (const auto& [k, v] : j["home"].items()) got.push_back(k);
  REQUIRE(got == keys);
  const DuelSummary s = summarize_duels("tacit", "event", std::span(&a, 1));
  const auto doc = duel_json(nlohmann::json{{"k", 1}}, std::span(&a, 1), s, 40);
  std::vector<std::string> top;
  for (const auto& [k, v] : doc.items()) top.push_back(k);
  REQUIRE(top == std::vector<std::string>{"config", "matches", "summary"});
  std::vector<std::string> sk;
  for (const auto& [k, v] : doc["summary"].items()) sk.push_back(k);
  REQUIRE(sk == std::vector<std::string>{"modes", "matches", "goal_difference", "wins", "draws",
                                         "losses", "goals_for", "goals_against", "teams"});
  REQUIRE(doc["summary"]["teams"].contains("tacit"));
  REQUIRE(doc["summary"]["teams"].contains("event"));
}

TEST_CASE("duel configs are validated") {
  DuelConfig c;
  c.teams = {5, 5};
  REQUIRE_THROWS_AS(c.validate(), std::invalid_argument);
  c.teams = {5, 6};
  c.sim.opponent_players = 5;
  REQUIRE_THROWS_AS(c.validate(), std::invalid_argument);
  c.sim.opponent_players = 7;
  c.agent_threads = 15;
  REQUIRE_THROWS_AS(c.validate(), std::invalid_argument);
}
