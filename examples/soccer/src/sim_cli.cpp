#include "sim_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <set>
#include <thread>

#include "tacit/core/codec.hpp"
#include "tacit/netem/profile.hpp"
#include "tacit/services/agent_params_yaml.hpp"
#include "tacit/soccer/duel.hpp"
#include "tacit/soccer/league.hpp"
#include "tacit/soccer/parallel.hpp"
#include "tacit/soccer/report.hpp"
#include "tacit/soccer/sim_params_yaml.hpp"
#include "tacit/soccer/snapshot_svg.hpp"
#include "tacit/soccer/sweep.hpp"
#include "tacit/soccer/team_agent_adapter.hpp"

namespace tacit::soccer {
namespace {

SimParams sim_params(const CommonOptions& c) {
  SimParams p = c.base;
  const bool file = !c.params_path.empty();
  auto use = [&](const char* option) { return !file || c.given.count(option) > 0; };
  if (use("--team-size")) p.own_players = c.team_size;
  if (use("--opponents")) p.opponent_players = c.opponents;
  if (use("--tick-hz")) p.tick_hz = c.tick_hz;
  if (use("--minutes")) {
    p.game.halves = 2;
    p.game.half_minutes = c.minutes / 2.0;
  }
  p.validate();
  return p;
}

/// The mode called `name`; std::invalid_argument (the CLI's exit 2) for an unknown one.
CoordinationMode parse_mode(const std::string& name) {
  const std::optional<CoordinationMode> m = mode_from_string(name);
  if (!m) throw std::invalid_argument("unknown coordination mode '" + name + "'");
  return *m;
}

/// The --modes list and --matches of `match` and `sweep`: at least one mode, each known and given
/// once, K >= 1. Throws std::invalid_argument (a usage error: exit 2).
void check_mode_list(const std::vector<std::string>& modes, int matches) {
  if (modes.empty()) throw std::invalid_argument("--modes: give at least one mode");
  if (matches < 1) throw std::invalid_argument("--matches must be >= 1");
  std::set<std::string> unique(modes.begin(), modes.end());
  if (unique.size() != modes.size()) throw std::invalid_argument("--modes: a mode is repeated");
  for (const std::string& mode : modes) parse_mode(mode);
}

MatchConfig base_config(const CommonOptions& c, const std::string& mode, std::uint64_t seed) {
  MatchConfig m;
  m.sim = sim_params(c);
  m.mode = parse_mode(mode);
  m.seed = seed;
  m.team_budget = c.budget;
  if (!c.shaper_path.empty()) {
    m.shaper = std::make_shared<const ShaperProfile>(load_shaper_profile(c.shaper_path));
  }
  m.agent_threads = c.agent_threads > 0 ? c.agent_threads : 1;  // 0: set by the command
  m.validate();
  return m;
}

/// CommonOptions::agent_threads = 0: the cores left to each of the matches running at once.
void set_agent_threads(std::vector<MatchConfig>& configs, int requested, int jobs) {
  int threads = requested;
  if (threads <= 0) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int running = std::max(1, std::min(jobs, static_cast<int>(configs.size())));
    threads = std::clamp(cores / running, 1, kMaxPlayers);
  }
  for (MatchConfig& c : configs) c.agent_threads = threads;
}

/// The experiment's settings common to `match` and `sweep` (the "config" object of their JSON).
nlohmann::json common_config(const CommonOptions& c, std::uint64_t seed, int matches,
                             const std::vector<std::string>& modes, const char* match_seeds) {
  nlohmann::json j = {{"minutes", c.minutes},
                      {"halves", 2},
                      {"budget", c.budget},
                      {"seed", seed},
                      {"matches", matches},
                      {"modes", modes},
                      {"team_size", c.team_size},
                      {"opponents", c.opponents},
                      {"tick_hz", c.tick_hz},
                      {"shaper", c.shaper_path.empty() ? "default" : c.shaper_path},
                      {"params", c.params_path.empty() ? "default" : c.params_path},
                      {"ci95", "student-t, t(0.975, K-1) * s / sqrt(K)"},
                      {"match_seeds", match_seeds}};
  // Only when given, so the config of a run with the default agent parameters stays as it was.
  if (!c.agent_params_path.empty()) j["agent_params"] = c.agent_params_path;
  return j;
}

/// The robots of a run: the --agent-params AgentParams (else the defaults), per-robot budgets.
AgentFactory agent_factory(const CommonOptions& c) {
  return team_agent_factory(c.agent_params, BudgetSharing::per_robot);
}

/// As agent_factory(), with the ELVD bisectors traced (AgentParams::elvd_mode = traced) so the
/// snapshot can draw the ELVD edges; the assignment does not depend on it.
AgentFactory agent_factory_for_pictures(const CommonOptions& c) {
  AgentParams params = c.agent_params;
  params.elvd_mode = ElvdMode::traced;
  return team_agent_factory(params, BudgetSharing::per_robot);
}

std::string fmt(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

DuelConfig duel_base(const CommonOptions& c) {
  DuelConfig d;
  d.sim = sim_params(c);
  d.sim.opponent_players = d.sim.own_players;
  d.team_budget = c.budget;
  if (!c.shaper_path.empty()) {
    d.shaper = std::make_shared<const ShaperProfile>(load_shaper_profile(c.shaper_path));
  }
  return d;
}

/// CommonOptions::agent_threads = 0: the cores left to each of the duels running at once.
int duel_threads(int requested, int jobs, std::size_t duels) {
  if (requested > 0) return requested;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int running = std::max(1, std::min(jobs, static_cast<int>(duels)));
  return std::clamp(cores / running, 1, 2 * kMaxPlayers);
}

nlohmann::json duel_config_json(const CommonOptions& c, std::uint64_t seed, int matches,
                                const std::vector<std::string>& modes) {
  nlohmann::json j = common_config(
      c, seed, matches, modes,
      "match k: derive_seed(seed, k / 2); even k: first mode home, odd k: first mode away");
  j.erase("opponents");
  j["sides"] = "home starts at -x with the kick-off; sides and kick-off swap at half time";
  j["teams"] = {5, 6};
  return j;
}

void print_duel(std::size_t done, std::size_t total, const DuelResult& r) {
  const DuelTeamResult& h = r.teams[0];
  const DuelTeamResult& a = r.teams[1];
  const auto striker = static_cast<std::size_t>(Role::striker);
  std::cerr << "[" << done << "/" << total << "] " << h.mode << " vs " << a.mode << " seed "
            << r.seed << ": goals " << h.goals << ":" << a.goals << ", shots " << h.shots << ":"
            << a.shots << ", possession " << fmt(h.possession, 2) << ", striker overlap "
            << fmt(h.roles.overlap_s_per_min[striker], 3) << " / "
            << fmt(a.roles.overlap_s_per_min[striker], 3) << " s/min, agreement "
            << fmt(h.roles.agreement, 3) << " / " << fmt(a.roles.agreement, 3) << ", packets "
            << h.packets_sent << " / " << a.packets_sent << ", " << fmt(r.sim_seconds, 1)
            << " s simulated, " << fmt(r.wall_seconds, 2) << " s wall ("
            << (r.wall_seconds > 0.0 ? fmt(r.sim_seconds / r.wall_seconds, 0) : "-")
            << "x real time)\n";
}

/// Refuses a duel series whose budgeted team used more packets than the budget or handed a
/// payload over the codec's limit to its channel (must never happen).
void check_bounds(std::span<const DuelResult> results, int budget) {
  for (const DuelResult& r : results) {
    for (const DuelTeamResult& t : r.teams) {
      if (t.budgeted && t.packets_sent > static_cast<std::uint64_t>(budget)) {
        throw std::logic_error("duel " + std::to_string(r.index) + ": " + t.mode + " sent " +
                               std::to_string(t.packets_sent) + " packets, over the budget");
      }
      if (t.max_payload_bytes > kEventMaxBytes) {
        throw std::logic_error("duel " + std::to_string(r.index) + ": " + t.mode +
                               " published a payload over " + std::to_string(kEventMaxBytes) +
                               " bytes");
      }
    }
  }
}

}  // namespace

void resolve_params(CommonOptions& c) {
  if (!c.agent_params_path.empty()) c.agent_params = load_agent_params_file(c.agent_params_path);
  if (c.params_path.empty()) return;
  c.base = load_sim_params(c.params_path);
  if (!c.given.count("--team-size")) c.team_size = c.base.own_players;
  if (!c.given.count("--opponents")) c.opponents = c.base.opponent_players;
  if (!c.given.count("--tick-hz")) c.tick_hz = c.base.tick_hz;
  if (!c.given.count("--minutes")) c.minutes = c.base.game.half_minutes * c.base.game.halves;
}

namespace {

/// `tacit-sim <command> --defaults [--out FILE]`: `text` on stdout or into FILE.
int write_defaults(const char* command, bool defaults, const std::string& out_path,
                   const std::string& text) {
  if (!defaults) {
    std::cerr << "tacit-sim " << command << ": give --defaults\n";
    return 2;
  }
  if (out_path.empty()) {
    std::cout << text;
  } else {
    write_text_file(out_path, text);
  }
  return 0;
}

}  // namespace

int run_params_command(bool defaults, const std::string& out_path) {
  return write_defaults("params", defaults, out_path, sim_params_yaml(SimParams{}));
}

int run_agent_params_command(bool defaults, const std::string& out_path) {
  return write_defaults("agent-params", defaults, out_path, agent_params_yaml(AgentParams{}));
}

int run_duel_command(const DuelCommandOptions& o) {
  std::vector<DuelConfig> configs;
  try {
    configs = duel_schedule(duel_base(o.common), parse_mode(o.home), parse_mode(o.away), o.matches,
                            o.seed);
    const int threads = duel_threads(o.common.agent_threads, o.jobs, configs.size());
    for (DuelConfig& c : configs) {
      c.agent_threads = threads;
      c.validate();
    }
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim duel: " << e.what() << "\n";
    return 2;
  }
  try {
    std::filesystem::create_directories(o.out_dir);
    std::cerr << "tacit-sim duel: " << o.home << " vs " << o.away << ", " << configs.size()
              << " matches, " << o.common.minutes << " min, budget " << o.common.budget
              << " per team, jobs " << o.jobs << ", agent threads " << configs.front().agent_threads
              << "\n";
    // A mode against itself: the exchanged match has the same seed and the same modes, so it is
    // the same match; it is played once and reported twice (from the other side).
    const bool mirror = o.home == o.away;
    std::vector<DuelConfig> to_run;
    for (const DuelConfig& c : configs) {
      if (!mirror || c.index % 2 == 0) to_run.push_back(c);
    }
    std::vector<DuelResult> results =
        run_duels(to_run, agent_factory(o.common), o.jobs, print_duel);
    if (mirror) {
      std::vector<DuelResult> both;
      for (const DuelResult& r : results) {
        both.push_back(r);
        both.push_back(r);
        both.back().index = r.index + 1;
      }
      results = std::move(both);
    }
    check_bounds(results, o.common.budget);
    const DuelSummary summary = summarize_duels(o.home, o.away, results);
    const std::filesystem::path out(o.out_dir);
    const nlohmann::json config = duel_config_json(o.common, o.seed, o.matches, {o.home, o.away});
    write_text_file((out / "duel.json").string(),
                    duel_json(config, results, summary, o.common.budget).dump(2) + "\n");
    const std::string title = o.home + " vs " + o.away + ", " + fmt(o.common.minutes, 0) +
                              " min, budget " + std::to_string(o.common.budget) + " per team";
    write_text_file((out / "duel.md").string(), duel_markdown(results, summary, title));
    std::cerr << "tacit-sim: " << o.home << " - " << o.away << " goal difference "
              << fmt(summary.goal_difference.mean, 2) << " ± "
              << fmt(summary.goal_difference.ci95, 2) << " per match (W/D/L " << summary.wins << "/"
              << summary.draws << "/" << summary.losses << "); wrote "
              << (out / "duel.json").string() << ", duel.md\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim duel: " << e.what() << "\n";
    return 1;
  }
}

int run_league_command(const LeagueCommandOptions& o) {
  std::vector<DuelConfig> configs;
  std::vector<std::pair<std::string, std::string>> pairs;
  try {
    if (o.modes.size() < 2) throw std::invalid_argument("--modes: give at least two modes");
    std::set<std::string> unique(o.modes.begin(), o.modes.end());
    if (unique.size() != o.modes.size()) throw std::invalid_argument("--modes: a mode is repeated");
    const DuelConfig base = duel_base(o.common);
    for (std::size_t i = 0; i < o.modes.size(); ++i) {
      for (std::size_t j = i + 1; j < o.modes.size(); ++j) {
        pairs.emplace_back(o.modes[i], o.modes[j]);
        for (DuelConfig& c : duel_schedule(base, parse_mode(o.modes[i]), parse_mode(o.modes[j]),
                                           o.matches, o.seed)) {
          configs.push_back(std::move(c));
        }
      }
    }
    const int threads = duel_threads(o.common.agent_threads, o.jobs, configs.size());
    for (DuelConfig& c : configs) {
      c.agent_threads = threads;
      c.validate();
    }
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim league: " << e.what() << "\n";
    return 2;
  }
  try {
    std::filesystem::create_directories(o.out_dir);
    std::cerr << "tacit-sim league: " << o.modes.size() << " modes, " << pairs.size() << " pairs x "
              << o.matches << " matches, " << o.common.minutes << " min, budget " << o.common.budget
              << " per team, jobs " << o.jobs << "\n";
    const std::vector<DuelResult> results =
        run_duels(configs, agent_factory(o.common), o.jobs, print_duel);
    check_bounds(results, o.common.budget);
    std::vector<LeaguePair> league;
    const auto k = static_cast<std::size_t>(o.matches);
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      LeaguePair lp;
      lp.a = pairs[p].first;
      lp.b = pairs[p].second;
      lp.results.assign(results.begin() + static_cast<std::ptrdiff_t>(p * k),
                        results.begin() + static_cast<std::ptrdiff_t>((p + 1) * k));
      lp.summary = summarize_duels(lp.a, lp.b, lp.results);
      league.push_back(std::move(lp));
    }
    const std::vector<LeagueRow> table = league_table(o.modes, league);
    const std::filesystem::path out(o.out_dir);
    const nlohmann::json config = duel_config_json(o.common, o.seed, o.matches, o.modes);
    write_text_file((out / "league.json").string(),
                    league_json(config, table, league, o.common.budget).dump(2) + "\n");
    const std::string title =
        "League, " + fmt(o.common.minutes, 0) + " min, budget " + std::to_string(o.common.budget) +
        " per team, K = " + std::to_string(o.matches) + " per pair, " +
        (o.common.shaper_path.empty() ? "clean channel" : o.common.shaper_path);
    write_text_file((out / "league.md").string(), league_markdown(o.modes, table, league, title));
    write_text_file((out / "league.svg").string(), league_svg(o.modes, league, title));
    std::cerr << "tacit-sim: wrote " << (out / "league.json").string()
              << ", league.md, league.svg\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim league: " << e.what() << "\n";
    return 1;
  }
}

int run_match_command(const MatchCommandOptions& o) {
  try {
    check_mode_list(o.modes, o.matches);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim match: " << e.what() << "\n";
    return 2;
  }
  try {
    std::vector<MatchConfig> configs;
    for (const std::string& mode : o.modes) {
      for (int k = 0; k < o.matches; ++k) {
        // The same K seeds for every mode: paired comparison of the modes on the same matches.
        MatchConfig c =
            base_config(o.common, mode, derive_seed(o.seed, static_cast<std::uint64_t>(k)));
        if (!o.trace_dir.empty()) {
          c.trace_path =
              (std::filesystem::path(o.trace_dir) / (mode + "-" + std::to_string(k) + ".jsonl"))
                  .string();
          c.trace_every = o.trace_every;
        }
        configs.push_back(std::move(c));
      }
    }
    std::filesystem::create_directories(o.out_dir);
    if (!o.trace_dir.empty()) std::filesystem::create_directories(o.trace_dir);
    set_agent_threads(configs, o.common.agent_threads, o.jobs);
    std::cerr << "tacit-sim: " << configs.size() << " matches (" << o.modes.size() << " modes x "
              << o.matches << "), " << o.common.minutes << " min, budget " << o.common.budget
              << ", jobs " << o.jobs << ", agent threads " << configs.front().agent_threads << "\n";
    const std::vector<MatchResult> results = run_matches(
        configs, agent_factory(o.common), o.jobs,
        [](std::size_t done, std::size_t total, const MatchResult& r) {
          std::cerr << "[" << done << "/" << total << "] " << r.mode << " seed " << r.seed
                    << ": overlap " << fmt(r.roles.overlap_total_s_per_min, 3) << " s/min, striker "
                    << fmt(r.roles.overlap_s_per_min[static_cast<std::size_t>(Role::striker)], 3)
                    << ", agreement " << fmt(r.roles.agreement, 3) << ", packets " << r.packets_sent
                    << ", goals " << r.goals_for << ":" << r.goals_against << ", shots "
                    << r.shots_for << ":" << r.shots_against << ", " << fmt(r.sim_seconds, 1)
                    << " s simulated, " << fmt(r.wall_seconds, 2) << " s wall ("
                    << (r.wall_seconds > 0.0 ? fmt(r.sim_seconds / r.wall_seconds, 0) : "-")
                    << "x real time)\n";
        });

    std::vector<ModeSummary> summaries;
    for (std::size_t m = 0; m < o.modes.size(); ++m) {
      const auto first = results.begin() + static_cast<std::ptrdiff_t>(m) * o.matches;
      summaries.push_back(
          summarize(o.modes[m], std::span(&*first, static_cast<std::size_t>(o.matches))));
    }
    const nlohmann::json config =
        common_config(o.common, o.seed, o.matches, o.modes,
                      "derive_seed(seed, k), k = 0..K-1, the same for every mode");
    const std::filesystem::path out(o.out_dir);
    write_text_file((out / "results.json").string(),
                    results_json(config, summaries).dump(2) + "\n");
    const std::string title = "Role overlap, " + fmt(o.common.minutes, 0) + " min, budget " +
                              std::to_string(o.common.budget) + " packets per team";
    write_text_file((out / "results.md").string(), results_markdown(summaries, title));
    write_text_file((out / "overlap.svg").string(), overlap_svg(summaries, title));
    std::cerr << "tacit-sim: wrote " << (out / "results.json").string() << ", results.md, "
              << "overlap.svg\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim match: " << e.what() << "\n";
    return 1;
  }
}

int run_sweep_command(const SweepCommandOptions& o) {
  std::vector<double> levels;
  std::optional<BurstSpec> burst;
  try {
    check_mode_list(o.modes, o.matches);
    levels = parse_loss_list(o.loss);
    if (!o.burst.empty()) burst = parse_burst(o.burst);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim sweep: " << e.what() << "\n";
    return 2;
  }
  try {
    ShaperProfile base;
    if (!o.common.shaper_path.empty()) base = load_shaper_profile(o.common.shaper_path);
    for (const ShaperPhase& ph : base.phases) {
      if (ph.loss) {
        throw std::invalid_argument("--shaper: phase '" + ph.name +
                                    "' sets its own loss; the sweep sets the loss itself");
      }
    }
    std::vector<LossParams> losses;
    for (double l : levels) losses.push_back(loss_for_level(l, burst));  // refuse before running

    // Every (level, mode, k) on the same K match seeds: paired across modes and levels.
    std::vector<MatchConfig> configs;
    for (std::size_t li = 0; li < levels.size(); ++li) {
      ShaperProfile profile = base;
      profile.impairments.loss = losses[li];
      auto shared = std::make_shared<const ShaperProfile>(profile);
      validate_shaper_profile(*shared, "sweep loss " + fmt(levels[li], 3) + " %");
      for (const std::string& mode : o.modes) {
        for (int k = 0; k < o.matches; ++k) {
          MatchConfig c =
              base_config(o.common, mode, derive_seed(o.seed, static_cast<std::uint64_t>(k)));
          c.shaper = shared;
          configs.push_back(std::move(c));
        }
      }
    }
    set_agent_threads(configs, o.common.agent_threads, o.jobs);
    std::filesystem::create_directories(o.out_dir);
    std::cerr << "tacit-sim sweep: " << configs.size() << " matches (" << levels.size()
              << " loss levels x " << o.modes.size() << " modes x " << o.matches << "), "
              << o.common.minutes << " min, budget " << o.common.budget << ", jobs " << o.jobs
              << "\n";
    const std::vector<MatchResult> results = run_matches(
        configs, agent_factory(o.common), o.jobs,
        [](std::size_t done, std::size_t total, const MatchResult& r) {
          std::cerr << "[" << done << "/" << total << "] " << r.mode << " seed " << r.seed
                    << ": striker "
                    << fmt(r.roles.overlap_s_per_min[static_cast<std::size_t>(Role::striker)], 3)
                    << " s/min, agreement " << fmt(r.roles.agreement, 3) << ", packets "
                    << r.packets_sent << ", delivered " << r.packets_delivered << "\n";
        });

    std::vector<SweepPoint> points;
    std::size_t at = 0;
    for (std::size_t li = 0; li < levels.size(); ++li) {
      SweepPoint p;
      p.loss_percent = levels[li];
      p.loss = losses[li];
      for (const std::string& mode : o.modes) {
        const bool budgeted = traits_of(parse_mode(mode)).budgeted();
        p.cells.push_back(
            summarize_cell(mode, std::span(&results[at], static_cast<std::size_t>(o.matches)),
                           budgeted, o.common.budget));
        at += static_cast<std::size_t>(o.matches);
      }
      points.push_back(std::move(p));
    }
    nlohmann::json burst_json = nullptr;
    if (burst) {
      burst_json = {
          {"r", burst->r}, {"loss_bad", burst->loss_bad}, {"loss_good", burst->loss_good}};
    }
    nlohmann::json config =
        common_config(o.common, o.seed, o.matches, o.modes,
                      "derive_seed(seed, k), k = 0..K-1, the same for every mode and level");
    config["loss_percent"] = levels;
    config["loss_side"] = "receiver";
    config["burst"] = burst_json;
    const std::filesystem::path out(o.out_dir);
    write_text_file((out / "sweep.json").string(),
                    sweep_json(config, points, o.common.budget).dump(2) + "\n");
    const std::string title = std::string(burst ? "Gilbert-Elliott" : "Bernoulli") +
                              " loss sweep, " + fmt(o.common.minutes, 0) + " min, budget " +
                              std::to_string(o.common.budget) +
                              ", K = " + std::to_string(o.matches);
    write_text_file((out / "sweep.svg").string(), sweep_svg(points, title));
    write_text_file((out / "sweep.md").string(), sweep_markdown(points, title));
    std::cerr << "tacit-sim: wrote " << (out / "sweep.json").string() << ", sweep.svg, sweep.md\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim sweep: " << e.what() << "\n";
    return 1;
  }
}

int run_snapshot_command(const SnapshotCommandOptions& o) {
  try {
    if (o.robot < 1 || o.robot > o.common.team_size) {
      throw std::invalid_argument("--robot must be in 1..team size");
    }
    MatchConfig c = base_config(o.common, o.mode, o.seed);
    std::optional<SnapshotScene> scene;
    run_match(c, agent_factory_for_pictures(o.common), [&](const TickView& v) {
      if (v.world.time() + 1e-9 < o.at) return true;
      scene = v.agents[static_cast<std::size_t>(o.robot - 1)]->scene(c.sim.field);
      for (Side s : {Side::own, Side::opponent}) {
        for (const RobotBody& r : v.world.robots(s)) {
          if (r.on_field()) scene->true_robots.push_back(r.pose);
        }
      }
      scene->true_ball = v.world.ball().position;
      return false;
    });
    if (!scene) {
      throw std::invalid_argument("the match ended before --at " + fmt(o.at, 1) + " s");
    }
    write_text_file(o.out_path, snapshot_svg(*scene));
    std::cerr << "tacit-sim: wrote " << o.out_path << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim snapshot: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tacit::soccer
