#include "tacit/soccer/duel.hpp"

#include "tacit/soccer/parallel_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "tacit/core/roles.hpp"
#include "tacit/netem/shaper.hpp"
#include "team_runtime.hpp"
#include "tick_pool.hpp"

namespace tacit::soccer {
namespace {

constexpr std::uint64_t kAwayStreams = 1000;  ///< stream offset of the away slot's robots

detail::TeamSetup setup_for(const DuelConfig& c, std::size_t slot) {
  detail::TeamSetup t;
  t.side = slot == 0 ? Side::own : Side::opponent;
  t.team = c.teams[slot];
  t.mode = c.modes[slot];
  t.budget = c.team_budget;
  t.shaper = c.shaper;
  t.stream_offset = slot == 0 ? 0 : kAwayStreams;
  return t;
}

void fill_team(DuelTeamResult& out, const SoccerWorld& world, detail::TeamRuntime& team,
               double possession_s) {
  const Side side = team.side();
  out.mode = std::string(to_string(team.setup().mode));
  out.team = team.setup().team;
  out.budgeted = traits_of(team.setup().mode).budgeted();
  out.goals = world.score(side);
  for (const RobotBody& r : world.robots(side)) {
    out.shots += r.shots;
    out.kicks += r.kicks;
    out.kicks_connected += r.kicks_connected;
    out.falls += r.falls;
    out.penalties += r.penalties;
  }
  out.possession = world.playing_time() > 0.0 ? possession_s / world.playing_time() : 0.0;
  out.roles = compute_role_metrics(team.roles());
  const detail::TeamPackets p = team.packets();
  out.packets_sent = p.sent;
  out.packets_refused = p.refused;
  out.packets_delivered = p.delivered;
  out.max_payload_bytes = p.max_payload_bytes;
}

std::string duel_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double striker_overlap(const RoleMetrics& m) {
  return m.overlap_s_per_min[static_cast<std::size_t>(Role::striker)];
}

}  // namespace

void DuelConfig::validate() const {
  sim.validate();
  if (sim.own_players != sim.opponent_players) {
    throw std::invalid_argument("DuelConfig.sim: both teams need the same number of players");
  }
  for (CoordinationMode m : modes) {
    if (to_string(m) == "invalid") throw std::invalid_argument("DuelConfig.modes: unknown mode");
  }
  if (team_budget < 0) throw std::invalid_argument("DuelConfig.team_budget: must be >= 0");
  if (teams[0] == teams[1]) throw std::invalid_argument("DuelConfig.teams: must differ");
  if (agent_threads < 1 || agent_threads > 2 * kMaxPlayers) {
    throw std::invalid_argument("DuelConfig.agent_threads: must be in 1..14");
  }
  if (shaper) validate_shaper_profile(*shaper, "DuelConfig.shaper");
}

DuelResult run_duel(const DuelConfig& config, const AgentFactory& factory) {
  config.validate();
  if (!factory) throw std::invalid_argument("run_duel: no agent factory");
  const auto wall_start = std::chrono::steady_clock::now();
  SimParams sp = config.sim;
  sp.game.swap_sides = true;
  SoccerWorld world(sp, derive_seed(config.seed, 1));
  detail::TeamRuntime home(world, setup_for(config, 0), factory, config.seed);
  detail::TeamRuntime away(world, setup_for(config, 1), factory, config.seed);
  const std::size_t n = home.size();
  const std::function<void(std::size_t)> step = [&](std::size_t i) {
    if (i < n) {
      home.step(world, i);
    } else {
      away.step(world, i - n);
    }
  };
  std::optional<detail::TickPool> pool;
  const int threads = std::min(config.agent_threads, static_cast<int>(2 * n));
  if (threads > 1) pool.emplace(threads - 1, step);
  const auto cognition_every = static_cast<std::size_t>(sp.cognition_every());
  const double dt = sp.dt();
  std::array<double, 2> possession{0.0, 0.0};

  for (std::size_t tick = 0; !world.finished(); ++tick) {
    const double now = world.time();
    const GameState state = world.game_state();
    const bool cognition = tick % cognition_every == 0;
    home.receive(now);
    away.receive(now);
    home.begin_step(now, state, cognition);
    away.begin_step(now, state, cognition);
    if (pool) {
      pool->run(2 * n);
    } else {
      for (std::size_t i = 0; i < 2 * n; ++i) step(i);
    }
    home.send(now);
    away.send(now);
    home.record(world, state, dt);
    away.record(world, state, dt);
    if (state == GameState::playing) {
      possession[static_cast<std::size_t>(world.ball().last_touch)] += dt;
    }
    world.step(home.commands(), away.commands());
  }

  DuelResult r;
  r.index = config.index;
  r.pair = config.pair;
  r.seed = config.seed;
  fill_team(r.teams[0], world, home, possession[0]);
  fill_team(r.teams[1], world, away, possession[1]);
  r.sim_seconds = world.time();
  r.playing_seconds = world.playing_time();
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

std::vector<DuelConfig> duel_schedule(const DuelConfig& base, CoordinationMode a,
                                      CoordinationMode b, int matches, std::uint64_t seed) {
  if (matches < 2 || matches % 2 != 0) {
    throw std::invalid_argument(
        "--matches must be even and >= 2 (each seed is played twice, home and away exchanged)");
  }
  std::vector<DuelConfig> out;
  for (int k = 0; k < matches; ++k) {
    DuelConfig c = base;
    c.pair = k / 2;
    c.index = k;
    c.seed = derive_seed(seed, static_cast<std::uint64_t>(k / 2));
    c.modes = k % 2 == 0 ? std::array{a, b} : std::array{b, a};
    out.push_back(c);
  }
  return out;
}

std::vector<DuelResult> run_duels(std::span<const DuelConfig> configs, const AgentFactory& factory,
                                  int jobs, const DuelProgressFn& progress) {
  return run_in_parallel<DuelResult>(
      configs, jobs, "run_duels", [&factory](const DuelConfig& c) { return run_duel(c, factory); },
      progress);
}

std::size_t slot_of(const DuelResult& r, const std::string& a, const std::string& b) {
  if (a == b) return static_cast<std::size_t>(r.index % 2);
  if (r.teams[0].mode == a && r.teams[1].mode == b) return 0;
  if (r.teams[1].mode == a && r.teams[0].mode == b) return 1;
  throw std::invalid_argument("duel " + std::to_string(r.index) + " is " + r.teams[0].mode +
                              " vs " + r.teams[1].mode + ", not " + a + " vs " + b);
}

DuelSummary summarize_duels(const std::string& a, const std::string& b,
                            std::span<const DuelResult> results) {
  if (results.empty()) throw std::invalid_argument("summarize_duels: no duels");
  DuelSummary s;
  s.a = a;
  s.b = b;
  s.matches = static_cast<int>(results.size());
  std::vector<double> gd;
  for (std::size_t m = 0; m < 2; ++m) s.mean[m].mode = m == 0 ? a : b;
  for (const DuelResult& r : results) {
    const std::size_t sa = slot_of(r, a, b);
    const DuelTeamResult& ta = r.teams[sa];
    const DuelTeamResult& tb = r.teams[1 - sa];
    gd.push_back(static_cast<double>(ta.goals - tb.goals));
    if (ta.goals > tb.goals) ++s.wins;
    if (ta.goals == tb.goals) ++s.draws;
    if (ta.goals < tb.goals) ++s.losses;
    s.goals_for += ta.goals;
    s.goals_against += tb.goals;
    for (std::size_t m = 0; m < 2; ++m) {
      const DuelTeamResult& t = m == 0 ? ta : tb;
      DuelTeamResult& mean = s.mean[m];
      mean.goals += t.goals;
      mean.shots += t.shots;
      mean.possession += t.possession;
      mean.roles.overlap_total_s_per_min += t.roles.overlap_total_s_per_min;
      mean.roles.overlap_s_per_min[static_cast<std::size_t>(Role::striker)] +=
          striker_overlap(t.roles);
      mean.roles.agreement += t.roles.agreement;
      mean.packets_sent += t.packets_sent;
    }
  }
  s.goal_difference = mean_ci95(gd);
  const double k = static_cast<double>(results.size());
  s.goals_for /= k;
  s.goals_against /= k;
  for (DuelTeamResult& mean : s.mean) {
    mean.possession /= k;
    mean.roles.overlap_total_s_per_min /= k;
    mean.roles.overlap_s_per_min[static_cast<std::size_t>(Role::striker)] /= k;
    mean.roles.agreement /= k;
  }
  return s;
}

nlohmann::ordered_json duel_team_json(const DuelTeamResult& t, int budget) {
  nlohmann::ordered_json j;
  j["mode"] = t.mode;
  j["team"] = t.team;
  j["goals"] = t.goals;
  j["shots"] = t.shots;
  j["kicks"] = t.kicks;
  j["kicks_connected"] = t.kicks_connected;
  j["possession"] = t.possession;
  j["overlap_total_s_per_min"] = t.roles.overlap_total_s_per_min;
  j["striker_overlap_s_per_min"] = striker_overlap(t.roles);
  j["agreement"] = t.roles.agreement;
  j["packets_sent"] = t.packets_sent;
  j["packets_refused"] = t.packets_refused;
  j["packets_delivered"] = t.packets_delivered;
  j["max_payload_bytes"] = t.max_payload_bytes;
  j["budget"] = t.budgeted ? nlohmann::ordered_json(budget) : nlohmann::ordered_json(nullptr);
  j["falls"] = t.falls;
  j["penalties"] = t.penalties;
  return j;
}

nlohmann::ordered_json duel_match_json(const DuelResult& r, int budget) {
  nlohmann::ordered_json j;
  j["index"] = r.index;
  j["pair"] = r.pair;
  j["seed"] = r.seed;
  j["sim_seconds"] = r.sim_seconds;
  j["playing_seconds"] = r.playing_seconds;
  j["home"] = duel_team_json(r.teams[0], budget);
  j["away"] = duel_team_json(r.teams[1], budget);
  return j;
}

nlohmann::ordered_json duel_summary_json(const DuelSummary& s) {
  const double k = static_cast<double>(std::max(1, s.matches));
  nlohmann::ordered_json j;
  j["modes"] = {s.a, s.b};
  j["matches"] = s.matches;
  j["goal_difference"] = {{"mean", s.goal_difference.mean}, {"ci95", s.goal_difference.ci95}};
  j["wins"] = s.wins;
  j["draws"] = s.draws;
  j["losses"] = s.losses;
  j["goals_for"] = s.goals_for;
  j["goals_against"] = s.goals_against;
  nlohmann::ordered_json teams = nlohmann::ordered_json::object();
  for (std::size_t m = 0; m < 2; ++m) {
    const DuelTeamResult& t = s.mean[m];
    nlohmann::ordered_json e;
    e["goals"] = t.goals / k;
    e["shots"] = t.shots / k;
    e["possession"] = t.possession;
    e["overlap_total_s_per_min"] = t.roles.overlap_total_s_per_min;
    e["striker_overlap_s_per_min"] = striker_overlap(t.roles);
    e["agreement"] = t.roles.agreement;
    e["packets_sent"] = static_cast<double>(t.packets_sent) / k;
    // A mode against itself: one entry (the first slot's view of the series).
    if (!teams.contains(t.mode)) teams[t.mode] = e;
  }
  j["teams"] = teams;
  return j;
}

nlohmann::ordered_json duel_json(const nlohmann::json& config, std::span<const DuelResult> results,
                                 const DuelSummary& summary, int budget) {
  nlohmann::ordered_json doc;
  doc["config"] = nlohmann::ordered_json::parse(config.dump());
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const DuelResult& r : results) list.push_back(duel_match_json(r, budget));
  doc["matches"] = list;
  doc["summary"] = duel_summary_json(summary);
  return doc;
}

std::string duel_markdown(std::span<const DuelResult> results, const DuelSummary& s,
                          const std::string& title) {
  std::string md = "# " + title + "\n\n";
  md += "| | " + s.a + " | " + s.b + " |\n|---|---:|---:|\n";
  const double k = static_cast<double>(std::max(1, s.matches));
  md += "| goals per match | " + duel_fixed(s.goals_for, 2) + " | " +
        duel_fixed(s.goals_against, 2) + " |\n";
  md += "| shots per match | " + duel_fixed(s.mean[0].shots / k, 2) + " | " +
        duel_fixed(s.mean[1].shots / k, 2) + " |\n";
  md += "| possession | " + duel_fixed(s.mean[0].possession, 3) + " | " +
        duel_fixed(s.mean[1].possession, 3) + " |\n";
  md += "| striker overlap (s/min) | " + duel_fixed(striker_overlap(s.mean[0].roles), 3) + " | " +
        duel_fixed(striker_overlap(s.mean[1].roles), 3) + " |\n";
  md += "| agreement | " + duel_fixed(s.mean[0].roles.agreement, 3) + " | " +
        duel_fixed(s.mean[1].roles.agreement, 3) + " |\n";
  md += "| packets per match | " + duel_fixed(static_cast<double>(s.mean[0].packets_sent) / k, 0) +
        " | " + duel_fixed(static_cast<double>(s.mean[1].packets_sent) / k, 0) + " |\n\n";
  md += s.a + " against " + s.b + ", K = " + std::to_string(s.matches) + ": goal difference " +
        duel_fixed(s.goal_difference.mean, 2) + " ± " + duel_fixed(s.goal_difference.ci95, 2) +
        " per match (95 % CI), won " + std::to_string(s.wins) + ", drawn " +
        std::to_string(s.draws) + ", lost " + std::to_string(s.losses) + ".\n\n";
  md +=
      "| match | pair | home | away | score | shots | possession home | striker overlap "
      "home / away | packets home / away |\n|---:|---:|---|---|---:|---:|---:|---:|---:|\n";
  for (const DuelResult& r : results) {
    const DuelTeamResult& h = r.teams[0];
    const DuelTeamResult& a = r.teams[1];
    md += "| " + std::to_string(r.index) + " | " + std::to_string(r.pair) + " | " + h.mode + " | " +
          a.mode + " | " + std::to_string(h.goals) + ":" + std::to_string(a.goals) + " | " +
          std::to_string(h.shots) + ":" + std::to_string(a.shots) + " | " +
          duel_fixed(h.possession, 2) + " | " + duel_fixed(striker_overlap(h.roles), 2) + " / " +
          duel_fixed(striker_overlap(a.roles), 2) + " | " + std::to_string(h.packets_sent) + " / " +
          std::to_string(a.packets_sent) + " |\n";
  }
  return md;
}

}  // namespace tacit::soccer
