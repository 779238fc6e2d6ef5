#include "tacit/soccer/match.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "tacit/core/roles.hpp"
#include "tacit/core/splitmix64.hpp"
#include "tacit/netem/shaper.hpp"
#include "tacit/soccer/behaviour.hpp"
#include "tacit/soccer/perception.hpp"
#include "tacit/soccer/trace.hpp"
#include "tacit/transport/inproc.hpp"
#include "team_runtime.hpp"
#include "tick_pool.hpp"

namespace tacit::soccer {

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  // splitmix64's mix of the seed and the stream's golden-ratio multiple: every bit of both moves
  // every bit of the result.
  return splitmix64_mix(seed ^ (0x9e3779b97f4a7c15ULL * (stream + 1)));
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

namespace {

/// The trace line of one tick (robot i's role, target, status and belief errors).
void write_trace(TraceWriter& trace, const SoccerWorld& world, const detail::TeamRuntime& team,
                 std::vector<TraceRobot>& robots, double now, GameState state) {
  const Vec2 ball = world.ball().position;
  for (std::size_t i = 0; i < team.size(); ++i) {
    const RobotBody& body = world.robot(Side::own, static_cast<int>(i) + 1);
    const AgentBelief b = team.agents()[i]->belief();
    TraceRobot& t = robots[i];
    t.number = static_cast<int>(i) + 1;
    t.role = team.recorded_role(i);
    t.pose = body.pose;
    t.target = team.decisions()[i]->target;
    t.status = body.status;
    t.pose_error = distance(b.pose.position, body.pose.position);
    t.heading_error = std::abs(normalize_angle(b.pose.heading - body.pose.heading));
    t.ball_error = b.ball_valid ? std::optional<double>(distance(b.ball, ball)) : std::nullopt;
  }
  trace.write(now, state, ball, robots);
}

/// The result fields after the last tick (the world's and the team's counts).
void finish_result(MatchResult& result, const SoccerWorld& world, detail::TeamRuntime& team,
                   bool keep_role_trace) {
  result.roles = compute_role_metrics(team.roles());
  const detail::TeamPackets p = team.packets();
  result.packets_sent = p.sent;
  result.packets_delivered = p.delivered;
  result.decode_failures = p.decode_failures;
  result.encode_failures = p.encode_failures;
  result.packets_refused = p.refused;
  result.goals_for = world.score(Side::own);
  result.goals_against = world.score(Side::opponent);
  result.sim_seconds = world.time();
  result.playing_seconds = world.playing_time();
  for (const RobotBody& r : world.robots(Side::opponent)) result.shots_against += r.shots;
  for (const RobotBody& r : world.robots(Side::own)) {
    result.shots_for += r.shots;
    result.falls += r.falls;
    result.penalties += r.penalties;
    result.kicks += r.kicks;
    result.kicks_connected += r.kicks_connected;
  }
  if (keep_role_trace) result.trace.emplace(std::move(team.roles()));
}

detail::TeamSetup team_setup(const MatchConfig& config) {
  detail::TeamSetup t;
  t.side = Side::own;
  t.team = config.team;
  t.mode = config.mode;
  t.budget = config.team_budget;
  t.shaper = config.shaper;
  t.unlimited_budget = config.unlimited_budget;
  return t;
}

}  // namespace

MatchResult run_match(const MatchConfig& config, const AgentFactory& factory,
                      const TickObserver& observer) {
  config.validate();
  if (!factory) throw std::invalid_argument("run_match: no agent factory");
  const auto wall_start = std::chrono::steady_clock::now();
  const SimParams& sp = config.sim;
  SoccerWorld world(sp, derive_seed(config.seed, 1));
  OpponentTeam opponents(sp);
  detail::TeamRuntime team(world, team_setup(config), factory, config.seed);
  std::optional<TraceWriter> trace;
  if (!config.trace_path.empty()) trace.emplace(config.trace_path);
  std::vector<TraceRobot> trace_robots(team.size());
  std::vector<RobotCommand> opp_cmd(static_cast<std::size_t>(sp.opponent_players));
  const std::function<void(std::size_t)> step = [&](std::size_t i) { team.step(world, i); };
  std::optional<detail::TickPool> pool;
  const int threads = std::min(config.agent_threads, sp.own_players);
  if (threads > 1) pool.emplace(threads - 1, step);
  const auto cognition_every = static_cast<std::size_t>(sp.cognition_every());
  const double dt = sp.dt();

  ShotTracker shots;
  for (std::size_t tick = 0; !world.finished(); ++tick) {
    const double now = world.time();
    const GameState state = world.game_state();
    team.receive(now);                                         // 1. radio in
    team.begin_step(now, state, tick % cognition_every == 0);  // 2.-3. perceive, decide, behave
    if (pool) {
      pool->run(team.size());
    } else {
      for (std::size_t i = 0; i < team.size(); ++i) step(i);
    }
    team.send(now);                 // 4. radio out
    team.record(world, state, dt);  // 5. record
    if (trace && tick % static_cast<std::size_t>(config.trace_every) == 0) {
      write_trace(*trace, world, team, trace_robots, now, state);
    }
    if (observer) {
      const TickView view{world, team.agents(), team.decisions(), opponents.intents()};
      if (!observer(view)) break;
    }
    opponents.decide(world, opp_cmd);
    world.step(team.commands(), opp_cmd);
    shots.after_step(world, team.recorded_roles());
  }
  if (trace) trace->close();

  MatchResult result;
  result.mode = std::string(to_string(config.mode));
  result.seed = config.seed;
  finish_result(result, world, team, config.keep_role_trace);
  result.shots_against_outcomes = shots.outcomes();
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace tacit::soccer
