// `tacit` command-line tool. Exit codes: 0 success, 2 invalid input or arguments (one line on
// stderr), 1 internal failure (one line on stderr). See docs/cli.md.
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tacit/cli/json_input.hpp"
#include "tacit/cli/solve.hpp"
#include "tacit/cli/team_tools.hpp"

namespace {

constexpr int kExitInternal = 1;
constexpr int kExitInput = 2;

// Messages are printed on exactly one line.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int fail(int code, const std::string& where, const std::string& message) {
  std::cerr << where << ": " << one_line(message) << '\n';
  return code;
}

std::string read_input(const std::string& in_file) {
  if (in_file.empty() || in_file == "-") {
    return {std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
  }
  std::ifstream f(in_file, std::ios::binary);
  if (!f) throw tacit::cli::InputError("cannot open input file '" + in_file + "'");
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) throw tacit::cli::InputError("cannot read input file '" + in_file + "'");
  return s.str();
}

int run_solve(const std::string& command, const std::string& in_file) {
  const std::string where = "tacit solve " + command;
  try {
    const std::string text = read_input(in_file);
    nlohmann::json input;
    try {
      input = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw tacit::cli::InputError(std::string("invalid JSON: ") + e.what());
    }
    const nlohmann::ordered_json output = tacit::cli::solve(command, input);
    std::cout << output.dump() << '\n';
    std::cout.flush();
    if (!std::cout) return fail(kExitInternal, where, "cannot write the output");
    return 0;
  } catch (const std::logic_error& e) {  // InputError, std::invalid_argument from the core, ...
    return fail(kExitInput, where, e.what());
  } catch (const nlohmann::json::exception& e) {
    return fail(kExitInput, where, e.what());
  } catch (const std::exception& e) {
    return fail(kExitInternal, where, std::string("internal error: ") + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tacit: coordination under a tiny radio budget (see docs/cli.md)", "tacit"};
  app.set_version_flag("--version", "tacit 0.1.0");

  std::string known;
  for (std::string_view c : tacit::cli::kSolveCommands) {
    known += (known.empty() ? "" : "|") + std::string(c);
  }
  CLI::App* solve = app.add_subcommand(
      "solve", "Run one algorithm: one JSON document on stdin (or --in), one on stdout");
  std::string command;
  std::string in_file;
  solve->add_option("cmd", command, "Command: " + known)->required();
  solve->add_option("--in", in_file, "Read the input from FILE instead of stdin ('-' = stdin)");

  tacit::cli::StatusOptions st;
  CLI::App* status = app.add_subcommand(
      "status", "Live table of the team from the daemons' status topic (tacit_local_status)");
  status->add_option("--transport", st.transport, "DDS vendor to listen with")
      ->check(CLI::IsMember({"cyclonedds", "fastdds"}));
  status->add_option("--domain", st.domain, "DDS domain id")->check(CLI::Range(0, 232));
  status->add_option("--interface", st.interface_address, "IPv4 address DDS uses");
  status->add_option("--team", st.team, "only this team (0: all)");
  status->add_option("--listen", st.listen_s, "seconds to listen before the first table")
      ->check(CLI::Range(0.1, 60.0));
  status->add_option("--count", st.count, "stop after this many tables (0: until Ctrl-C)");
  status->add_flag("--once", st.once, "print one table and exit");
  status->add_flag("--json", st.json, "one JSON document per table instead");

  tacit::cli::TeamUpOptions tu;
  std::vector<std::string> faults;
  CLI::App* team_up = app.add_subcommand(
      "team-up", "Run N tacitd and the live simulator on this host over DDS; print the result");
  team_up->add_option("--robots", tu.robots, "number of robots, each a tacitd (1..7)")
      ->check(CLI::Range(1, 7));
  team_up
      ->add_option("--transport", tu.transport,
                   "cyclonedds | fastdds | mixed (alternating) | spl-udp (SPL broadcasts)")
      ->check(CLI::IsMember({"cyclonedds", "fastdds", "mixed", "spl-udp"}));
  team_up->add_flag("--game-controller", tu.game_controller,
                    "the simulator plays the GameController; the daemons take its game state "
                    "and budget, and its team message count is printed beside tacit's");
  team_up
      ->add_option("--team-port", tu.team_port,
                   "spl-udp: UDP port of the team messages (0: 10000 + team 1)")
      ->check(CLI::Range(0, 65535));
  team_up->add_option("--gc-port", tu.gc_port, "GameController control data port")
      ->check(CLI::Range(1, 65535));
  team_up->add_option("--gc-return-port", tu.gc_return_port, "GameController return data port")
      ->check(CLI::Range(1, 65535));
  team_up->add_option("--duration", tu.duration, "seconds of wall time")
      ->check(CLI::Range(2.0, 7200.0));
  team_up->add_option("--shaper", tu.shaper, "shaper profile: a name in deploy/shaper or a path");
  team_up->add_option("--mode", tu.mode, "coordination mode of every daemon");
  team_up->add_option("--domain", tu.domain, "DDS domain id")->check(CLI::Range(0, 232));
  team_up->add_option("--budget", tu.budget,
                      "team packets for the run (default: the SPL rate, 1 per second)");
  team_up->add_option("--seed", tu.seed, "seed of the simulator and the daemons");
  team_up->add_option("--bin-dir", tu.bin_dir, "where tacitd and tacit-sim-live are");
  team_up->add_option("--keep", tu.keep_dir, "keep configs, logs and results in this directory");
  team_up->add_option("--log-level", tu.log_level, "of every daemon (debug: every event)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  team_up->add_option("--agent-params", tu.agent_params,
                      "AgentParams YAML every daemon loads (default: the built-in defaults)");
  team_up->add_option("--fault", faults, "kill:R@S, restart:R@S, stop:R@S, cont:R@S (repeatable)");
  team_up->add_flag("--json", tu.json, "print the result as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return fail(kExitInput, "tacit", e.what());
  }
  if (solve->parsed()) return run_solve(command, in_file);
  if (status->parsed()) return tacit::cli::run_status(st);
  if (team_up->parsed()) {
    try {
      for (const std::string& f : faults) tu.faults.push_back(tacit::cli::parse_fault(f));
    } catch (const std::invalid_argument& e) {
      return fail(kExitInput, "tacit team-up", e.what());
    }
    return tacit::cli::run_team_up(tu);
  }
  return fail(kExitInput, "tacit", "no command given (try --help)");
}
