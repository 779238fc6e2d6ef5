// Separate hosts: three network namespaces joined by a bridge (in a fourth, "hub", namespace),
// one tacitd in each on its own address 10.77.<n>.x — Cyclone DDS, Fast DDS, Cyclone DDS. They
// must discover each other over SPDP multicast on the bridge, hear each other's events and agree
// on one assignment, and exit 0 on SIGTERM. Only addresses inside the namespaces are used. Where
// namespaces cannot be made (not root, no CAP_SYS_ADMIN, no `ip`), the test says why and skips.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tacit/process/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string ip_binary() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (access(p, X_OK) == 0) return p;
  return {};
}

int sh(const std::string& command) {
  return std::system((command + " >/dev/null 2>&1").c_str());
}

/// The namespaces of this test process (names carry the pid), removed on destruction.
class Network {
 public:
  explicit Network(int hosts) : hosts_(hosts), tag_(std::to_string(getpid() % 100000)) {}
  ~Network() { teardown(); }
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  std::string ns(int host) const { return "tacit" + tag_ + "-" + std::to_string(host); }
  std::string hub() const { return "tacit" + tag_ + "-hub"; }
  std::string address(int host) const {
    return "10.77." + std::to_string(getpid() % 200 + 1) + "." + std::to_string(host);
  }

  /// Builds the network; returns an empty string, or why it cannot be built.
  std::string build() {
    const std::string ip = ip_binary();
    if (ip.empty()) return "no `ip` binary (iproute2)";
    if (geteuid() != 0) return "not root: cannot create network namespaces";
    if (sh(ip + " netns add " + hub()) != 0) return "`ip netns add` failed (no CAP_SYS_ADMIN?)";
    made_.push_back(hub());
    std::vector<std::string> steps = {ip + " -n " + hub() + " link set lo up",
                                      ip + " -n " + hub() + " link add br0 type bridge",
                                      ip + " -n " + hub() + " link set br0 up"};
    for (int h = 1; h <= hosts_; ++h) {
      const std::string n = ns(h), v = "v" + std::to_string(h);
      if (sh(ip + " netns add " + n) != 0) return "`ip netns add " + n + "` failed";
      made_.push_back(n);
      steps.push_back(ip + " -n " + n + " link set lo up");
      steps.push_back(ip + " -n " + n + " link add eth0 type veth peer name " + v + " netns " +
                      hub());
      steps.push_back(ip + " -n " + n + " addr add " + address(h) + "/24 dev eth0");
      steps.push_back(ip + " -n " + n + " link set eth0 multicast on up");
      steps.push_back(ip + " -n " + n + " route add 224.0.0.0/4 dev eth0");
      steps.push_back(ip + " -n " + hub() + " link set " + v + " master br0");
      steps.push_back(ip + " -n " + hub() + " link set " + v + " up");
    }
    for (const std::string& s : steps)
      if (sh(s) != 0) return "network set-up step failed: " + s;
    return {};
  }

  void teardown() {
    const std::string ip = ip_binary();
    for (const std::string& n : made_) sh(ip + " netns del " + n);
    made_.clear();
  }

 private:
  int hosts_;
  std::string tag_;
  std::vector<std::string> made_;
};

/// tacitd inside a namespace (`ip netns exec` execs it: same pid), stdout and stderr in `log`.
/// Killed on destruction.
class HostDaemon {
 public:
  HostDaemon(const std::string& ns, const std::string& config, const std::string& stats,
             const std::string& log)
      : process_({ip_binary(), "netns", "exec", ns, TACIT_TACITD, "--config", config,
                  "--stats-file", stats},
                 log_options(log)) {}
  void terminate() { process_.signal(SIGTERM); }
  std::optional<tacit::ExitStatus> wait(std::chrono::milliseconds timeout) {
    return process_.wait(timeout);
  }

 private:
  static tacit::ChildOptions log_options(const std::string& log) {
    tacit::ChildOptions o;
    o.stdout_to = tacit::ChildOptions::Output::file;
    o.stdout_path = log;
    o.stderr_to = tacit::ChildOptions::ErrorOutput::same_as_stdout;
    return o;
  }
  tacit::ChildProcess process_;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("daemons in separate network namespaces discover each other and agree over DDS") {
  constexpr int kHosts = 3;
  Network net(kHosts);
  const std::string why = net.build();
  if (!why.empty()) {
    WARN("SKIPPED: " << why);
    return;
  }
  char tmpl[] = "/tmp/tacit-netns-XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const fs::path dir = tmpl;
  const char* transports[kHosts] = {"cyclonedds", "fastdds", "cyclonedds"};
  std::vector<std::unique_ptr<HostDaemon>> daemons;
  for (int h = 1; h <= kHosts; ++h) {
    const fs::path cfg = dir / ("robot-" + std::to_string(h) + ".yaml");
    std::ofstream(cfg) << "team: 3\nrobot: " << h << "\nteam_size: " << kHosts
                       << "\ntransport: " << transports[h - 1]
                       << "\ndomain: 7\ninterface: " << net.address(h)
                       << "\nmode: tacit\nperception: static\ntick_rate: 20\n"
                       << "initial_pose: {x: " << -1.2 * h << ", y: " << 0.4 * h << "}\n";
    daemons.push_back(std::make_unique<HostDaemon>(
        net.ns(h), cfg.string(), (dir / ("stats-" + std::to_string(h) + ".json")).string(),
        (dir / ("robot-" + std::to_string(h) + ".log")).string()));
  }
  // 8 s of running together, counted from the slowest start: a Fast DDS daemon under TSan takes
  // seconds to come up, and a daemon that starts late hears only what is sent after it started.
  const auto start_deadline = std::chrono::steady_clock::now() + 30s;
  for (int h = 1; h <= kHosts; ++h) {
    const fs::path log = dir / ("robot-" + std::to_string(h) + ".log");
    while (slurp(log).find("started: team") == std::string::npos &&
           std::chrono::steady_clock::now() < start_deadline)
      std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(8s);
  for (auto& d : daemons) d->terminate();
  std::vector<nlohmann::json> stats;
  for (int h = 1; h <= kHosts; ++h) {
    INFO("robot " << h << " log:\n" << slurp(dir / ("robot-" + std::to_string(h) + ".log")));
    CHECK(daemons[h - 1]->wait(3000ms) == tacit::ExitStatus::exited(0));
    stats.push_back(nlohmann::json::parse(slurp(dir / ("stats-" + std::to_string(h) + ".json"))));
  }
  for (int h = 1; h <= kHosts; ++h) {
    INFO("stats of robot " << h << ": " << stats[h - 1].dump());
    std::vector<int> others;
    for (int o = 1; o <= kHosts; ++o)
      if (o != h) others.push_back(o);
    CHECK(stats[h - 1]["heard_from"].get<std::vector<int>>() == others);
    CHECK(stats[h - 1]["team_roles"].size() == kHosts);
    CHECK(stats[h - 1]["team_roles"] == stats[0]["team_roles"]);  // one agreed assignment
  }
  fs::remove_all(dir);
}
