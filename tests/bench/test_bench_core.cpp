// tacit-bench core: seeded scenes, the frame and events it feeds the core, and the report's
// shape (tiny runs: no timing is asserted).
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core_bench.hpp"
#include "core_scene.hpp"
#include "tacit/core/codec.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/process/child_process.hpp"
#include "voronoi_once.hpp"

using namespace tacit;
using namespace tacit::bench;

namespace {

const char* const kStages[] = {"psi",
                               "delta",
                               "merge",
                               "v_pvd",
                               "v_elvd",
                               "v_elvd_traced",
                               "coord_greedy_pvd",
                               "coord_greedy_elvd",
                               "coord_hungarian_elvd",
                               "codec",
                               "pipeline_pvd",
                               "pipeline_elvd",
                               "tick_pvd",
                               "tick_elvd"};

/// The built tacit-bench with `args`: its stdout, and how it ended in `status`. `quiet`: its
/// stderr goes to /dev/null (the cases that fail on purpose).
std::string run_bench(const std::vector<std::string>& args, std::optional<ExitStatus>& status,
                      bool quiet = false) {
  std::vector<std::string> argv = {TACIT_BENCH};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildOptions o;
  o.stdout_to = ChildOptions::Output::pipe;
  if (quiet) {
    o.stderr_to = ChildOptions::ErrorOutput::file;
    o.stderr_path = "/dev/null";
  }
  ChildProcess p(argv, o);
  const std::optional<std::string> out = p.read_to_eof(std::chrono::minutes(5));
  REQUIRE(out);
  status = p.wait();
  return *out;
}

}  // namespace

TEST_CASE("make_scene is a function of its seed and keeps robots apart on the field") {
  for (int n : {7, 100}) {
    const Scene a = make_scene(n, n, 42);
    const Scene b = make_scene(n, n, 42);
    REQUIRE(a.team.size() == static_cast<std::size_t>(n));
    REQUIRE(a.opponents.size() == static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < a.team.size(); ++i) CHECK(a.team[i] == b.team[i]);
    for (std::size_t i = 0; i < a.opponents.size(); ++i) {
      CHECK(a.opponents[i].position == b.opponents[i].position);
      CHECK(a.opponents[i].heading == b.opponents[i].heading);
    }
    std::vector<Vec2> all{a.ball};
    for (const Pose2& p : a.team) all.push_back(p.position);
    for (const Opponent& o : a.opponents) all.push_back(o.position);
    for (std::size_t i = 0; i < all.size(); ++i) {
      CHECK(a.field.inside(all[i]));
      for (std::size_t j = i + 1; j < all.size(); ++j) CHECK(distance(all[i], all[j]) >= 0.3);
    }
    CHECK(a.team.front().position.x <= -1.0);  // the observer stands in its own half
  }
  CHECK(make_scene(7, 7, 1).ball != make_scene(7, 7, 2).ball);
  CHECK_THROWS_AS(make_scene(0, 7, 1), std::invalid_argument);
  CHECK_THROWS_AS(make_scene(7, -1, 1), std::invalid_argument);
}

TEST_CASE("observer_frame sees the ball, at most the asked obstacles and four landmarks") {
  const Scene s = make_scene(7, 7, 3);
  Rng rng(5);
  const PerceptionFrame f = observer_frame(s, 1.5, 4, rng);
  CHECK(f.time == 1.5);
  REQUIRE(f.balls.size() == 1);
  CHECK(distance(s.team.front().to_field(f.balls[0].relative), s.ball) < 0.2);
  CHECK(f.obstacles.size() == 4);
  CHECK(f.landmarks.size() == 4);
  CHECK(observer_frame(s, 1.5, 100, rng).obstacles.size() == 7);
}

TEST_CASE("robot_event reports the nearby opponents nearest first and fits the codec") {
  const Scene s = make_scene(100, 100, 9);
  Rng rng(1);
  for (RobotId r : {1, 50, 100}) {
    const TeamEvent e = robot_event(s, r, 2.0, rng);
    CHECK(e.sender == r);
    CHECK(e.stamp == 2.0);
    CHECK(e.obstacles.size() <= kCodecMaxObstacles);
    const Vec2 me = s.team[static_cast<std::size_t>(r - 1)].position;
    for (std::size_t i = 0; i < e.obstacles.size(); ++i) {
      CHECK(distance(e.obstacles[i].position, me) < 3.2);  // 3 m + noise
      if (i > 0)
        CHECK(distance(e.obstacles[i].position, me) + 0.2 >=
              distance(e.obstacles[i - 1].position, me));
    }
    if (r <= kCodecMaxRobot) {
      CHECK(decode_event(encode_event(e)).ok());
    } else {
      CHECK_THROWS_AS(encode_event(e), CodecError);  // the codec carries robot ids 1..31
    }
  }
  // 100 opponents on 54 m²: 3 m around a robot holds more than fit one packet.
  CHECK(robot_event(s, 50, 2.0, rng).obstacles.size() == kCodecMaxObstacles);
  CHECK_THROWS_AS(robot_event(s, 0, 2.0, rng), std::invalid_argument);
  CHECK_THROWS_AS(robot_event(s, 101, 2.0, rng), std::invalid_argument);
}

TEST_CASE("run_core_bench reports every stage, the ratios and the targets") {
  CoreBenchOptions o;
  o.ticks = 2;
  o.sizes = {7, 21};
  const CoreBenchReport r = run_core_bench(o);
  REQUIRE(r.scenes.size() == 2);
  const nlohmann::json j = nlohmann::json::parse(report_json(r).dump());
  CHECK(j.at("bench") == "core");
  CHECK(j.at("ticks") == 2);
  const auto& s7 = j.at("scenes").at(0);
  CHECK(s7.at("label") == "7v7");
  CHECK(s7.at("team_agent_tick") == true);
  for (const char* stage : kStages) {
    INFO(stage);
    REQUIRE(s7.at("stages").contains(stage));
    CHECK(s7.at("stages").at(stage).at("count") == 2);
    CHECK(s7.at("stages").at(stage).at("median_us").get<double>() >= 0.0);
    CHECK(s7.at("stages").at(stage).at("p99_us").get<double>() >=
          s7.at("stages").at(stage).at("median_us").get<double>());
    CHECK(s7.at("scaling_vs_7v7").at(stage) == 1.0);
  }
  for (const char* key :
       {"v_elvd_over_pvd", "v_elvd_traced_over_untraced", "coord_hungarian_over_greedy",
        "pipeline_elvd_over_pvd", "tick_elvd_over_pvd"})
    CHECK(s7.at("ratios").contains(key));
  // 21 robots exceed AgentConfig.team_size: no TeamAgent::tick, every other stage.
  const auto& s21 = j.at("scenes").at(1);
  CHECK(s21.at("label") == "21+21");
  CHECK(s21.at("team_agent_tick") == false);
  CHECK_FALSE(s21.at("stages").contains("tick_elvd"));
  CHECK(s21.at("stages").contains("pipeline_elvd"));
  CHECK_FALSE(s21.at("ratios").contains("tick_elvd_over_pvd"));
  CHECK(s21.at("elvd_nodes").get<int>() > 0);
  REQUIRE(j.at("targets").size() == 3);
  CHECK(j.at("targets").at(0).at("measured") == true);
  CHECK(j.at("targets").at(1).at("measured") == true);
  CHECK(j.at("targets").at(2).at("measured") == false);  // no 100+100 scene
  for (const auto& t : j.at("targets")) {
    CHECK(t.contains("name"));
    CHECK(t.contains("value"));
    CHECK(t.contains("limit"));
    CHECK(t.contains("met"));
  }
}

TEST_CASE("the Markdown report has a row per stage, the ratios and the targets") {
  CoreBenchOptions o;
  o.ticks = 2;
  o.sizes = {7, 21};
  const std::string md = format_markdown(run_core_bench(o));
  CHECK(md.find("| stage | 7v7 | 21+21 | 21+21 ÷ 7v7 |\n| --- | ---: | ---: | ---: |\n") !=
        std::string::npos);
  for (const char* stage : kStages) {
    INFO(stage);
    CHECK(md.find(std::string("| `") + stage + "` | ") != std::string::npos);
  }
  // TeamAgent::tick is not run at 21+21: a dash in its column, no scaling.
  CHECK(md.find("| `tick_elvd` | ") != std::string::npos);
  CHECK(md.find(" | — |  |\n") != std::string::npos);
  CHECK(md.find("| `v_elvd_certified` ÷ `v_pvd` | ") != std::string::npos);
  CHECK(md.find("| target | figure | value | result |") != std::string::npos);
  CHECK(md.find("not measured") != std::string::npos);  // no 100+100 scene
}

TEST_CASE("run_core_bench refuses zero ticks and scenes below two robots") {
  CoreBenchOptions o;
  o.ticks = 0;
  CHECK_THROWS_AS(run_core_bench(o), std::invalid_argument);
  o.ticks = 1;
  o.sizes = {7, 1};
  CHECK_THROWS_AS(run_core_bench(o), std::invalid_argument);
  o.sizes = {};
  CHECK_THROWS_AS(run_core_bench(o), std::invalid_argument);
}

TEST_CASE("tacit-bench core --json prints the report and rejects bad options") {
  std::optional<ExitStatus> status;
  const std::string out = run_bench({"core", "--ticks", "2", "--sizes", "7", "--json"}, status);
  REQUIRE(status == ExitStatus::exited(0));
  const nlohmann::json j = nlohmann::json::parse(out);
  CHECK(j.at("scenes").size() == 1);
  CHECK(j.at("scenes").at(0).at("stages").contains("tick_elvd"));
  run_bench({"core", "--ticks", "0"}, status, true);
  CHECK(status != ExitStatus::exited(0));
  run_bench({"core", "--sizes", "1"}, status, true);
  CHECK(status != ExitStatus::exited(0));
  const std::string table = run_bench({"core", "--ticks", "2", "--sizes", "7"}, status);
  CHECK(status == ExitStatus::exited(0));
  CHECK(table.find("targets:") != std::string::npos);
  const std::string md = run_bench({"core", "--ticks", "2", "--sizes", "7", "--markdown"}, status);
  CHECK(status == ExitStatus::exited(0));
  CHECK(md.find("| stage | 7v7 |") != std::string::npos);
  run_bench({"core", "--json", "--markdown"}, status, true);
  CHECK(status != ExitStatus::exited(0));
}

TEST_CASE("voronoi-once runs V on the core scene of a size and seed, in each ELVD mode") {
  // The scene and the sites are those of `tacit-bench core --seed 2` at 20 + 20.
  const Scene scene = make_scene(20, 20, 2 + 20);
  std::vector<AsymmetricSite> sites;
  for (const Opponent& o : scene.opponents)
    sites.push_back({o.position, Vec2::from_polar(1.0, o.heading), 1.0});
  ElvdOptions certified;
  certified.mode = ElvdMode::certified;
  const Elvd expected = elliptical_line_voronoi(sites, Bounds::of_field(scene.field), certified);
  VoronoiOnceOptions o;
  o.size = 20;
  o.seed = 2;
  const VoronoiOnceResult r = run_voronoi_once(o);
  CHECK(r.pvd_nodes > 0);
  REQUIRE(r.elvd_nodes.size() == expected.nodes.size());
  for (std::size_t i = 0; i < r.elvd_nodes.size(); ++i) {
    CHECK(r.elvd_nodes[i].x == expected.nodes[i].x);
    CHECK(r.elvd_nodes[i].y == expected.nodes[i].y);
  }
  CHECK(r.elvd_boundary_nodes.size() == expected.boundary_nodes.size());
  CHECK(r.elvd_complete);
  // Here the seeds-only nodes are among the certified ones, with the same values (not so by
  // construction: the certified mode's own seeds skip some flips, and test_elvd_certified counts
  // the exceptions), and the traced mode is its own computation with nodes of its own.
  o.mode = "seeds";
  const VoronoiOnceResult seeds = run_voronoi_once(o);
  CHECK(seeds.elvd_nodes.size() < r.elvd_nodes.size());  // here the seeds miss 2 of 27
  for (const Vec2 q : seeds.elvd_nodes) {
    CAPTURE(q.x, q.y);
    CHECK(std::find_if(r.elvd_nodes.begin(), r.elvd_nodes.end(),
                       [&](Vec2 p) { return p.x == q.x && p.y == q.y; }) != r.elvd_nodes.end());
  }
  o.mode = "traced";
  CHECK_FALSE(run_voronoi_once(o).elvd_nodes.empty());
  o.mode = "exact";
  CHECK_THROWS_AS(run_voronoi_once(o), std::invalid_argument);
  o.mode = "certified";
  o.size = 1;
  CHECK_THROWS_AS(run_voronoi_once(o), std::invalid_argument);
}

TEST_CASE("tacit-bench voronoi-once prints the counts and, with --nodes, every node") {
  std::optional<ExitStatus> status;
  const std::string out = run_bench(
      {"voronoi-once", "--size", "7", "--seed", "1", "--mode", "certified", "--nodes"}, status);
  REQUIRE(status == ExitStatus::exited(0));
  CHECK(out.find("size 7 seed 1 mode certified: pvd_nodes ") == 0);
  CHECK(out.find("\nN ") != std::string::npos);
  CHECK(out.find("\nB ") != std::string::npos);
  run_bench({"voronoi-once", "--mode", "exact"}, status, true);
  CHECK(status != ExitStatus::exited(0));
  run_bench({"voronoi-once", "--size", "1"}, status, true);
  CHECK(status != ExitStatus::exited(0));
}
