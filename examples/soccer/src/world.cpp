#include "tacit/soccer/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tacit/core/ball_physics.hpp"

namespace tacit::soccer {
namespace {

constexpr double kPi = 3.141592653589793;

int index(Side s) {
  return static_cast<int>(s);
}

/// Kick-off slots of players 1..6 as fractions of (half length, half width), own team (x < 0).
/// The highest-numbered player of a team of n >= 2 is the kick taker and uses the centre spot.
constexpr std::array<std::array<double, 2>, 6> kKickoffSlots = {{
    {-0.933, 0.0},    // 1 goalie, 0.3 m in front of the goal line on a 9 m field
    {-0.667, 0.367},  // 2
    {-0.667, -0.367},
    {-0.444, 0.0},
    {-0.267, 0.6},
    {-0.267, -0.6},
}};

WalkCommand clip(const WalkCommand& c, const WalkParams& w) {
  if (!std::isfinite(c.forward) || !std::isfinite(c.left) || !std::isfinite(c.turn)) {
    throw std::invalid_argument("SoccerWorld::step: walk command is not finite");
  }
  WalkCommand out = c;
  const double fmax = out.forward >= 0.0 ? w.forward_max : w.backward_max;
  const double s = std::hypot(out.forward / fmax, out.left / w.sideways_max);
  if (s > 1.0) {
    out.forward /= s;
    out.left /= s;
  }
  out.turn = std::clamp(out.turn, -w.turn_max, w.turn_max);
  return out;
}

void integrate(Pose2& pose, const WalkCommand& c, double h) {
  const double mid = pose.heading + 0.5 * c.turn * h;
  pose.position += Vec2{c.forward * h, c.left * h}.rotated(mid);
  pose.heading = normalize_angle(pose.heading + c.turn * h);
}

}  // namespace

const char* to_string(BodyStatus s) {
  switch (s) {
    case BodyStatus::active:
      return "active";
    case BodyStatus::kicking:
      return "kicking";
    case BodyStatus::fallen:
      return "fallen";
    case BodyStatus::penalized:
      return "penalized";
  }
  return "invalid";
}

SoccerWorld::SoccerWorld(const SimParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {
  params_.validate();
  for (Side s : {Side::own, Side::opponent}) {
    const int n = s == Side::own ? params_.own_players : params_.opponent_players;
    auto& team = robots_[index(s)];
    team.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      team[static_cast<std::size_t>(i)].side = s;
      team[static_cast<std::size_t>(i)].number = i + 1;
    }
  }
  events_.reserve(64);
  kickoff_ = params_.game.own_kickoff_first ? Side::own : Side::opponent;
  start_ready(kickoff_);
  for (Side s : {Side::own, Side::opponent}) {
    for (RobotBody& r : robots_[index(s)]) {
      r.pose = kickoff_pose(s, r.number);
      r.odometry_pose = r.pose;
    }
  }
  events_.clear();
}

const RobotBody& SoccerWorld::robot(Side s, int number) const {
  const auto& team = robots_[index(s)];
  if (number < 1 || number > static_cast<int>(team.size())) {
    throw std::out_of_range("SoccerWorld::robot: no player " + std::to_string(number));
  }
  return team[static_cast<std::size_t>(number - 1)];
}

RobotBody& SoccerWorld::body(Side s, int number) {
  return const_cast<RobotBody&>(static_cast<const SoccerWorld*>(this)->robot(s, number));
}

Pose2 SoccerWorld::kickoff_pose(Side s, int number) const {
  const int n = static_cast<int>(robots_[index(s)].size());
  if (number < 1 || number > n) {
    throw std::out_of_range("SoccerWorld::kickoff_pose: no player " + std::to_string(number));
  }
  const FieldDimensions& f = params_.field;
  Vec2 p;
  if (n >= 2 && number == n) {
    const bool taker = kickoff_ == s;
    const double gap = params_.walk.robot_radius + params_.ball.radius + 0.05;
    p = taker ? Vec2{-gap, 0.0} : Vec2{-(f.centre_circle_radius + 0.25), 0.0};
  } else {
    const auto& slot = kKickoffSlots[static_cast<std::size_t>(number - 1)];
    p = {slot[0] * f.half_length(), slot[1] * f.half_width()};
  }
  if (attack_sign(s) > 0.0) return {p, 0.0};
  return {-p, kPi};
}

Pose2 SoccerWorld::to_team_frame(Side s, const Pose2& p) const {
  if (attack_sign(s) > 0.0) return p;
  return {-p.position, normalize_angle(p.heading + kPi)};
}

double SoccerWorld::to_team_frame(Side s, double direction) const {
  return attack_sign(s) > 0.0 ? direction : normalize_angle(direction + kPi);
}

void SoccerWorld::swap_ends() {
  swapped_ = !swapped_;
  for (auto& team : robots_) {
    for (RobotBody& r : team) {
      r.pose = {-r.pose.position, normalize_angle(r.pose.heading + kPi)};
      r.velocity = {};
      r.turn_rate = 0.0;
    }
  }
  ball_.position = -ball_.position;
  ball_.velocity = {};
}

bool SoccerWorld::is_shot(const RobotBody& r, Vec2 velocity) const {
  const FieldDimensions& f = params_.field;
  const double line = attack_sign(r.side) * f.half_length();
  const Vec2 from = ball_.position;
  if (velocity.x * attack_sign(r.side) <= 0.0) return false;
  const double t = (line - from.x) / velocity.x;  // > 0: the line is ahead along x
  if (!(t > 0.0)) return false;
  const double y = from.y + velocity.y * t;
  if (std::abs(y) >= f.goal_width / 2.0) return false;
  const double path = t * velocity.norm();
  const double speed = velocity.norm();
  const double reach = params_.ball.deceleration > 0.0
                           ? speed * speed / (2.0 * params_.ball.deceleration)
                           : path + 1.0;
  return reach >= path;
}

void SoccerWorld::emit(WorldEventKind kind, Side side, int number) {
  events_.push_back({kind, side, number, time_});
}

void SoccerWorld::enter_state(GameState s) {
  state_ = s;
  state_since_ = time_;
  emit(WorldEventKind::state_change, Side::own, 0);
}

void SoccerWorld::start_ready(Side kickoff) {
  kickoff_ = kickoff;
  ball_.position = {};
  ball_.velocity = {};
  for (auto& team : robots_) {
    for (RobotBody& r : team) {
      if (r.status == BodyStatus::kicking) r.status = BodyStatus::active;
    }
  }
  enter_state(GameState::ready);
}

void SoccerWorld::set_ball(Vec2 position, Vec2 velocity) {
  if (!is_finite(position) || !is_finite(velocity)) {
    throw std::invalid_argument("SoccerWorld::set_ball: not finite");
  }
  ball_.position = position;
  ball_.velocity = velocity;
}

void SoccerWorld::place_robot(Side s, int number, const Pose2& pose) {
  if (!is_finite(pose.position) || !std::isfinite(pose.heading)) {
    throw std::invalid_argument("SoccerWorld::place_robot: pose not finite");
  }
  body(s, number).pose = pose;
}

void SoccerWorld::start_playing() {
  if (state_ != GameState::playing) enter_state(GameState::playing);
}

void SoccerWorld::force_fall(Side s, int number) {
  fall(body(s, number));
}
void SoccerWorld::force_penalty(Side s, int number) {
  penalise(body(s, number));
}

bool SoccerWorld::everyone_placed() const {
  for (Side s : {Side::own, Side::opponent}) {
    for (const RobotBody& r : robots_[index(s)]) {
      if (!r.on_field()) continue;
      if (distance(r.pose.position, kickoff_pose(s, r.number).position) >
          params_.game.placement_tolerance) {
        return false;
      }
    }
  }
  return true;
}

void SoccerWorld::place_stragglers() {
  for (Side s : {Side::own, Side::opponent}) {
    for (RobotBody& r : robots_[index(s)]) {
      if (!r.on_field()) continue;
      const Pose2 spot = kickoff_pose(s, r.number);
      if (distance(r.pose.position, spot.position) > params_.game.placement_tolerance) {
        r.pose = spot;  // the referee carries it there (odometry does not see it)
        ++r.placements;
      }
      if (r.status == BodyStatus::fallen) {
        r.status = BodyStatus::active;  // placed upright
      }
      r.velocity = {};
      r.turn_rate = 0.0;
    }
  }
}

void SoccerWorld::fall(RobotBody& r) {
  if (!r.on_field()) return;
  const FallParams& f = params_.fall;
  r.status = BodyStatus::fallen;
  r.status_until = time_ + rng_.uniform(f.down_min, f.down_max);
  r.velocity = {};
  r.turn_rate = 0.0;
  r.pose.position +=
      Vec2{rng_.normal(0.0, f.getup_position_stddev), rng_.normal(0.0, f.getup_position_stddev)};
  r.pose.heading = normalize_angle(r.pose.heading + rng_.normal(0.0, f.getup_heading_stddev));
  ++r.falls;
  emit(WorldEventKind::fall, r.side, r.number);
}

void SoccerWorld::penalise(RobotBody& r) {
  if (!r.on_field()) return;
  const FieldDimensions& f = params_.field;
  r.status = BodyStatus::penalized;
  r.status_until = time_ + params_.penalty.duration;
  r.velocity = {};
  r.turn_rate = 0.0;
  // Off the carpet, out of everyone's way (it is neither simulated nor perceived there).
  const double side_sign = attack_sign(r.side);
  r.pose.position = {side_sign * (-f.half_length() + 0.5 * r.number),
                     side_sign * (f.half_width() + f.border + 1.0)};
  ++r.penalties;
  emit(WorldEventKind::penalty, r.side, r.number);
}

void SoccerWorld::unpenalise(RobotBody& r) {
  const FieldDimensions& f = params_.field;
  const double x = attack_sign(r.side) > 0.0 ? -f.half_length() + f.penalty_mark_distance
                                             : f.half_length() - f.penalty_mark_distance;
  const double y_sign = ball_.position.y > 0.0 ? -1.0 : 1.0;  // the touch line farther away
  r.pose = {{x, y_sign * f.half_width()}, -y_sign * kPi / 2.0};
  ++r.placements;
  r.status = BodyStatus::active;
  r.velocity = {};
  r.turn_rate = 0.0;
}

void SoccerWorld::update_statuses() {
  for (auto& team : robots_) {
    for (RobotBody& r : team) {
      if (r.status == BodyStatus::active || time_ < r.status_until) continue;
      switch (r.status) {
        case BodyStatus::fallen:
          r.status = BodyStatus::active;
          break;
        case BodyStatus::kicking:
          resolve_kick(r);
          break;
        case BodyStatus::penalized:
          unpenalise(r);
          break;
        case BodyStatus::active:
          break;
      }
    }
  }
}

void SoccerWorld::start_kick(RobotBody& r, const RobotCommand& c) {
  if (!std::isfinite(c.kick_direction)) {
    throw std::invalid_argument("SoccerWorld::step: kick direction is not finite");
  }
  const KickParams& k = params_.kick;
  r.status = BodyStatus::kicking;
  r.status_until = time_ + rng_.uniform(k.duration_min, k.duration_max);
  r.kick_direction = c.kick_direction;
  r.kick_speed = std::isfinite(c.kick_speed) ? std::max(0.0, c.kick_speed) : 0.0;
  r.velocity = {};
  r.turn_rate = 0.0;
  ++r.kicks;
}

void SoccerWorld::resolve_kick(RobotBody& r) {
  r.status = BodyStatus::active;
  if (state_ != GameState::playing) return;
  const KickParams& k = params_.kick;
  const Vec2 rel = r.pose.to_local(ball_.position);
  const double gap = rel.norm() - params_.walk.robot_radius - params_.ball.radius;
  if (gap > k.reach || std::abs(rel.angle()) > k.cone_half_angle) return;  // missed
  const double offset = std::clamp(normalize_angle(r.kick_direction - r.pose.heading),
                                   -k.max_direction_offset, k.max_direction_offset);
  const double dir = r.pose.heading + offset + rng_.normal(0.0, k.direction_stddev);
  const double mean = r.kick_speed > 0.0 ? r.kick_speed : k.speed_mean;
  const double sigma = r.kick_speed > 0.0 ? k.speed_stddev * mean / k.speed_mean : k.speed_stddev;
  const double speed = std::clamp(rng_.normal(mean, sigma), 0.1, params_.ball.max_speed);
  ball_.velocity = Vec2::from_polar(speed, dir);
  ball_.last_touch = r.side;
  ++r.kicks_connected;
  if (is_shot(r, ball_.velocity)) ++r.shots;
  emit(WorldEventKind::kick, r.side, r.number);
}

void SoccerWorld::move_robots(std::span<const RobotCommand> own, std::span<const RobotCommand> opp,
                              double h) {
  const bool can_walk = state_ == GameState::ready || state_ == GameState::playing;
  for (Side s : {Side::own, Side::opponent}) {
    std::span<const RobotCommand> cmds = s == Side::own ? own : opp;
    for (RobotBody& r : robots_[index(s)]) {
      if (r.status != BodyStatus::active || !can_walk) {
        r.velocity = {};
        r.turn_rate = 0.0;
        continue;
      }
      const WalkCommand c = clip(cmds[static_cast<std::size_t>(r.number - 1)].walk, params_.walk);
      const Vec2 before = r.pose.position;
      integrate(r.pose, c, h);
      integrate(r.odometry_pose, c, h);
      r.velocity = (r.pose.position - before) / h;
      r.turn_rate = c.turn;
    }
  }
}

void SoccerWorld::collide_robots(double h) {
  const double min_d = 2.0 * params_.walk.robot_radius;
  const FieldDimensions& f = params_.field;
  const double xmax = f.half_length() + f.border - params_.walk.robot_radius;
  const double ymax = f.half_width() + f.border - params_.walk.robot_radius;
  const bool pushing_counts = params_.penalty.enabled && state_ == GameState::playing;
  const double push_p = 1.0 - std::exp(-params_.penalty.pushing_rate_per_s * h);
  for (int sa = 0; sa < 2; ++sa) {
    for (std::size_t ia = 0; ia < robots_[sa].size(); ++ia) {
      RobotBody& a = robots_[sa][ia];
      if (!a.on_field()) continue;
      for (int sb = sa; sb < 2; ++sb) {
        for (std::size_t ib = sb == sa ? ia + 1 : 0; ib < robots_[sb].size(); ++ib) {
          RobotBody& b = robots_[sb][ib];
          if (!b.on_field()) continue;
          const Vec2 d = b.pose.position - a.pose.position;
          const double d2 = d.squared_norm();
          if (d2 >= min_d * min_d) continue;
          const double dist = std::sqrt(d2);
          const Vec2 n = dist > 1e-9 ? d / dist : Vec2{1.0, 0.0};
          const double overlap = min_d - dist;
          // Pushing is judged on the approach speed before the bodies are separated.
          if (pushing_counts && sa != sb) {
            if (a.on_field() && a.velocity.dot(n) > params_.penalty.pushing_min_speed &&
                rng_.uniform() < push_p) {
              penalise(a);
            }
            if (b.on_field() && b.velocity.dot(-n) > params_.penalty.pushing_min_speed &&
                rng_.uniform() < push_p) {
              penalise(b);
            }
          }
          a.in_contact = b.in_contact = true;
          if (!a.on_field() || !b.on_field()) continue;
          a.pose.position -= n * (0.5 * overlap);
          b.pose.position += n * (0.5 * overlap);
        }
      }
    }
  }
  for (auto& team : robots_) {
    for (RobotBody& r : team) {
      if (!r.on_field()) continue;
      r.pose.position.x = std::clamp(r.pose.position.x, -xmax, xmax);
      r.pose.position.y = std::clamp(r.pose.position.y, -ymax, ymax);
    }
  }
}

void SoccerWorld::move_ball(double h) {
  const BallMotion m = roll_ball(ball_.position, ball_.velocity, h, params_.ball.deceleration);
  ball_.position = m.position;
  ball_.velocity = m.velocity;
  const double contact = params_.walk.robot_radius + params_.ball.radius;
  const double e = params_.ball.robot_restitution;
  for (auto& team : robots_) {
    for (RobotBody& r : team) {
      if (!r.on_field()) continue;
      const Vec2 d = ball_.position - r.pose.position;
      const double d2 = d.squared_norm();
      if (d2 >= contact * contact) continue;
      const double dist = std::sqrt(d2);
      const Vec2 n = dist > 1e-9 ? d / dist : Vec2::from_polar(1.0, r.pose.heading);
      ball_.position = r.pose.position + n * contact;
      const double vn = (ball_.velocity - r.velocity).dot(n);
      if (vn < 0.0) ball_.velocity -= n * ((1.0 + e) * vn);
      ball_.last_touch = r.side;
    }
  }
  const double speed = ball_.velocity.norm();
  if (speed > params_.ball.max_speed) ball_.velocity *= params_.ball.max_speed / speed;
}

void SoccerWorld::referee_ball() {
  const FieldDimensions& f = params_.field;
  const double r = params_.ball.radius;
  const Vec2 p = ball_.position;
  const double hl = f.half_length(), hw = f.half_width();
  if (std::abs(p.x) > hl + r) {
    const bool at_opponent_goal = p.x > 0.0;  // the goal at +x (the opponents' without a swap)
    const Side plus = attack_sign(Side::own) > 0.0 ? Side::own : Side::opponent;
    if (std::abs(p.y) < f.goal_width / 2.0) {
      const Side scorer = at_opponent_goal ? plus : other(plus);
      ++score_[index(scorer)];
      emit(WorldEventKind::goal, scorer, 0);
      start_ready(other(scorer));
      return;
    }
    // Over the goal line outside the posts.
    const Side defender = at_opponent_goal ? other(plus) : plus;
    const double sx = at_opponent_goal ? 1.0 : -1.0;
    const double sy = p.y >= 0.0 ? 1.0 : -1.0;
    if (ball_.last_touch != defender) {  // goal kick
      ball_.position = {sx * (hl - f.goal_area_length), sy * f.goal_area_width / 2.0};
    } else {  // corner kick
      ball_.position = {sx * (hl - 0.1), sy * (hw - 0.1)};
    }
    ball_.velocity = {};
    emit(WorldEventKind::ball_out, ball_.last_touch, 0);
    return;
  }
  if (std::abs(p.y) > hw + r) {
    const double back = -attack_sign(ball_.last_touch);
    const double x = std::clamp(p.x + back, -hl + 0.1, hl - 0.1);
    ball_.position = {x, (p.y > 0.0 ? 1.0 : -1.0) * (hw - 0.1)};
    ball_.velocity = {};
    emit(WorldEventKind::ball_out, ball_.last_touch, 0);
  }
}

void SoccerWorld::apply_hazards(double dt) {
  const bool walking_state = state_ == GameState::ready || state_ == GameState::playing;
  if (!walking_state) return;
  const FallParams& f = params_.fall;
  const FieldDimensions& fd = params_.field;
  const double m = params_.penalty.leave_field_margin;
  for (auto& team : robots_) {
    for (RobotBody& r : team) {
      if (!r.upright()) continue;
      const bool moving = r.velocity.norm() > 0.02 || std::abs(r.turn_rate) > 0.05;
      const double hazard =
          (moving ? f.rate_per_min / 60.0 : 0.0) + (r.in_contact ? f.contact_rate_per_s : 0.0);
      if (hazard > 0.0 && rng_.uniform() < 1.0 - std::exp(-hazard * dt)) {
        fall(r);
        continue;
      }
      if (params_.penalty.enabled && state_ == GameState::playing &&
          (std::abs(r.pose.position.x) > fd.half_length() + m ||
           std::abs(r.pose.position.y) > fd.half_width() + m)) {
        penalise(r);
      }
    }
  }
}

void SoccerWorld::step(std::span<const RobotCommand> own, std::span<const RobotCommand> opponent) {
  if (own.size() != robots_[0].size() || opponent.size() != robots_[1].size()) {
    throw std::invalid_argument("SoccerWorld::step: need one command per robot (own " +
                                std::to_string(robots_[0].size()) + ", opponent " +
                                std::to_string(robots_[1].size()) + ")");
  }
  for (std::span<const RobotCommand> cmds : {own, opponent}) {
    for (const RobotCommand& c : cmds) {
      if (!std::isfinite(c.walk.forward) || !std::isfinite(c.walk.left) ||
          !std::isfinite(c.walk.turn) || !std::isfinite(c.kick_direction)) {
        throw std::invalid_argument("SoccerWorld::step: command is not finite");
      }
    }
  }
  events_.clear();
  if (state_ == GameState::finished) return;
  const double dt = params_.dt();

  // The state at the start of the step holds for the whole step (what the runner recorded).
  const GameState at_start = state_;
  const bool was_playing = at_start == GameState::playing;

  update_statuses();
  for (auto& team : robots_) {
    for (RobotBody& r : team) r.in_contact = false;
  }
  if (state_ == GameState::playing) {
    for (Side s : {Side::own, Side::opponent}) {
      std::span<const RobotCommand> cmds = s == Side::own ? own : opponent;
      for (RobotBody& r : robots_[index(s)]) {
        const RobotCommand& c = cmds[static_cast<std::size_t>(r.number - 1)];
        if (r.status == BodyStatus::active && c.kick) start_kick(r, c);
      }
    }
  }

  const double h = dt / params_.substeps;
  for (int i = 0; i < params_.substeps; ++i) {
    move_robots(own, opponent, h);
    collide_robots(h);
    if (state_ == GameState::playing) {
      move_ball(h);
      referee_ball();
    }
  }
  apply_hazards(dt);

  // Times are tick counts times dt (no drift from summing dt).
  ++ticks_;
  time_ = static_cast<double>(ticks_) * dt;
  if (was_playing) {
    ++playing_ticks_;
    ++half_playing_ticks_;
    playing_time_ = static_cast<double>(playing_ticks_) * dt;
    // The half ends on the tick that completes it (tolerance for the rounding of n * dt).
    if (static_cast<double>(half_playing_ticks_) * dt >= params_.game.half_minutes * 60.0 - 1e-9) {
      emit(WorldEventKind::half_end, Side::own, half_);
      half_playing_ticks_ = 0;
      if (half_ + 1 < params_.game.halves) {
        ++half_;
        if (params_.game.swap_sides) swap_ends();
        const bool own_first = params_.game.own_kickoff_first;
        const bool own_kicks = (half_ % 2 == 0) == own_first;
        start_ready(own_kicks ? Side::own : Side::opponent);
      } else {
        enter_state(GameState::finished);
      }
    }
  }

  // Referee timing, deciding the state of the next step (not in a step that changed it).
  if (state_ != at_start) return;
  if (state_ == GameState::ready &&
      (everyone_placed() || time_ - state_since_ >= params_.game.ready_max_s - 1e-9)) {
    place_stragglers();
    ball_.position = {};
    ball_.velocity = {};
    enter_state(GameState::set);
  } else if (state_ == GameState::set && time_ - state_since_ >= params_.game.set_s - 1e-9) {
    enter_state(GameState::playing);
  }
}

}  // namespace tacit::soccer
