// tacit-exchange: two processes exchange team events over real DDS through the netem shaper and
// report what was sent, refused, lost and delivered. The first "main job" of tacit (issue 2);
// `tacit team-up` (issue 5) runs a whole team of daemons.
//
//   tacit-exchange [--transport cyclonedds|fastdds|inproc] [--peer-transport X]
//                  [--shaper PROFILE.yaml] [--packets N] [--rate HZ] [--domain D] [--json]
//
// The process spawns its peer (this same binary with --peer) and both publish N encoded
// TeamEvents at RATE Hz on one team topic, through a shaper each. With the SPL profile the
// team budget (1200) is smaller than what the two try to send, so refusals show.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tacit/core/codec.hpp"
#include "tacit/netem/shaper.hpp"
#include "tacit/process/child_process.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit {
namespace {

struct Options {
  std::string transport = "cyclonedds";
  std::string peer_transport;  // empty: same as transport
  std::string shaper;          // empty: built-in SPL defaults
  int packets = 700;
  double rate = 200.0;
  std::uint32_t domain = 17;
  bool json = false;
  int peer = 0;  // hidden: run as robot `peer` and print a JSON report
  std::uint64_t seed = 1;
  double match_timeout = 15.0;
};

nlohmann::json run_robot(const Options& o, std::uint16_t robot, const std::string& backend) {
  SteadyClock clock;
  TransportConfig tc;
  tc.backend = backend;
  tc.domain_id = o.domain;
  InprocBus bus;  // only used by the inproc backend (which then has no peer process)
  auto transport = make_transport(tc, {&clock, &bus});
  ChannelConfig cc;
  cc.team = 1;
  cc.sender = robot;
  const ShaperProfile profile =
      o.shaper.empty() ? ShaperProfile{} : load_shaper_profile(o.shaper);
  auto channel = open_shaped_channel(*transport, cc, profile, clock, o.seed * 100 + robot);

  const auto start = std::chrono::steady_clock::now();
  while (channel->matched_peers() < 1 &&
         std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o.match_timeout))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const bool matched = channel->matched_peers() >= 1;
  // Matching is not symmetric in time: our reader may match the peer's writer before the peer's
  // reader matches ours (cross-vendor up to ~1 s, docs/dds-interop.md). Settle before sending.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));

  std::uint64_t attempted = 0, ok = 0, decoded = 0, decode_rejects = 0;
  std::map<std::string, std::uint64_t> status_counts;
  std::vector<ReceivedPacket> inbox;
  auto drain = [&] {
    inbox.clear();
    channel->take(inbox);
    for (const ReceivedPacket& p : inbox) {
      const DecodeResult r = decode_event(p.packet.payload);
      if (r) ++decoded;
      else ++decode_rejects;
    }
  };
  const auto period = std::chrono::duration<double>(1.0 / o.rate);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < o.packets; ++i) {
    TeamEvent e;
    e.sender = robot;
    e.stamp = i / o.rate;
    e.reasons = kReasonPeriodic;
    e.pose = {{-1.0 * robot, 0.5 * i / o.packets}, 0.1};
    e.pose_confidence = 0.9;
    e.ball_valid = true;
    e.ball_position = {0.3, -0.2};
    e.ball_confidence = 0.8;
    const std::vector<std::uint8_t> payload = encode_event(e);
    ++attempted;
    const TransportStatus s = channel->publish(payload);
    ++status_counts[to_string(s)];
    if (s == TransportStatus::ok) ++ok;
    drain();
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  // Linger for stragglers (delay line, the peer's last sends).
  const auto linger_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(1000);
  while (std::chrono::steady_clock::now() < linger_end) {
    channel->wait(std::chrono::milliseconds(50));
    drain();
  }
  nlohmann::json report;
  report["robot"] = robot;
  report["backend"] = channel->backend_name();
  report["matched"] = matched;
  report["attempted"] = attempted;
  report["publish_status"] = status_counts;
  report["decoded"] = decoded;
  report["decode_rejects"] = decode_rejects;
  report["budget_used"] = channel->budget_used();
  report["budget_remaining"] = channel->budget_remaining();
  nlohmann::json counters;
  for (const auto& [name, value] : counters_as_list(channel->shaper_counters()))
    counters[name] = value;
  report["shaper"] = counters;
  channel->close();
  return report;
}

/// This same binary with --peer: robot 2, its JSON report on the pipe of its stdout.
std::unique_ptr<ChildProcess> spawn_peer(const Options& o, const std::string& backend) {
  std::vector<std::string> args = {std::filesystem::read_symlink("/proc/self/exe").string(),
                                   "--peer", "2",
                                   "--transport", backend,
                                   "--packets", std::to_string(o.packets),
                                   "--rate", std::to_string(o.rate),
                                   "--domain", std::to_string(o.domain),
                                   "--seed", std::to_string(o.seed)};
  if (!o.shaper.empty()) {
    args.push_back("--shaper");
    args.push_back(o.shaper);
  }
  ChildOptions options;
  options.stdout_to = ChildOptions::Output::pipe;
  return std::make_unique<ChildProcess>(args, options);
}

/// An upper bound of the peer's run: match timeout, settling, sending, linger, and slack.
std::chrono::milliseconds peer_time_limit(const Options& o) {
  const double seconds = o.match_timeout + 1.5 + o.packets / o.rate + 1.0 + 30.0;
  return std::chrono::milliseconds(static_cast<long>(seconds * 1000.0));
}

void print_table(const std::vector<nlohmann::json>& reports) {
  std::printf("%-6s %-22s %9s %7s %12s %10s %9s %9s %10s %8s\n", "robot", "transport",
              "attempted", "sent", "over-budget", "too-large", "lost-tx", "lost-rx",
              "delivered", "decoded");
  for (const auto& r : reports) {
    const auto& s = r["shaper"];
    std::printf("%-6d %-22s %9llu %7llu %12llu %10llu %9llu %9llu %10llu %8llu\n",
                r["robot"].get<int>(), r["backend"].get<std::string>().c_str(),
                r["attempted"].get<unsigned long long>(), s["sent"].get<unsigned long long>(),
                s["refused_over_budget"].get<unsigned long long>(),
                s["refused_too_large"].get<unsigned long long>(),
                s["lost_on_send"].get<unsigned long long>(),
                (s["lost_on_receive"].get<unsigned long long>() +
                 s["partitioned"].get<unsigned long long>()),
                s["delivered"].get<unsigned long long>(), r["decoded"].get<unsigned long long>());
  }
}

}  // namespace
}  // namespace tacit

int main(int argc, char** argv) {
  using namespace tacit;
  Options o;
  CLI::App app{"Two processes exchange team events over DDS through the netem shaper."};
  app.add_option("--transport", o.transport, "backend of this process")
      ->check(CLI::IsMember(known_transport_backends()));
  app.add_option("--peer-transport", o.peer_transport, "backend of the peer (default: same)")
      ->check(CLI::IsMember(known_transport_backends()));
  app.add_option("--shaper", o.shaper, "shaper profile YAML (default: built-in SPL limits)");
  app.add_option("--packets", o.packets, "events each process tries to send")
      ->check(CLI::Range(1, 100000));
  app.add_option("--rate", o.rate, "sends per second per process")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--seed", o.seed, "shaper seed");
  app.add_flag("--json", o.json, "print the reports as JSON");
  app.add_option("--peer", o.peer, "internal: run as the peer robot")->group("");
  CLI11_PARSE(app, argc, argv);

  try {
    if (o.peer != 0) {
      std::cout << run_robot(o, static_cast<std::uint16_t>(o.peer), o.transport).dump()
                << std::endl;
      return 0;
    }
    const std::string peer_backend = o.peer_transport.empty() ? o.transport : o.peer_transport;
    if (o.transport == "inproc" || peer_backend == "inproc") {
      std::cerr << "tacit-exchange: inproc cannot cross processes; use cyclonedds or fastdds\n";
      return 2;
    }
    // Killed and reaped by its destructor when this process throws.
    const std::unique_ptr<ChildProcess> peer = spawn_peer(o, peer_backend);
    std::fprintf(stderr,
                 "tacit-exchange: robot 1 (%s) and robot 2 (%s, pid %d), %d events each "
                 "at %.0f Hz, domain %u\n",
                 o.transport.c_str(), peer_backend.c_str(), peer->pid(), o.packets, o.rate,
                 o.domain);
    const nlohmann::json mine = run_robot(o, 1, o.transport);
    const std::optional<std::string> text = peer->read_to_eof(peer_time_limit(o));
    if (!text) throw std::runtime_error("the peer process did not finish in time");
    std::optional<ExitStatus> status = peer->wait(std::chrono::milliseconds(5000));
    if (!status) status = peer->kill();
    if (!status->success() || text->empty())
      throw std::runtime_error("the peer process failed (" + status->describe() + ")");
    const nlohmann::json theirs = nlohmann::json::parse(*text);
    const std::vector<nlohmann::json> reports = {mine, theirs};
    if (o.json) {
      std::cout << nlohmann::json(reports).dump(2) << std::endl;
    } else {
      print_table(reports);
      const auto team_sent = mine["shaper"]["sent"].get<std::uint64_t>() +
                             theirs["shaper"]["sent"].get<std::uint64_t>();
      const auto limit = mine["budget_used"].get<std::uint64_t>() +
                         mine["budget_remaining"].get<std::uint64_t>();
      std::printf("team: %llu packets sent against a budget of %llu. Each shaper counts its own "
                  "sends plus what it hears,\nas the GameController's count is seen from a "
                  "robot; packets lost on the way are not heard, so the team can overshoot.\n"
                  "tacit's agent (core BudgetManager, per-robot shares) rules that out.\n",
                  static_cast<unsigned long long>(team_sent),
                  static_cast<unsigned long long>(limit));
    }
    return (mine["matched"].get<bool>() && theirs["matched"].get<bool>()) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "tacit-exchange: " << e.what() << "\n";
    return 2;
  }
}
