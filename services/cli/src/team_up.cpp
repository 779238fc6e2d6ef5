// `tacit team-up`: N tacitd processes and the live simulator on this host, over DDS (or the SPL's
// UDP broadcasts: --transport spl-udp) through the daemons' shapers, optionally with the
// simulator playing the GameController (--game-controller); stops them all with SIGTERM and
// prints what the team did (docs/cli.md).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "tacit/cli/team_tools.hpp"
#include "tacit/core/coordination_mode.hpp"
#include "tacit/process/child_process.hpp"
#include "tacit/services/agent_params_yaml.hpp"

namespace fs = std::filesystem;

namespace tacit::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_team_up_interrupt(int) {
  g_interrupted = true;
}

using SteadyTime = std::chrono::steady_clock::time_point;

double seconds_since(SteadyTime t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A daemon or the simulator: stdout+stderr appended to `log`, SIGKILLed by the kernel when
/// team-up ends (die_with_parent) and by the destructor. Throws as ChildProcess does.
std::unique_ptr<ChildProcess> start_child(const std::vector<std::string>& argv,
                                          const std::string& log) {
  ChildOptions o;
  o.stdout_to = ChildOptions::Output::file;
  o.stdout_path = log;
  o.stderr_to = ChildOptions::ErrorOutput::same_as_stdout;
  o.append = true;
  o.die_with_parent = true;
  return std::make_unique<ChildProcess>(argv, o);
}

bool running(const std::unique_ptr<ChildProcess>& c) {
  return c && c->running();
}

void send(const std::unique_ptr<ChildProcess>& c, int sig) {
  if (c) c->signal(sig);
}

/// Waits up to `timeout` s; returns whether the child has exited (or never started).
bool wait_for(const std::unique_ptr<ChildProcess>& c, double timeout) {
  return !c || c->wait(std::chrono::milliseconds(static_cast<long>(timeout * 1000.0))).has_value();
}

/// "exit N", "signal N", "running" or "not started".
std::string outcome(const std::unique_ptr<ChildProcess>& c) {
  if (!c) return "not started";
  if (c->running()) return "running";
  return c->status()->describe();
}

bool exited_zero(const std::unique_ptr<ChildProcess>& c) {
  return c && !c->running() && c->status()->success();
}

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

/// A shaper profile by name (deploy/shaper/<name>.yaml in the source tree or the installed
/// share/tacit/shaper) or by path.
std::string find_profile(const std::string& name, const std::string& bin_dir) {
  if (name.find('/') != std::string::npos || name.ends_with(".yaml")) return name;
  const std::vector<fs::path> dirs = {
#ifdef TACIT_SOURCE_DIR
      fs::path(TACIT_SOURCE_DIR) / "deploy" / "shaper",
#endif
      fs::path(bin_dir) / ".." / "share" / "tacit" / "shaper", "/usr/local/share/tacit/shaper",
      "/usr/share/tacit/shaper"};
  for (const fs::path& d : dirs)
    if (fs::exists(d / (name + ".yaml"))) return (d / (name + ".yaml")).string();
  throw std::invalid_argument("shaper profile '" + name + "' not found (looked in deploy/shaper " +
                              "and share/tacit/shaper; give a path)");
}

std::string robot_transport(const TeamUpOptions& o, int robot) {
  if (o.transport != "mixed") return o.transport;
  return robot % 2 == 1 ? "cyclonedds" : "fastdds";
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

Fault parse_fault(const std::string& spec) {
  const auto colon = spec.find(':'), at = spec.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon)
    throw std::invalid_argument("fault '" + spec + "': expected KIND:ROBOT@SECONDS");
  const std::string kind = spec.substr(0, colon);
  Fault f;
  if (kind == "kill")
    f.kind = Fault::kill;
  else if (kind == "restart")
    f.kind = Fault::restart;
  else if (kind == "stop")
    f.kind = Fault::stop;
  else if (kind == "cont")
    f.kind = Fault::cont;
  else
    throw std::invalid_argument("fault '" + spec + "': kind must be kill, restart, stop or cont");
  try {
    std::size_t used = 0;
    const std::string robot = spec.substr(colon + 1, at - colon - 1);
    f.robot = std::stoi(robot, &used);
    if (used != robot.size()) throw std::invalid_argument("robot");
    const std::string when = spec.substr(at + 1);
    f.at = std::stod(when, &used);
    if (used != when.size()) throw std::invalid_argument("time");
  } catch (const std::exception&) {
    throw std::invalid_argument("fault '" + spec + "': robot and seconds must be numbers");
  }
  if (!(f.at >= 0.0) || !std::isfinite(f.at))
    throw std::invalid_argument("fault '" + spec + "': seconds must be >= 0");
  return f;
}

namespace {

/// Checks the options; returns 2 (and says why) when they are unusable.
std::optional<int> check_options(const TeamUpOptions& o) {
  auto bad = [](const std::string& why) {
    std::cerr << "tacit team-up: " << why << "\n";
    return std::optional<int>(2);
  };
  if (o.robots < 1 || o.robots > 7) return bad("--robots must be 1..7");
  if (o.transport != "cyclonedds" && o.transport != "fastdds" && o.transport != "mixed" &&
      o.transport != "spl-udp")
    return bad("--transport must be cyclonedds, fastdds, mixed or spl-udp");
  if (!mode_from_string(o.mode)) return bad("unknown --mode '" + o.mode + "'");
  for (const Fault& f : o.faults)
    if (f.robot < 1 || f.robot > o.robots)
      return bad("a fault names robot " + std::to_string(f.robot) + " outside 1.." +
                 std::to_string(o.robots));
  return std::nullopt;
}

/// The run directory and what is in it before anything starts.
struct RunSetup {
  std::string bin_dir, tacitd, sim;
  int budget = 0;
  std::string profile_path;
  fs::path dir;
};

/// The DDS vendor of the local topics (and of the simulator): spl-udp keeps them on Cyclone.
std::string local_vendor(const TeamUpOptions& o) {
  return o.transport == "mixed" || o.transport == "spl-udp" ? "cyclonedds" : o.transport;
}

/// One robot's config file.
void write_robot_config(const TeamUpOptions& o, const RunSetup& run, int r) {
  std::ofstream c(run.dir / ("robot-" + std::to_string(r) + ".yaml"));
  c << "team: 1\nrobot: " << r << "\nteam_size: " << o.robots
    << "\ntransport: " << robot_transport(o, r) << "\ndomain: " << o.domain
    << "\ninterface: 127.0.0.1\nshaper_profile: shaper.yaml\nmode: " << o.mode
    << "\ntick_rate: 30\nlog_level: " << o.log_level << "\nmatch_duration: " << o.duration
    << "\nteam_budget: " << run.budget << "\nperception: dds\nseed: " << (o.seed * 100 + r)
    << "\nstate_file: state-" << r << ".json\n";
  if (!o.agent_params.empty()) c << "agent_params: agent-params.yaml\n";
  if (o.transport == "spl-udp")
    c << "spl_udp:\n  broadcast_address: 127.255.255.255\n  port: " << o.team_port << "\n";
  if (o.game_controller)
    c << "game_controller:\n  enabled: true\n  address: 0.0.0.0\n  port: " << o.gc_port
      << "\n  return_port: " << o.gc_return_port << "\n";
}

/// Finds the programs and the profile, makes the run directory and writes the configs.
/// Returns the exit code on failure.
std::optional<int> prepare_run(const TeamUpOptions& o, RunSetup& run) {
  run.bin_dir = o.bin_dir.empty() ? self_dir() : o.bin_dir;
  run.tacitd = run.bin_dir + "/tacitd";
  run.sim = run.bin_dir + "/tacit-sim-live";
  for (const std::string& b : {run.tacitd, run.sim})
    if (access(b.c_str(), X_OK) != 0) {
      std::cerr << "tacit team-up: cannot run " << b << " (build it, or give --bin-dir)\n";
      return 2;
    }
  run.budget = o.budget > 0 ? o.budget : std::max(10, static_cast<int>(std::ceil(o.duration)));
  YAML::Node profile;
  try {
    run.profile_path = find_profile(o.shaper, run.bin_dir);
    profile = YAML::LoadFile(run.profile_path);
  } catch (const std::exception& e) {
    std::cerr << "tacit team-up: --shaper: " << e.what() << "\n";
    return 2;
  }
  if (!o.agent_params.empty()) {
    try {
      (void)load_agent_params_file(o.agent_params);  // refused here, not by five daemons
    } catch (const AgentParamsError& e) {
      std::cerr << "tacit team-up: --agent-params: " << e.what() << "\n";
      return 2;
    }
  }
  // The run directory: configs, the shaper profile with the run's budget, logs, results.
  if (!o.keep_dir.empty()) {
    run.dir = o.keep_dir;
    fs::create_directories(run.dir);
  } else {
    std::string tmpl = (fs::temp_directory_path() / "tacit-team-up-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) {
      std::cerr << "tacit team-up: cannot make a temporary directory\n";
      return 1;
    }
    run.dir = tmpl;
  }
  profile["budget"]["enabled"] = true;
  profile["budget"]["packets"] = run.budget;
  {
    std::ofstream(run.dir / "shaper.yaml")
        << "# " << run.profile_path << " with this run's budget\n"
        << profile << "\n";
  }
  if (!o.agent_params.empty()) {
    // The daemons load the copy, so the kept directory says what the run used.
    std::error_code ec;
    fs::copy_file(o.agent_params, run.dir / "agent-params.yaml",
                  fs::copy_options::overwrite_existing, ec);
    if (ec) {
      std::cerr << "tacit team-up: --agent-params: cannot copy " << o.agent_params << ": "
                << ec.message() << "\n";
      return 1;
    }
  }
  for (int r = 1; r <= o.robots; ++r) write_robot_config(o, run, r);
  return std::nullopt;
}

/// The processes of one run: the daemons (with their fault state) and the simulator.
struct TeamProcesses {
  std::vector<std::unique_ptr<ChildProcess>> daemons;  // null: not started
  std::vector<bool> killed;
  std::unique_ptr<ChildProcess> simulator;

  /// (Re)starts robot r's daemon; false (and says why) if it cannot be started.
  bool start_daemon(const RunSetup& run, int r) {
    const std::string n = std::to_string(r);
    auto& d = daemons[static_cast<std::size_t>(r - 1)];
    d.reset();  // a restart: the previous run has exited (the destructor only closes)
    try {
      d = start_child({run.tacitd, "--config", (run.dir / ("robot-" + n + ".yaml")).string(),
                       "--stats-file", (run.dir / ("stats-" + n + ".json")).string()},
                      (run.dir / ("robot-" + n + ".log")).string());
    } catch (const std::exception& e) {
      std::cerr << "tacit team-up: " << e.what() << "\n";
      return false;
    }
    return true;
  }

  bool start_simulator(const TeamUpOptions& o, const RunSetup& run) {
    std::vector<std::string> argv = {run.sim,
                                     "--robots",
                                     std::to_string(o.robots),
                                     "--duration",
                                     std::to_string(o.duration),
                                     "--transport",
                                     local_vendor(o),
                                     "--domain",
                                     std::to_string(o.domain),
                                     "--seed",
                                     std::to_string(o.seed),
                                     "--out",
                                     (run.dir / "summary.json").string()};
    if (o.game_controller) {
      const std::uint16_t team_port = o.team_port != 0 ? o.team_port : 10001;
      for (const std::string& a :
           {std::string("--game-controller"), std::string("--gc-team"), std::string("1"),
            std::string("--gc-port"), std::to_string(o.gc_port), std::string("--gc-team-port"),
            std::to_string(team_port), std::string("--gc-return-port"),
            std::to_string(o.gc_return_port), std::string("--gc-budget"),
            std::to_string(run.budget)})
        argv.push_back(a);
    }
    try {
      simulator = start_child(argv, (run.dir / "sim.log").string());
    } catch (const std::exception& e) {
      std::cerr << "tacit team-up: " << e.what() << "\n";
      return false;
    }
    return true;
  }
};

/// Applies the faults in time order while the simulator runs; returns what was done.
nlohmann::json run_faults(const TeamUpOptions& o, const RunSetup& run, TeamProcesses& p,
                          SteadyTime t0) {
  std::vector<Fault> faults = o.faults;
  std::stable_sort(faults.begin(), faults.end(),
                   [](const Fault& a, const Fault& b) { return a.at < b.at; });
  std::size_t next_fault = 0;
  nlohmann::json fault_log = nlohmann::json::array();
  while (running(p.simulator) && !g_interrupted) {
    const double t = seconds_since(t0);
    while (next_fault < faults.size() && faults[next_fault].at <= t) {
      const Fault& f = faults[next_fault++];
      const auto i = static_cast<std::size_t>(f.robot - 1);
      const std::unique_ptr<ChildProcess>& d = p.daemons[i];
      const char* what = "";
      switch (f.kind) {
        case Fault::kill:
          send(d, SIGKILL);
          wait_for(d, 2.0);
          p.killed[i] = true;
          what = "kill";
          break;
        case Fault::restart:
          if (!running(d)) p.start_daemon(run, f.robot);
          p.killed[i] = false;
          what = "restart";
          break;
        case Fault::stop:
          send(d, SIGSTOP);
          what = "stop";
          break;
        case Fault::cont:
          send(d, SIGCONT);
          what = "cont";
          break;
      }
      fault_log.push_back({{"fault", what}, {"robot", f.robot}, {"at_s", t}});
    }
    if (o.duration + 60.0 < t) {
      std::cerr << "tacit team-up: the simulator did not finish in time; stopping it\n";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return fault_log;
}

/// Stops every daemon with SIGTERM (each must exit 0 within 2 s: tacitd's contract); returns
/// how long each took.
std::vector<double> stop_daemons(TeamProcesses& p) {
  for (auto& d : p.daemons) send(d, SIGCONT);  // a stopped daemon cannot handle SIGTERM
  std::vector<double> stop_s(p.daemons.size(), 0.0);
  for (auto& d : p.daemons) send(d, SIGTERM);
  const auto stop_t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < p.daemons.size(); ++i) {
    const bool exited = wait_for(p.daemons[i], std::max(0.1, 5.0 - seconds_since(stop_t0)));
    stop_s[i] = seconds_since(stop_t0);
    if (!exited) {
      send(p.daemons[i], SIGKILL);
      wait_for(p.daemons[i], 2.0);
    }
  }
  return stop_s;
}

/// One row per daemon (exit, stop time, packets, rejects); `packets` = the team's total and
/// `all_clean` false when a daemon not killed by a fault did not stop cleanly.
nlohmann::json daemon_rows(const TeamUpOptions& o, const RunSetup& run, TeamProcesses& p,
                           const std::vector<double>& stop_s, const nlohmann::json& summary,
                           std::uint64_t& packets, bool& all_clean) {
  nlohmann::json robots = nlohmann::json::array();
  packets = 0;
  all_clean = true;
  for (std::size_t i = 0; i < p.daemons.size(); ++i) {
    const int r = static_cast<int>(i) + 1;
    const nlohmann::json stats = read_json(run.dir / ("stats-" + std::to_string(r) + ".json"));
    const bool ok = exited_zero(p.daemons[i]) && stop_s[i] <= 2.5;
    if (!p.killed[i] && !ok) all_clean = false;
    nlohmann::json row{{"robot", r},
                       {"transport", robot_transport(o, r)},
                       {"exit", outcome(p.daemons[i])},
                       {"stopped_in_s", stop_s[i]},
                       {"killed_by_fault", static_cast<bool>(p.killed[i])}};
    // Packets: the last incarnation's own count at exit (stats file) plus what earlier ones
    // sent (the simulator's view of the status records); the status alone if it left none.
    std::uint64_t sent = 0, earlier = 0;
    if (summary.is_object() && summary.contains("per_robot")) {
      sent = summary["per_robot"][i].value("packets_sent", std::uint64_t{0});
      earlier = summary["per_robot"][i].value("packets_earlier", std::uint64_t{0});
    }
    if (stats.is_object()) {
      sent = stats.contains("sends_in_match")
                 ? stats.value("sends_in_match", std::uint64_t{0})
                 : earlier + stats.value("events_published", std::uint64_t{0});
      row["rejects"] = stats.value("rejects", nlohmann::json::object());
      if (stats.contains("game_controller")) row["game_controller"] = stats["game_controller"];
    }
    row["packets_sent"] = sent;
    packets += sent;
    robots.push_back(row);
  }
  return robots;
}

void print_text(const TeamUpOptions& o, const nlohmann::json& out, const nlohmann::json& summary,
                const RunSetup& run) {
  std::cout << "team-up: " << o.robots << " tacitd (" << o.transport << "), mode " << o.mode << ", "
            << o.duration << " s wall";
  if (summary.is_object())
    std::cout << ", " << summary["playing_seconds"].get<double>() << " s of play";
  std::cout << "\n";
  if (summary.is_object()) {
    std::cout << "role overlap (s per minute of play, two or more robots holding one role):\n";
    for (const auto& [role, v] : summary["roles"].items())
      std::cout << "  " << role << ": " << v.get<double>() << "\n";
    std::cout << "  total: " << summary["overlap_total_s_per_min"].get<double>() << "\n";
    std::cout << "agreement (all daemons computed the same assignment): "
              << summary["agreement"].get<double>() << " of play, "
              << summary["agreement_last_10s"].get<double>() << " in the last 10 s\n";
    for (const auto& j : summary["rejoins"])
      std::cout << "robot " << j["robot"] << " back at " << j["back_at"] << " s, agreed after "
                << j["agreed_after_s"] << " s\n";
  } else {
    std::cout << "no summary from the simulator (see " << (run.dir / "sim.log").string() << ")\n";
  }
  const std::uint64_t packets = out["team_packets"].get<std::uint64_t>();
  std::cout << "packets used: " << packets << " of " << run.budget
            << (out["within_budget"].get<bool>() ? " (within budget)" : " (OVER BUDGET)") << "\n";
  if (out.contains("game_controller")) {
    const nlohmann::json& g = out["game_controller"];
    std::cout << "GameController count: " << g.value("team_messages_counted", 0) << " of "
              << g.value("team_messages_heard", 0) << " heard (counted in standby, ready, set, "
              << "playing), " << g.value("oversize", 0) << " oversize, "
              << g.value("over_budget", 0) << " over budget, messageBudget left "
              << g.value("budget_left", 0) << " of " << g.value("budget_start", 0)
              << "; tacit's count " << packets << "\n";
  }
  for (const auto& r : out["daemons"])
    std::cout << "  robot " << r["robot"] << " " << r["transport"].get<std::string>() << ": "
              << r["packets_sent"] << " sent, " << r["exit"].get<std::string>()
              << (r["killed_by_fault"].get<bool>() ? " (killed by a fault)" : "") << "\n";
  std::cout << (out["ok"].get<bool>() ? "ok" : "FAILED") << "\n";
}

/// Whether every daemon that no fault hit refused perception samples as time jumps or as going
/// backwards: what the perception of a second simulator on the same DDS domain (another team-up)
/// does to them, its match clock being another — more than 2 s away (a jump) or less (the
/// clock that is behind sends samples older than the last one used). One simulator's samples
/// reach a daemon in order. A fault (a stopped or restarted daemon) may cause either of its own.
bool foreign_perception(const nlohmann::json& robots, const nlohmann::json& fault_log) {
  int checked = 0;
  for (const auto& row : robots) {
    const int robot = row["robot"].get<int>();
    bool hit = false;
    for (const auto& f : fault_log) hit = hit || f.value("robot", 0) == robot;
    if (hit) continue;
    ++checked;
    const nlohmann::json rejects = row.value("rejects", nlohmann::json::object());
    if (rejects.value("perception.time_jump", std::uint64_t{0}) == 0 &&
        rejects.value("perception.time_went_backwards", std::uint64_t{0}) == 0)
      return false;
  }
  return checked > 0;
}

/// The result document (the JSON of --json) from the run's outcome.
nlohmann::json result_json(const TeamUpOptions& o, const RunSetup& run, TeamProcesses& p,
                           const nlohmann::json& summary, const nlohmann::json& fault_log,
                           const std::vector<double>& stop_s, bool sim_done) {
  std::uint64_t packets = 0;
  bool all_clean = true;
  const nlohmann::json robots = daemon_rows(o, run, p, stop_s, summary, packets, all_clean);
  nlohmann::json out{{"robots", o.robots},
                     {"transport", o.transport},
                     {"mode", o.mode},
                     {"duration_s", o.duration},
                     {"budget", run.budget},
                     {"shaper", run.profile_path},
                     {"agent_params", o.agent_params},
                     {"dir", run.dir.string()},
                     {"daemons", robots},
                     {"faults", fault_log},
                     {"simulator", outcome(p.simulator)}};
  bool ok = sim_done && exited_zero(p.simulator) && summary.is_object() && all_clean;
  if (summary.is_object()) {
    for (const char* k :
         {"playing_seconds", "roles", "overlap_total_s_per_min", "agreement", "agreement_last_10s",
          "first_agreement_at", "rejoins", "outages", "goals_for", "goals_against"})
      out[k] = summary[k];
    out["disagreements"] = summary.value("disagreements", nlohmann::json::array());
    if (summary.contains("game_controller")) out["game_controller"] = summary["game_controller"];
  }
  out["team_packets"] = packets;
  out["within_budget"] = packets <= static_cast<std::uint64_t>(run.budget);
  ok = ok && packets <= static_cast<std::uint64_t>(run.budget);
  // Every mode sends at least its first event: a team that sent nothing never coordinated (seen
  // with a second team-up on the same DDS domain: the daemons refused the other simulator's
  // perception as time jumps, counted in their rejects).
  ok = ok && packets > 0;
  // A run that another simulator's perception reached did not measure this team.
  const bool foreign = foreign_perception(robots, fault_log);
  out["foreign_perception"] = foreign;
  ok = ok && !foreign;
  // With the GameController: it must not have seen an illegal message (oversize, over budget).
  if (o.game_controller)
    ok = ok && out.contains("game_controller") &&
         !out["game_controller"].value("illegal_communication", true);
  out["ok"] = ok;
  return out;
}

}  // namespace

int run_team_up(const TeamUpOptions& o) {
  if (const auto rc = check_options(o)) return *rc;
  RunSetup run;
  if (const auto rc = prepare_run(o, run)) return *rc;

  std::signal(SIGINT, on_team_up_interrupt);
  std::signal(SIGTERM, on_team_up_interrupt);
  const auto t0 = std::chrono::steady_clock::now();
  TeamProcesses p;
  p.daemons.resize(static_cast<std::size_t>(o.robots));
  p.killed.assign(p.daemons.size(), false);
  for (int r = 1; r <= o.robots; ++r) {
    if (!p.start_daemon(run, r)) {
      std::cerr << "tacit team-up: cannot start tacitd " << r << "\n";
      return 1;
    }
  }
  if (!p.start_simulator(o, run)) {
    std::cerr << "tacit team-up: cannot start tacit-sim-live\n";
    return 1;
  }
  if (!o.json)
    std::cerr << "tacit team-up: " << o.robots << " robots (" << o.transport << "), mode " << o.mode
              << ", " << o.duration << " s, budget " << run.budget << " packets, shaper "
              << run.profile_path << (o.game_controller ? ", GameController stand-in" : "")
              << "; files in " << run.dir.string() << "\n";

  const nlohmann::json fault_log = run_faults(o, run, p, t0);
  send(p.simulator, SIGTERM);
  const bool sim_done = wait_for(p.simulator, 10.0);
  if (!sim_done) send(p.simulator, SIGKILL);
  const std::vector<double> stop_s = stop_daemons(p);
  const nlohmann::json summary = read_json(run.dir / "summary.json");
  const nlohmann::json out = result_json(o, run, p, summary, fault_log, stop_s, sim_done);
  const bool ok = out["ok"].get<bool>();
  if (o.json)
    std::cout << out.dump(2) << "\n";
  else
    print_text(o, out, summary, run);
  if (o.keep_dir.empty() && ok)
    fs::remove_all(run.dir);
  else if (!ok)
    std::cerr << "tacit team-up: files kept in " << run.dir.string() << "\n";
  if (out["foreign_perception"].get<bool>())
    std::cerr << "tacit team-up: every daemon refused perception samples from another match "
                 "clock: another simulator (a second team-up?) publishes on DDS domain "
              << o.domain << "; run one team per domain (--domain)\n";
  if (out["team_packets"].get<std::uint64_t>() == 0)
    std::cerr << "tacit team-up: no daemon sent a team packet, the team never coordinated "
                 "(another team on DDS domain "
              << o.domain << "? see the daemons' rejects)\n";
  return ok ? 0 : 1;
}

}  // namespace tacit::cli
