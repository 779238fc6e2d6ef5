// The tacitd binary as child processes: config errors (exit 2, nothing started), --check,
// sd_notify (READY, WATCHDOG), SIGTERM, SIGHUP reload, and daemons of one team on one host over
// Cyclone DDS, Fast DDS and both. Loopback only; each test has its own DDS domain; every child is
// killed and reaped when a test fails; every wait is bounded.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstring>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tacit/process/child_process.hpp"

#include "../support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using tacit::test::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One tacitd child with stdout/stderr in files. Killed and reaped on destruction.
class Daemon {
 public:
  Daemon(const std::vector<std::string>& args, const std::string& log_prefix,
         const std::map<std::string, std::string>& env = {})
      : out_(log_prefix + ".out"), err_(log_prefix + ".err"), process_(argv(args), options(env)) {}
  void signal(int sig) { process_.signal(sig); }
  /// How it ended within `timeout`, or std::nullopt (still running).
  std::optional<tacit::ExitStatus> wait(std::chrono::milliseconds timeout) {
    return process_.wait(timeout);
  }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }
  /// Waits up to `timeout` until stderr contains `needle`.
  bool wait_for_log(const std::string& needle, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (err().find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }

 private:
  static std::vector<std::string> argv(const std::vector<std::string>& args) {
    std::vector<std::string> a = {TACIT_TACITD};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  }
  tacit::ChildOptions options(const std::map<std::string, std::string>& env) {
    tacit::ChildOptions o;
    o.stdout_to = tacit::ChildOptions::Output::file;
    o.stdout_path = out_;
    o.stderr_to = tacit::ChildOptions::ErrorOutput::file;
    o.stderr_path = err_;
    o.set_env = env;
    // Not the test runner's own systemd context: each test sets the one it wants.
    o.unset_env = {"NOTIFY_SOCKET", "WATCHDOG_USEC", "WATCHDOG_PID"};
    return o;
  }

  std::string out_, err_;
  tacit::ChildProcess process_;
};

std::string config_text(int robot, const std::string& transport, int domain,
                        const std::string& extra = "") {
  std::ostringstream s;
  s << "team: 7\nrobot: " << robot << "\nteam_size: 3\ntransport: " << transport
    << "\ndomain: " << domain << "\ninterface: 127.0.0.1\nmode: perfect\ntick_rate: 20\n"
    << "perception: static\n"
    << "initial_pose: {x: " << -1.0 * robot << ", y: 0.0, heading: 0.0}\n"
    << extra;
  return s.str();
}

const std::string kNoBudgetProfile = "budget:\n  enabled: false\nloss:\n  model: none\n";

void require_config_error(const TempDir& dir, const std::string& name, const std::string& text,
                          const std::string& needle) {
  const std::string path = text.empty() ? dir.file(name) : dir.write(name, text);
  Daemon d({"--config", path}, dir.file(name + ".run"));
  const auto rc = d.wait(10s);
  INFO("stderr: " << d.err());
  REQUIRE(rc.has_value());
  CHECK(*rc == tacit::ExitStatus::exited(2));
  CHECK(d.err().find(needle) != std::string::npos);
  CHECK(d.err().find(path) != std::string::npos);
  CHECK(d.err().find("started") == std::string::npos);  // nothing started
  CHECK(d.out().empty());
}

/// Runs daemons for the given transports as robots 1..n of one team, lets them talk, stops them
/// with SIGTERM (the last one with SIGINT), requires exit 0 and returns their statistics.
std::vector<nlohmann::json> run_team(const std::string& tag,
                                     const std::vector<std::string>& transports, int domain) {
  TempDir dir(tag);
  const std::string profile = dir.write("profile.yaml", kNoBudgetProfile);
  std::vector<std::unique_ptr<Daemon>> daemons;
  for (std::size_t i = 0; i < transports.size(); ++i) {
    const int robot = static_cast<int>(i) + 1;
    const std::string cfg =
        dir.write("robot-" + std::to_string(robot) + ".yaml",
                  config_text(robot, transports[i], domain, "shaper_profile: " + profile + "\n"));
    daemons.push_back(std::make_unique<Daemon>(
        std::vector<std::string>{"--config", cfg, "--stats-file",
                                 dir.file("stats-" + std::to_string(robot) + ".json")},
        dir.file("robot-" + std::to_string(robot))));
  }
  for (auto& d : daemons) REQUIRE(d->wait_for_log("started", 10s));
  // Matching takes up to about 1 s across vendors (docs/dds-interop.md); perfect mode sends at
  // every tick (20 Hz), so a few seconds give each pair many chances.
  std::this_thread::sleep_for(4s);
  // The last robot is stopped with SIGINT (Ctrl-C in a foreground run), the others with SIGTERM.
  for (std::size_t i = 0; i < daemons.size(); ++i)
    daemons[i]->signal(i + 1 == daemons.size() ? SIGINT : SIGTERM);
  const auto stop_deadline = std::chrono::steady_clock::now() + 2s;
  std::vector<nlohmann::json> stats;
  for (std::size_t i = 0; i < daemons.size(); ++i) {
    // Every daemon stops within 2 s of the signal (closing the DDS participant included).
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        stop_deadline - std::chrono::steady_clock::now());
    const auto rc = daemons[i]->wait(std::max(left, std::chrono::milliseconds(0)));
    INFO("robot " << i + 1 << " stderr: " << daemons[i]->err());
    REQUIRE(rc.has_value());
    CHECK(*rc == tacit::ExitStatus::exited(0));
    CHECK(daemons[i]->err().find(i + 1 == daemons.size()
                                     ? "SIGINT: stopping"
                                     : "SIGTERM: stopping") != std::string::npos);
    stats.push_back(
        nlohmann::json::parse(slurp(dir.file("stats-" + std::to_string(i + 1) + ".json"))));
  }
  return stats;
}

void require_all_heard(const std::vector<nlohmann::json>& stats) {
  for (std::size_t i = 0; i < stats.size(); ++i) {
    INFO("stats of robot " << i + 1 << ": " << stats[i].dump());
    std::vector<int> expected;
    for (std::size_t j = 0; j < stats.size(); ++j)
      if (j != i) expected.push_back(static_cast<int>(j) + 1);
    CHECK(stats[i]["heard_from"].get<std::vector<int>>() == expected);
    CHECK(stats[i]["events_published"].get<int>() > 10);
    CHECK(stats[i]["events_decoded"].get<int>() > 5);
    CHECK(stats[i]["packet_rejects"].empty());
    CHECK(stats[i]["agent"]["events_applied"].get<int>() > 0);
    // Its own memory (docs/reliability.md "Memory under sustained input").
    CHECK(stats[i]["memory"]["rss_kb"].get<std::int64_t>() > 1000);
    CHECK(stats[i]["memory"]["peak_rss_kb"].get<std::int64_t>() >=
          stats[i]["memory"]["rss_kb"].get<std::int64_t>());
    CHECK(stats[i]["memory"]["heap_in_use_bytes"].get<std::int64_t>() >= 0);
  }
}

}  // namespace

TEST_CASE("bad config files exit 2 with the reason on stderr and start nothing") {
  TempDir dir("badcfg");
  require_config_error(dir, "unknown-key.yaml", config_text(1, "cyclonedds", 90) + "colour: red\n",
                       "colour: unknown key");
  require_config_error(dir, "wrong-type.yaml",
                       config_text(1, "cyclonedds", 90) + "team_budget: lots\n",
                       "team_budget: expected an integer");
  require_config_error(dir, "missing.yaml", "", "cannot open the file");
  require_config_error(dir, "transport.yaml", config_text(1, "zenoh", 90),
                       "unknown transport 'zenoh' (known: cyclonedds, fastdds, spl-udp)");
  require_config_error(dir, "range.yaml", config_text(1, "fastdds", 300), "out of range [0, 232]");
}

TEST_CASE(
    "check flag gives 0 for a valid config and 2 for an invalid one and bad command lines exit 2") {
  TempDir dir("check");
  const std::string good = dir.write("good.yaml", config_text(2, "fastdds", 91));
  Daemon ok({"--config", good, "--check"}, dir.file("ok"));
  REQUIRE(ok.wait(10s) == tacit::ExitStatus::exited(0));
  CHECK(ok.out().find("OK") != std::string::npos);
  const std::string bad = dir.write("bad.yaml", config_text(2, "fastdds", 91) + "tick_rate: -1\n");
  Daemon ko({"--config", bad, "--check"}, dir.file("ko"));
  REQUIRE(ko.wait(10s) == tacit::ExitStatus::exited(2));
  CHECK(ko.err().find("tick_rate") != std::string::npos);
  Daemon no_args({}, dir.file("noargs"));
  REQUIRE(no_args.wait(10s) == tacit::ExitStatus::exited(2));
}

TEST_CASE(
    "sd_notify sends READY and WATCHDOG at half of WATCHDOG_USEC and STATUS and SIGTERM exits 0 "
    "within 2 s") {
  TempDir dir("notify");
  const std::string sock_path = dir.file("notify.sock");
  const int sock = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  REQUIRE(sock >= 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  REQUIRE(sock_path.size() < sizeof addr.sun_path);
  std::strcpy(addr.sun_path, sock_path.c_str());
  REQUIRE(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  timeval tv{0, 200000};
  ::setsockopt(sock, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);

  const std::string cfg = dir.write("robot.yaml", config_text(1, "cyclonedds", 92));
  Daemon d({"--config", cfg}, dir.file("d"),
           {{"NOTIFY_SOCKET", sock_path}, {"WATCHDOG_USEC", "500000"}});
  bool ready = false, status = false;
  int watchdogs = 0;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end && !(ready && status && watchdogs >= 2)) {
    char buf[4096];
    const ssize_t n = ::recv(sock, buf, sizeof buf, 0);
    if (n <= 0) continue;
    const std::string msg(buf, static_cast<std::size_t>(n));
    if (msg.find("READY=1") != std::string::npos) ready = true;
    if (msg.find("WATCHDOG=1") != std::string::npos && ready) ++watchdogs;
    if (msg.find("STATUS=role ") != std::string::npos &&
        msg.find("budget left") != std::string::npos)
      status = true;
  }
  INFO("stderr: " << d.err());
  CHECK(ready);
  CHECK(status);
  CHECK(watchdogs >= 2);
  const auto t0 = std::chrono::steady_clock::now();
  d.signal(SIGTERM);
  const auto rc = d.wait(2s);
  ::close(sock);
  REQUIRE(rc.has_value());
  CHECK(*rc == tacit::ExitStatus::exited(0));
  CHECK(std::chrono::steady_clock::now() - t0 < 2s);
  CHECK(d.err().find("<6>robot 1: SIGTERM: stopping") != std::string::npos);
}

TEST_CASE("SIGHUP reloads the shaper profile and the log level and a bad file keeps the old ones") {
  TempDir dir("sighup");
  const std::string profile = dir.write("profile.yaml", kNoBudgetProfile);
  const std::string cfg_text = config_text(1, "cyclonedds", 93, "shaper_profile: profile.yaml\n");
  const std::string cfg = dir.write("robot.yaml", cfg_text);
  Daemon d({"--config", cfg, "--stats-file", dir.file("stats.json")}, dir.file("d"));
  REQUIRE(d.wait_for_log("started", 10s));

  // A size limit below the smallest event: every send from now on is refused as too large. (The
  // profile's budget.packets would not do: a daemon's budget is its config's team_budget.)
  dir.write("profile.yaml", "budget:\n  enabled: false\nsize:\n  limit_bytes: 20\n");
  dir.write("robot.yaml", cfg_text + "log_level: warn\n");
  d.signal(SIGHUP);
  REQUIRE(d.wait_for_log("SIGHUP: reloaded shaper profile " + profile + " and log level warn", 5s));

  // Perfect mode sends at every tick (20 Hz) once the discovery hold is over (no teammate ever
  // shows up here: 3 s after the first tick, docs/tacitd.md): then a second of refused sends.
  std::this_thread::sleep_for(4s);
  dir.write("profile.yaml", "budget:\n  packets: many\n");
  d.signal(SIGHUP);
  REQUIRE(d.wait_for_log("SIGHUP: reload failed", 5s));
  CHECK(d.err().find("<3>robot 1: SIGHUP: reload failed, keeping the old settings (1 errors)") !=
        std::string::npos);

  d.signal(SIGTERM);
  REQUIRE(d.wait(5s) == tacit::ExitStatus::exited(0));
  // log level warn was applied: the info line of the stop is not there.
  CHECK(d.err().find("stopped at") == std::string::npos);
  const auto stats = nlohmann::json::parse(slurp(dir.file("stats.json")));
  CHECK(stats["reloads"] == 1);
  CHECK(stats["reload_errors"] == 1);
  // The reloaded profile's size limit was applied: sends were refused.
  CHECK(stats["publish_refused"].value("payload_too_large", 0) > 0);
}

TEST_CASE("three Cyclone DDS daemons of one team hear each other and exit 0 on SIGTERM") {
  require_all_heard(run_team("cyclone", {"cyclonedds", "cyclonedds", "cyclonedds"}, 94));
}

TEST_CASE("two Fast DDS daemons of one team hear each other and exit 0 on SIGTERM") {
  require_all_heard(run_team("fastdds", {"fastdds", "fastdds"}, 95));
}

TEST_CASE("mixed vendors: Cyclone DDS and Fast DDS daemons hear each other") {
  require_all_heard(run_team("mixed", {"cyclonedds", "fastdds", "cyclonedds"}, 96));
}
