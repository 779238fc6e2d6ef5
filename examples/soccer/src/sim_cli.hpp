#pragma once
// The commands of tacit-sim (parsed in tacit_sim_main.cpp with CLI11).
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "tacit/core/team_agent.hpp"
#include "tacit/soccer/sim_params.hpp"

namespace tacit::soccer {

struct CommonOptions {
  double minutes = 20.0;  ///< playing minutes per match (two halves)
  int budget = 1200;      ///< packets per team per match
  int team_size = 7;
  int opponents = 7;
  double tick_hz = 30.0;
  std::string shaper_path;  ///< YAML shaper profile; empty: SPL defaults (clean channel)
  /// Threads per match for the robots' steps (same results). 0: the cores left per running
  /// match, hardware_concurrency / min(jobs, matches), in 1..7 (one match on 2 cores: 2).
  int agent_threads = 0;
  /// --params FILE: SimParams from YAML (sim_params_yaml.hpp); empty: the defaults. The options
  /// above that the command line gives explicitly (in `given`) override the file's values.
  std::string params_path;
  SimParams base;               ///< the file's SimParams (resolve_params), else the defaults
  std::set<std::string> given;  ///< options given on the command line ("--minutes", ...)
  /// --agent-params FILE: the robots' AgentParams from YAML (agent_params_yaml.hpp); empty: the
  /// defaults. The match's field still replaces the file's field (team_agent_factory).
  std::string agent_params_path;
  AgentParams agent_params;  ///< the file's AgentParams (resolve_params), else the defaults
};

/// Loads --params into `c.base` and takes the file's team sizes, tick rate and minutes where
/// the command line did not give them; loads --agent-params into `c.agent_params`. Throws
/// SimParamsError or AgentParamsError.
void resolve_params(CommonOptions& c);

/// `tacit-sim params --defaults`: the default SimParams as YAML on stdout.
int run_params_command(bool defaults, const std::string& out_path);

/// `tacit-sim agent-params --defaults`: the default AgentParams as YAML on stdout (or the file).
int run_agent_params_command(bool defaults, const std::string& out_path);

struct MatchCommandOptions {
  CommonOptions common;
  std::vector<std::string> modes;
  int matches = 10;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out_dir;
  std::string trace_dir;  ///< empty: no traces
  int trace_every = 1;
};

struct SnapshotCommandOptions {
  CommonOptions common;
  std::string mode = "event-elvd";
  std::uint64_t seed = 1;
  double at = 60.0;  ///< simulated seconds since the start of the match
  int robot = 1;
  std::string out_path;
};

struct SweepCommandOptions {
  CommonOptions common;
  std::vector<std::string> modes;
  std::string loss = "0,20,40,60,80,95";  ///< percent list (parse_loss_list, sweep.hpp)
  std::string burst;                      ///< empty: Bernoulli; else parse_burst syntax
  int matches = 3;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out_dir;
};

struct DuelCommandOptions {
  CommonOptions common;
  std::string home = "tacit";
  std::string away = "event";
  int matches = 20;  ///< even: each seed is played twice, home and away exchanged
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out_dir;
};

struct LeagueCommandOptions {
  CommonOptions common;
  std::vector<std::string> modes;
  int matches = 20;  ///< per pair, even
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out_dir;
};

/// All return the process exit code (0 ok, 1 failure) and print errors on stderr.
int run_match_command(const MatchCommandOptions& options);
int run_snapshot_command(const SnapshotCommandOptions& options);
/// Writes DIR/sweep.json and DIR/sweep.svg (sweep.hpp).
int run_sweep_command(const SweepCommandOptions& options);
/// Writes DIR/duel.json and DIR/duel.md (duel.hpp). Exit 2 on bad arguments.
int run_duel_command(const DuelCommandOptions& options);
/// Writes DIR/league.json, league.md and league.svg (league.hpp). Exit 2 on bad arguments.
int run_league_command(const LeagueCommandOptions& options);

}  // namespace tacit::soccer
