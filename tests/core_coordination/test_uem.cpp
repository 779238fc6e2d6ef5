// The UEM entries, the N-of-M filter with V's nodes, the target refinement and the W correction.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tacit/core/utility_matrix.hpp"

using namespace tacit;

namespace {

UemAgent agent_at(RobotId id, Vec2 p, double heading = 0.0) {
  UemAgent a;
  a.robot = id;
  a.pose.position = p;
  a.pose.heading = heading;
  return a;
}

Task task(const std::string& name, Role role, int rank, Vec2 target, int variant = 0) {
  Task t;
  t.name = name;
  t.role = role;
  t.rank = rank;
  t.variant = variant;
  t.target = target;
  return t;
}

/// Field tasks in rank order, like make_tasks without the goalie.
std::vector<Task> field_tasks() {
  return {task("striker", Role::striker, 1, {0.0, 0.0}),
          task("defender1", Role::defender1, 2, {-2.0, 0.0}),
          task("jolly", Role::jolly, 3, {1.5, -1.8}),
          task("jolly_centre", Role::jolly, 4, {2.0, 0.0}, 1),
          task("defender2", Role::defender2, 5, {-3.0, -0.8}),
          task("defender2_ball_side", Role::defender2, 6, {-3.0, 0.8}, 1),
          task("libero", Role::libero, 7, {-2.3, 0.0}),
          task("libero_ball_side", Role::libero, 8, {-2.3, 1.5}, 1),
          task("supporter", Role::supporter, 9, {-1.5, -0.5}),
          task("second_forward", Role::supporter, 10, {2.0, 1.2}, 1)};
}

std::vector<std::string> names(const std::vector<Task>& ts, const TaskSelection& s) {
  std::vector<std::string> out;
  for (std::size_t c : s.columns) out.push_back(ts[c].name);
  return out;
}

}  // namespace

TEST_CASE("UEM entry: distance / heading and persistence terms / exact values") {
  const UtilityWeights w{1.0, 0.2, 0.4};
  const UtilityParams p;
  const Task t = task("striker", Role::striker, 1, {3.0, 0.0});
  UemAgent a = agent_at(2, {0.0, 0.0}, 0.0);
  // 1/(1 + 3) + 0.2·(1 + cos 0)/2
  CHECK(utility(a, t, w, p, 10.0) == Approx(0.25 + 0.2));
  a.pose.heading = M_PI;  // facing away: heading term 0
  CHECK(utility(a, t, w, p, 10.0) == Approx(0.25));
  a.pose.heading = M_PI / 2;  // sideways: half
  CHECK(utility(a, t, w, p, 10.0) == Approx(0.25 + 0.1));
  a.pose.position = {3.0, 0.0};  // on the target: full distance and heading terms
  CHECK(utility(a, t, w, p, 10.0) == Approx(1.0 + 0.2));
  // Persistence: 0.4 · 0.9^(now − since), only for the held role.
  a = agent_at(2, {0.0, 0.0}, 0.0);
  a.held_role = Role::striker;
  a.held_since = 8.0;
  CHECK(utility(a, t, w, p, 10.0) == Approx(0.45 + 0.4 * 0.81));
  CHECK(utility(a, t, w, p, 11.0) - 0.45 == Approx((utility(a, t, w, p, 10.0) - 0.45) * 0.9));
  a.held_since = 20.0;  // in the future: no decay below the full bonus
  CHECK(utility(a, t, w, p, 10.0) == Approx(0.45 + 0.4));
  a.held_role = Role::jolly;
  CHECK(utility(a, t, w, p, 10.0) == Approx(0.45));
  // Distance scale d0 = 2 m: 1/(1 + 3/2).
  UtilityParams p2;
  p2.distance_scale = 2.0;
  CHECK(utility(agent_at(1, {0.0, 0.0}), t, w, p2, 0.0) == Approx(0.4 + 0.2));
}

TEST_CASE("build_uem: shape / non-negative / rows × columns / bad input rejected") {
  const std::vector<Task> ts = field_tasks();
  const std::vector<UemAgent> as = {agent_at(2, {0.0, 0.0}), agent_at(3, {-3.0, 1.0}, 2.0),
                                    agent_at(4, {4.0, -2.9}, -1.0)};
  const UtilityMatrix u = build_uem(as, ts, UtilityWeights{}, UtilityParams{}, 0.0);
  CHECK(u.rows() == 3);
  CHECK(u.cols() == 10);
  CHECK(u.minCoeff() >= 0.0);
  CHECK(u(0, 0) == Approx(utility(as[0], ts[0], UtilityWeights{}, UtilityParams{}, 0.0)));
  CHECK(u(2, 3) == Approx(utility(as[2], ts[3], UtilityWeights{}, UtilityParams{}, 0.0)));
  std::vector<UemAgent> bad = as;
  bad[1].pose.position.x = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(build_uem(bad, ts, UtilityWeights{}, UtilityParams{}, 0.0),
                    Catch::Contains("robot 3"));
  CHECK_THROWS_AS(
      build_uem(as, ts, UtilityWeights{}, UtilityParams{}, std::numeric_limits<double>::infinity()),
      std::invalid_argument);
  UtilityParams p;
  p.persistence_decay = 1.5;
  CHECK_THROWS_AS(validate(p), std::invalid_argument);
  p = UtilityParams{};
  p.path_samples = 0;
  CHECK_THROWS_AS(validate(p), std::invalid_argument);
  FilterParams f;
  f.max_offset = -1.0;
  CHECK_THROWS_AS(validate(f), std::invalid_argument);
}

TEST_CASE("filter without nodes: the N highest-priority roles / primary tasks") {
  const std::vector<Task> ts = field_tasks();
  const FilterParams p;
  CHECK(names(ts, select_tasks(ts, 3, {}, p)) ==
        std::vector<std::string>{"striker", "defender1", "jolly"});
  CHECK(names(ts, select_tasks(ts, 6, {}, p)) == std::vector<std::string>{"striker", "defender1",
                                                                          "jolly", "defender2",
                                                                          "libero", "supporter"});
  CHECK(select_tasks(ts, 10, {}, p).columns.size() == 6);  // at most one task per role
  CHECK(select_tasks(ts, 0, {}, p).columns.empty());
  const TaskSelection s = select_tasks(ts, 2, {}, p);
  CHECK(s.mandatory == std::vector<bool>{true, false});
  CHECK(std::isinf(s.node_distance[0]));
}

TEST_CASE("filter with nodes: striker mandatory / then nearest to a node / ties by rank") {
  const std::vector<Task> ts = field_tasks();
  const FilterParams p;
  // Nodes right on the alternative spots jolly_centre and second_forward, and near libero.
  const std::vector<Vec2> nodes = {{2.0, 0.0}, {2.0, 1.2}, {-2.3, 0.3}};
  const TaskSelection s = select_tasks(ts, 4, nodes, p);
  // striker (mandatory); jolly_centre (0 m) and second_forward (0 m, tie → rank order);
  // libero (0.3 m) before libero_ball_side (1.2 m) and all others.
  CHECK(names(ts, s) ==
        std::vector<std::string>{"striker", "jolly_centre", "libero", "second_forward"});
  CHECK(s.mandatory == std::vector<bool>{true, false, false, false});
  CHECK(s.node_distance[1] == 0.0);
  CHECK(s.node_distance[2] == Approx(0.3));
  // With one slot only the mandatory striker remains.
  CHECK(names(ts, select_tasks(ts, 1, nodes, p)) == std::vector<std::string>{"striker"});
  // No mandatory roles: the node-nearest tasks win (ties by rank).
  FilterParams none = p;
  none.mandatory_field_roles = 0;
  CHECK(names(ts, select_tasks(ts, 2, nodes, none)) ==
        std::vector<std::string>{"jolly_centre", "second_forward"});
  // Nodes that are not finite are rejected.
  const std::vector<Vec2> bad = {{std::numeric_limits<double>::quiet_NaN(), 0.0}};
  CHECK_THROWS_AS(select_tasks(ts, 3, bad, p), std::invalid_argument);
}

TEST_CASE("filter: targets closer than min_separation are incompatible in the first pass") {
  std::vector<Task> ts = {
      task("striker", Role::striker, 1, {0.0, 0.0}), task("a", Role::jolly, 2, {0.2, 0.0}),
      task("b", Role::libero, 3, {3.0, 0.0}), task("c", Role::supporter, 4, {0.1, 0.1})};
  const std::vector<Vec2> nodes = {{0.2, 0.0}};
  FilterParams p;
  // 'a' is nearest to the node but 0.2 m from the striker: skipped; 'b' far from the node but
  // compatible; 'c' too close to the striker.
  CHECK(names(ts, select_tasks(ts, 2, nodes, p)) == std::vector<std::string>{"striker", "b"});
  // Needing 4 tasks, the second pass fills the slots ignoring separation, in node order.
  CHECK(names(ts, select_tasks(ts, 4, nodes, p)) ==
        std::vector<std::string>{"striker", "a", "b", "c"});
}

TEST_CASE("refinement: targets move toward their nearest node by at most max_offset") {
  std::vector<Task> ts = {task("striker", Role::striker, 1, {0.0, 0.0}),
                          task("jolly", Role::jolly, 2, {1.0, 1.0}),
                          task("libero", Role::libero, 3, {-2.0, 0.0})};
  const std::vector<Vec2> nodes = {{1.6, 1.8}, {-2.1, 0.0}};
  FilterParams p;
  p.max_offset = 0.5;
  const FieldDimensions f;
  const TaskSelection s = select_tasks(ts, 3, nodes, p);
  const std::vector<Task> r = refine_targets(ts, s, nodes, p, f, 0.2);
  REQUIRE(r.size() == 3);
  CHECK(r[0].target == Vec2{0.0, 0.0});             // mandatory: not offset
  CHECK(r[1].target.x == Approx(1.0 + 0.5 * 0.6));  // toward (1.6,1.8): (0.6,0.8) · 0.5
  CHECK(r[1].target.y == Approx(1.0 + 0.5 * 0.8));
  CHECK(r[2].target.x == Approx(-2.1));  // node nearer than max_offset: reaches it
  // Refining the mandatory tasks on request: the striker's nearest node is (−2.1, 0).
  p.refine_mandatory = true;
  const std::vector<Task> m = refine_targets(ts, s, nodes, p, f, 0.2);
  CHECK(m[0].target.x == Approx(-0.5));
  CHECK(m[0].target.y == Approx(0.0).margin(1e-12));
  // Without nodes: unchanged.
  const std::vector<Task> u = refine_targets(ts, select_tasks(ts, 3, {}, p), {}, p, f, 0.2);
  CHECK(u[1].target == Vec2{1.0, 1.0});
  // Clamped into the field.
  std::vector<Task> edge = {task("striker", Role::striker, 1, {0.0, 0.0}),
                            task("jolly", Role::jolly, 2, {4.2, 2.7})};
  const std::vector<Vec2> out_node = {{6.0, 2.7}};
  const std::vector<Task> e = refine_targets(edge, select_tasks(edge, 2, out_node, FilterParams{}),
                                             out_node, FilterParams{}, f, 0.2);
  CHECK(e[1].target.x == Approx(4.3));
}

TEST_CASE("W correction: exact values along the path / clamped at zero") {
  // One obstacle at the origin whose area of interest points to +x.
  const std::vector<AsymmetricSite> obs = {{{0.0, 0.0}, {1.0, 0.0}, 0.5}};
  UtilityParams p;
  p.path_samples = 1;  // W at the target only
  p.correction_alpha = 1.0;
  p.correction_weight = 0.3;
  // Target 2 m in front of it: W = 2·e^(−2).
  CHECK(path_correction({-5.0, 0.0}, {2.0, 0.0}, obs, p) == Approx(2.0 * std::exp(-2.0)));
  // Behind it: W = 0; to the side: e^(−2).
  CHECK(path_correction({-5.0, 0.0}, {-2.0, 0.0}, obs, p) == Approx(0.0).margin(1e-15));
  CHECK(path_correction({-5.0, 0.0}, {0.0, 2.0}, obs, p) == Approx(std::exp(-2.0)));
  // Two samples: mean of the midpoint and the target.
  p.path_samples = 2;
  CHECK(path_correction({0.0, 2.0}, {2.0, 0.0}, obs, p) ==
        Approx((std::exp(-std::sqrt(2.0)) * (1.0 + std::cos(M_PI / 4)) + 2.0 * std::exp(-2.0)) /
               2.0));
  CHECK(path_correction({0.0, 2.0}, {2.0, 0.0}, {}, p) == 0.0);

  // Applied to a UEM: U −= w_W · W̄, never below 0.
  p.path_samples = 1;
  const std::vector<UemAgent> as = {agent_at(2, {3.0, 0.0})};
  const std::vector<Task> ts = {task("striker", Role::striker, 1, {2.0, 0.0})};
  UtilityMatrix u = build_uem(as, ts, UtilityWeights{}, p, 0.0);
  const double before = u(0, 0);
  apply_voronoi_correction(u, as, ts, obs, p);
  CHECK(u(0, 0) == Approx(before - 0.3 * 2.0 * std::exp(-2.0)));
  p.correction_weight = 100.0;
  UtilityMatrix z = build_uem(as, ts, UtilityWeights{}, p, 0.0);
  apply_voronoi_correction(z, as, ts, obs, p);
  CHECK(z(0, 0) == 0.0);
  UtilityMatrix wrong(2, 1);
  CHECK_THROWS_AS(apply_voronoi_correction(wrong, as, ts, obs, p), std::invalid_argument);
}

TEST_CASE("W correction steers the auction away from paths through an area of interest") {
  // Two agents mirror-symmetric about the x axis, equally far from the target (−1, 0). An
  // obstacle at the origin looks up-left, toward robot 2: robot 2's path runs through its area of
  // interest, robot 3's does not.
  const std::vector<UemAgent> as = {agent_at(2, {-1.0, 1.5}), agent_at(3, {-1.0, -1.5})};
  const std::vector<Task> ts = {task("striker", Role::striker, 1, {-1.0, 0.0})};
  UtilityParams p;
  UtilityMatrix u = build_uem(as, ts, UtilityWeights{}, p, 0.0);
  CHECK(u(0, 0) == Approx(u(1, 0)));  // symmetric: a tie, greedy would pick robot 2 (row 0)
  const std::vector<AsymmetricSite> tilted = {{{0.0, 0.0}, {-1.0, 1.0}, 0.5}};  // looks at robot 2
  apply_voronoi_correction(u, as, ts, tilted, p);
  CHECK(u(0, 0) < u(1, 0));
  CHECK(assign_priority_greedy(u).task_of_agent == std::vector<int>{-1, 0});
}

TEST_CASE("W correction: the whole-matrix form equals path_correction cell by cell") {
  // Several agents, tasks and obstacles (one without an area of interest), K = 5: every cell must
  // be bit-identical to max(0, U − w_W · path_correction(p_i, t_j)) (the per-column end-point memo
  // and the prepared sites change nothing). One agent stands on a target, one on an obstacle.
  const std::vector<AsymmetricSite> obs = {{{0.5, 0.3}, {1.0, 0.2}, 1.0},
                                           {{-1.7, 1.1}, {-0.3, -1.0}, 1.0},
                                           {{2.2, -1.4}, {0.0, 0.0}, 0.0},
                                           {{-3.1, -2.2}, {0.7, 0.7}, 1.0}};
  const std::vector<UemAgent> as = {agent_at(2, {-4.1, 0.3}, 0.4), agent_at(3, {1.5, -1.8}, -2.0),
                                    agent_at(4, {0.5, 0.3}, 1.0), agent_at(5, {3.3, 2.9}, 3.0),
                                    agent_at(6, {-0.123456789, -2.987654321}, -0.7)};
  const std::vector<Task> ts = field_tasks();
  UtilityParams p;
  p.correction_weight = 0.7;
  const UtilityMatrix before = build_uem(as, ts, UtilityWeights{}, p, 0.0);
  UtilityMatrix u = before;
  apply_voronoi_correction(u, as, ts, obs, p);
  for (std::size_t i = 0; i < as.size(); ++i) {
    for (std::size_t j = 0; j < ts.size(); ++j) {
      const auto r = static_cast<Eigen::Index>(i);
      const auto c = static_cast<Eigen::Index>(j);
      const double w = path_correction(as[i].pose.position, ts[j].target, obs, p);
      CHECK(u(r, c) == std::max(0.0, before(r, c) - p.correction_weight * w));
    }
  }
}
