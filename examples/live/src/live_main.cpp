// tacit-sim-live: the soccer simulator in real time as its own process, for a team of tacitd
// daemons (tacit team-up starts both). Every own robot's perception goes out on
// tacit_local_perception; the daemons' roles come back on tacit_local_role and their status on
// tacit_local_status (docs/topics.md). Prints nothing on stdout; writes the summary JSON to --out.
//
//   tacit-sim-live --robots N --duration S [--transport cyclonedds|fastdds] [--domain D]
//                  [--seed S] [--speed X] [--out FILE]
//                  [--game-controller [--gc-team T] [--gc-port P] [--gc-team-port P]
//                   [--gc-return-port P] [--gc-budget B]]
// --game-controller also plays the GameController for the own team (game_controller_standin.hpp)
// and adds its counts to the summary ("game_controller").
//
// Exit codes: 0 done (or stopped by SIGTERM/SIGINT: the summary covers the time run), 1 runtime
// failure, 2 bad arguments.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "game_controller_standin.hpp"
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

struct LiveOptions {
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
  bool game_controller = false;
  tacit::live::StandInConfig gc;
};

/// Parses the command line; returns an exit code when the program must end (help: 0, bad
/// arguments: 2), std::nullopt to go on.
std::optional<int> parse_options(int argc, char** argv, LiveOptions& o) {
  CLI::App app{"tacit-sim-live: the soccer simulator in real time for a team of tacitd daemons"};
  app.add_option("--robots", o.robots, "own robots, each a tacitd (1..7)")->check(CLI::Range(1, 7));
  app.add_option("--opponents", o.opponents, "scripted opponents (default: as many)")
      ->check(CLI::Range(0, 7));
  app.add_option("--duration", o.duration, "seconds of wall time to run")
      ->check(CLI::Range(1.0, 7200.0));
  app.add_option("--transport", o.transport, "DDS vendor of this process")
      ->check(CLI::IsMember({"cyclonedds", "fastdds"}));
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--interface", o.interface_address, "IPv4 address DDS uses");
  app.add_option("--seed", o.seed, "simulation seed");
  app.add_option("--speed", o.speed, "simulated seconds per wall second")
      ->check(CLI::Range(0.1, 10.0));
  app.add_option("--role-timeout", o.role_timeout, "s without a role from a daemon: it is gone")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--out", o.out_path, "write the summary JSON here");
  app.add_flag("--game-controller", o.game_controller,
               "play the GameController for the own team (control data, team message count)");
  app.add_option("--gc-team", o.gc.team, "own team number")->check(CLI::Range(1, 254));
  app.add_option("--gc-address", o.gc.data_address, "where control data goes (broadcast)");
  app.add_option("--gc-port", o.gc.data_port, "UDP port of the control data (3838)");
  app.add_option("--gc-team-port", o.gc.team_port, "team message port (0: 10000 + team)");
  app.add_option("--gc-return-port", o.gc.return_port, "UDP port of the return data (3939)");
  app.add_option("--gc-budget", o.gc.budget, "messageBudget at the start")
      ->check(CLI::Range(0, 65535));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (o.opponents < 0) o.opponents = o.robots;
  o.gc.players_per_team = static_cast<std::uint8_t>(o.robots);
  o.gc.opponent_team = static_cast<std::uint8_t>(o.gc.team + 1);
  return std::nullopt;
}

/// The local topics this process talks to the daemons on.
struct LocalTopics {
  std::unique_ptr<tacit::Transport> dds;
  std::unique_ptr<tacit::LocalChannel> perception_out, team_in;
  void close() {
    if (team_in) team_in->close();
    if (perception_out) perception_out->close();
    team_in.reset();
    perception_out.reset();
    dds.reset();
  }
};

LocalTopics open_topics(const LiveOptions& o, const tacit::Clock& clock) {
  using namespace tacit;
  LocalTopics t;
  TransportConfig tc;
  tc.backend = o.transport;
  tc.domain_id = o.domain;
  tc.interface_address = o.interface_address;
  t.dds = make_transport(tc, TransportContext{&clock, nullptr});
  LocalChannelConfig pc;
  pc.publish = kLocalPerception;
  pc.history_depth = 32;  // unkeyed: the depth covers all robots' frames of a tick
  t.perception_out = t.dds->open_local(pc);
  LocalChannelConfig rc;
  rc.subscribe = kLocalRole | kLocalStatus;
  rc.inbox_capacity = 4096;
  t.team_in = t.dds->open_local(rc);
  return t;
}

tacit::soccer::MatchConfig match_config(const LiveOptions& o) {
  tacit::soccer::MatchConfig mc;
  mc.sim.own_players = o.robots;
  mc.sim.opponent_players = o.opponents;
  mc.sim.game.halves = 1;
  mc.sim.game.ready_max_s = 3.0;
  mc.sim.game.set_s = 1.0;
  mc.sim.game.half_minutes = o.duration * o.speed / 60.0;
  mc.seed = o.seed;
  // The match's own channels are unused (the daemons talk over DDS, each in its configured mode):
  // no budget on them, and the mode is only what the remote agents are created with.
  mc.unlimited_budget = true;
  mc.sim.validate();  // throws std::invalid_argument
  return mc;
}

/// The simulator's own metrics, tick by tick: a robot whose daemon is gone counts as inactive
/// (like a penalised one); agreement, rejoins, outages and the disagreement episodes.
class LiveObserver {
 public:
  LiveObserver(const LiveOptions& o, const tacit::soccer::MatchConfig& mc,
               tacit::live::TeamBoard& board, const std::function<double()>& steady,
               tacit::live::GameControllerStandIn* gc)
      : o_(o),
        tick_hz_(mc.sim.tick_hz),
        board_(board),
        steady_(steady),
        gc_(gc),
        n_(static_cast<std::size_t>(o.robots)),
        trace_(o.robots),
        roles_(n_),
        assignments_(n_ * n_),
        on_field_(new bool[n_]()),
        active_(new bool[n_]()),
        was_alive_(n_, false),
        back_at_(n_, -1.0),
        gone_at_(n_, -1.0),
        tail_from_(std::max(0.0, o.duration * o.speed - 10.0)) {}

  /// The match's TickObserver: false ends the match.
  bool operator()(const tacit::soccer::TickView& v);
  /// Adds the metrics to `summary`.
  void fill(nlohmann::json& summary) const;

 private:
  /// Roles, assignments, liveness of every own robot; whether all live robots agree.
  bool track_robots(const tacit::soccer::TickView& v, double now, double s);
  void record_disagreement(const tacit::soccer::TickView& v, bool all_agree, double now, double s);
  void play_game_controller(const tacit::soccer::TickView& v, double s);

  static constexpr std::size_t kMaxEpisodes = 64;
  const LiveOptions& o_;
  double tick_hz_;
  tacit::live::TeamBoard& board_;
  const std::function<double()>& steady_;
  tacit::live::GameControllerStandIn* gc_;
  std::size_t n_;
  tacit::soccer::RoleTrace trace_;
  std::vector<tacit::RoleId> roles_, assignments_;
  std::unique_ptr<bool[]> on_field_, active_;  // RoleTrace spans
  std::vector<bool> was_alive_;
  std::vector<double> back_at_, gone_at_;
  nlohmann::json rejoins_ = nlohmann::json::array();
  nlohmann::json outages_ = nlohmann::json::array();
  // Where the team disagreed: each episode's start, length and every live robot's view at its
  // start (the first kMaxEpisodes), so that a low agreement can be traced to its cause.
  nlohmann::json disagreements_ = nlohmann::json::array();
  double first_agreement_ = -1.0;
  bool agreed_before_ = false;
  double agree_tail_ = 0.0, tail_time_ = 0.0;
  double tail_from_;
  double last_time_ = 0.0;
};

bool LiveObserver::track_robots(const tacit::soccer::TickView& v, double now, double s) {
  using namespace tacit;
  bool all_agree = true;
  const std::vector<std::pair<RobotId, RoleId>>* reference = nullptr;
  for (std::size_t i = 0; i < n_; ++i) {
    const int number = static_cast<int>(i) + 1;
    const soccer::RobotBody& body = v.world.robot(soccer::Side::own, number);
    const bool alive = board_.alive(number, s, o_.role_timeout);
    const AgentOutput& d = *v.outputs[i];
    roles_[i] = alive ? d.role : kNoRole;
    on_field_[i] = body.on_field();
    active_[i] = alive && body.on_field() && body.status != soccer::BodyStatus::fallen;
    for (std::size_t j = 0; j < n_; ++j) assignments_[i * n_ + j] = kNoRole;
    for (const auto& [robot, r] : d.team_roles)
      if (robot >= 1 && robot <= o_.robots && role_from_id(r))
        assignments_[i * n_ + static_cast<std::size_t>(robot - 1)] = r;
    if (alive) {
      if (!reference)
        reference = &d.team_roles;
      else if (d.team_roles != *reference)
        all_agree = false;
    }
    if (alive && !was_alive_[i] && board_.robot(number).roles_received > 0 && now > 0.5) {
      back_at_[i] = now;
      if (gone_at_[i] >= 0) outages_.back()["back_at"] = now;
    }
    if (!alive && was_alive_[i]) {
      gone_at_[i] = now;
      outages_.push_back({{"robot", number}, {"gone_at", now}});
    }
    was_alive_[i] = alive;
  }
  return reference != nullptr && all_agree;
}

void LiveObserver::record_disagreement(const tacit::soccer::TickView& v, bool all_agree, double now,
                                       double s) {
  if (!all_agree && agreed_before_ && disagreements_.size() < kMaxEpisodes) {
    nlohmann::json views;
    for (std::size_t i = 0; i < n_; ++i) {
      if (!board_.alive(static_cast<int>(i) + 1, s, o_.role_timeout)) continue;
      std::string view;
      for (const auto& [robot, r] : v.outputs[i]->team_roles)
        view += (view.empty() ? "" : " ") + std::to_string(robot) + ":" + role_key(r);
      views[std::to_string(i + 1)] = view;
    }
    disagreements_.push_back({{"at", now}, {"views", views}});
  }
  // The last recorded episode ends (later ones past kMaxEpisodes are not recorded).
  if (all_agree && !agreed_before_ && !disagreements_.empty() &&
      !disagreements_.back().contains("lasted_s")) {
    disagreements_.back()["lasted_s"] = now - disagreements_.back()["at"].get<double>();
  }
  agreed_before_ = all_agree;
}

void LiveObserver::play_game_controller(const tacit::soccer::TickView& v, double s) {
  if (!gc_) return;
  tacit::live::StandInGame g;
  g.state = v.world.game_state();
  g.first_half = v.world.half() == 0;
  g.secs_remaining = static_cast<int>(o_.duration * o_.speed - v.world.playing_time());
  for (std::size_t i = 0; i < n_; ++i)
    g.penalized.push_back(v.world.robot(tacit::soccer::Side::own, static_cast<int>(i) + 1).status ==
                          tacit::soccer::BodyStatus::penalized);
  gc_->tick(s, g);
}

bool LiveObserver::operator()(const tacit::soccer::TickView& v) {
  const double now = v.world.time();
  const double dt = now - last_time_ > 0 ? now - last_time_ : 1.0 / tick_hz_;
  last_time_ = now;
  const double s = steady_();
  play_game_controller(v, s);
  const bool all_agree = track_robots(v, now, s);
  record_disagreement(v, all_agree, now, s);
  for (std::size_t i = 0; i < n_; ++i) {
    if (back_at_[i] >= 0 && all_agree) {
      rejoins_.push_back({{"robot", static_cast<int>(i) + 1},
                          {"back_at", back_at_[i]},
                          {"agreed_after_s", now - back_at_[i]}});
      back_at_[i] = -1.0;
    }
  }
  if (all_agree && first_agreement_ < 0) first_agreement_ = now;
  if (now >= tail_from_) {
    tail_time_ += dt;
    if (all_agree) agree_tail_ += dt;
  }
  trace_.add_tick(dt, v.world.game_state() == tacit::GameState::playing, roles_,
                  std::span<const bool>(on_field_.get(), n_),
                  std::span<const bool>(active_.get(), n_), assignments_);
  if (g_stop || s >= o_.duration) return false;
  // Real time: wait until the wall clock catches up with the simulation.
  const double ahead = now / o_.speed - steady_();
  if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
  return !g_stop;
}

void LiveObserver::fill(nlohmann::json& summary) const {
  using namespace tacit;
  const soccer::RoleMetrics m = soccer::compute_role_metrics(trace_);
  nlohmann::json roles_json;
  for (Role r : kAllRoles)
    roles_json[std::string(to_string(r))] = m.overlap_s_per_min[static_cast<std::size_t>(r)];
  summary["playing_seconds"] = m.playing_seconds;
  summary["roles"] = roles_json;
  summary["overlap_total_s_per_min"] = m.overlap_total_s_per_min;
  summary["agreement"] = m.agreement;
  summary["agreement_last_10s"] = tail_time_ > 0 ? agree_tail_ / tail_time_ : 0.0;
  summary["first_agreement_at"] = first_agreement_;
  summary["rejoins"] = rejoins_;
  summary["disagreements"] = disagreements_;
  summary["outages"] = outages_;
}

/// Every own robot as the board heard it (roles, packets, budget, rejects).
nlohmann::json per_robot_json(const tacit::live::TeamBoard& board, int robots) {
  nlohmann::json per_robot = nlohmann::json::array();
  for (int r = 1; r <= robots; ++r) {
    const tacit::live::TeamBoard::Robot& b = board.robot(r);
    nlohmann::json j{{"robot", r},
                     {"roles_received", b.roles_received},
                     {"role", b.role ? role_key(b.role->role) : "none"},
                     {"packets_sent", b.packets_earlier + (b.status ? b.status->packets_sent : 0)},
                     {"packets_earlier", b.packets_earlier}};
    if (b.status) {
      j["backend"] = b.status->backend;
      j["budget_remaining"] = b.status->budget_remaining;
      nlohmann::json rejects;
      for (const tacit::local::CauseCount& c : b.status->rejects) rejects[c.cause] = c.count;
      j["rejects"] = rejects;
    }
    per_robot.push_back(j);
  }
  return per_robot;
}

bool write_summary(const std::string& out_path, const nlohmann::json& summary) {
  if (out_path.empty()) {
    std::cout << summary.dump(2) << "\n";
    return true;
  }
  std::ofstream out(out_path, std::ios::trunc);
  out << summary.dump(2) << "\n";
  if (!out) {
    std::cerr << "tacit-sim-live: cannot write " << out_path << "\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tacit;
  LiveOptions o;
  if (const auto rc = parse_options(argc, argv, o)) return *rc;
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);

  const auto wall_start = std::chrono::steady_clock::now();
  const std::function<double()> steady = [wall_start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  SteadyClock clock;
  LocalTopics topics;
  std::unique_ptr<live::GameControllerStandIn> gc;
  try {
    topics = open_topics(o, clock);
    if (o.game_controller) gc = std::make_unique<live::GameControllerStandIn>(o.gc);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim-live: cannot start " << o.transport << ": " << e.what() << "\n";
    return 1;
  }
  live::TeamBoard board(*topics.team_in, o.robots);
  live::LiveLink link{topics.perception_out.get(), &board, &steady, o.role_timeout};
  soccer::MatchConfig mc;
  try {
    mc = match_config(o);
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim-live: " << e.what() << "\n";
    return 2;
  }

  LiveObserver observer(o, mc, board, steady, gc.get());
  soccer::MatchResult result;
  try {
    result = soccer::run_match(mc, live::remote_agent_factory(link),
                               [&observer](const soccer::TickView& v) { return observer(v); });
  } catch (const std::exception& e) {
    std::cerr << "tacit-sim-live: the match failed: " << e.what() << "\n";
    return 1;
  }
  nlohmann::json summary{{"robots", o.robots},
                         {"opponents", o.opponents},
                         {"transport", o.transport},
                         {"duration_s", steady()},
                         {"sim_seconds", result.sim_seconds},
                         {"team_packets", board.team_packets()},
                         {"goals_for", result.goals_for},
                         {"goals_against", result.goals_against},
                         {"per_robot", per_robot_json(board, o.robots)}};
  observer.fill(summary);
  if (gc) summary["game_controller"] = gc->summary();
  if (!write_summary(o.out_path, summary)) return 1;
  topics.close();
  return 0;
}
