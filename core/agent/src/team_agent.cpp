#include "tacit/core/team_agent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tacit/core/small_stable_sort.hpp"

namespace tacit {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

/// The LM-shaped view of this robot that its teammates hold (consistent-inputs mode).
LocalModel as_local_model(const TeammateModel& as_seen, RobotId robot, double now) {
  LocalModel lm;
  lm.time = now;
  lm.self = as_seen.state;
  lm.self.robot = robot;
  lm.ball = as_seen.ball;
  lm.obstacles = as_seen.obstacles;
  return lm;
}

}  // namespace

void AgentParams::validate() const {
  local.validate();
  teammate.validate();
  merge.validate();
  tacit::validate(coordination);
  tacit::validate(events);
  require(std::isfinite(area_of_interest) && area_of_interest >= 0.0,
          "AgentParams.area_of_interest must be finite and >= 0");
  require(min_site_confidence >= 0.0 && min_site_confidence <= 1.0,
          "AgentParams.min_site_confidence must be in [0, 1]");
}

void AgentConfig::validate() const {
  require(team_size >= 1 && team_size <= 20, "AgentConfig.team_size must be in 1..20");
  require(robot >= 1 && robot <= team_size, "AgentConfig.robot must be in 1..team_size");
  require(std::isfinite(match_duration) && match_duration > 0.0,
          "AgentConfig.match_duration must be finite and > 0");
  require(team_budget > 0, "AgentConfig.team_budget must be > 0");
  require(is_finite(initial_pose.position) && std::isfinite(initial_pose.heading),
          "AgentConfig.initial_pose must be finite");
  params.validate();
}

namespace {

BudgetParams budget_params(const AgentConfig& c) {
  BudgetParams b;
  b.team_budget = c.team_budget;
  b.match_duration = c.match_duration;
  b.team_size = c.team_size;
  // Reserves scale with the budget (B-Human's 30 / 15 of 1200) so small test budgets stay valid.
  b.normal_reserve = std::max(0, c.team_budget * 30 / 1200);
  b.priority_reserve = std::max(0, c.team_budget * 15 / 1200);
  b.sharing = c.budget_sharing;
  return b;
}

const AgentConfig& validated(const AgentConfig& c) {
  c.validate();
  return c;
}

}  // namespace

TeamAgent::TeamAgent(const AgentConfig& config, std::uint64_t seed)
    : config_(validated(config)),
      traits_(traits_of(config.mode)),
      rng_(seed),
      estimator_(config.robot, config.params.local, config.initial_pose, rng_),
      self_as_seen_(config.robot, config.params.teammate),
      event_policy_(config.params.events),
      budget_(budget_params(config), config.robot - 1) {
  for (RobotId j = 1; j <= config_.team_size; ++j) {
    if (j == config_.robot) continue;
    teammates_.push_back(make_teammate_model(j));
  }
  pending_.resize(teammates_.size());
  if (traits_.fixed_rate) {
    fixed_rate_ = FixedRatePolicy::for_budget(config_.match_duration, config_.team_size,
                                              config_.team_budget, config_.robot - 1);
  }
  target_ = config_.initial_pose.position;
  if (!traits_.every_tick && !traits_.fixed_rate) event_policy_.raise(kReasonHello);
}

void TeamAgent::on_event(const TeamEvent& event) {
  ++counters_.events_received;
  const RobotId s = event.sender;
  if (s < 1 || s > config_.team_size || s == config_.robot) {
    ++counters_.events_invalid;
    return;
  }
  const std::size_t slot = static_cast<std::size_t>(s < config_.robot ? s - 1 : s - 2);
  // A teammate (re)started after our last event reached the team: it has not heard us.
  if ((event.reasons & kReasonHello) && !traits_.every_tick && !traits_.fixed_rate &&
      !(last_accepted_send_ >= event.stamp))
    event_policy_.raise(kReasonAnswer);
  pending_[slot].push_back(event);
}

TeammatePrediction TeamAgent::hint_for(RobotId robot) const {
  TeammatePrediction hint;
  // Consistent inputs: every robot predicts robot j from j's own events alone (toward the walk
  // target j reported), so all models of j are the same function of the same events.
  if (traits_.consistent_inputs) return hint;
  if (robot == config_.robot) {
    if (have_assignment_ && role_ != kNoRole) {
      hint.has_walk_target = true;
      hint.walk_target = target_;
      hint.role = role_;
    }
    return hint;
  }
  if (!have_assignment_) return hint;
  if (const AgentAssignment* a = assignment_.find(robot); a != nullptr && a->role) {
    hint.has_walk_target = true;
    hint.walk_target = a->target;
    hint.role = to_role_id(a->role);
  }
  return hint;
}

void TeamAgent::update_position_generator(const DistributedWorldModel& dwm) {
  sites_.clear();
  nodes_.clear();
  if (traits_.generator == PositionGenerator::none) return;
  for (const ObstacleBelief& o : dwm.obstacles) {
    if (o.kind == ObstacleKind::teammate || o.confidence < config_.params.min_site_confidence)
      continue;
    if (!is_finite(o.position) || !std::isfinite(o.heading)) continue;
    AsymmetricSite s;
    s.at = o.position;
    if (traits_.generator == PositionGenerator::elvd) {
      s.dir = Vec2::from_polar(1.0, o.heading);
      s.f = config_.params.area_of_interest;
    }
    sites_.push_back(s);
  }
  const Bounds bounds = Bounds::of_field(config_.params.coordination.field);
  if (traits_.generator == PositionGenerator::point_voronoi) {
    std::vector<Vec2> points;
    points.reserve(sites_.size());
    for (const AsymmetricSite& s : sites_) points.push_back(s.at);
    pvd_ = point_voronoi(points, bounds);
    nodes_ = pvd_.nodes;
  } else {
    ElvdOptions options;
    options.trace_bisectors = config_.params.trace_bisectors;
    options.certify_nodes = config_.params.certify_elvd_nodes;
    elvd_ = elliptical_line_voronoi(sites_, bounds, options);
    nodes_ = elvd_.nodes;
  }
}

Vec2 TeamAgent::local_target(const LocalModel& lm, const AgentAssignment& mine) const {
  if (mine.task < 0 || static_cast<std::size_t>(mine.task) >= assignment_.tasks.size())
    return mine.target;
  const Task& shared = assignment_.tasks[static_cast<std::size_t>(mine.task)];
  const CoordinationParams& cp = config_.params.coordination;
  try {
    // The task targets depend on the ball alone (make_tasks): the ball of f on the private
    // inputs is all of the private DWM that is needed.
    DistributedWorldModel private_dwm;
    private_dwm.ball = merge_world_ball(lm, teammates_, config_.params.merge);
    // No ball in the private inputs (lost, and no teammate sees it): its position means
    // nothing, so keep the place the shared decision computed.
    if (!private_dwm.ball.valid) return mine.target;
    const std::vector<Task> tasks = make_tasks(
        private_dwm, assignment_.context, cp.profiles.of(assignment_.context), cp.field, cp.tasks);
    for (const Task& t : tasks) {
      if (t.name != shared.name) continue;
      // The shared refinement (toward V's nearest node), carried over as an offset.
      return clamp_to_field(t.target + (mine.target - shared.target), cp.field,
                            cp.tasks.field_margin);
    }
  } catch (const std::invalid_argument&) {
    // f or the task targets refused the private inputs: keep the shared target
  }
  return mine.target;
}

AgentOutput TeamAgent::tick(double now, const PerceptionFrame& frame, GameState game_state,
                            int team_packets_used) {
  // Ψ
  const LocalModel& lm = estimator_.update(frame, rng_);

  // δ for every teammate: the events received since the last tick, in stamp order, then
  // prediction to now toward the target this robot computed for the teammate.
  for (std::size_t k = 0; k < teammates_.size(); ++k) {
    TeammateModel& model = teammates_[k];
    const TeammatePrediction hint = hint_for(model.robot);
    std::vector<TeamEvent>& events = pending_[k];
    small_stable_sort(events.begin(), events.end(),
                      [](const TeamEvent& a, const TeamEvent& b) { return a.stamp < b.stamp; });
    for (const TeamEvent& e : events) {
      TeammateUpdate status = TeammateUpdate::predicted;
      model = update_teammate_model(model, &e, now, hint, config_.params.teammate, &status);
      if (status == TeammateUpdate::event_applied)
        ++counters_.events_applied;
      else if (status == TeammateUpdate::event_stale)
        ++counters_.events_stale;
      else
        ++counters_.events_invalid;
    }
    if (events.empty())
      model = update_teammate_model(model, nullptr, now, hint, config_.params.teammate);
    events.clear();
  }

  // f: with consistent inputs this robot stands in the DWM as its teammates model it — its
  // pose, ball and obstacles as last sent and predicted by δ — so every robot that heard the same
  // events merges the same models into the same DWM.
  const TeammatePrediction self_hint = hint_for(config_.robot);
  const TeammateModel& as_seen = self_as_seen_.predict(now, self_hint);
  if (traits_.consistent_inputs) {
    LocalModel shared = as_local_model(as_seen, config_.robot, now);
    // ... and with the weight they give it (its model confidence, which decays with the age of
    // its last event), not local_model_confidence: otherwise this robot alone would weigh its
    // ball and obstacles differently and, near a tie, compute another assignment.
    MergeParams merge = config_.params.merge;
    merge.local_model_confidence =
        std::isfinite(as_seen.confidence) ? std::clamp(as_seen.confidence, 0.0, 1.0) : 0.0;
    dwm_ = merge_world_model(shared, teammates_, merge);
  } else {
    dwm_ = merge_world_model(lm, teammates_, config_.params.merge);
  }

  // V, then context, tasks, UEM, W and Φ.
  try {
    update_position_generator(dwm_);  // sites_ stays empty without a generator: no W then
    const PersistenceState previous =
        traits_.consistent_inputs ? persistence_from_reported(dwm_, now) : persistence_;
    assignment_ = coordinate(dwm_, nodes_, sites_, config_.params.coordination, previous, now,
                             traits_.method);
    persistence_ = assignment_.persistence;
    have_assignment_ = true;
  } catch (const std::invalid_argument&) {
    ++counters_.coordination_errors;  // keep the previous assignment
  }

  AgentOutput out;
  role_ = kNoRole;
  target_ = lm.self.pose.position;
  if (have_assignment_) {
    if (const AgentAssignment* mine = assignment_.find(config_.robot); mine && mine->role) {
      role_ = to_role_id(mine->role);
      target_ = traits_.local_targets ? local_target(lm, *mine) : mine->target;
    }
    out.team_roles.reserve(assignment_.agents.size());
    for (const AgentAssignment& a : assignment_.agents)
      out.team_roles.emplace_back(a.robot, to_role_id(a.role));
  }
  estimator_.set_intent(role_, target_);
  out.role = role_;
  out.target = target_;

  // Should we tell the team something?
  if (traits_.every_tick) {
    out.event_to_send = make_event(now, game_state, kReasonPeriodic);
  } else if (traits_.fixed_rate) {
    if (fixed_rate_->due(now)) {
      ++counters_.sends_wanted;
      if (team_packets_used < config_.team_budget)
        out.event_to_send = make_event(now, game_state, kReasonPeriodic);
      else
        ++counters_.sends_held_by_budget;
    }
  } else {
    const ModelDrift drift = model_drift(as_seen, lm);
    const EventSnapshot snapshot = make_snapshot(lm, game_state, role_, drift.pose_error,
                                                 drift.ball_error, drift.role_mismatch);
    const EventDecision decision = event_policy_.update(snapshot);
    if (decision.send) {
      ++counters_.sends_wanted;
      if (budget_.may_send(now, decision.priority, std::max(0, team_packets_used)))
        out.event_to_send = make_event(now, game_state, decision.reasons);
      else
        ++counters_.sends_held_by_budget;
    }
  }
  return out;
}

void TeamAgent::perceive(const PerceptionFrame& frame) {
  estimator_.update(frame, rng_);
}

void TeamAgent::on_event_sent(const TeamEvent& event, bool accepted, double now) {
  if (!accepted) {
    ++counters_.sends_refused;
    return;
  }
  ++counters_.sends_accepted;
  last_accepted_send_ = now;
  self_as_seen_.on_sent(event, now, hint_for(config_.robot));
  if (traits_.every_tick) return;
  if (traits_.fixed_rate) {
    fixed_rate_->on_sent(now);
    return;
  }
  event_policy_.on_sent(now);
  budget_.on_sent(now);
}

TeamEvent TeamAgent::make_event(double now, GameState game_state, std::uint16_t reasons) const {
  const LocalModel& lm = estimator_.model();
  TeamEvent e;
  e.sender = config_.robot;
  e.stamp = now;
  e.reasons = reasons;
  e.game_state = game_state;
  e.pose = lm.self.pose;
  e.pose_confidence = std::clamp(lm.self.pose_confidence, 0.0, 1.0);
  e.velocity = lm.self.velocity;
  e.walk_target = target_;
  e.role = role_;
  e.fallen = lm.self.fallen;
  e.penalized = lm.self.penalized;
  e.ball_valid = lm.ball.valid;
  if (lm.ball.valid) {
    e.ball_position = lm.ball.position;
    e.ball_velocity = lm.ball.velocity;
    e.ball_confidence = std::clamp(lm.ball.confidence, 0.0, 1.0);
    e.ball_age = std::max(0.0, now - lm.ball.last_seen);
  }
  std::vector<ObstacleBelief> obstacles;
  obstacles.reserve(lm.obstacles.size());
  for (const ObstacleBelief& o : lm.obstacles)
    if (o.kind != ObstacleKind::teammate) obstacles.push_back(o);
  small_stable_sort(
      obstacles.begin(), obstacles.end(),
      [](const ObstacleBelief& a, const ObstacleBelief& b) { return a.confidence > b.confidence; });
  e.obstacles.reserve(obstacles.size());
  for (const ObstacleBelief& o : obstacles)
    e.obstacles.push_back({o.position, o.heading, std::clamp(o.confidence, 0.0, 1.0)});
  return e;
}

}  // namespace tacit
