#include "tacit/core/team_agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tacit/core/small_stable_sort.hpp"
#include "tacit/core/splitmix64.hpp"

namespace tacit {

namespace {

/// s after the lacking teammate's event before the first robot relays (AgentParams::urgent_relay):
/// a packet another robot sent in the same instant carried the relay already.
constexpr double kUrgentRelayWait = 0.05;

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
  require(std::isfinite(commit_delay) && commit_delay >= 0.0,
          "AgentParams.commit_delay must be finite and >= 0");
  require(std::isfinite(striker_commit_delay) && striker_commit_delay >= 0.0,
          "AgentParams.striker_commit_delay must be finite and >= 0");
  require(std::isfinite(commit_delay_per_loss) && commit_delay_per_loss >= 0.0,
          "AgentParams.commit_delay_per_loss must be finite and >= 0");
  require(std::isfinite(striker_commit_delay_per_loss) && striker_commit_delay_per_loss >= 0.0,
          "AgentParams.striker_commit_delay_per_loss must be finite and >= 0");
  require(std::isfinite(striker_commit_delay_per_loss_squared) &&
              striker_commit_delay_per_loss_squared >= 0.0,
          "AgentParams.striker_commit_delay_per_loss_squared must be finite and >= 0");
  require(std::isfinite(striker_out_delay) && striker_out_delay >= 0.0,
          "AgentParams.striker_out_delay must be finite and >= 0");
  striker.validate();
  require(std::isfinite(records_pose_drift) && records_pose_drift >= 0.0,
          "AgentParams.records_pose_drift must be finite and >= 0");
  require(std::isfinite(records_ball_drift) && records_ball_drift >= 0.0,
          "AgentParams.records_ball_drift must be finite and >= 0");
  require(std::isfinite(max_record_age) && max_record_age > 0.0,
          "AgentParams.max_record_age must be finite and > 0");
  require(std::isfinite(repair_after) && repair_after > 0.0,
          "AgentParams.repair_after must be finite and > 0");
  require(std::isfinite(assumed_loss) && assumed_loss >= 0.0 && assumed_loss <= 1.0,
          "AgentParams.assumed_loss must be in [0, 1]");
  require(urgent_repair == 0.0 || urgent_repair == 1.0, "AgentParams.urgent_repair must be 0 or 1");
  require(urgent_relay == 0.0 || urgent_relay == 1.0, "AgentParams.urgent_relay must be 0 or 1");
  require(std::isfinite(repair_stagger) && repair_stagger >= 0.0,
          "AgentParams.repair_stagger must be finite and >= 0");
  require(std::isfinite(striker_min_interval) && striker_min_interval >= 0.0,
          "AgentParams.striker_min_interval must be finite and >= 0");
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
  // Priority events borrow at most a few packets from the robot's pace (budget.hpp).
  b.priority_credit = std::max(1, b.priority_reserve / 3);
  // The first record, sent when the match starts, does not delay the first paced send.
  b.start_packets = 1;
  b.sharing = c.budget_sharing;
  return b;
}

const AgentConfig& validated(const AgentConfig& c) {
  c.validate();
  return c;
}

/// The event policy's thresholds of `c`'s mode (mode tacit: its coarse drift thresholds).
EventParams event_params(const AgentConfig& c) {
  EventParams e = c.params.events;
  if (traits_of(c.mode).inputs == CoordinationInputs::shared_records) {
    e.pose_drift_threshold = c.params.records_pose_drift;
    e.ball_drift_threshold = c.params.records_ball_drift;
    // What changes the team's decision is found by check_outcome (a changed role or striker);
    // the game state comes from the GameController to every robot.
    e.ignored_reasons = kReasonGameState | kReasonFallen | kReasonRecovered | kReasonRoleChange |
                        kReasonBallFound | kReasonBallLost;
  }
  return e;
}

/// The coordination parameters a mode uses: the paper's modes keep SPQR's forward jolly.
CoordinationParams coordination_of(const CoordinationParams& params, const ModeTraits& traits) {
  CoordinationParams p = params;
  if (!traits.shot_line_jolly) p.tasks.defend_jolly_gap = 0.0;
  return p;
}

}  // namespace

TeamAgent::TeamAgent(const AgentConfig& config, std::uint64_t seed)
    : config_(validated(config)),
      traits_(traits_of(config.mode)),
      coordination_(coordination_of(config_.params.coordination, traits_)),
      rng_(seed),
      estimator_(config.robot, config.params.local, config.initial_pose, rng_),
      self_as_seen_(config.robot, config.params.teammate),
      table_(config.robot, config.team_size),
      self_shared_(make_teammate_model(config.robot)),
      self_latest_(make_teammate_model(config.robot)),
      event_policy_(event_params(config)),
      budget_(budget_params(config), config.robot - 1) {
  for (RobotId j = 1; j <= config_.team_size; ++j) {
    if (j == config_.robot) continue;
    teammates_.push_back(make_teammate_model(j));
  }
  pending_.resize(teammates_.size());
  if (traits_.inputs == CoordinationInputs::shared_records) shared_ = teammates_;
  if (traits_.send == SendPolicy::fixed_rate) {
    fixed_rate_ = FixedRatePolicy::for_budget(config_.match_duration, config_.team_size,
                                              config_.team_budget, config_.robot - 1);
  }
  target_ = config_.initial_pose.position;
  receive_loss_ = config_.params.assumed_loss;  // until the packet path has measured the channel
  // The first event of an event-based robot says "I know nothing of you" (mode tacit: it is its
  // restart record, SharedRecord::restart, and its empty acks make the teammates relay to it).
  if (traits_.send == SendPolicy::events) event_policy_.raise(kReasonHello);
}

double TeamAgent::commit_delay() const {
  return config_.params.commit_delay + config_.params.commit_delay_per_loss * team_loss_;
}

double TeamAgent::striker_commit_delay() const {
  // Never longer than D: above about 55 % loss the L² term would have the striker decision wait
  // for older records than the roles do.
  return std::min(commit_delay(), config_.params.striker_commit_delay +
                                      config_.params.striker_commit_delay_per_loss * team_loss_ +
                                      config_.params.striker_commit_delay_per_loss_squared *
                                          team_loss_ * team_loss_);
}

std::size_t TeamAgent::slot_of(RobotId robot) const {
  return static_cast<std::size_t>(robot < config_.robot ? robot - 1 : robot - 2);
}

const TeammateModel& TeamAgent::self_as_seen() const {
  return traits_.inputs == CoordinationInputs::shared_records ? self_latest_
                                                              : self_as_seen_.model();
}

std::span<const TeammateModel> TeamAgent::auction_teammates() const {
  if (traits_.inputs == CoordinationInputs::shared_records) return shared_;
  return teammates_;
}

void TeamAgent::on_event(const TeamEvent& event) {
  ++counters_.events_received;
  const RobotId s = event.sender;
  if (s < 1 || s > config_.team_size || s == config_.robot) {
    ++counters_.events_invalid;
    return;
  }
  // A teammate (re)started after our last event reached the team: it has not heard us.
  if ((event.reasons & kReasonHello) && exchanges_hellos() && !(last_accepted_send_ >= event.stamp))
    event_policy_.raise(kReasonAnswer);
  if (traits_.inputs == CoordinationInputs::shared_records) {
    table_.on_direct(event);
    for (const SharedRecord& r : event.relays) table_.on_relay(r);
  }
  pending_[slot_of(s)].push_back(event);
}

TeammatePrediction TeamAgent::hint_for(RobotId robot) const {
  TeammatePrediction hint;
  // Shared inputs: every robot predicts robot j from j's own events alone (toward the walk
  // target j reported), so all models of j are the same function of the same events.
  if (traits_.shared()) return hint;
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
  const Bounds bounds = Bounds::of_field(coordination_.field);
  if (traits_.generator == PositionGenerator::point_voronoi) {
    std::vector<Vec2> points;
    points.reserve(sites_.size());
    for (const AsymmetricSite& s : sites_) points.push_back(s.at);
    pvd_ = point_voronoi(points, bounds);
    nodes_ = pvd_.nodes;
  } else {
    ElvdOptions options;
    options.mode = config_.params.elvd_mode;
    elvd_ = elliptical_line_voronoi(sites_, bounds, options);
    nodes_ = elvd_.nodes;
  }
}

Vec2 TeamAgent::local_target(const LocalModel& lm, const AgentAssignment& mine) const {
  if (mine.task < 0 || static_cast<std::size_t>(mine.task) >= assignment_.tasks.size())
    return mine.target;
  const Task& shared = assignment_.tasks[static_cast<std::size_t>(mine.task)];
  const CoordinationParams& cp = coordination_;
  try {
    // The task targets depend on the ball alone (make_tasks): the ball of f on the private
    // inputs is all of the private DWM that is needed.
    DistributedWorldModel private_dwm;
    private_dwm.ball = merge_world_ball(lm, teammates_, config_.params.merge);
    // No ball in the private inputs (lost, and no teammate sees it): its position means
    // nothing, so keep the place the shared decision computed.
    if (!private_dwm.ball.valid) return mine.target;
    const ContextProfile& profile = cp.profiles.of(assignment_.context);
    const std::vector<Task> tasks =
        make_tasks(private_dwm, assignment_.context, profile, cp.field, cp.tasks);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const Task& t = tasks[i];
      if (t.name != shared.name) continue;
      if (traits_.inputs != CoordinationInputs::shared_records) {
        // The shared refinement (toward V's nearest node), carried over as an offset.
        return clamp_to_field(t.target + (mine.target - shared.target), cp.field,
                              cp.tasks.field_margin);
      }
      // V ran on the private DWM (update_position_generator): refine toward its nodes as the
      // filter would, the mandatory (ball-bound) roles and the goalie excepted.
      if (t.role == Role::goalie) return t.target;
      const auto rank = static_cast<int>(
          std::find(profile.field_priority.begin(), profile.field_priority.end(), t.role) -
          profile.field_priority.begin());
      TaskSelection one;
      one.columns = {i};
      one.mandatory = {rank < cp.filter.mandatory_field_roles};
      one.node_distance = {0.0};
      return refine_targets(tasks, one, nodes_, cp.filter, cp.field, cp.tasks.field_margin)
          .front()
          .target;
    }
  } catch (const std::invalid_argument&) {
    // f or the task targets refused the private inputs: keep the shared target
  }
  return mine.target;
}

void TeamAgent::update_teammates(double now) {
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
}

void TeamAgent::update_shared_models(double now) {
  // A pure function of (record, now): the prediction runs from the record's stamp in one
  // closed-form step, so a robot that got the record ten ticks later (through a relay) holds the
  // same model, bit for bit, as one that heard the event itself.
  // The channel's loss L: the mean of what the records committed at the largest delay report (the
  // same on every robot that holds the same records; the worst of them is biased upward by a
  // burst at one robot), then the delay D it gives.
  const AgentParams& ap = config_.params;
  const double oldest = now - (ap.commit_delay + ap.commit_delay_per_loss);
  team_loss_ = 0.0;
  int reports = 0;
  for (RobotId r = 1; r <= config_.team_size; ++r) {
    if (const SharedRecord* rec = table_.committed(r, oldest)) {
      team_loss_ += rec->loss;
      ++reports;
    }
  }
  // No record is that old yet (the first D + D per loss seconds of the match): the team has not
  // measured its channel, and every robot assumes the same loss (AgentParams::assumed_loss).
  team_loss_ = reports > 0 ? team_loss_ / reports : ap.assumed_loss;
  // The auction runs on the records committed D ago (TeamTable::committed).
  const TeammateModelParams& p = config_.params.teammate;
  commit_time_ = now - commit_delay();
  const auto model_of = [&](RobotId robot, const SharedRecord* r) {
    if (!r) return update_teammate_model(make_teammate_model(robot), nullptr, now, {}, p);
    const TeamEvent e = event_of(*r);
    return update_teammate_model(make_teammate_model(robot), &e, now, {}, p);
  };
  for (TeammateModel& m : shared_) m = model_of(m.robot, table_.committed(m.robot, commit_time_));
  self_shared_ = model_of(config_.robot, table_.committed(config_.robot, commit_time_));
  // What the teammates will hold once they commit the own newest record: the event policy
  // keeps this, not the delayed one, within its thresholds of the LM.
  self_latest_ = model_of(config_.robot, table_.record(config_.robot));
}

const TeammateModel& TeamAgent::merge_inputs(const LocalModel& lm, double now) {
  const TeammatePrediction self_hint = hint_for(config_.robot);
  const bool records = traits_.inputs == CoordinationInputs::shared_records;
  if (records) update_shared_models(now);
  const TeammateModel& as_seen = records ? self_shared_ : self_as_seen_.predict(now, self_hint);
  if (!traits_.shared()) {
    dwm_ = merge_world_model(lm, teammates_, config_.params.merge);
    return as_seen;
  }
  // Shared inputs: this robot stands in the DWM as its teammates model it — its pose, ball and
  // obstacles as last sent and predicted by δ — so every robot that holds the same models merges
  // them into the same DWM, and with the weight they give it (its model confidence, which decays
  // with the age of its last event), not local_model_confidence: otherwise this robot alone would
  // weigh its ball and obstacles differently and, near a tie, compute another assignment.
  const LocalModel shared = as_local_model(as_seen, config_.robot, now);
  MergeParams merge = config_.params.merge;
  merge.local_model_confidence =
      std::isfinite(as_seen.confidence) ? std::clamp(as_seen.confidence, 0.0, 1.0) : 0.0;
  dwm_ = merge_world_model(shared, auction_teammates(), merge);
  return records ? self_latest_ : as_seen;
}

void TeamAgent::coordinate_team(double now) {
  try {
    const bool v_in_auction = traits_.inputs != CoordinationInputs::shared_records;
    if (v_in_auction) {
      update_position_generator(dwm_);  // sites_ stays empty without a generator: no W then
    } else {
      // V on the private DWM places the robot (local_target); the auction runs without V.
      update_position_generator(
          merge_world_model(estimator_.model(), teammates_, config_.params.merge));
    }
    const PersistenceState previous =
        traits_.shared() ? persistence_from_reported(dwm_, now) : persistence_;
    const std::span<const Vec2> nodes =
        v_in_auction ? std::span<const Vec2>(nodes_) : std::span<const Vec2>();
    const std::span<const AsymmetricSite> sites =
        v_in_auction ? std::span<const AsymmetricSite>(sites_) : std::span<const AsymmetricSite>();
    std::optional<RobotId> striker;
    if (traits_.striker_claims) {
      // Who plays the ball is decided on the records committed D_s ago, a robot that reports
      // itself out (fallen, penalised) taken out from striker_out_delay after its stamp.
      const TeammateModelParams& p = config_.params.teammate;
      const double at = now - striker_commit_delay();
      striker_commit_time_ = at;
      const double out_at = std::max(at, now - config_.params.striker_out_delay);
      striker_out_time_ = out_at;
      const auto model_of = [&](RobotId robot) {
        const SharedRecord* r = table_.committed(robot, at, out_at);
        const TeamEvent e = r ? event_of(*r) : TeamEvent{};
        return update_teammate_model(make_teammate_model(robot), r ? &e : nullptr, now, {}, p);
      };
      std::vector<TeammateModel> models;
      models.reserve(shared_.size());
      for (const TeammateModel& m : shared_) models.push_back(model_of(m.robot));
      striker = striker_of(model_of(config_.robot), models, now, std::nullopt);
    }
    assignment_ =
        coordinate(dwm_, nodes, sites, coordination_, previous, now, traits_.method, striker);
    persistence_ = assignment_.persistence;
    have_assignment_ = true;
  } catch (const std::invalid_argument&) {
    ++counters_.coordination_errors;  // keep the previous assignment
  }
}

std::uint64_t TeamAgent::shared_inputs_digest() const {
  const std::uint64_t roles = table_.digest(commit_time_);
  if (!traits_.striker_claims) return roles;
  const std::uint64_t striker = table_.digest(striker_commit_time_, striker_out_time_);
  return hash_combine(roles, striker);
}

std::optional<RobotId> TeamAgent::striker_of(const TeammateModel& self,
                                             std::span<const TeammateModel> teammates, double now,
                                             std::optional<RobotId> favoured) const {
  // Every candidate is timed to the same ball, the one f merges from these models: each robot's
  // own ball is as old as its record, the merged one as fresh as the freshest sighting.
  MergeParams merge = config_.params.merge;
  merge.local_model_confidence =
      std::isfinite(self.confidence) ? std::clamp(self.confidence, 0.0, 1.0) : 0.0;
  const BallBelief ball =
      merge_world_ball(as_local_model(self, config_.robot, now), teammates, merge);
  std::vector<StrikerCandidate> candidates = striker_candidates(teammates, self, ball);
  for (StrikerCandidate& c : candidates)
    if (favoured && c.robot == *favoured) c.bonus = config_.params.striker.event_margin;
  return choose_striker(candidates, coordination_.field.opponent_goal(), config_.params.striker);
}

std::vector<StrikerCandidate> TeamAgent::striker_candidates(std::span<const TeammateModel> models,
                                                            const TeammateModel& self,
                                                            const BallBelief& team_ball) const {
  std::vector<StrikerCandidate> out;
  out.reserve(models.size() + 1);
  const auto add = [&](const TeammateModel& m, RobotId robot) {
    const AgentState& s = m.state;
    if (robot == coordination_.goalie_robot || !s.active || s.fallen || s.penalized) return;
    StrikerCandidate c;
    c.robot = robot;
    c.pose = s.pose;
    c.sees_ball = m.ball.valid;
    c.ball = team_ball.valid || !m.ball.valid ? team_ball.position : m.ball.position;
    c.holds_striker = s.role == to_role_id(Role::striker);
    out.push_back(c);
  };
  for (const TeammateModel& m : models) add(m, m.robot);
  add(self, config_.robot);
  return out;
}

void TeamAgent::check_striker_claim(double now, const LocalModel& lm) {
  if (config_.robot == coordination_.goalie_robot ||
      now - last_striker_event_ < config_.params.striker_min_interval)
    return;
  // The team once it has committed everything sent so far (the newest records) ...
  const TeammateModelParams& p = config_.params.teammate;
  std::vector<TeammateModel> newest;
  newest.reserve(shared_.size());
  for (const TeammateModel& m : shared_) {
    const SharedRecord* r = table_.record(m.robot);
    const TeamEvent e = r ? event_of(*r) : TeamEvent{};
    newest.push_back(
        update_teammate_model(make_teammate_model(m.robot), r ? &e : nullptr, now, {}, p));
  }
  const std::optional<RobotId> pending = striker_of(self_latest_, newest, now, std::nullopt);
  // ... against the team with this robot as it is now (what its next event would tell), the
  // striker the team will pick getting an extra margin (a claim or release must win clearly).
  TeamEvent e;
  e.sender = config_.robot;
  e.stamp = now;
  e.pose = lm.self.pose;
  e.walk_target = target_;
  e.role = role_;
  e.fallen = lm.self.fallen;
  e.penalized = lm.self.penalized;
  e.ball_valid = lm.ball.valid;
  if (lm.ball.valid) {
    e.ball_position = lm.ball.position;
    e.ball_velocity = lm.ball.velocity;
    e.ball_confidence = std::clamp(lm.ball.confidence, 0.0, 1.0);
  }
  const TeammateModel fresh =
      update_teammate_model(make_teammate_model(config_.robot), &e, now, {}, p);
  const std::optional<RobotId> claimed = striker_of(fresh, newest, now, pending);
  if (claimed == pending) return;
  event_policy_.raise(kReasonStriker);
  last_striker_event_ = now;
  ++counters_.striker_events;
  // The event says which role this robot takes — striker for a claim, the one the team would
  // give it for a release — since the striker rule's stay bonus follows the reported role.
  announced_role_ = to_role_id(Role::striker);
  if (claimed == config_.robot) return;
  MergeParams merge = config_.params.merge;
  merge.local_model_confidence = std::clamp(fresh.confidence, 0.0, 1.0);
  const DistributedWorldModel dwm =
      merge_world_model(as_local_model(fresh, config_.robot, now), newest, merge);
  const TeamAssignment a =
      coordinate(dwm, {}, {}, coordination_, persistence_from_reported(dwm, now), now,
                 traits_.method, claimed);
  const AgentAssignment* mine = a.find(config_.robot);
  announced_role_ = mine ? to_role_id(mine->role) : kNoRole;
}

void TeamAgent::check_repair(double now, const LocalModel& lm) {
  const SharedRecord* own = table_.record(config_.robot);
  if (own && now - own->stamp > config_.params.max_record_age) event_policy_.raise(kReasonPeriodic);
  // Falls are not sent (they are over before most events would reach the team), but a robot
  // that its teammates hold fallen or penalised (an event sent for another reason said so) is
  // out of their auction: it says at once that it is back.
  if (own && ((own->fallen && !lm.self.fallen) || (own->penalized && !lm.self.penalized)))
    event_policy_.raise(kReasonRecovered);
  // A teammate is known to have lost an own record (its last acks say so), and nobody may hold
  // the record to relay it but this robot. If the role its record reports is not the one this
  // robot's assignment gives it, the loss shows in what it plays: the repair goes out at once,
  // as a priority send (AgentParams::urgent_repair); else with the next paced send.
  urgent_repair_ = false;
  for (RobotId k = 1; k <= config_.team_size; ++k) {
    if (!table_.known_to_lack(config_.robot, k)) continue;
    event_policy_.raise(kReasonRepair);
    if (config_.params.urgent_repair == 0.0 || !have_assignment_) continue;
    const SharedRecord* theirs = table_.record(k);
    const AgentAssignment* given = assignment_.find(k);
    const RoleId role = given && given->role ? to_role_id(given->role) : kNoRole;
    urgent_repair_ = urgent_repair_ || (theirs && theirs->role != kNoRole && theirs->role != role);
  }
  // Every packet carries its sender's own record: the newest stamp held is the last packet.
  double last_packet = kNever;
  int older = 0;  // teammates whose newest record is older than ours: they go first
  const double mine = own ? own->stamp : kNever;
  for (RobotId r = 1; r <= config_.team_size; ++r) {
    const SharedRecord* rec = table_.record(r);
    const double s = rec ? rec->stamp : kNever;
    last_packet = std::max(last_packet, s);
    if (r != config_.robot && (s < mine || (s == mine && r < config_.robot))) ++older;
  }
  urgent_relay_ = false;
  if (last_packet == kNever) return;  // no record held yet: nothing to relay
  urgent_relay_ = !urgent_repair_ && config_.params.urgent_relay != 0.0 && have_assignment_ &&
                  striker_record_lacked(now, last_packet);
  urgent_repair_ = urgent_repair_ || urgent_relay_;
  const double wait = config_.params.repair_after + config_.params.repair_stagger * older;
  if (now - last_packet >= wait && !table_.relays(1).empty()) event_policy_.raise(kReasonRepair);
}

bool TeamAgent::striker_record_lacked(double now, double last_packet) const {
  const RoleId striker = to_role_id(Role::striker);
  for (RobotId j = 1; j <= config_.team_size; ++j) {
    if (j == config_.robot) continue;
    const SharedRecord* r = table_.record(j);
    if (!r) continue;
    const SharedRecord* before = table_.committed(j, std::nextafter(r->stamp, kNever));
    if (r->role != striker && !(before && before->role == striker)) continue;
    for (RobotId k = 1; k <= config_.team_size; ++k) {
      if (k == config_.robot || k == j || !table_.known_to_lack(j, k)) continue;
      const SharedRecord* theirs = table_.record(k);
      if (!theirs || last_packet > theirs->stamp) continue;  // a packet since k's: it relayed
      // The lowest number first, so robot 1 (the goalie) makes most relays; turns from j + 1
      // on, which spread them, measured worse (docs/results.md).
      int rank = 0;
      for (RobotId q = 1; q < config_.robot; ++q) rank += q != j && q != k;
      if (now - theirs->stamp >= kUrgentRelayWait + config_.params.repair_stagger * rank)
        return true;
    }
  }
  return false;
}

std::optional<TeamEvent> TeamAgent::decide_send(double now, GameState game_state,
                                                int team_packets_used, const LocalModel& lm,
                                                const TeammateModel& as_seen) {
  // The GameController's budget bounds every mode, also those that ignore the budget manager
  // (every tick: the paper's unlimited baseline; fixed rate): its normal reserve holds.
  const std::optional<int> reported = budget_.reported_remaining();
  const bool reported_allows = !reported || *reported > budget_.params().normal_reserve;
  switch (traits_.send) {
    case SendPolicy::every_tick:
      if (reported_allows) return make_event(now, game_state, kReasonPeriodic);
      ++counters_.sends_held_by_budget;
      return std::nullopt;
    case SendPolicy::fixed_rate:
      if (!fixed_rate_->due(played_)) return std::nullopt;
      ++counters_.sends_wanted;
      if (team_packets_used < config_.team_budget && reported_allows)
        return make_event(now, game_state, kReasonPeriodic);
      ++counters_.sends_held_by_budget;
      return std::nullopt;
    case SendPolicy::events:
      break;
  }
  if (traits_.striker_claims) {
    try {
      check_striker_claim(now, lm);
    } catch (const std::invalid_argument&) {
      ++counters_.coordination_errors;  // f or Φ refused the inputs: no claim this tick
    }
  }
  if (traits_.inputs == CoordinationInputs::shared_records) check_repair(now, lm);
  const ModelDrift drift = model_drift(as_seen, lm);
  const EventSnapshot snapshot =
      make_snapshot(lm, game_state, role_, drift.pose_error, drift.ball_error, drift.role_mismatch);
  EventDecision decision = event_policy_.update(snapshot);
  if (urgent_repair_ && decision.priority == Priority::normal) {
    decision.priority = Priority::priority;
    decision.send = true;  // not debounced: one per teammate's packet that shows the lack
  }
  if (!decision.send) return std::nullopt;
  ++counters_.sends_wanted;
  if (budget_.may_send(played_, decision.priority, std::max(0, team_packets_used))) {
    if (urgent_repair_) ++counters_.urgent_repairs;
    if (urgent_relay_) ++counters_.urgent_relays;
    return make_event(now, game_state, decision.reasons);
  }
  ++counters_.sends_held_by_budget;
  return std::nullopt;
}

AgentOutput TeamAgent::tick(double now, const PerceptionFrame& frame, GameState game_state,
                            int team_packets_used) {
  // The budget is paced over the playing time (the GameController's clock stops between a goal
  // and the next kick-off, and the match time goes on): count the seconds played.
  if (last_tick_ != kNever && game_state == GameState::playing && now > last_tick_)
    played_ += now - last_tick_;
  last_tick_ = now;
  const LocalModel& lm = estimator_.update(frame, rng_);  // Ψ
  update_teammates(now);                                  // δ
  const TeammateModel& as_seen = merge_inputs(lm, now);   // f
  coordinate_team(now);                                   // V, context, tasks, UEM, W, Φ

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
  out.event_to_send = decide_send(now, game_state, team_packets_used, lm, as_seen);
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
  for (int k = 0; k < 16; ++k)
    if (event.reasons & (1u << k)) ++counters_.sent_by_reason[static_cast<std::size_t>(k)];
  ++own_events_;
  last_accepted_send_ = now;
  if (traits_.inputs == CoordinationInputs::shared_records)
    table_.on_own(record_of(event));
  else
    self_as_seen_.on_sent(event, now, hint_for(config_.robot));
  switch (traits_.send) {
    case SendPolicy::every_tick:
      return;
    case SendPolicy::fixed_rate:
      fixed_rate_->on_sent(played_);
      return;
    case SendPolicy::events:
      event_policy_.on_sent(now);
      budget_.on_sent(played_);
      announced_role_ = kNoRole;
      return;
  }
}

TeamEvent TeamAgent::make_event(double now, GameState game_state, std::uint16_t reasons) const {
  const LocalModel& lm = estimator_.model();
  TeamEvent e;
  e.sender = config_.robot;
  e.counter = static_cast<std::uint8_t>(own_events_ % kRecordCounterModulo);
  e.stamp = now;
  e.reasons = reasons;
  e.game_state = game_state;
  e.pose = lm.self.pose;
  e.pose_confidence = std::clamp(lm.self.pose_confidence, 0.0, 1.0);
  e.velocity = lm.self.velocity;
  e.walk_target = target_;
  e.role = announced_role_ != kNoRole ? announced_role_ : role_;
  e.restart = own_events_ == 0;  // until the network took one
  e.loss = receive_loss_;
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
  if (traits_.inputs == CoordinationInputs::shared_records) {
    e.acks = table_.acks(now - commit_delay());
    e.acks[static_cast<std::size_t>(config_.robot - 1)] = e.counter;
    // The own previous record goes out again only on a channel that loses packets (L > 0): on a
    // lossless one nobody lacks it, and its room goes to obstacles.
    e.relays = table_.relays(static_cast<std::size_t>(config_.team_size),
                             team_loss_ > 0.0 ? OwnRecord::include : OwnRecord::exclude);
  }
  return e;
}

}  // namespace tacit
