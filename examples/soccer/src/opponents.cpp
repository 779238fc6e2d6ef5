#include "tacit/soccer/opponents.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tacit/soccer/walk_controller.hpp"

namespace tacit::soccer {

const char* to_string(OpponentRole r) {
  switch (r) {
    case OpponentRole::none:
      return "none";
    case OpponentRole::keeper:
      return "keeper";
    case OpponentRole::chaser:
      return "chaser";
    case OpponentRole::second_chaser:
      return "second_chaser";
    case OpponentRole::defender:
      return "defender";
    case OpponentRole::marker:
      return "marker";
  }
  return "invalid";
}

OpponentTeam::OpponentTeam(const SimParams& params) : params_(params) {
  params_.validate();
  intents_.resize(static_cast<std::size_t>(params_.opponent_players));
  order_.reserve(kMaxPlayers);
}

int OpponentTeam::select_roles(const SoccerWorld& world) {
  const OpponentParams& op = params_.opponents;
  const std::span<const RobotBody> team = world.robots(Side::opponent);
  const Vec2 ball = world.ball().position;
  const Vec2 their_goal = params_.field.opponent_goal();
  auto upright = [&](int number) { return team[static_cast<std::size_t>(number - 1)].upright(); };
  for (std::size_t i = 0; i < team.size(); ++i) {
    dist_to_ball_[i] = distance(team[i].pose.position, ball);
  }
  auto ball_dist = [&](int number) { return dist_to_ball_[static_cast<std::size_t>(number - 1)]; };

  // Field players available for roles (player 1 is the keeper).
  order_.clear();
  for (const RobotBody& r : team) {
    if (r.number != 1 && r.upright()) order_.push_back(r.number);
  }
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    const double da = ball_dist(a), db = ball_dist(b);
    return da != db ? da < db : a < b;
  });
  // Chaser with hysteresis.
  if (chaser_ != 0 && (!upright(chaser_) || chaser_ == 1)) chaser_ = 0;
  if (!order_.empty()) {
    if (chaser_ == 0 || ball_dist(order_.front()) + op.chaser_hysteresis < ball_dist(chaser_)) {
      chaser_ = order_.front();
    }
  } else {
    chaser_ = 0;
  }
  std::vector<int>::iterator end = order_.end();
  if (chaser_ != 0) end = std::remove(order_.begin(), order_.end(), chaser_);
  order_.erase(end, order_.end());
  int second = 0;
  if (op.chasers == 2 && !order_.empty()) {
    second = order_.front();
    order_.erase(order_.begin());
  }
  // Defenders: the remaining players nearest their goal.
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
    return distance(team[static_cast<std::size_t>(a - 1)].pose.position, their_goal) <
           distance(team[static_cast<std::size_t>(b - 1)].pose.position, their_goal);
  });
  return second;
}

void OpponentTeam::decide(const SoccerWorld& world, std::span<RobotCommand> out) {
  if (out.size() != intents_.size()) {
    throw std::invalid_argument("OpponentTeam::decide: need one command per opponent");
  }
  for (RobotCommand& c : out) c = RobotCommand{};
  const FieldDimensions& f = params_.field;
  const OpponentParams& op = params_.opponents;
  const std::span<const RobotBody> team = world.robots(Side::opponent);
  const Vec2 ball = world.ball().position;
  const Vec2 their_goal = f.opponent_goal();  // they defend +x
  const Vec2 our_goal = f.own_goal();

  for (std::size_t i = 0; i < team.size(); ++i) {
    intents_[i] = {};
    const RobotBody& r = team[i];
    if (world.game_state() == GameState::ready && r.on_field()) {
      const Pose2 spot = world.kickoff_pose(Side::opponent, r.number);
      intents_[i] = {OpponentRole::none, spot.position, spot.heading};
      out[i].walk = walk_to(r.pose, spot.position, spot.heading, params_);
    }
  }
  if (world.game_state() != GameState::playing) return;

  const int second = select_roles(world);
  auto ball_dist = [&](int number) { return dist_to_ball_[static_cast<std::size_t>(number - 1)]; };

  const Vec2 goal_to_ball = (ball - their_goal).normalized();
  auto set_walk = [&](int number, OpponentRole role, Vec2 target) {
    const std::size_t i = static_cast<std::size_t>(number - 1);
    const RobotBody& r = team[i];
    target = {std::clamp(target.x, -f.half_length(), f.half_length()),
              std::clamp(target.y, -f.half_width(), f.half_width())};
    const double face = (ball - target).angle();
    out[i].walk = walk_to(r.pose, target, face, params_);
    const double heading =
        distance(r.pose.position, target) > 0.3 ? (target - r.pose.position).angle() : face;
    intents_[i] = {role, target, heading};
  };
  auto set_kick = [&](int number, OpponentRole role) {
    const std::size_t i = static_cast<std::size_t>(number - 1);
    const bool shoot = distance(ball, our_goal) <= op.shoot_range;
    const Vec2 aim = shoot ? our_goal : Vec2{ball.x - 3.0, 0.5 * ball.y};
    const double dir = (aim - ball).angle();
    out[i] = approach_and_kick(team[i].pose, ball, dir, params_);
    intents_[i] = {role, ball, dir};
  };

  // Keeper.
  if (!team.empty() && team[0].upright()) {
    const bool in_box = ball.x >= f.half_length() - f.penalty_area_length &&
                        std::abs(ball.y) <= f.penalty_area_width / 2.0;
    bool nearest = true;
    for (const RobotBody& r : team) {
      if (r.number != 1 && r.upright() && ball_dist(r.number) < ball_dist(1)) nearest = false;
    }
    if (in_box && nearest) {
      set_kick(1, OpponentRole::keeper);
    } else {
      const double y =
          std::clamp(0.5 * ball.y, -f.goal_width / 2.0 + 0.1, f.goal_width / 2.0 - 0.1);
      set_walk(1, OpponentRole::keeper, {f.half_length() - op.keeper_depth, y});
    }
  }
  if (chaser_ != 0) set_kick(chaser_, OpponentRole::chaser);
  if (second != 0) {
    set_walk(second, OpponentRole::second_chaser, ball + goal_to_ball * -op.second_chaser_gap);
  }
  std::size_t k = 0;
  for (; k < order_.size() && k < 2; ++k) {
    const double depth = k == 0 ? op.defender_depth1 : op.defender_depth2;
    set_walk(order_[k], OpponentRole::defender, their_goal + goal_to_ball * depth);
  }
  // Markers: our upright field robots, most advanced (largest x) first, each taken once by the
  // nearest free marker.
  std::span<const RobotBody> ours = world.robots(Side::own);
  std::array<bool, kMaxPlayers> marked{};
  for (; k < order_.size(); ++k) {
    const int m = order_[k];
    const Vec2 mp = team[static_cast<std::size_t>(m - 1)].pose.position;
    int best = -1;
    double best_score = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < ours.size(); ++j) {
      if (ours[j].number == 1 || !ours[j].on_field() || marked[j]) continue;
      // Prefer the most advanced, then the nearest.
      const double score = -ours[j].pose.position.x + 0.5 * distance(ours[j].pose.position, mp);
      if (score < best_score) {
        best_score = score;
        best = static_cast<int>(j);
      }
    }
    if (best < 0) {
      set_walk(m, OpponentRole::defender, their_goal + goal_to_ball * op.defender_depth2);
      continue;
    }
    marked[static_cast<std::size_t>(best)] = true;
    const Vec2 target_robot = ours[static_cast<std::size_t>(best)].pose.position;
    set_walk(m, OpponentRole::marker,
             target_robot + (ball - target_robot).normalized() * op.marking_gap);
  }
}

}  // namespace tacit::soccer
