#include "tacit/core/world_merge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "param_check.hpp"
#include "tacit/core/dbscan.hpp"
#include "tacit/core/small_stable_sort.hpp"

namespace tacit {

void MergeParams::validate() const {
  using namespace detail;
  const char* o = "MergeParams";
  require_unit(local_model_confidence, o, "local_model_confidence");
  require_non_negative(teammate_exclusion_radius, o, "teammate_exclusion_radius");
  require_non_negative(obstacle_eps, o, "obstacle_eps");
  require(obstacle_min_pts >= 1, o, "obstacle_min_pts", "must be >= 1");
  require_unit(min_obstacle_weight, o, "min_obstacle_weight");
  require_non_negative(ball_consistency_radius, o, "ball_consistency_radius");
  require_unit(min_ball_weight, o, "min_ball_weight");
}

namespace {

// One model's contribution, in robot-id order.
struct Contribution {
  RobotId robot;
  double weight;  // model confidence
  const BallBelief* ball;
  const std::vector<ObstacleBelief>* obstacles;
};

bool finite_ball(const BallBelief& b) {
  return is_finite(b.position) && is_finite(b.velocity) && std::isfinite(b.confidence) &&
         std::isfinite(b.position_variance);
}

}  // namespace

BallBelief merge_balls(std::span<const WeightedBall> beliefs, const MergeParams& params) {
  std::vector<const WeightedBall*> use;
  use.reserve(beliefs.size());
  for (const WeightedBall& wb : beliefs) {
    if (wb.ball.valid && finite_ball(wb.ball) && std::isfinite(wb.weight) &&
        wb.weight > params.min_ball_weight) {
      use.push_back(&wb);
    }
  }
  BallBelief out;
  if (use.empty()) return out;

  // Largest consistent group (by total weight; ties: lower index).
  const double r2 = params.ball_consistency_radius * params.ball_consistency_radius;
  std::size_t best = 0;
  double best_weight = -1.0;
  for (std::size_t i = 0; i < use.size(); ++i) {
    double w = 0.0;
    for (const WeightedBall* b : use) {
      if ((b->ball.position - use[i]->ball.position).squared_norm() <= r2) w += b->weight;
    }
    if (w > best_weight) {
      best_weight = w;
      best = i;
    }
  }
  const Vec2 centre = use[best]->ball.position;

  double wsum = 0.0, w2var = 0.0, wmax = 0.0;
  Vec2 p, v;
  double last_seen = kNever;
  for (const WeightedBall* b : use) {
    if ((b->ball.position - centre).squared_norm() > r2) continue;
    const double w = b->weight;
    wsum += w;
    p += b->ball.position * w;
    v += b->ball.velocity * w;
    w2var += w * w * b->ball.position_variance;
    wmax = std::max(wmax, w);
    last_seen = std::max(last_seen, b->ball.last_seen);
  }
  out.valid = true;
  out.position = p / wsum;
  out.velocity = v / wsum;
  out.confidence = std::min(1.0, wmax);
  out.position_variance = w2var / (wsum * wsum);
  out.last_seen = last_seen;
  return out;
}

std::vector<ObstacleBelief> merge_obstacles(std::span<const WeightedObstacle> obstacles,
                                            const MergeParams& params) {
  std::vector<Vec2> points;
  points.reserve(obstacles.size());
  for (const WeightedObstacle& o : obstacles) points.push_back(o.obstacle.position);
  const std::vector<int> labels = dbscan(points, params.obstacle_eps, params.obstacle_min_pts);
  const std::size_t n_clusters = dbscan_cluster_count(labels);

  struct Acc {
    double wsum = 0.0, c = 0.0, s = 0.0, miss = 1.0, last_seen = kNever;
    Vec2 p, v;
  };
  std::vector<Acc> acc(n_clusters);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (labels[i] < 0) continue;
    Acc& a = acc[static_cast<std::size_t>(labels[i])];
    const ObstacleBelief& o = obstacles[i].obstacle;
    const double w = obstacles[i].weight;
    a.wsum += w;
    a.p += o.position * w;
    a.v += o.velocity * w;
    a.c += w * std::cos(o.heading);
    a.s += w * std::sin(o.heading);
    a.miss *= 1.0 - std::min(1.0, w);
    a.last_seen = std::max(a.last_seen, o.last_seen);
  }
  std::vector<ObstacleBelief> out;
  out.reserve(n_clusters);
  for (const Acc& a : acc) {
    ObstacleBelief b;
    b.position = a.p / a.wsum;
    b.velocity = a.v / a.wsum;
    b.heading = std::atan2(a.s, a.c);
    b.confidence = 1.0 - a.miss;
    b.kind = ObstacleKind::opponent;
    b.track_id = -1;
    b.last_seen = a.last_seen;
    out.push_back(b);
  }
  return out;
}

namespace {

/// The checked contributions of f (the LM and every TLM with its model confidence), in robot-id
/// order; throws std::invalid_argument as merge_world_model documents.
std::vector<Contribution> sorted_contributions(const LocalModel& lm,
                                               std::span<const TeammateModel> teammates,
                                               const MergeParams& params, const char* who) {
  params.validate();
  const RobotId self = lm.self.robot;
  if (self < 1) throw std::invalid_argument(std::string(who) + ": lm.self.robot must be >= 1");
  std::vector<Contribution> contributions;
  contributions.reserve(teammates.size() + 1);
  contributions.push_back({self, params.local_model_confidence, &lm.ball, &lm.obstacles});
  for (const TeammateModel& tm : teammates) {
    if (tm.robot < 1) {
      throw std::invalid_argument(std::string(who) + ": teammate robot id must be >= 1, got " +
                                  std::to_string(tm.robot));
    }
    if (tm.state.robot != 0 && tm.state.robot != tm.robot) {
      throw std::invalid_argument(std::string(who) + ": teammate model " +
                                  std::to_string(tm.robot) + " holds the state of robot " +
                                  std::to_string(tm.state.robot));
    }
    const double conf = std::isfinite(tm.confidence) ? std::clamp(tm.confidence, 0.0, 1.0) : 0.0;
    contributions.push_back({tm.robot, conf, &tm.ball, &tm.obstacles});
  }
  small_stable_sort(contributions.begin(), contributions.end(),
                    [](const Contribution& a, const Contribution& b) { return a.robot < b.robot; });
  for (std::size_t i = 1; i < contributions.size(); ++i) {
    if (contributions[i].robot == contributions[i - 1].robot) {
      throw std::invalid_argument(std::string(who) + ": robot id " +
                                  std::to_string(contributions[i].robot) + " appears twice");
    }
  }
  return contributions;
}

}  // namespace

BallBelief merge_world_ball(const LocalModel& lm, std::span<const TeammateModel> teammates,
                            const MergeParams& params) {
  const std::vector<Contribution> contributions =
      sorted_contributions(lm, teammates, params, "merge_world_ball");
  std::vector<WeightedBall> balls;
  balls.reserve(contributions.size());
  for (const Contribution& c : contributions)
    balls.push_back({*c.ball, c.ball->confidence * c.weight});
  return merge_balls(balls, params);
}

DistributedWorldModel merge_world_model(const LocalModel& lm,
                                        std::span<const TeammateModel> teammates,
                                        const MergeParams& params) {
  const std::vector<Contribution> contributions =
      sorted_contributions(lm, teammates, params, "merge_world_model");
  const RobotId self = lm.self.robot;

  DistributedWorldModel dwm;
  dwm.time = lm.time;
  dwm.team.reserve(teammates.size() + 1);
  dwm.team.push_back(lm.self);
  for (const TeammateModel& tm : teammates) {
    AgentState s = tm.state;
    s.robot = tm.robot;
    if (tm.last_event == kNever) s.active = false;  // never heard of: not on the team sheet
    dwm.team.push_back(s);
  }
  small_stable_sort(dwm.team.begin(), dwm.team.end(),
                    [](const AgentState& a, const AgentState& b) { return a.robot < b.robot; });

  // Poses that explain obstacles as team members.
  std::vector<Vec2> team_poses;
  team_poses.reserve(dwm.team.size());
  for (const AgentState& s : dwm.team) {
    const bool known = s.robot == self || s.stamp != kNever;  // never-heard teammates: no pose
    if (known && !s.penalized && is_finite(s.pose.position)) team_poses.push_back(s.pose.position);
  }
  const double ex2 = params.teammate_exclusion_radius * params.teammate_exclusion_radius;

  std::vector<WeightedObstacle> obstacles;
  std::vector<WeightedBall> balls;
  std::size_t reported = 0;
  for (const Contribution& c : contributions) reported += c.obstacles->size();
  obstacles.reserve(reported);
  balls.reserve(contributions.size());
  for (const Contribution& c : contributions) {
    balls.push_back({*c.ball, c.ball->confidence * c.weight});
    for (const ObstacleBelief& o : *c.obstacles) {
      if (o.kind == ObstacleKind::teammate) continue;
      if (!is_finite(o.position) || !is_finite(o.velocity) || !std::isfinite(o.heading) ||
          !std::isfinite(o.confidence)) {
        continue;
      }
      const double w = std::clamp(o.confidence, 0.0, 1.0) * c.weight;
      if (w < params.min_obstacle_weight || w <= 0.0) continue;
      const bool is_team = std::any_of(team_poses.begin(), team_poses.end(), [&](Vec2 t) {
        return (o.position - t).squared_norm() <= ex2;
      });
      if (is_team) continue;
      obstacles.push_back({o, w});
    }
  }
  dwm.ball = merge_balls(balls, params);
  dwm.obstacles = merge_obstacles(obstacles, params);
  return dwm;
}

}  // namespace tacit
