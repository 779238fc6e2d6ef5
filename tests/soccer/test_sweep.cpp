// tacit-sim sweep: --loss / --burst parsing, the loss of each level, and the sweep.json schema
// and sweep.svg of a tiny sweep (real TeamAgents, real shaper, 12 s of play per match).
#include <catch2/catch.hpp>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "tacit/netem/profile.hpp"
#include "tacit/soccer/parallel.hpp"
#include "tacit/soccer/sweep.hpp"
#include "tacit/soccer/team_agent_adapter.hpp"
#include "xml_check.hpp"

using namespace tacit;
using namespace tacit::soccer;

TEST_CASE("parse_loss_list: percent levels in order - bad items are refused by name") {
  CHECK(parse_loss_list("0,20,40,60,80,95") == std::vector<double>{0, 20, 40, 60, 80, 95});
  CHECK(parse_loss_list(" 12.5 , 100") == std::vector<double>{12.5, 100});
  CHECK(parse_loss_list("50") == std::vector<double>{50});
  CHECK_THROWS_WITH(parse_loss_list(""), Catch::Contains("at least one"));
  CHECK_THROWS_WITH(parse_loss_list("0,,20"), Catch::Contains("empty item"));
  CHECK_THROWS_WITH(parse_loss_list("0,x"), Catch::Contains("'x' is not a number"));
  CHECK_THROWS_WITH(parse_loss_list("20%"), Catch::Contains("not a number"));
  CHECK_THROWS_WITH(parse_loss_list("101"), Catch::Contains("outside 0..100"));
  CHECK_THROWS_WITH(parse_loss_list("-5"), Catch::Contains("outside 0..100"));
  CHECK_THROWS_WITH(parse_loss_list("nan"), Catch::Contains("not a number"));
  CHECK_THROWS_WITH(parse_loss_list("20,20"), Catch::Contains("repeated"));
}

TEST_CASE("parse_burst: r required - bad and good optional - anything else refused") {
  const BurstSpec a = parse_burst("r=0.25");
  CHECK(a.r == 0.25);
  CHECK(a.loss_bad == 1.0);
  CHECK(a.loss_good == 0.0);
  const BurstSpec b = parse_burst("good=0.01, bad=0.9,r=0.5");
  CHECK(b.r == 0.5);
  CHECK(b.loss_bad == 0.9);
  CHECK(b.loss_good == 0.01);
  CHECK_THROWS_WITH(parse_burst(""), Catch::Contains("not key=value"));
  CHECK_THROWS_WITH(parse_burst("bad=0.9"), Catch::Contains("r=... is required"));
  CHECK_THROWS_WITH(parse_burst("r=0"), Catch::Contains("r must be > 0"));
  CHECK_THROWS_WITH(parse_burst("r=1.5"), Catch::Contains("probability"));
  CHECK_THROWS_WITH(parse_burst("r=0.2,p=0.1"), Catch::Contains("unknown key 'p'"));
  CHECK_THROWS_WITH(parse_burst("r=0.2,r=0.3"), Catch::Contains("repeated"));
  CHECK_THROWS_WITH(parse_burst("r=0.2,good=0.5,bad=0.5"), Catch::Contains("must be <"));
  CHECK_THROWS_WITH(parse_burst("r=abc"), Catch::Contains("probability"));
}

TEST_CASE("loss_for_level: Bernoulli p = L - Gilbert-Elliott p solved for stationary loss L") {
  const LossParams none = loss_for_level(0.0, std::nullopt);
  CHECK(none.model == LossModel::none);
  const LossParams b = loss_for_level(40.0, std::nullopt);
  CHECK(b.model == LossModel::bernoulli);
  CHECK(b.probability == Approx(0.4));
  CHECK(b.side == LossSide::receiver);
  for (double level : {0.0, 20.0, 40.0, 60.0}) {
    const BurstSpec burst{0.5, 1.0, 0.0};
    const LossParams g = loss_for_level(level, burst);
    REQUIRE(g.model == LossModel::gilbert_elliott);
    const GilbertElliottParams& ge = g.gilbert_elliott;
    CHECK(ge.r == 0.5);
    const double pi_bad = ge.p / (ge.p + ge.r);
    const double stationary = pi_bad * ge.one_minus_h + (1 - pi_bad) * ge.one_minus_k;
    CHECK(stationary == Approx(level / 100.0).margin(1e-12));
  }
  // With bad = 1 the highest level is 1 / (1 + r) (p = 1): 66.7 % for r = 0.5.
  CHECK_THROWS_WITH(loss_for_level(80.0, BurstSpec{0.5, 1.0, 0.0}), Catch::Contains("> 1"));
  const BurstSpec partial{0.5, 0.8, 0.05};
  const LossParams g = loss_for_level(30.0, partial);
  const double pi_bad = g.gilbert_elliott.p / (g.gilbert_elliott.p + 0.5);
  CHECK(pi_bad * 0.8 + (1 - pi_bad) * 0.05 == Approx(0.3));
  CHECK_THROWS_WITH(loss_for_level(90.0, partial), Catch::Contains("not reachable"));
  CHECK_THROWS_WITH(loss_for_level(2.0, partial), Catch::Contains("not reachable"));
  // 95 % with r = 0.02 needs p = 0.38; with bad = 1 and r = 0.1 it needs p = 1.9 > 1.
  CHECK(loss_for_level(95.0, BurstSpec{0.02, 1.0, 0.0}).gilbert_elliott.p == Approx(0.38));
  CHECK_THROWS_WITH(loss_for_level(95.0, BurstSpec{0.1, 1.0, 0.0}), Catch::Contains("> 1"));
  CHECK_THROWS_AS(loss_for_level(101.0, std::nullopt), std::invalid_argument);
}

TEST_CASE("summarize_cell refuses a budgeted match over the budget") {
  MatchResult r;
  r.mode = "event";
  r.packets_sent = 13;
  r.roles.agreement = 0.5;
  const std::vector<MatchResult> one{r};
  CHECK_THROWS_AS(summarize_cell("event", one, true, 12), std::logic_error);
  const SweepCell c = summarize_cell("event", one, true, 13);
  CHECK(c.agreement.mean == 0.5);
  CHECK(summarize_cell("perfect", one, false, 12).budgeted == false);
  CHECK_THROWS_AS(summarize_cell("event", {}, true, 12), std::invalid_argument);
}

TEST_CASE("a tiny sweep: budget held at every level - sweep.json schema - sweep.svg") {
  const std::vector<std::string> modes{"event", "tacit"};
  const std::vector<double> levels{0.0, 60.0};
  const int budget = 40;  // tight, so the budget is the limit in 12 s of play
  std::vector<SweepPoint> points;
  for (double level : levels) {
    auto profile = std::make_shared<ShaperProfile>();
    profile->impairments.loss = loss_for_level(level, std::nullopt);
    validate_shaper_profile(*profile, "test");
    std::vector<MatchConfig> configs;
    for (const std::string& mode : modes) {
      for (std::uint64_t k = 0; k < 2; ++k) {
        MatchConfig c;
        c.sim.game.half_minutes = 0.1;
        c.mode = *mode_from_string(mode);
        c.seed = derive_seed(11, k);
        c.team_budget = budget;
        c.shaper = profile;
        configs.push_back(c);
      }
    }
    const std::vector<MatchResult> results = run_matches(configs, team_agent_factory(), 2);
    SweepPoint p;
    p.loss_percent = level;
    p.loss = profile->impairments.loss;
    for (std::size_t m = 0; m < modes.size(); ++m) {
      for (std::size_t k = 0; k < 2; ++k) {
        const MatchResult& r = results[m * 2 + k];
        REQUIRE(r.packets_sent <= static_cast<std::uint64_t>(budget));  // never over the budget
        REQUIRE(r.decode_failures == 0);
        if (level == 0.0) {  // every packet reaches the 6 teammates, but those of the last tick
          REQUIRE(r.packets_delivered % 6 == 0);
          REQUIRE(r.packets_delivered <= r.packets_sent * 6);
          REQUIRE(r.packets_delivered + 7 * 6 >= r.packets_sent * 6);
        }
      }
      p.cells.push_back(summarize_cell(modes[m], std::span(&results[m * 2], 2), true, budget));
    }
    points.push_back(p);
  }
  // 60 % loss delivers fewer packets per sent packet than none.
  const SweepCell& clean = points[0].cells[0];
  const SweepCell& lossy = points[1].cells[0];
  REQUIRE(lossy.packets_delivered_mean / std::max(1.0, lossy.summary.packets_mean) <
          clean.packets_delivered_mean / std::max(1.0, clean.summary.packets_mean));

  const nlohmann::json config = {{"budget", budget}, {"loss_percent", levels}};
  const nlohmann::ordered_json doc = sweep_json(config, points, budget);
  REQUIRE(doc["config"]["budget"] == budget);
  REQUIRE(doc["points"].size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& p = doc["points"][i];
    REQUIRE(p["loss_percent"] == levels[i]);
    REQUIRE(p["loss"]["model"] == "bernoulli");
    REQUIRE(p["loss"]["probability"].get<double>() == Approx(levels[i] / 100.0));
    REQUIRE(p["modes"].size() == 2);
    for (const std::string& mode : modes) {
      const auto& c = p["modes"][mode];
      REQUIRE(c["matches"] == 2);
      REQUIRE(c["roles"].size() == 7);
      for (const char* role :
           {"striker", "defender1", "jolly", "defender2", "libero", "supporter", "goalie"}) {
        REQUIRE(c["roles"][role]["overlap_s_per_min"].is_number());
        REQUIRE(c["roles"][role]["ci95"].get<double>() >= 0.0);
      }
      REQUIRE(c["overlap_total_s_per_min"]["mean"].is_number());
      REQUIRE(c["overlap_total_s_per_min"]["ci95"].is_number());
      REQUIRE(c["agreement"]["mean"].get<double>() >= 0.0);
      REQUIRE(c["agreement"]["mean"].get<double>() <= 1.0);
      REQUIRE(c["agreement"]["ci95"].is_number());
      REQUIRE(c["packets_per_team"]["max"].get<int>() <= budget);
      REQUIRE(c["packets_per_team"]["mean"].is_number());
      REQUIRE(c["budget"] == budget);
      REQUIRE(c["packets_delivered_per_match"].is_number());
      REQUIRE(c["goals_for"].is_number());
      REQUIRE(c["goals_against"].is_number());
    }
  }
  // Keys in schema order.
  auto it = doc["points"][0]["modes"]["event"].begin();
  REQUIRE(it.key() == "matches");
  REQUIRE((++it).key() == "roles");

  const std::string svg = sweep_svg(points, "tiny sweep");
  const auto tree = test::parse_xml(svg);
  REQUIRE(test::count_elements(tree, "polyline") == 4);  // 2 modes x 2 panels
  REQUIRE(svg.find("striker overlap") != std::string::npos);
  REQUIRE(svg.find("fill=\"none\" fill=") == std::string::npos);  // no attribute twice
  REQUIRE(svg.find("agreement") != std::string::npos);
  REQUIRE_THROWS_AS(sweep_svg({}, "x"), std::invalid_argument);
  // sweep.md: five tables, a row per level and a column per mode, the cells as in sweep.json.
  const std::string md = sweep_markdown(points, "tiny sweep");
  REQUIRE(md.rfind("# tiny sweep\n", 0) == 0);
  std::size_t tables = 0;
  for (std::size_t at = md.find("| loss % |"); at != std::string::npos;
       at = md.find("| loss % |", at + 1))
    ++tables;
  REQUIRE(tables == 5);
  const SweepCell& c = points[1].cells[0];
  char agreement[64];
  std::snprintf(agreement, sizeof agreement, "| 60 | %.3f ± %.3f |", c.agreement.mean,
                c.agreement.ci95);
  REQUIRE(md.find(agreement) != std::string::npos);
  REQUIRE_THROWS_AS(sweep_markdown({}, "x"), std::invalid_argument);
  REQUIRE_THROWS_AS(sweep_json(config, {}, budget), std::invalid_argument);
}
