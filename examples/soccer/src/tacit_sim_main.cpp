// tacit-sim: the soccer experiment of the paper (section 4) on the 2-D simulator.
//   tacit-sim match --modes fixed,event,event-vd,event-elvd,perfect,tacit --matches 10 --minutes 20
//     --budget 1200 --seed 1 --jobs 2 --out results/ [--trace traces/]
//   tacit-sim snapshot --mode event-elvd --seed 1 --at 120 --robot 3 --out field.svg
//   tacit-sim sweep --modes event,tacit --loss 0,20,40,60,80,95 [--burst r=0.25] --matches 3
//     --out sweep/
//   tacit-sim duel --home tacit --away event --matches 20 --minutes 20 --budget 1200 --seed 1
//     --jobs 2 [--shaper deploy/shaper/spl.yaml] --out duel/
//   tacit-sim league --modes fixed,event,event-vd,event-elvd,perfect,tacit --matches 20
//     [--shaper FILE] --out league/
//   tacit-sim params --defaults [--out sim.yaml]
//   tacit-sim agent-params --defaults [--out agent.yaml]   (read back with --agent-params FILE)
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <thread>

#include "sim_cli.hpp"

namespace {

using namespace tacit::soccer;

void add_common(CLI::App* cmd, CommonOptions& c) {
  cmd->add_option("--minutes", c.minutes, "playing minutes per match (two halves)")
      ->check(CLI::Range(0.1, 600.0));
  cmd->add_option("--budget", c.budget, "team packets per match")->check(CLI::Range(1, 1000000));
  cmd->add_option("--team-size", c.team_size, "own players")->check(CLI::Range(1, 7));
  cmd->add_option("--opponents", c.opponents, "opponent players")->check(CLI::Range(0, 7));
  cmd->add_option("--tick-hz", c.tick_hz, "simulation / agent rate")->check(CLI::Range(1.0, 200.0));
  cmd->add_option("--shaper", c.shaper_path, "YAML shaper profile (default: clean SPL channel)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--agent-threads", c.agent_threads,
                  "threads per match for the robots (results identical); 0 (default): the "
                  "cores left per running match")
      ->check(CLI::Range(0, 7));
  cmd->add_option("--params", c.params_path,
                  "YAML simulator parameters (tacit-sim params --defaults); command-line "
                  "options given explicitly override the file")
      ->check(CLI::ExistingFile);
  cmd->add_option("--agent-params", c.agent_params_path,
                  "YAML agent parameters of every robot (tacit-sim agent-params --defaults)")
      ->check(CLI::ExistingFile);
}

// After parsing: which common options were given, then the --params and --agent-params files
// (exit 2 if bad).
bool resolve(CLI::App* cmd, CommonOptions& c) {
  for (const char* o : {"--minutes", "--team-size", "--opponents", "--tick-hz"}) {
    if (cmd->count(o) > 0) c.given.insert(o);
  }
  try {
    resolve_params(c);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim " << cmd->get_name() << ": " << e.what() << "\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // The robots' packet paths log their hellos at info level, as a daemon's journal wants; here
  // stderr carries the progress lines, so only warnings and errors of the packet path show.
  spdlog::set_level(spdlog::level::warn);
  CLI::App app{"tacit-sim: 2-D SPL soccer simulator for tacit's coordination experiment"};
  app.require_subcommand(1);

  MatchCommandOptions match;
  match.modes = {"fixed", "event", "event-vd", "event-elvd", "perfect", "tacit"};
  match.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* m = app.add_subcommand("match", "run K matches per mode and write the result files");
  add_common(m, match.common);
  m->add_option("--modes", match.modes, "comma-separated coordination modes")->delimiter(',');
  m->add_option("--matches", match.matches, "matches per mode (K)")->check(CLI::Range(1, 100000));
  m->add_option("--seed", match.seed, "base seed");
  m->add_option("--jobs", match.jobs, "parallel matches")->check(CLI::Range(1, 256));
  m->add_option("--out", match.out_dir, "output directory")->required();
  m->add_option("--trace", match.trace_dir, "directory for one JSON-lines trace per match");
  m->add_option("--trace-every", match.trace_every, "trace every n-th tick")
      ->check(CLI::Range(1, 100000));

  SnapshotCommandOptions snap;
  CLI::App* s = app.add_subcommand("snapshot", "draw the field as one robot believes it (SVG)");
  add_common(s, snap.common);
  s->add_option("--mode", snap.mode, "coordination mode");
  s->add_option("--seed", snap.seed, "match seed");
  s->add_option("--at", snap.at, "simulated seconds since the start")->check(CLI::Range(0.0, 1e6));
  s->add_option("--robot", snap.robot, "player number")->check(CLI::Range(1, 7));
  s->add_option("--out", snap.out_path, "output SVG file")->required();

  SweepCommandOptions sweep;
  sweep.modes = match.modes;
  sweep.jobs = match.jobs;
  CLI::App* w = app.add_subcommand(
      "sweep", "run K matches per mode at every loss level and write sweep.json + sweep.svg");
  add_common(w, sweep.common);
  w->add_option("--modes", sweep.modes, "comma-separated coordination modes")->delimiter(',');
  w->add_option("--loss", sweep.loss, "loss levels in percent, e.g. 0,20,40,60,80,95");
  w->add_option("--burst", sweep.burst,
                "Gilbert-Elliott bursts: r=R[,bad=B][,good=G] (p solved per level)");
  w->add_option("--matches", sweep.matches, "matches per mode and level (K)")
      ->check(CLI::Range(1, 100000));
  w->add_option("--seed", sweep.seed, "base seed");
  w->add_option("--jobs", sweep.jobs, "parallel matches")->check(CLI::Range(1, 256));
  w->add_option("--out", sweep.out_dir, "output directory")->required();

  DuelCommandOptions duel;
  duel.jobs = match.jobs;
  CLI::App* d = app.add_subcommand(
      "duel", "two tacit teams, one per mode, K matches (seeds paired home/away); duel.json");
  add_common(d, duel.common);
  d->add_option("--home", duel.home, "mode of the home team in even matches")->required();
  d->add_option("--away", duel.away, "mode of the away team in even matches")->required();
  d->add_option("--matches", duel.matches, "matches (K, even: each seed home and away)")
      ->check(CLI::Range(2, 100000));
  d->add_option("--seed", duel.seed, "base seed");
  d->add_option("--jobs", duel.jobs, "parallel matches")->check(CLI::Range(1, 256));
  d->add_option("--out", duel.out_dir, "output directory")->required();

  LeagueCommandOptions league;
  league.modes = match.modes;
  league.jobs = match.jobs;
  CLI::App* l = app.add_subcommand(
      "league", "every pair of modes plays K duels; league.json, league.md, league.svg");
  add_common(l, league.common);
  l->add_option("--modes", league.modes, "comma-separated coordination modes")->delimiter(',');
  l->add_option("--matches", league.matches, "duels per pair (K, even)")
      ->check(CLI::Range(2, 100000));
  l->add_option("--seed", league.seed, "base seed");
  l->add_option("--jobs", league.jobs, "parallel matches")->check(CLI::Range(1, 256));
  l->add_option("--out", league.out_dir, "output directory")->required();

  bool defaults = false;
  std::string params_out;
  CLI::App* pa = app.add_subcommand("params", "write the simulator parameters as YAML");
  pa->add_flag("--defaults", defaults, "the default SimParams (every field)");
  pa->add_option("--out", params_out, "output file (default: stdout)");

  bool agent_defaults = false;
  std::string agent_params_out;
  CLI::App* ap = app.add_subcommand("agent-params", "write the robots' agent parameters as YAML");
  ap->add_flag("--defaults", agent_defaults, "the default AgentParams (every field of the file)");
  ap->add_option("--out", agent_params_out, "output file (default: stdout)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every usage error (unknown option, bad value, missing
    // argument) prints CLI11's message and exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (pa->parsed()) return run_params_command(defaults, params_out);
  if (ap->parsed()) return run_agent_params_command(agent_defaults, agent_params_out);
  if (m->parsed()) return resolve(m, match.common) ? run_match_command(match) : 2;
  if (d->parsed()) return resolve(d, duel.common) ? run_duel_command(duel) : 2;
  if (l->parsed()) return resolve(l, league.common) ? run_league_command(league) : 2;
  if (w->parsed()) return resolve(w, sweep.common) ? run_sweep_command(sweep) : 2;
  if (!resolve(s, snap.common)) return 2;
  return run_snapshot_command(snap);
}
