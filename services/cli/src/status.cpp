// `tacit status`: the team from the daemons' status records (tacit_local_status).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <thread>

#include "tacit/cli/team_tools.hpp"
#include "tacit/core/roles.hpp"
#include "tacit/transport/local_channel.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit::cli {
namespace {

std::atomic<bool> g_status_interrupted{false};
extern "C" void on_status_interrupt(int) {
  g_status_interrupted = true;
}

std::string role_name(int id) {
  const auto r = role_from_id(static_cast<RoleId>(id));
  return r ? std::string(to_string(*r)) : std::string("none");
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

nlohmann::ordered_json status_json(const std::map<int, local::RobotStatus>& latest,
                                   std::int64_t now_wall_ns) {
  std::map<std::uint32_t, int> votes;
  for (const auto& [robot, s] : latest) ++votes[s.assignment_digest];
  std::uint32_t majority = 0;
  int best = -1;
  for (const auto& [digest, n] : votes)
    if (n > best) best = n, majority = digest;
  nlohmann::ordered_json robots = nlohmann::ordered_json::array();
  for (const auto& [robot, s] : latest) {
    double max_age = -1.0;
    int never = 0;
    for (const local::TeammateHeard& t : s.teammates) {
      if (t.age_s < 0)
        ++never;
      else
        max_age = std::max(max_age, static_cast<double>(t.age_s));
    }
    nlohmann::ordered_json rejects = nlohmann::ordered_json::object();
    for (const local::CauseCount& c : s.rejects) rejects[c.cause] = c.count;
    robots.push_back(
        {{"team", s.team},
         {"robot", s.robot},
         {"role", role_name(s.role)},
         {"body", std::string(local::body_name(s.body))},
         {"target", {s.target_x, s.target_y}},
         {"match_time", s.match_time},
         {"packets_sent", s.packets_sent},
         {"team_packets_used", s.team_packets_used},
         {"budget_remaining", s.budget_remaining},
         {"oldest_teammate_event_age_s", max_age},
         {"teammates_never_heard", never},
         {"agrees", s.assignment_digest == majority},
         {"assignment_digest", s.assignment_digest},
         {"status_age_s", (now_wall_ns - s.stamp_ns) / 1e9},
         {"backend", s.backend},
         {"game_controller", std::string(local::game_controller_name(s.game_controller))},
         {"gc_message_budget", s.gc_message_budget},
         {"packets_rejected", s.packets_rejected},
         {"perception_rejected", s.perception_rejected},
         {"rejects", rejects}});
  }
  const bool all_agree = votes.size() == 1 && !latest.empty();
  return {{"robots", robots}, {"robots_heard", latest.size()}, {"all_agree", all_agree}};
}

std::string status_table(const nlohmann::ordered_json& status) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-4s %-5s %-16s %-14s %5s %9s %6s %9s %-6s %-10s %-7s\n",
                "team", "robot", "role", "target", "sent", "team used", "left", "heard age",
                "agrees", "backend", "gc");
  o << line;
  for (const auto& r : status["robots"]) {
    const double age = r["oldest_teammate_event_age_s"].get<double>();
    const int never = r["teammates_never_heard"].get<int>();
    std::string heard = never > 0 ? std::to_string(never) + " never"
                        : age < 0 ? "-"
                                  : (std::to_string(static_cast<int>(age * 10) / 10) + "." +
                                     std::to_string(static_cast<int>(age * 10) % 10) + " s");
    char target[32];
    std::snprintf(target, sizeof target, "(%.2f, %.2f)", r["target"][0].get<double>(),
                  r["target"][1].get<double>());
    // A robot without a role says why when its body is the reason: "none/fallen".
    std::string role = r["role"].get<std::string>();
    if (r["body"] != "active") role += "/" + r["body"].get<std::string>();
    std::snprintf(line, sizeof line, "%-4d %-5d %-16s %-14s %5u %9u %6u %9s %-6s %-10s %-7s\n",
                  r["team"].get<int>(), r["robot"].get<int>(), role.c_str(), target,
                  r["packets_sent"].get<unsigned>(), r["team_packets_used"].get<unsigned>(),
                  r["budget_remaining"].get<unsigned>(), heard.c_str(),
                  r["agrees"].get<bool>() ? "yes" : "NO", r["backend"].get<std::string>().c_str(),
                  r["game_controller"].get<std::string>().c_str());
    o << line;
  }
  o << status["robots_heard"].get<std::size_t>() << " robots heard; "
    << (status["all_agree"].get<bool>() ? "all agree on one assignment"
                                        : "assignments differ (or nobody heard)")
    << "\n";
  return o.str();
}

int run_status(const StatusOptions& options) {
  SteadyClock clock;
  std::unique_ptr<Transport> transport;
  std::unique_ptr<LocalChannel> channel;
  try {
    TransportConfig tc;
    tc.backend = options.transport;
    tc.domain_id = options.domain;
    tc.interface_address = options.interface_address;
    transport = make_transport(tc, TransportContext{&clock, nullptr});
    LocalChannelConfig lc;
    lc.subscribe = kLocalStatus;
    lc.inbox_capacity = 4096;
    channel = transport->open_local(lc);
  } catch (const std::exception& e) {
    std::cerr << "tacit status: " << e.what() << "\n";
    return 1;
  }
  std::signal(SIGINT, on_status_interrupt);
  std::signal(SIGTERM, on_status_interrupt);
  std::map<int, local::RobotStatus> latest;
  std::vector<local::RobotStatus> inbox;
  auto collect = [&](double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!g_status_interrupted && std::chrono::steady_clock::now() < until) {
      channel->wait(std::chrono::milliseconds(100));
      inbox.clear();
      channel->take(inbox);
      for (local::RobotStatus& s : inbox) {
        if (options.team != 0 && s.team != options.team) continue;
        latest[s.team * 100 + s.robot] = std::move(s);
      }
    }
  };
  collect(options.listen_s);
  int shown = 0;
  while (true) {
    const nlohmann::ordered_json j = status_json(latest, wall_ns());
    if (options.json) {
      std::cout << j.dump() << std::endl;
    } else {
      if (!options.once) std::cout << "\x1b[H\x1b[2J";  // redraw in place
      std::cout << status_table(j) << std::flush;
    }
    ++shown;
    if (options.once || g_status_interrupted || (options.count > 0 && shown >= options.count))
      break;
    collect(1.0);
  }
  channel->close();
  channel.reset();
  transport.reset();
  return 0;
}

}  // namespace tacit::cli
