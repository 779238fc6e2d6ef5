// The whole coordination step: goalie, N of M, Φ, persistence, and determinism across agents.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "tacit/core/coordinate.hpp"

using namespace tacit;

namespace {

AgentState agent(RobotId id, Vec2 at, double heading = 0.0) {
  AgentState a;
  a.robot = id;
  a.pose.position = at;
  a.pose.heading = heading;
  a.active = true;
  return a;
}

/// A 7-robot team in a typical spread, ball at (1.0, 0.5), two opponents.
DistributedWorldModel match_dwm() {
  DistributedWorldModel d;
  d.time = 100.0;
  d.ball.valid = true;
  d.ball.confidence = 0.9;
  d.ball.position = {1.0, 0.5};
  d.team = {agent(1, {-4.2, 0.0}),       agent(2, {0.6, 0.4}, 0.3), agent(3, {-2.0, 0.5}),
            agent(4, {1.5, -2.0}, 1.0),  agent(5, {-3.0, -1.0}),    agent(6, {-2.5, 1.5}),
            agent(7, {-0.5, -0.5}, -0.4)};
  ObstacleBelief o;
  o.position = {2.5, 1.0};
  o.heading = M_PI;
  o.confidence = 0.8;
  d.obstacles = {o};
  o.position = {0.0, -1.5};
  o.heading = 0.5 * M_PI;
  d.obstacles.push_back(o);
  return d;
}

std::vector<AsymmetricSite> sites_of(const DistributedWorldModel& d) {
  std::vector<AsymmetricSite> s;
  for (const ObstacleBelief& o : d.obstacles) {
    s.push_back({o.position, Vec2::from_polar(1.0, o.heading), 0.6});
  }
  return s;
}

void check_same(const TeamAssignment& a, const TeamAssignment& b) {
  CHECK(a.context == b.context);
  CHECK(a.selected == b.selected);
  CHECK(a.rows == b.rows);
  REQUIRE(a.uem.rows() == b.uem.rows());
  REQUIRE(a.uem.cols() == b.uem.cols());
  CHECK((a.uem.array() == b.uem.array()).all());  // bit-identical
  CHECK(a.assignment == b.assignment);
  CHECK(a.agents == b.agents);
  CHECK(a.persistence == b.persistence);
}

}  // namespace

TEST_CASE("7 robots / no V: goalie fixed to player 1 / the six field roles once each") {
  const DistributedWorldModel d = match_dwm();
  const TeamAssignment t = coordinate(d, {}, {}, CoordinationParams{}, {}, 100.0, Method::greedy);
  CHECK(t.context == Context::attack);
  CHECK(t.tasks.size() == 11);
  CHECK(t.rows == std::vector<RobotId>{2, 3, 4, 5, 6, 7});
  CHECK(t.uem.rows() == 6);
  CHECK(t.uem.cols() == 6);
  CHECK(t.uem.minCoeff() >= 0.0);
  REQUIRE(t.agents.size() == 7);
  CHECK(t.agents[0].role == Role::goalie);
  CHECK(t.agents[0].target == t.tasks[0].target);
  std::set<Role> roles;
  for (const AgentAssignment& a : t.agents) {
    REQUIRE(a.role.has_value());
    roles.insert(*a.role);
    CHECK(a.available);
    CHECK(a.task >= 0);
    CHECK(t.tasks[static_cast<std::size_t>(a.task)].role == *a.role);
  }
  CHECK(roles.size() == 7);
  // Robot 2 stands right behind the ball: it is the striker.
  CHECK(t.find(2)->role == Role::striker);
  CHECK(t.find(2)->target == t.tasks[1].target);
  // Persistence: every robot now holds its role since now.
  REQUIRE(t.persistence.entries.size() == 7);
  for (const PersistenceEntry& e : t.persistence.entries) CHECK(e.since == 100.0);
  CHECK(t.find(99) == nullptr);
}

TEST_CASE("N = available agents: fallen and penalised robots get no role") {
  DistributedWorldModel d = match_dwm();
  d.team[3].fallen = true;     // robot 4
  d.team[5].penalized = true;  // robot 6
  const TeamAssignment t = coordinate(d, {}, {}, CoordinationParams{}, {}, 100.0, Method::greedy);
  CHECK(t.rows == std::vector<RobotId>{2, 3, 5, 7});
  // The 4 highest-priority field roles (attack order): striker, defender1, jolly, defender2.
  std::vector<Role> cols;
  for (const Task& c : t.columns) cols.push_back(c.role);
  CHECK(cols == std::vector<Role>{Role::striker, Role::defender1, Role::jolly, Role::defender2});
  CHECK_FALSE(t.find(4)->role.has_value());
  CHECK_FALSE(t.find(4)->available);
  CHECK(t.find(4)->target == d.team[3].pose.position);
  CHECK_FALSE(t.find(6)->role.has_value());
  CHECK(t.persistence.find(4) == nullptr);
  CHECK(t.find(1)->role == Role::goalie);
}

TEST_CASE("without an available player 1 there is no goalie - field roles for everyone else") {
  DistributedWorldModel d = match_dwm();
  d.team[0].penalized = true;
  const TeamAssignment t = coordinate(d, {}, {}, CoordinationParams{}, {}, 100.0, Method::greedy);
  CHECK_FALSE(t.find(1)->role.has_value());
  CHECK(t.rows.size() == 6);
  for (RobotId r : t.rows) CHECK(t.find(r)->role.has_value());
  CHECK(t.find(1)->task == -1);
}

TEST_CASE("persistence keeps a role through a tie and keeps its start time") {
  DistributedWorldModel d;
  d.ball.valid = true;
  d.ball.confidence = 1.0;
  d.ball.position = {0.0, 0.0};
  // Robots 2 and 3 mirror-symmetric about the striker target's axis: equal utilities.
  d.team = {agent(1, {-4.0, 0.0}), agent(2, {-0.25, 1.0}, -M_PI / 2),
            agent(3, {-0.25, -1.0}, M_PI / 2)};
  const TeamAssignment fresh =
      coordinate(d, {}, {}, CoordinationParams{}, {}, 50.0, Method::greedy);
  CHECK(fresh.find(2)->role == Role::striker);  // tie → lower robot id
  PersistenceState prev;
  prev.entries = {{3, Role::striker, 45.0}};
  const TeamAssignment kept =
      coordinate(d, {}, {}, CoordinationParams{}, prev, 50.0, Method::greedy);
  CHECK(kept.find(3)->role == Role::striker);
  CHECK(kept.persistence.find(3)->since == 45.0);  // unchanged role: start time kept
  CHECK(kept.persistence.find(2)->since == 50.0);  // new role: now
  const TeamAssignment opt =
      coordinate(d, {}, {}, CoordinationParams{}, prev, 50.0, Method::optimal);
  CHECK(opt.find(3)->role == Role::striker);
}

TEST_CASE("with V's nodes: node-near alternatives are chosen and targets refined") {
  const DistributedWorldModel d = match_dwm();
  const CoordinationParams params;
  const TeamAssignment base = coordinate(d, {}, {}, params, {}, 100.0, Method::greedy);
  // Put nodes on the alternative spots of jolly and supporter.
  const auto find_task = [&](const char* name) {
    return *std::find_if(base.tasks.begin(), base.tasks.end(),
                         [&](const Task& t) { return t.name == name; });
  };
  const Vec2 jc = find_task("jolly_centre").target, sf = find_task("second_forward").target;
  const std::vector<Vec2> nodes = {jc, sf + Vec2{0.0, 0.3}};
  const TeamAssignment t = coordinate(d, nodes, {}, params, {}, 100.0, Method::greedy);
  std::set<std::string> chosen;
  for (const Task& c : t.columns) chosen.insert(c.name);
  CHECK(chosen.count("jolly_centre") == 1);
  CHECK(chosen.count("second_forward") == 1);
  CHECK(chosen.count("striker") == 1);
  CHECK(t.columns.size() == 6);
  for (const Task& c : t.columns) {
    if (c.name == "second_forward") {
      CHECK(c.target.x == Approx(sf.x));
      CHECK(c.target.y == Approx(sf.y + 0.3));  // within max_offset: reaches the node
    }
    if (c.name == "striker") CHECK(c.target == find_task("striker").target);  // not offset
  }
}

TEST_CASE("W correction in the step keeps the UEM non-negative and never raises utilities") {
  const DistributedWorldModel d = match_dwm();
  const std::vector<AsymmetricSite> sites = sites_of(d);
  const TeamAssignment plain =
      coordinate(d, {}, {}, CoordinationParams{}, {}, 100.0, Method::optimal);
  const TeamAssignment w =
      coordinate(d, {}, sites, CoordinationParams{}, {}, 100.0, Method::optimal);
  CHECK(w.uem.minCoeff() >= 0.0);
  CHECK((w.uem.array() <= plain.uem.array()).all());
  CHECK((w.uem.array() < plain.uem.array()).any());
  CHECK(w.assignment.total >= assign_priority_greedy(w.uem).total - 1e-12);
}

TEST_CASE("determinism: the same DWM on 7 agents gives the same assignment") {
  const DistributedWorldModel base = match_dwm();
  const std::vector<AsymmetricSite> sites = sites_of(base);
  const std::vector<Vec2> nodes = {{1.8, -0.4}, {-1.2, 2.1}, {0.3, 2.2}, {-2.6, -2.0}};
  PersistenceState prev;
  prev.entries = {{2, Role::striker, 90.0}, {4, Role::jolly, 80.0}, {7, Role::supporter, 95.0}};
  for (Method m : {Method::greedy, Method::optimal}) {
    std::vector<TeamAssignment> results;
    std::mt19937_64 g(99);
    for (int agent_no = 0; agent_no < 7; ++agent_no) {
      // Each agent holds its own copy of the DWM; the team list arrives in a different order.
      DistributedWorldModel mine = base;
      for (std::size_t i = mine.team.size(); i > 1; --i) {
        std::swap(mine.team[i - 1], mine.team[static_cast<std::size_t>(g() % i)]);
      }
      results.push_back(coordinate(mine, nodes, sites, CoordinationParams{}, prev, 100.0, m));
    }
    for (std::size_t k = 1; k < results.size(); ++k) check_same(results[0], results[k]);
  }
}

TEST_CASE("optimal total is never below greedy's on the same filtered UEM") {
  std::mt19937_64 g(5);
  for (int rep = 0; rep < 50; ++rep) {
    DistributedWorldModel d = match_dwm();
    for (AgentState& a : d.team) {
      a.pose.position = {static_cast<double>(g() % 900) / 100.0 - 4.5,
                         static_cast<double>(g() % 600) / 100.0 - 3.0};
      a.pose.heading = static_cast<double>(g() % 628) / 100.0 - 3.14;
    }
    d.ball.position = {static_cast<double>(g() % 900) / 100.0 - 4.5,
                       static_cast<double>(g() % 600) / 100.0 - 3.0};
    const TeamAssignment gr = coordinate(d, {}, {}, CoordinationParams{}, {}, 0.0, Method::greedy);
    const TeamAssignment op = coordinate(d, {}, {}, CoordinationParams{}, {}, 0.0, Method::optimal);
    CHECK(op.assignment.total >= gr.assignment.total - 1e-12);
    CHECK((op.uem.array() == gr.uem.array()).all());
  }
}

TEST_CASE("greedy applies W only to cells that can win and assigns as on the fully corrected UEM") {
  std::mt19937_64 g(11);
  auto coord = [&g] { return static_cast<double>(g() % 1000) / 1000.0; };
  std::size_t corrected_cells = 0, all_cells = 0;
  for (int rep = 0; rep < 50; ++rep) {
    DistributedWorldModel d = match_dwm();
    for (AgentState& a : d.team) {
      a.pose.position = {9.0 * coord() - 4.5, 6.0 * coord() - 3.0};
      a.pose.heading = 6.28 * coord() - 3.14;
    }
    for (ObstacleBelief& o : d.obstacles) {
      o.position = {9.0 * coord() - 4.5, 6.0 * coord() - 3.0};
      o.heading = 6.28 * coord() - 3.14;
    }
    d.ball.position = {9.0 * coord() - 4.5, 6.0 * coord() - 3.0};
    const std::vector<AsymmetricSite> sites = sites_of(d);
    const std::vector<Vec2> nodes = {{9.0 * coord() - 4.5, 6.0 * coord() - 3.0},
                                     {9.0 * coord() - 4.5, 6.0 * coord() - 3.0}};
    PersistenceState prev;
    prev.entries = {{2, Role::striker, 90.0}, {5, Role::defender1, 95.0}};
    const TeamAssignment gr =
        coordinate(d, nodes, sites, CoordinationParams{}, prev, 100.0, Method::greedy);
    // The optimal path corrects every cell; its UEM is the fully corrected one.
    const TeamAssignment full =
        coordinate(d, nodes, sites, CoordinationParams{}, prev, 100.0, Method::optimal);
    const TeamAssignment plain =
        coordinate(d, nodes, {}, CoordinationParams{}, prev, 100.0, Method::optimal);
    REQUIRE(gr.uem.rows() == full.uem.rows());
    REQUIRE(gr.uem.cols() == full.uem.cols());
    CHECK(gr.assignment == assign_priority_greedy(full.uem));
    std::size_t with_w = 0;
    for (Eigen::Index i = 0; i < gr.uem.rows(); ++i) {
      for (Eigen::Index j = 0; j < gr.uem.cols(); ++j) {
        // A cell is either corrected (as in the full UEM) or untouched (as without obstacles).
        const bool corrected = gr.uem(i, j) == full.uem(i, j);
        CHECK((corrected || gr.uem(i, j) == plain.uem(i, j)));
        if (corrected && full.uem(i, j) != plain.uem(i, j)) ++with_w;
      }
      // The cell a row got is always corrected.
      const int got = gr.assignment.task_of_agent[static_cast<std::size_t>(i)];
      if (got >= 0) CHECK(gr.uem(i, got) == full.uem(i, got));
    }
    corrected_cells += with_w;
    all_cells += static_cast<std::size_t>(gr.uem.size());
  }
  // Fewer than the 21 of 36 cells that the rows-still-free scan reads.
  CHECK(corrected_cells * 36 < all_cells * 21);
}

TEST_CASE("coordinate rejects bad input with clear errors") {
  DistributedWorldModel d = match_dwm();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DistributedWorldModel dup = d;
  dup.team[3].robot = 2;
  CHECK_THROWS_WITH(coordinate(dup, {}, {}, CoordinationParams{}, {}, 0.0, Method::greedy),
                    Catch::Contains("appears twice"));
  DistributedWorldModel bad_pose = d;
  bad_pose.team[2].pose.position.y = nan;
  CHECK_THROWS_WITH(coordinate(bad_pose, {}, {}, CoordinationParams{}, {}, 0.0, Method::greedy),
                    Catch::Contains("robot 3"));
  bad_pose.team[2].fallen = true;  // unavailable: its pose is not used
  CHECK_NOTHROW(coordinate(bad_pose, {}, {}, CoordinationParams{}, {}, 0.0, Method::greedy));
  DistributedWorldModel bad_ball = d;
  bad_ball.ball.position.x = nan;
  CHECK_THROWS_AS(coordinate(bad_ball, {}, {}, CoordinationParams{}, {}, 0.0, Method::greedy),
                  std::invalid_argument);
  const std::vector<Vec2> bad_nodes = {{nan, 0.0}};
  CHECK_THROWS_AS(coordinate(d, bad_nodes, {}, CoordinationParams{}, {}, 0.0, Method::greedy),
                  std::invalid_argument);
  const std::vector<AsymmetricSite> bad_sites = {{{0.0, nan}, {1.0, 0.0}, 0.5}};
  CHECK_THROWS_AS(coordinate(d, {}, bad_sites, CoordinationParams{}, {}, 0.0, Method::greedy),
                  std::invalid_argument);
  CHECK_THROWS_AS(coordinate(d, {}, {}, CoordinationParams{}, {}, nan, Method::greedy),
                  std::invalid_argument);
  CoordinationParams p;
  p.utility.persistence_decay = 0.0;
  CHECK_THROWS_AS(coordinate(d, {}, {}, p, {}, 0.0, Method::greedy), std::invalid_argument);
}

TEST_CASE("edge cases: empty team / names / persistence from reported roles") {
  DistributedWorldModel empty;
  const TeamAssignment t =
      coordinate(empty, {}, {}, CoordinationParams{}, {}, 0.0, Method::optimal);
  CHECK(t.agents.empty());
  CHECK(t.uem.size() == 0);
  CHECK(t.context == Context::ball_lost);
  CHECK(to_string(Method::greedy) == "greedy");
  CHECK(method_from_string("hungarian") == Method::optimal);
  CHECK(method_from_string("optimal") == Method::optimal);
  CHECK_FALSE(method_from_string("best").has_value());
  DistributedWorldModel d = match_dwm();
  d.team[6].role = to_role_id(Role::supporter);
  d.team[2].role = to_role_id(Role::defender1);
  d.team[4].role = 42;  // not a role: ignored
  const PersistenceState s = persistence_from_reported(d, 7.0);
  REQUIRE(s.entries.size() == 2);
  CHECK(s.entries[0] == PersistenceEntry{3, Role::defender1, 7.0});
  CHECK(s.entries[1] == PersistenceEntry{7, Role::supporter, 7.0});
}
