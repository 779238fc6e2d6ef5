#include "tacit/soccer/match.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "tacit/core/roles.hpp"
#include "tacit/netem/shaper.hpp"
#include "tacit/soccer/behaviour.hpp"
#include "tacit/soccer/perception.hpp"
#include "tacit/soccer/trace.hpp"
#include "tacit/transport/inproc.hpp"
#include "tick_pool.hpp"

namespace tacit::soccer {
namespace {

/// Player 1 keeps goal (SPL rule; CoordinationParams::goalie_robot, world.cpp's kick-off pose).
constexpr int kGoalieNumber = 1;

TimeNs to_ns(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed ^ (0x9e3779b97f4a7c15ULL * (stream + 1));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

SnapshotScene MatchAgent::scene(const FieldDimensions& field) const {
  SnapshotScene s;
  s.field = field;
  const AgentBelief b = belief();
  s.teammates.push_back({0, b.pose, "self", true, true});
  s.ball_valid = b.ball_valid;
  s.ball = b.ball;
  return s;
}

void MatchConfig::validate() const {
  sim.validate();
  if (to_string(mode) == "invalid") throw std::invalid_argument("MatchConfig.mode: unknown mode");
  if (team_budget < 0) throw std::invalid_argument("MatchConfig.team_budget: must be >= 0");
  if (trace_every < 1) throw std::invalid_argument("MatchConfig.trace_every: must be >= 1");
  if (agent_threads < 1 || agent_threads > kMaxPlayers) {
    throw std::invalid_argument("MatchConfig.agent_threads: must be in 1..7");
  }
  if (shaper) validate_shaper_profile(*shaper, "MatchConfig.shaper");
}

MatchResult run_match(const MatchConfig& config, const AgentFactory& factory,
                      const TickObserver& observer) {
  config.validate();
  if (!factory) throw std::invalid_argument("run_match: no agent factory");
  const auto wall_start = std::chrono::steady_clock::now();
  const SimParams& sp = config.sim;
  const int n = sp.own_players;
  const std::size_t un = static_cast<std::size_t>(n);

  SoccerWorld world(sp, derive_seed(config.seed, 1));
  OpponentTeam opponents(sp);

  // Radio: inproc bus + shaper per robot + the team ledger.
  InprocBus bus;
  ManualClock clock(0);
  TransportConfig tc;
  tc.backend = "inproc";
  const TransportContext ctx{&clock, &bus};
  std::unique_ptr<Transport> transport = make_inproc_transport(tc, ctx);
  TeamBudgetLedger ledger;
  ShaperProfile profile = config.shaper ? *config.shaper : ShaperProfile{};
  if (config.unlimited_budget || !traits_of(config.mode).budgeted()) profile.budget.enabled = false;
  // One budget value: the agents' BudgetManager and the shaper's ledger both read team_budget.
  if (profile.budget.enabled)
    profile.budget.packets = static_cast<std::uint64_t>(config.team_budget);
  std::vector<std::unique_ptr<ShapedChannel>> channels;
  std::vector<std::unique_ptr<MatchAgent>> agents;
  std::vector<PerceptionModel> perception;
  perception.reserve(un);
  for (int r = 1; r <= n; ++r) {
    ChannelConfig cc;
    cc.topic = "tacit_team";
    cc.team = config.team;
    cc.sender = static_cast<std::uint16_t>(r);
    channels.push_back(open_shaped_channel(*transport, cc, profile, clock,
                                           derive_seed(config.seed, 100 + r), &ledger));
    AgentConfig agent;
    agent.robot = r;
    agent.team_size = n;
    agent.team = config.team;
    agent.mode = config.mode;
    agent.match_duration = sp.match_playing_seconds();
    agent.team_budget = config.team_budget;
    agent.initial_pose = world.robot(Side::own, r).pose;
    agent.params.local.field = sp.field;
    agent.params.coordination.field = sp.field;
    agents.push_back(factory(agent, derive_seed(config.seed, 200 + r), *channels.back()));
    if (!agents.back()) throw std::invalid_argument("run_match: the factory returned no agent");
    perception.emplace_back(sp, r, derive_seed(config.seed, 300 + r));
  }

  std::optional<TraceWriter> trace;
  if (!config.trace_path.empty()) trace.emplace(config.trace_path);

  MatchResult result;
  result.mode = std::string(to_string(config.mode));
  result.seed = config.seed;
  RoleTrace roles(n);
  const double dt = sp.dt();
  roles.reserve(static_cast<std::size_t>(
      (sp.match_playing_seconds() + sp.game.halves * (sp.game.ready_max_s + sp.game.set_s) + 60) /
      dt));

  std::vector<RobotCommand> own_cmd(un), opp_cmd(static_cast<std::size_t>(sp.opponent_players));
  std::vector<const AgentOutput*> decisions(un, nullptr);
  std::vector<std::optional<double>> head_target(un);
  std::array<RoleId, kMaxPlayers> tick_roles{};
  std::array<bool, kMaxPlayers> on_field{}, active{};
  std::vector<RoleId> assignments(un * un, kNoRole);
  std::vector<TraceRobot> trace_robots(un);
  std::size_t tick_index = 0;
  const auto cognition_every = static_cast<std::size_t>(sp.cognition_every());
  int used = 0;
  bool cognition = true;
  double tick_now = 0.0;
  GameState tick_state = GameState::ready;
  const std::function<void(std::size_t)> step = [&](std::size_t i) {
    const int number = static_cast<int>(i) + 1;
    const PerceptionFrame& frame = perception[i].observe(world, head_target[i]);
    decisions[i] = cognition ? &agents[i]->tick(tick_now, frame, tick_state, used)
                             : &agents[i]->perceive(tick_now, frame, tick_state, used);
    const AgentBelief b = agents[i]->belief();
    BehaviourInput in;
    in.role = decisions[i]->role;
    in.target = decisions[i]->target;
    in.believed_pose = b.pose;
    in.ball_valid = b.ball_valid;
    in.believed_ball = b.ball;
    in.game_state = tick_state;
    in.kickoff_pose = world.kickoff_pose(Side::own, number);
    own_cmd[i] = own_behaviour(in, sp);
    head_target[i].reset();
    if (b.ball_valid &&
        distance(b.ball, b.pose.position) < sp.perception.head_track_ball_distance) {
      head_target[i] = normalize_angle((b.ball - b.pose.position).angle() - b.pose.heading);
    }
  };
  std::optional<detail::TickPool> pool;
  const int threads = std::min(config.agent_threads, n);
  if (threads > 1) pool.emplace(threads - 1, step);

  while (!world.finished()) {
    const double now = world.time();
    const GameState state = world.game_state();
    clock.set(to_ns(now));

    // 1. Radio: senders first, then every robot's packet path takes what reached it.
    for (auto& ch : channels) ch->pump();
    for (std::size_t i = 0; i < un; ++i) agents[i]->receive(now);

    // 2.-3. Perceive, coordinate, behave (robot i touches only robot i's state: see tick_pool).
    used = static_cast<int>(std::min<std::uint64_t>(ledger.used(), 1u << 30));
    cognition = tick_index % cognition_every == 0;
    tick_now = now;
    tick_state = state;
    if (pool) {
      pool->run(un);
    } else {
      for (std::size_t i = 0; i < un; ++i) step(i);
    }

    // 4. Every robot's packet path sends the event its agent wants to send.
    for (std::size_t i = 0; i < un; ++i) agents[i]->send(now);

    // 5. Record.
    int nearest = 0;  // the active field player truly nearest to the ball (the goalie excluded)
    double nearest_d2 = 0.0;
    std::optional<std::uint64_t> first_digest;
    std::optional<bool> inputs_agree;
    for (std::size_t i = 0; i < un; ++i) {
      const int number = static_cast<int>(i) + 1;
      const RobotBody& body = world.robot(Side::own, number);
      const RoleId role = decisions[i]->role;
      tick_roles[i] = role_from_id(role) ? role : kNoRole;
      on_field[i] = body.on_field();
      active[i] = body.on_field() && body.status != BodyStatus::fallen;
      if (active[i] && number != kGoalieNumber) {
        const double d2 = (body.pose.position - world.ball().position).squared_norm();
        if (nearest == 0 || d2 < nearest_d2) nearest = number, nearest_d2 = d2;
      }
      if (const std::optional<std::uint64_t> d = agents[i]->inputs_digest(); d && active[i]) {
        if (!first_digest) {
          first_digest = d;
          inputs_agree = true;
        } else if (*d != *first_digest) {
          inputs_agree = false;
        }
      }
      for (std::size_t j = 0; j < un; ++j) assignments[i * un + j] = kNoRole;
      for (const auto& [robot, r] : decisions[i]->team_roles) {
        if (robot >= 1 && robot <= n && role_from_id(r)) {
          assignments[i * un + static_cast<std::size_t>(robot - 1)] = r;
        }
      }
    }
    roles.add_tick(dt, state == GameState::playing, std::span(tick_roles.data(), un),
                   std::span<const bool>(on_field.data(), un),
                   std::span<const bool>(active.data(), un), assignments, nearest, inputs_agree);
    if (trace && tick_index % static_cast<std::size_t>(config.trace_every) == 0) {
      const Vec2 ball = world.ball().position;
      for (std::size_t i = 0; i < un; ++i) {
        const RobotBody& body = world.robot(Side::own, static_cast<int>(i) + 1);
        const AgentBelief b = agents[i]->belief();
        TraceRobot& t = trace_robots[i];
        t.number = static_cast<int>(i) + 1;
        t.role = tick_roles[i];
        t.target = decisions[i]->target;
        t.status = body.status;
        t.pose_error = distance(b.pose.position, body.pose.position);
        t.heading_error = std::abs(normalize_angle(b.pose.heading - body.pose.heading));
        t.ball_error = b.ball_valid ? std::optional<double>(distance(b.ball, ball)) : std::nullopt;
      }
      trace->write(now, state, ball, trace_robots);
    }
    ++tick_index;

    if (observer) {
      const TickView view{world, agents, decisions, opponents.intents()};
      if (!observer(view)) break;
    }

    opponents.decide(world, opp_cmd);
    world.step(own_cmd, opp_cmd);
  }
  if (trace) trace->close();

  result.roles = compute_role_metrics(roles);
  result.packets_sent = ledger.used();
  for (const std::unique_ptr<MatchAgent>& a : agents) {
    const PacketPathCounters* c = a->packet_counters();
    if (!c) continue;
    result.packets_delivered += c->events_decoded;
    for (const auto& [cause, k] : c->rejects) result.decode_failures += k;
    result.encode_failures += c->encode_errors;
    for (const auto& [status, k] : c->publish_refused) result.packets_refused += k;
    result.packets_refused += c->sends_held_for_discovery + c->encode_errors;
  }
  result.goals_for = world.score(Side::own);
  result.goals_against = world.score(Side::opponent);
  result.sim_seconds = world.time();
  result.playing_seconds = world.playing_time();
  for (const RobotBody& r : world.robots(Side::own)) {
    result.falls += r.falls;
    result.penalties += r.penalties;
    result.kicks += r.kicks;
    result.kicks_connected += r.kicks_connected;
  }
  if (config.keep_role_trace) result.trace.emplace(std::move(roles));
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace tacit::soccer
