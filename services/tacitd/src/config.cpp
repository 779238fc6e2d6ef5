#include "tacit/daemon/config.hpp"
#include "tacit/transport/bounded_file.hpp"
#include "tacit/transport/team_key.hpp"

#include <arpa/inet.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "tacit/core/team_agent.hpp"
#include "tacit/netem/profile.hpp"
#include "tacit/services/agent_params_yaml.hpp"

namespace tacit {
namespace {

std::string format_error(const std::string& origin, int line, int column, const std::string& key,
                         const std::string& reason) {
  std::ostringstream s;
  s << origin << ":" << line << ":" << column << ": " << (key.empty() ? "<config>" : key) << ": "
    << reason;
  return s.str();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

/// Reads one YAML mapping with strict checks; every error carries the node's position.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& reason) const {
    const YAML::Mark m = node.Mark();
    const int line = m.is_null() ? 0 : m.line + 1;
    const int column = m.is_null() ? 0 : m.column + 1;
    throw ConfigError(origin_, line, column, key, reason);
  }

  void require_scalar(const YAML::Node& node, const std::string& key, const char* expected) const {
    if (!node.IsScalar()) fail(node, key, std::string("expected ") + expected);
  }

  long long integer(const YAML::Node& node, const std::string& key, long long lo,
                    long long hi) const {
    require_scalar(node, key, "an integer");
    long long v = 0;
    try {
      v = node.as<long long>();
    } catch (const YAML::Exception&) {
      fail(node, key, "expected an integer, got '" + node.Scalar() + "'");
    }
    if (v < lo || v > hi)
      fail(node, key,
           "value " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    return v;
  }

  std::uint64_t unsigned64(const YAML::Node& node, const std::string& key) const {
    require_scalar(node, key, "a non-negative integer");
    const std::string& s = node.Scalar();
    if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      fail(node, key, "expected a non-negative integer, got '" + s + "'");
    try {
      return node.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(node, key, "value '" + s + "' out of range [0, 18446744073709551615]");
    }
  }

  /// A finite number in [lo, hi] (lo_open: lo itself excluded).
  double number(const YAML::Node& node, const std::string& key, double lo, double hi,
                bool lo_open = false) const {
    require_scalar(node, key, "a number");
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, key, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(node, key, "expected a finite number, got '" + node.Scalar() + "'");
    if (v < lo || v > hi || (lo_open && v == lo)) {
      std::ostringstream r;
      r << "value " << v << " out of range " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
      fail(node, key, r.str());
    }
    return v;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    require_scalar(node, key, "a string");
    return node.Scalar();
  }

  std::string one_of(const YAML::Node& node, const std::string& key,
                     const std::vector<std::string>& known, const char* what) const {
    const std::string v = string(node, key);
    if (std::find(known.begin(), known.end(), v) == known.end())
      fail(node, key, "unknown " + std::string(what) + " '" + v + "' (known: " + join(known) + ")");
    return v;
  }

  /// Throws for any key of `map` not in `known` (the message lists the known keys).
  void only_keys(const YAML::Node& map, const std::string& prefix,
                 const std::vector<std::string>& known) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(kv.first, prefix, "keys must be strings");
      const std::string k = kv.first.Scalar();
      const std::string path = prefix.empty() ? k : prefix + "." + k;
      if (std::find(known.begin(), known.end(), k) == known.end())
        fail(kv.first, path, "unknown key (known: " + join(known) + ")");
      if (!seen.insert(k).second) fail(kv.first, path, "duplicate key");
    }
  }

  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

std::string resolve_relative(const std::string& origin, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute() || origin.find('/') == std::string::npos) return path;
  return (fs::path(origin).parent_path() / p).string();
}

const std::vector<std::string> kTopKeys = {"team",           "robot",          "team_size",
                                           "transport",      "domain",         "interface",
                                           "topic",          "shaper_profile", "mode",
                                           "roles",          "tick_rate",      "log_level",
                                           "match_duration", "team_budget",    "initial_pose",
                                           "seed",           "stats_file",     "perception",
                                           "state_file",     "team_key_file",  "game_controller",
                                           "spl_udp",        "agent_params"};

void check_ipv4(const Reader& r, const YAML::Node& n, const std::string& key,
                const std::string& text) {
  in_addr addr{};
  if (inet_pton(AF_INET, text.c_str(), &addr) != 1)
    r.fail(n, key, "'" + text + "' is not an IPv4 address (dotted quad)");
}

GameControllerConfig parse_game_controller(const Reader& r, const YAML::Node& n) {
  const std::string k = "game_controller";
  if (!n.IsMap()) r.fail(n, k, "expected a mapping (enabled, address, port, ...)");
  r.only_keys(n, k,
              {"enabled", "address", "port", "return_address", "return_port", "return_rate",
               "timeout", "max_packets_per_tick"});
  GameControllerConfig g;
  g.enabled = true;
  if (n["enabled"]) {
    const std::string v = r.one_of(n["enabled"], k + ".enabled", {"true", "false"}, "value");
    g.enabled = v == "true";
  }
  if (n["address"]) {
    g.address = r.string(n["address"], k + ".address");
    check_ipv4(r, n["address"], k + ".address", g.address);
  }
  if (n["port"]) g.port = static_cast<std::uint16_t>(r.integer(n["port"], k + ".port", 1, 65535));
  if (n["return_address"]) {
    g.return_address = r.string(n["return_address"], k + ".return_address");
    check_ipv4(r, n["return_address"], k + ".return_address", g.return_address);
  }
  if (n["return_port"])
    g.return_port =
        static_cast<std::uint16_t>(r.integer(n["return_port"], k + ".return_port", 1, 65535));
  if (n["return_rate"]) g.return_rate = r.number(n["return_rate"], k + ".return_rate", 0.5, 2.0);
  if (n["timeout"]) g.timeout = r.number(n["timeout"], k + ".timeout", 0.5, 60.0);
  if (n["max_packets_per_tick"])
    g.max_packets_per_tick = static_cast<int>(
        r.integer(n["max_packets_per_tick"], k + ".max_packets_per_tick", 1, 4096));
  return g;
}

SplUdpConfig parse_spl_udp(const Reader& r, const YAML::Node& n) {
  const std::string k = "spl_udp";
  if (!n.IsMap()) r.fail(n, k, "expected a mapping (broadcast_address, port)");
  r.only_keys(n, k, {"broadcast_address", "port", "local_transport"});
  SplUdpConfig s;
  if (n["broadcast_address"]) {
    s.broadcast_address = r.string(n["broadcast_address"], k + ".broadcast_address");
    check_ipv4(r, n["broadcast_address"], k + ".broadcast_address", s.broadcast_address);
  }
  if (n["port"]) s.port = static_cast<std::uint16_t>(r.integer(n["port"], k + ".port", 0, 65535));
  if (n["local_transport"])
    s.local_transport = r.one_of(n["local_transport"], k + ".local_transport",
                                 {"cyclonedds", "fastdds"}, "local transport");
  return s;
}

/// The attack context's field-role priority order: all six field roles once each.
std::vector<Role> parse_roles(const Reader& r, const YAML::Node& n) {
  std::vector<Role> roles;
  if (!n.IsSequence()) r.fail(n, "roles", "expected a list of the six field roles");
  std::vector<std::string> field_names;
  for (Role role : kAllRoles)
    if (role != Role::goalie) field_names.emplace_back(to_string(role));
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string key = "roles[" + std::to_string(i) + "]";
    const std::string name = r.one_of(n[i], key, field_names, "field role");
    const Role role = *role_from_string(name);
    if (std::find(roles.begin(), roles.end(), role) != roles.end())
      r.fail(n[i], key, "role '" + name + "' listed twice");
    roles.push_back(role);
  }
  if (roles.size() != kRoleCount - 1)
    r.fail(n, "roles",
           "expected all six field roles in priority order (" + join(field_names) + "), got " +
               std::to_string(roles.size()));
  return roles;
}

}  // namespace

ConfigError::ConfigError(std::string origin, int line, int column, std::string key,
                         std::string reason)
    : std::runtime_error(format_error(origin, line, column, key, reason)),
      origin_(std::move(origin)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

const std::vector<std::string>& known_log_levels() {
  static const std::vector<std::string> levels = {"trace", "debug",    "info", "warn",
                                                  "error", "critical", "off"};
  return levels;
}

std::vector<std::string> daemon_transport_backends() {
  std::vector<std::string> out;
  for (const auto& b : known_transport_backends())
    if (b != "inproc") out.push_back(b);
  return out;
}

std::uint64_t DaemonConfig::effective_seed() const {
  return seed ? *seed : 1000ULL * team + static_cast<std::uint64_t>(robot);
}

DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& origin) {
  const Reader r(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) {
    if (root.IsNull()) throw ConfigError(origin, 0, 0, "", "empty config (expected a mapping)");
    r.fail(root, "", "expected a mapping of keys at the top level");
  }
  r.only_keys(root, "", kTopKeys);
  for (const char* required : {"team", "robot", "transport"})
    if (!root[required]) throw ConfigError(origin, 0, 0, required, "required key is missing");

  DaemonConfig c;
  c.origin = origin;
  c.team = static_cast<std::uint16_t>(r.integer(root["team"], "team", 0, 255));
  if (root["team_size"])
    c.team_size = static_cast<int>(r.integer(root["team_size"], "team_size", 1, 20));
  c.robot = static_cast<int>(r.integer(root["robot"], "robot", 1, 20));
  if (c.robot > c.team_size)
    r.fail(root["robot"], "robot",
           "robot " + std::to_string(c.robot) + " is outside the team 1.." +
               std::to_string(c.team_size) + " (team_size)");
  c.transport = r.one_of(root["transport"], "transport", daemon_transport_backends(), "transport");
  if (root["domain"])
    c.domain = static_cast<std::uint32_t>(r.integer(root["domain"], "domain", 0, 232));
  if (root["interface"]) {
    c.interface_address = r.string(root["interface"], "interface");
    in_addr addr{};
    if (inet_pton(AF_INET, c.interface_address.c_str(), &addr) != 1)
      r.fail(root["interface"], "interface",
             "'" + c.interface_address + "' is not an IPv4 address (e.g. 127.0.0.1)");
  }
  if (root["topic"]) {
    c.topic = r.string(root["topic"], "topic");
    const bool ok = !c.topic.empty() && c.topic.size() <= 64 &&
                    std::all_of(c.topic.begin(), c.topic.end(), [](char ch) {
                      return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                             (ch >= '0' && ch <= '9') || ch == '_';
                    });
    if (!ok) r.fail(root["topic"], "topic", "expected 1..64 characters of [A-Za-z0-9_]");
  }
  if (root["shaper_profile"]) {
    const YAML::Node n = root["shaper_profile"];
    const std::string given = r.string(n, "shaper_profile");
    if (given.empty()) r.fail(n, "shaper_profile", "empty path (omit the key for the defaults)");
    c.shaper_profile_path = resolve_relative(origin, given);
    try {
      c.shaper_profile =
          std::make_shared<const ShaperProfile>(load_shaper_profile(c.shaper_profile_path));
    } catch (const ShaperProfileError& e) {
      r.fail(n, "shaper_profile", std::string("unusable profile: ") + e.what());
    }
  }
  if (root["mode"]) {
    std::vector<std::string> names;
    for (CoordinationMode m : all_coordination_modes()) names.emplace_back(to_string(m));
    c.mode = *mode_from_string(r.one_of(root["mode"], "mode", names, "mode"));
  }
  if (root["agent_params"]) {
    const YAML::Node n = root["agent_params"];
    const std::string given = r.string(n, "agent_params");
    if (given.empty()) r.fail(n, "agent_params", "empty path (omit the key for the defaults)");
    c.agent_params_path = resolve_relative(origin, given);
    try {
      c.agent_params =
          std::make_shared<const AgentParams>(load_agent_params_file(c.agent_params_path));
    } catch (const AgentParamsError& e) {
      r.fail(n, "agent_params", std::string("unusable agent params: ") + e.what());
    }
  }
  if (root["roles"]) c.roles = parse_roles(r, root["roles"]);
  if (root["tick_rate"]) c.tick_rate = r.number(root["tick_rate"], "tick_rate", 0.0, 1000.0, true);
  if (root["log_level"])
    c.log_level = r.one_of(root["log_level"], "log_level", known_log_levels(), "log level");
  if (root["match_duration"])
    c.match_duration = r.number(root["match_duration"], "match_duration", 0.0, 1e6, true);
  if (root["team_budget"])
    c.team_budget = static_cast<int>(r.integer(root["team_budget"], "team_budget", 1, 1000000));
  if (root["initial_pose"]) {
    const YAML::Node n = root["initial_pose"];
    if (!n.IsMap()) r.fail(n, "initial_pose", "expected a mapping with x, y, heading");
    r.only_keys(n, "initial_pose", {"x", "y", "heading"});
    if (n["x"]) c.initial_pose.position.x = r.number(n["x"], "initial_pose.x", -20.0, 20.0);
    if (n["y"]) c.initial_pose.position.y = r.number(n["y"], "initial_pose.y", -20.0, 20.0);
    if (n["heading"])
      c.initial_pose.heading = r.number(n["heading"], "initial_pose.heading", -7.0, 7.0);
  }
  if (root["perception"])
    c.perception =
        r.one_of(root["perception"], "perception", {"dds", "static"}, "perception source");
  if (root["seed"]) c.seed = r.unsigned64(root["seed"], "seed");
  if (root["stats_file"]) c.stats_file = r.string(root["stats_file"], "stats_file");
  if (root["team_key_file"]) {
    const YAML::Node n = root["team_key_file"];
    const std::string given = r.string(n, "team_key_file");
    if (given.empty()) r.fail(n, "team_key_file", "empty path (omit the key for none)");
    c.team_key_file = resolve_relative(origin, given);
    try {
      c.team_key = std::make_shared<const TeamKey>(load_team_key(c.team_key_file));
    } catch (const TeamKeyError& e) {
      r.fail(n, "team_key_file", std::string("unusable key file: ") + e.what());
    }
  }
  if (root["state_file"]) {
    const std::string given = r.string(root["state_file"], "state_file");
    if (given.empty())
      r.fail(root["state_file"], "state_file", "empty path (omit the key for none)");
    c.state_file = resolve_relative(origin, given);
  }

  if (root["game_controller"])
    c.game_controller = parse_game_controller(r, root["game_controller"]);
  if (root["spl_udp"]) {
    if (c.transport != "spl-udp")
      r.fail(root["spl_udp"], "spl_udp", "only meaningful with transport: spl-udp");
    c.spl_udp = parse_spl_udp(r, root["spl_udp"]);
  }

  if (!c.shaper_profile) c.shaper_profile = std::make_shared<const ShaperProfile>();
  try {
    check_agent_config(c);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin, 0, 0, "", std::string("agent rejects the config: ") + e.what());
  }
  return c;
}

DaemonConfig load_daemon_config(const std::string& path) {
  try {
    return parse_daemon_config(read_bounded_file(path, kMaxDaemonConfigBytes), path);
  } catch (const BoundedFileError& e) {
    throw ConfigError(path, 0, 0, "", e.what());
  }
}

TransportConfig to_transport_config(const DaemonConfig& config) {
  TransportConfig t;
  t.backend = config.transport;
  t.domain_id = config.domain;
  t.interface_address = config.interface_address;
  t.broadcast_address = config.spl_udp.broadcast_address;
  t.team_port = config.spl_udp.port;
  t.local_backend = config.spl_udp.local_transport;
  return t;
}

}  // namespace tacit
