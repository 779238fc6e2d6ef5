#include "daemon_stats.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <vector>

#include "tacit/daemon/memory_usage.hpp"

namespace tacit {

std::string status_line(const DaemonStatus& s) {
  std::string line =
      "role " + role_name(s.role) + ", budget left " + std::to_string(s.budget_remaining) +
      ", sent " + std::to_string(s.events_sent) + ", heard " + std::to_string(s.events_received) +
      ", peers " + std::to_string(s.matched_peers);
  if (s.game_controller != GameControllerLink::off)
    line += ", GameController " + std::string(to_string(s.game_controller));
  return line;
}

nlohmann::json stats_json(const DaemonConfig& config, const DaemonCore& core,
                          const ShapedLink& link, const RunCounters& run, double now,
                          const std::string& shaper_path, const GameControllerInput* gc) {
  const PacketPathCounters& c = core.counters();
  const AgentCounters& a = core.agent().counters();
  const TeamTableCounters& t = core.agent().table().counters();
  nlohmann::json j;
  j["team"] = config.team;
  j["robot"] = config.robot;
  j["transport"] = config.transport;
  j["domain"] = config.domain;
  j["mode"] = std::string(to_string(config.mode));
  j["match_time"] = now;
  j["role"] = role_name(core.role());
  j["ticks"] = core.ticks();
  j["packets_taken"] = c.packets_taken;
  j["packet_rejects"] = c.rejects;
  j["relay_rejects"] = c.relay_rejects;
  j["events_decoded"] = c.events_decoded;
  j["budget_heard"] = c.budget_heard;
  j["encode_errors"] = c.encode_errors;
  j["events_published"] = c.events_published;
  j["publish_refused"] = c.publish_refused;
  j["heard_from"] = std::vector<int>(c.heard_from.begin(), c.heard_from.end());
  j["agent"] = {{"events_received", a.events_received},
                {"events_applied", a.events_applied},
                {"events_stale", a.events_stale},
                {"events_invalid", a.events_invalid},
                {"sends_wanted", a.sends_wanted},
                {"sends_held_by_budget", a.sends_held_by_budget},
                {"sends_accepted", a.sends_accepted},
                {"sends_refused", a.sends_refused},
                {"urgent_repairs", a.urgent_repairs},
                {"urgent_relays", a.urgent_relays},
                {"coordination_errors", a.coordination_errors}};
  j["table"] = {{"direct_applied", t.direct_applied}, {"direct_stale", t.direct_stale},
                {"direct_same", t.direct_same},       {"relays_applied", t.relays_applied},
                {"relays_same", t.relays_same},       {"relays_stale", t.relays_stale},
                {"relays_invalid", t.relays_invalid}};
  nlohmann::json shaper;
  for (const auto& [name, value] : link.shaper_counters()) shaper[name] = value;
  j["shaper"] = shaper;
  nlohmann::json auth = nlohmann::json::object();
  for (const auto& [name, value] : link.auth_counters()) auth[name] = value;
  j["auth"] = auth;
  j["sender_restarts"] = c.sender_restarts;
  j["shaper_profile"] = shaper_path;
  j["budget_used"] = link.used();
  j["budget_remaining"] = link.remaining();
  j["reloads"] = run.reloads;
  j["reload_errors"] = run.reload_errors;
  j["watchdog_pings"] = run.watchdog_pings;
  j["late_ticks"] = run.late_ticks;
  const DaemonStatus status = core.status(now);
  std::map<std::string, std::uint64_t> rejects = status.rejects;
  if (gc != nullptr) {
    for (const auto& [cause, n] : gc->rejects()) rejects[cause] += n;
    const auto left = core.agent().budget().reported_remaining();
    j["game_controller"] = {{"status", std::string(to_string(gc->last_status()))},
                            {"accepted", gc->accepted()},
                            {"returns_sent", gc->returns_sent()},
                            {"losses", gc->losses()},
                            {"capped_polls", gc->capped_polls()},
                            {"budget_remaining", left ? *left : -1},
                            {"extension", core.agent().budget().extension()}};
  }
  j["rejects"] = rejects;
  j["sends_held_for_discovery"] = c.sends_held_for_discovery;
  j["sends_in_match"] = core.own_sends_in_match();
  j["silence_hellos"] = c.silence_hellos;
  j["unheard_hellos"] = c.unheard_hellos;
  nlohmann::json team = nlohmann::json::array();
  for (const auto& [robot, role] : status.team_roles)
    team.push_back({{"robot", robot}, {"role", role_name(role)}});
  j["team_roles"] = team;
  const MemoryUsage m = read_memory_usage();
  j["memory"] = {{"rss_kb", m.rss_kb},
                 {"peak_rss_kb", m.peak_rss_kb},
                 {"heap_in_use_bytes", m.heap_in_use_bytes},
                 {"heap_free_bytes", m.heap_free_bytes}};
  return j;
}

std::int64_t wall_seconds() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int read_sent_state(const std::string& path, double match_duration) {
  std::ifstream in(path);
  if (!in) return 0;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const std::int64_t age = wall_seconds() - j.at("wall_s").get<std::int64_t>();
    if (age < 0 || static_cast<double>(age) > match_duration + 60.0) return 0;
    return std::max(0, j.at("sent").get<int>());
  } catch (const std::exception& e) {
    spdlog::warn("state file {} unusable, counting from 0: {}", path, e.what());
    return 0;
  }
}

bool write_json_file(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << j.dump(2) << "\n";
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

}  // namespace tacit
