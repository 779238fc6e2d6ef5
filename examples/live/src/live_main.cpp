// tacit-sim-live: the soccer simulator in real time as its own process, for a team of tacitd
// daemons (tacit team-up starts both). Every own robot's perception goes out on
// tacit_local_perception; the daemons' roles come back on tacit_local_role and their status on
// tacit_local_status (docs/topics.md). Prints nothing on stdout; writes the summary JSON to --out.
//
//   tacit-sim-live --robots N --duration S [--transport cyclonedds|fastdds] [--domain D]
//                  [--seed S] [--speed X] [--out FILE]
//
// Exit codes: 0 done (or stopped by SIGTERM/SIGINT: the summary covers the time run), 1 runtime
// failure, 2 bad arguments.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "remote_agent.hpp"
#include "tacit/core/roles.hpp"
#include "tacit/soccer/match.hpp"
#include "tacit/soccer/metrics.hpp"
#include "tacit/transport/transport.hpp"

namespace {

std::atomic<bool> g_stop{false};  // set by the signal handler only
extern "C" void on_signal(int) {
  g_stop = true;
}

std::string role_key(tacit::RoleId id) {
  const auto r = tacit::role_from_id(id);
  return r ? std::string(tacit::to_string(*r)) : std::string("none");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tacit;
  int robots = 5;
  int opponents = -1;
  double duration = 60.0;
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;
  std::string interface_address = "127.0.0.1";
  std::uint64_t seed = 1;
  double speed = 1.0;
  double role_timeout = 1.0;
  std::string out_path;
  CLI::App app{"tacit-sim-live: the soccer simulator in real time for a team of tacitd daemons"};
  app.add_option("--robots", robots, "own robots, each a tacitd (1..7)")->check(CLI::Range(1, 7));
  app.add_option("--opponents", opponents, "scripted opponents (default: as many)")
      ->check(CLI::Range(0, 7));
  app.add_option("--duration", duration, "seconds of wall time to run")
      ->check(CLI::Range(1.0, 7200.0));
  app.add_option("--transport", transport, "DDS vendor of this process")
      ->check(CLI::IsMember({"cyclonedds", "fastdds"}));
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--interface", interface_address, "IPv4 address DDS uses");
  app.add_option("--seed", seed, "simulation seed");
  app.add_option("--speed", speed, "simulated seconds per wall second")
      ->check(CLI::Range(0.1, 10.0));
  app.add_option("--role-timeout", role_timeout, "s without a role from a daemon: it is gone")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--out", out_path, "write the summary JSON here");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (opponents < 0) opponents = robots;
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);

  const auto wall_start = std::chrono::steady_clock::now();
  const std::function<double()> steady = [wall_start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  SteadyClock clock;
  std::unique_ptr<Transport> dds;
  std::unique_ptr<LocalChannel> perception_out, team_in;
  try {
    TransportConfig tc;
    tc.backend = transport;
    tc.domain_id = domain;
    tc.interface_address = interface_address;
    dds = make_transport(tc, TransportContext{&clock, nullptr});
    LocalChannelConfig pc;
    pc.publish = kLocalPerception;
    pc.history_depth = 32;  // unkeyed: the depth covers all robots' frames of a tick
    perception_out = dds->open_local(pc);
    LocalChannelConfig rc;
    rc.subscribe = kLocalRole | kLocalStatus;
    rc.inbox_capacity = 4096;
    team_in = dds->open_local(rc);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim-live: cannot start " << transport << ": " << e.what() << "\n";
    return 1;
  }
  live::TeamBoard board(*team_in, robots);
  live::LiveLink link{perception_out.get(), &board, &steady, role_timeout};

  soccer::MatchConfig mc;
  mc.sim.own_players = robots;
  mc.sim.opponent_players = opponents;
  mc.sim.game.halves = 1;
  mc.sim.game.ready_max_s = 3.0;
  mc.sim.game.set_s = 1.0;
  mc.sim.game.half_minutes = duration * speed / 60.0;
  mc.seed = seed;
  // The match's own channels are unused (the daemons talk over DDS, each in its configured mode):
  // no budget on them, and the mode is only what the remote agents are created with.
  mc.unlimited_budget = true;
  try {
    mc.sim.validate();
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim-live: " << e.what() << "\n";
    return 2;
  }

  // Our own metrics: a robot whose daemon is gone counts as inactive (like a penalised one).
  const auto n = static_cast<std::size_t>(robots);
  soccer::RoleTrace trace(robots);
  std::vector<RoleId> roles(n), assignments(n * n);
  std::unique_ptr<bool[]> on_field_b(new bool[n]()), active_b(new bool[n]());  // RoleTrace spans
  std::vector<bool> was_alive(n, false);
  std::vector<double> back_at(n, -1.0);
  nlohmann::json rejoins = nlohmann::json::array();
  nlohmann::json outages = nlohmann::json::array();
  std::vector<double> gone_at(n, -1.0);
  double first_agreement = -1.0;
  // Where the team disagreed: each episode's start, length and every live robot's view at its
  // start (the first kMaxEpisodes), so that a low agreement can be traced to its cause.
  constexpr std::size_t kMaxEpisodes = 64;
  nlohmann::json disagreements = nlohmann::json::array();
  bool agreed_before = false;
  double agree_tail = 0.0, tail_time = 0.0;
  const double tail_from = std::max(0.0, duration * speed - 10.0);
  double last_time = 0.0;

  const soccer::TickObserver observer = [&](const soccer::TickView& v) {
    const double now = v.world.time();
    const double dt = now - last_time > 0 ? now - last_time : 1.0 / mc.sim.tick_hz;
    last_time = now;
    const double s = steady();
    bool all_agree = true;
    const std::vector<std::pair<RobotId, RoleId>>* reference = nullptr;
    for (std::size_t i = 0; i < n; ++i) {
      const int number = static_cast<int>(i) + 1;
      const soccer::RobotBody& body = v.world.robot(soccer::Side::own, number);
      const bool alive = board.alive(number, s, role_timeout);
      const AgentOutput& d = *v.outputs[i];
      roles[i] = alive ? d.role : kNoRole;
      on_field_b[i] = body.on_field();
      active_b[i] = alive && body.on_field() && body.status != soccer::BodyStatus::fallen;
      for (std::size_t j = 0; j < n; ++j) assignments[i * n + j] = kNoRole;
      for (const auto& [robot, r] : d.team_roles)
        if (robot >= 1 && robot <= robots && role_from_id(r))
          assignments[i * n + static_cast<std::size_t>(robot - 1)] = r;
      if (alive) {
        if (!reference)
          reference = &d.team_roles;
        else if (d.team_roles != *reference)
          all_agree = false;
      }
      if (alive && !was_alive[i] && board.robot(number).roles_received > 0 && now > 0.5) {
        back_at[i] = now;
        if (gone_at[i] >= 0) outages.back()["back_at"] = now;
      }
      if (!alive && was_alive[i]) {
        gone_at[i] = now;
        outages.push_back({{"robot", number}, {"gone_at", now}});
      }
      was_alive[i] = alive;
    }
    if (!reference) all_agree = false;
    if (!all_agree && agreed_before && disagreements.size() < kMaxEpisodes) {
      nlohmann::json views;
      for (std::size_t i = 0; i < n; ++i) {
        if (!board.alive(static_cast<int>(i) + 1, s, role_timeout)) continue;
        std::string view;
        for (const auto& [robot, r] : v.outputs[i]->team_roles)
          view += (view.empty() ? "" : " ") + std::to_string(robot) + ":" + role_key(r);
        views[std::to_string(i + 1)] = view;
      }
      disagreements.push_back({{"at", now}, {"views", views}});
    }
    // The last recorded episode ends (later ones past kMaxEpisodes are not recorded).
    if (all_agree && !agreed_before && !disagreements.empty() &&
        !disagreements.back().contains("lasted_s")) {
      disagreements.back()["lasted_s"] = now - disagreements.back()["at"].get<double>();
    }
    agreed_before = all_agree;
    for (std::size_t i = 0; i < n; ++i) {
      if (back_at[i] >= 0 && all_agree) {
        rejoins.push_back({{"robot", static_cast<int>(i) + 1},
                           {"back_at", back_at[i]},
                           {"agreed_after_s", now - back_at[i]}});
        back_at[i] = -1.0;
      }
    }
    if (all_agree && first_agreement < 0) first_agreement = now;
    if (now >= tail_from) {
      tail_time += dt;
      if (all_agree) agree_tail += dt;
    }
    trace.add_tick(dt, v.world.game_state() == GameState::playing, roles,
                   std::span<const bool>(on_field_b.get(), n),
                   std::span<const bool>(active_b.get(), n), assignments);
    if (g_stop || s >= duration) return false;
    // Real time: wait until the wall clock catches up with the simulation.
    const double ahead = now / speed - steady();
    if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    return !g_stop;
  };

  soccer::MatchResult result;
  try {
    result = soccer::run_match(mc, live::remote_agent_factory(link), observer);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim-live: the match failed: " << e.what() << "\n";
    return 1;
  }
  const soccer::RoleMetrics m = soccer::compute_role_metrics(trace);
  nlohmann::json roles_json;
  for (Role r : kAllRoles) {
    roles_json[std::string(to_string(r))] = m.overlap_s_per_min[static_cast<std::size_t>(r)];
  }
  nlohmann::json per_robot = nlohmann::json::array();
  for (int r = 1; r <= robots; ++r) {
    const live::TeamBoard::Robot& b = board.robot(r);
    nlohmann::json j{{"robot", r},
                     {"roles_received", b.roles_received},
                     {"role", b.role ? role_key(b.role->role) : "none"},
                     {"packets_sent", b.packets_earlier + (b.status ? b.status->packets_sent : 0)},
                     {"packets_earlier", b.packets_earlier}};
    if (b.status) {
      j["backend"] = b.status->backend;
      j["budget_remaining"] = b.status->budget_remaining;
      nlohmann::json rejects;
      for (const local::CauseCount& c : b.status->rejects) rejects[c.cause] = c.count;
      j["rejects"] = rejects;
    }
    per_robot.push_back(j);
  }
  nlohmann::json summary{{"robots", robots},
                         {"opponents", opponents},
                         {"transport", transport},
                         {"duration_s", steady()},
                         {"sim_seconds", result.sim_seconds},
                         {"playing_seconds", m.playing_seconds},
                         {"roles", roles_json},
                         {"overlap_total_s_per_min", m.overlap_total_s_per_min},
                         {"agreement", m.agreement},
                         {"agreement_last_10s", tail_time > 0 ? agree_tail / tail_time : 0.0},
                         {"first_agreement_at", first_agreement},
                         {"team_packets", board.team_packets()},
                         {"goals_for", result.goals_for},
                         {"goals_against", result.goals_against},
                         {"per_robot", per_robot},
                         {"rejoins", rejoins},
                         {"disagreements", disagreements},
                         {"outages", outages}};
  if (!out_path.empty()) {
    std::ofstream out(out_path, std::ios::trunc);
    out << summary.dump(2) << "\n";
    if (!out) {
      std::cerr << "tacit-sim-live: cannot write " << out_path << "\n";
      return 1;
    }
  } else {
    std::cout << summary.dump(2) << "\n";
  }
  team_in->close();
  perception_out->close();
  team_in.reset();
  perception_out.reset();
  dds.reset();
  return 0;
}
