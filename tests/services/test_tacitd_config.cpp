// tacitd's config loader: a pure function from YAML text to a validated DaemonConfig, or a
// ConfigError naming origin, line, key and reason.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "tacit/daemon/agent_config.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/daemon/domain_ports.hpp"

#include "../support/temp_dir.hpp"

using tacit::ConfigError;
using tacit::DaemonConfig;
using tacit::parse_daemon_config;
using tacit::test::TempDir;

namespace {

const std::string kMinimal = "team: 3\nrobot: 2\ntransport: cyclonedds\n";

/// Parses `text` and requires a ConfigError; returns it.
ConfigError error_of(const std::string& text, const std::string& origin = "robot.yaml") {
  try {
    parse_daemon_config(text, origin);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError for:\n" << text);
  throw std::logic_error("unreachable");
}

bool contains(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

}  // namespace

TEST_CASE("minimal config takes the documented defaults") {
  const DaemonConfig c = parse_daemon_config(kMinimal, "robot.yaml");
  CHECK(c.origin == "robot.yaml");
  CHECK(c.team == 3);
  CHECK(c.robot == 2);
  CHECK(c.team_size == 7);
  CHECK(c.transport == "cyclonedds");
  CHECK(c.domain == 0);
  CHECK(c.interface_address == "127.0.0.1");
  CHECK(c.topic == "tacit_team");
  CHECK(c.shaper_profile_path.empty());
  REQUIRE(c.shaper_profile != nullptr);
  CHECK(c.mode == tacit::CoordinationMode::event_elvd);
  CHECK(c.roles.empty());
  CHECK(c.tick_rate == 30.0);
  CHECK(c.log_level == "info");
  CHECK(c.match_duration == 1200.0);
  CHECK(c.team_budget == 1200);
  CHECK(c.initial_pose == tacit::Pose2{});
  CHECK_FALSE(c.seed.has_value());
  CHECK(c.effective_seed() == 3002);
  CHECK(c.stats_file.empty());
}

TEST_CASE("every key is read") {
  const DaemonConfig c = parse_daemon_config(R"(
team: 12
robot: 4
team_size: 5
transport: fastdds
domain: 42
interface: 10.0.0.7
topic: team_12
mode: tacit
roles: [defender1, striker, jolly, defender2, libero, supporter]
tick_rate: 15.5
log_level: debug
match_duration: 600
team_budget: 900
initial_pose: {x: -1.5, y: 2.25, heading: 0.5}
seed: 18446744073709551615
stats_file: /tmp/x.json
)",
                                             "all.yaml");
  CHECK(c.team == 12);
  CHECK(c.robot == 4);
  CHECK(c.team_size == 5);
  CHECK(c.transport == "fastdds");
  CHECK(c.domain == 42);
  CHECK(c.interface_address == "10.0.0.7");
  CHECK(c.topic == "team_12");
  CHECK(c.mode == tacit::CoordinationMode::tacit);
  REQUIRE(c.roles.size() == 6);
  CHECK(c.roles[0] == tacit::Role::defender1);
  CHECK(c.roles[5] == tacit::Role::supporter);
  CHECK(c.tick_rate == 15.5);
  CHECK(c.log_level == "debug");
  CHECK(c.match_duration == 600.0);
  CHECK(c.team_budget == 900);
  CHECK(c.initial_pose.position.x == -1.5);
  CHECK(c.initial_pose.position.y == 2.25);
  CHECK(c.initial_pose.heading == 0.5);
  CHECK(c.effective_seed() == 18446744073709551615ULL);
  CHECK(c.stats_file == "/tmp/x.json");

  const tacit::AgentConfig a = tacit::to_agent_config(c);
  CHECK(a.robot == 4);
  CHECK(a.team == 12);
  CHECK(a.team_size == 5);
  CHECK(a.team_budget == 900);
  CHECK(a.match_duration == 600.0);
  CHECK(a.params.coordination.profiles.attack.field_priority[0] == tacit::Role::defender1);
  CHECK(a.params.coordination.profiles.attack.field_priority[1] == tacit::Role::striker);
  CHECK_NOTHROW(a.validate());

  const tacit::TransportConfig t = tacit::to_transport_config(c);
  CHECK(t.backend == "fastdds");
  CHECK(t.domain_id == 42);
  CHECK(t.interface_address == "10.0.0.7");
}

TEST_CASE("unknown key is named with its line and column and the known keys") {
  const ConfigError e = error_of(kMinimal + "colour: red\n");
  CHECK(e.origin() == "robot.yaml");
  CHECK(e.line() == 4);
  CHECK(e.column() == 1);
  CHECK(e.key() == "colour");
  CHECK(contains(e.reason(), "unknown key"));
  CHECK(contains(e.reason(), "tick_rate"));
  CHECK(std::string(e.what()) == "robot.yaml:4:1: colour: " + e.reason());

  const ConfigError nested = error_of(kMinimal + "initial_pose:\n  x: 1\n  z: 2\n");
  CHECK(nested.key() == "initial_pose.z");
  CHECK(nested.line() == 6);
  CHECK(nested.column() == 3);

  const ConfigError dup = error_of(kMinimal + "domain: 1\ndomain: 2\n");
  CHECK(dup.key() == "domain");
  CHECK(contains(dup.reason(), "duplicate"));
}

TEST_CASE("wrong types are refused with the key and what was expected") {
  ConfigError e = error_of(kMinimal + "domain: seven\n");
  CHECK(e.key() == "domain");
  CHECK(e.line() == 4);
  CHECK(contains(e.reason(), "expected an integer"));
  CHECK(contains(e.reason(), "seven"));

  e = error_of(kMinimal + "tick_rate: [30]\n");
  CHECK(e.key() == "tick_rate");
  CHECK(contains(e.reason(), "expected a number"));

  e = error_of(kMinimal + "team_size: 2.5\n");
  CHECK(e.key() == "team_size");

  e = error_of(kMinimal + "initial_pose: 3\n");
  CHECK(e.key() == "initial_pose");
  CHECK(contains(e.reason(), "mapping"));

  e = error_of(kMinimal + "roles: striker\n");
  CHECK(e.key() == "roles");

  e = error_of(kMinimal + "seed: -1\n");
  CHECK(e.key() == "seed");

  e = error_of(kMinimal + "match_duration: .nan\n");
  CHECK(e.key() == "match_duration");
  CHECK(contains(e.reason(), "finite"));
}

TEST_CASE("unknown transport: the message lists the known ones") {
  const ConfigError e = error_of("team: 1\nrobot: 1\ntransport: zenoh\n");
  CHECK(e.key() == "transport");
  CHECK(e.line() == 3);
  CHECK(contains(e.reason(), "'zenoh'"));
  CHECK(contains(e.reason(), "cyclonedds"));
  CHECK(contains(e.reason(), "fastdds"));
  // inproc cannot cross processes: not a daemon transport.
  CHECK(error_of("team: 1\nrobot: 1\ntransport: inproc\n").key() == "transport");
}

TEST_CASE("out-of-range values name the range") {
  ConfigError e = error_of(kMinimal + "domain: 233\n");
  CHECK(e.key() == "domain");
  CHECK(contains(e.reason(), "out of range [0, 232]"));

  e = error_of(kMinimal + "tick_rate: 0\n");
  CHECK(e.key() == "tick_rate");
  CHECK(contains(e.reason(), "out of range (0, 1000]"));

  e = error_of("team: 1\nrobot: 8\ntransport: fastdds\n");
  CHECK(e.key() == "robot");
  CHECK(contains(e.reason(), "team_size"));

  e = error_of("team: 256\nrobot: 1\ntransport: fastdds\n");
  CHECK(e.key() == "team");

  e = error_of(kMinimal + "team_budget: 0\n");
  CHECK(e.key() == "team_budget");

  e = error_of(kMinimal + "interface: 300.1.1.1\n");
  CHECK(e.key() == "interface");
  CHECK(contains(e.reason(), "IPv4"));

  e = error_of(kMinimal + "log_level: loud\n");
  CHECK(e.key() == "log_level");
  CHECK(contains(e.reason(), "warn"));

  e = error_of(kMinimal + "mode: chaotic\n");
  CHECK(e.key() == "mode");
  CHECK(contains(e.reason(), "event-elvd"));

  e = error_of(kMinimal + "roles: [striker, striker, jolly, defender2, libero, supporter]\n");
  CHECK(e.key() == "roles[1]");
  CHECK(contains(e.reason(), "twice"));

  e = error_of(kMinimal + "roles: [striker, goalie]\n");
  CHECK(e.key() == "roles[1]");

  e = error_of(kMinimal + "roles: [striker, jolly]\n");
  CHECK(e.key() == "roles");
  CHECK(contains(e.reason(), "six"));

  e = error_of(kMinimal + "topic: 'a b'\n");
  CHECK(e.key() == "topic");
}

TEST_CASE("missing required keys and empty text and YAML syntax errors") {
  CHECK(error_of("team: 1\ntransport: fastdds\n").key() == "robot");
  CHECK(error_of("robot: 1\ntransport: fastdds\n").key() == "team");
  CHECK(error_of("team: 1\nrobot: 1\n").key() == "transport");
  CHECK(contains(error_of("").reason(), "empty"));
  CHECK(contains(error_of("- 1\n- 2\n").reason(), "mapping"));
  const ConfigError syntax = error_of("team: [1\nrobot: 2\n");
  CHECK(contains(syntax.reason(), "YAML syntax"));
  CHECK(syntax.line() >= 1);
}

TEST_CASE("missing file gives a ConfigError naming the file at line 0") {
  const std::string path = "/nonexistent/tacitd/robot-9.yaml";
  try {
    tacit::load_daemon_config(path);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.origin() == path);
    CHECK(e.line() == 0);
    CHECK(contains(e.what(), path));
    CHECK(contains(e.reason(), "cannot open"));
  }
}

TEST_CASE("a device a directory or an oversized file is refused without reading it all") {
  const auto reason_of = [](const std::string& path) {
    try {
      tacit::load_daemon_config(path);
    } catch (const ConfigError& e) {
      CHECK(e.origin() == path);
      CHECK(e.line() == 0);
      return e.reason();
    }
    FAIL("no error for " << path);
    return std::string();
  };
  CHECK(contains(reason_of("/dev/zero"), "not a regular file"));  // would never end
  const TempDir dir("tacitd-config");
  CHECK(contains(reason_of(dir.path.string()), "not a regular file"));
  const std::string big =
      dir.write("big.yaml", kMinimal + "# " + std::string(tacit::kMaxDaemonConfigBytes, 'x'));
  CHECK(contains(reason_of(big), "larger than " + std::to_string(tacit::kMaxDaemonConfigBytes)));
  // Just under the limit still loads (the chunked read keeps every byte).
  const std::string fits = dir.write(
      "fits.yaml", kMinimal + "# " +
                       std::string(tacit::kMaxDaemonConfigBytes - kMinimal.size() - 3, 'x') + "\n");
  CHECK(tacit::load_daemon_config(fits).robot == tacit::parse_daemon_config(kMinimal, "m").robot);
}

TEST_CASE("shaper profile is relative to the config folder and validated at load time") {
  const TempDir dir("tacitd-config");
  dir.write("clean.yaml", "budget:\n  enabled: true\n  packets: 77\n");
  dir.write("bad.yaml", "budget:\n  packets: -5\n");
  const std::string good =
      dir.write("robot.yaml", kMinimal + "shaper_profile: clean.yaml\nlog_level: warn\n");
  const DaemonConfig c = tacit::load_daemon_config(good);
  CHECK(c.shaper_profile_path == (dir.path / "clean.yaml").string());
  REQUIRE(c.shaper_profile != nullptr);
  CHECK(c.log_level == "warn");

  const std::string bad = dir.write("robot-bad.yaml", kMinimal + "shaper_profile: bad.yaml\n");
  try {
    tacit::load_daemon_config(bad);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "shaper_profile");
    CHECK(e.line() == 4);
    CHECK(contains(e.reason(), "bad.yaml"));
  }
  const std::string missing =
      dir.write("robot-missing.yaml", kMinimal + "shaper_profile: nope.yaml\n");
  CHECK_THROWS_AS(tacit::load_daemon_config(missing), ConfigError);
}

TEST_CASE("agent_params is relative to the config folder and loaded at parse time") {
  const TempDir dir("tacitd-config");
  dir.write("agent.yaml", "commit_delay: 1.25\nstriker:\n  stay_bonus: 5\n");
  const std::string good = dir.write(
      "robot.yaml", kMinimal +
                        "agent_params: agent.yaml\nroles: [jolly, striker, defender1, defender2, "
                        "libero, supporter]\n");
  const DaemonConfig c = tacit::load_daemon_config(good);
  CHECK(c.agent_params_path == (dir.path / "agent.yaml").string());
  REQUIRE(c.agent_params != nullptr);
  CHECK(c.agent_params->commit_delay == 1.25);
  const tacit::AgentConfig a = tacit::to_agent_config(c);
  CHECK(a.params.commit_delay == 1.25);
  CHECK(a.params.striker.stay_bonus == 5.0);
  CHECK(a.params.repair_after == tacit::AgentParams{}.repair_after);
  // `roles` still sets the attack order over the agent params.
  CHECK(a.params.coordination.profiles.attack.field_priority[0] == tacit::Role::jolly);
  CHECK(a.params.coordination.profiles.attack.field_priority[1] == tacit::Role::striker);
  // Without the key: no file, the default AgentParams.
  const DaemonConfig plain = parse_daemon_config(kMinimal, "robot.yaml");
  CHECK(plain.agent_params == nullptr);
  CHECK(plain.agent_params_path.empty());
  CHECK(tacit::to_agent_config(plain).params.commit_delay == tacit::AgentParams{}.commit_delay);

  // A missing file, an unknown key and a refused value: errors at the key, naming the file.
  const std::string missing =
      dir.write("robot-missing.yaml", kMinimal + "agent_params: nope.yaml\n");
  try {
    tacit::load_daemon_config(missing);
    FAIL("no error for a missing agent params file");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "agent_params");
    CHECK(e.line() == 4);
    CHECK(contains(e.reason(), (dir.path / "nope.yaml").string()));
  }
  dir.write("bad-key.yaml", "striker:\n  stay_bonuss: 1\n");
  const std::string bad_key =
      dir.write("robot-bad-key.yaml", kMinimal + "agent_params: bad-key.yaml\n");
  try {
    tacit::load_daemon_config(bad_key);
    FAIL("no error for an unknown agent params key");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "agent_params");
    CHECK(contains(e.reason(), "bad-key.yaml: striker.stay_bonuss: unknown key"));
  }
  dir.write("bad-value.yaml", "commit_delay: -1\n");
  const std::string bad_value =
      dir.write("robot-bad-value.yaml", kMinimal + "agent_params: bad-value.yaml\n");
  try {
    tacit::load_daemon_config(bad_value);
    FAIL("no error for a negative commit_delay");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "agent_params");
    CHECK(contains(e.reason(), "bad-value.yaml: commit_delay: must be finite and >= 0"));
  }
  CHECK(error_of(kMinimal + "agent_params: \"\"\n").key() == "agent_params");
  CHECK(error_of(kMinimal + "agent_params: [a, b]\n").key() == "agent_params");
}

TEST_CASE("the example configs in deploy/config are valid") {
  for (const char* name : {"robot-1.yaml", "robot-2.yaml", "robot-3.yaml", "robot-spl-3.yaml"}) {
    INFO(name);
    std::ifstream in(std::string(TACIT_SOURCE_DIR) + "/deploy/config/" + name);
    REQUIRE(in);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The examples point at the installed profile; check them against the source tree's.
    const std::string installed = "/usr/local/share/tacit/shaper/";
    const auto at = text.find(installed);
    REQUIRE(at != std::string::npos);
    text.replace(at, installed.size(), std::string(TACIT_SOURCE_DIR) + "/deploy/shaper/");
    CHECK_NOTHROW(parse_daemon_config(text, name));
  }
}

TEST_CASE("game_controller and spl_udp keys are read strictly") {
  const DaemonConfig off = parse_daemon_config(kMinimal, "robot.yaml");
  CHECK_FALSE(off.game_controller.enabled);
  const DaemonConfig gc = parse_daemon_config(
      kMinimal + "game_controller: {port: 4000, return_address: 10.0.0.1, timeout: 3}\n", "r.yaml");
  CHECK(gc.game_controller.enabled);  // the key alone enables it
  CHECK(gc.game_controller.port == 4000);
  CHECK(gc.game_controller.return_address == "10.0.0.1");
  CHECK(gc.game_controller.return_port == 3939);
  CHECK(gc.game_controller.timeout == 3.0);
  CHECK_FALSE(parse_daemon_config(kMinimal + "game_controller: {enabled: false}\n", "r.yaml")
                  .game_controller.enabled);
  CHECK(contains(error_of(kMinimal + "game_controller: {prot: 1}\n").what(),
                 "game_controller.prot: unknown key"));
  CHECK(contains(error_of(kMinimal + "game_controller: {return_rate: 5}\n").what(),
                 "out of range"));  // the GameController wants 0.5..2 Hz
  CHECK(contains(error_of(kMinimal + "game_controller: {address: field}\n").what(),
                 "not an IPv4 address"));
  const DaemonConfig spl = parse_daemon_config(
      "team: 33\nrobot: 2\ntransport: spl-udp\n"
      "spl_udp: {broadcast_address: 10.0.255.255, port: 0, local_transport: fastdds}\n",
      "r.yaml");
  CHECK(spl.transport == "spl-udp");
  const tacit::TransportConfig tc = tacit::to_transport_config(spl);
  CHECK(tc.broadcast_address == "10.0.255.255");
  CHECK(tc.team_port == 0);
  CHECK(tc.local_backend == "fastdds");
  CHECK(contains(error_of(kMinimal + "spl_udp: {port: 1}\n").what(),
                 "only meaningful with transport: spl-udp"));
  CHECK(contains(error_of("team: 1\nrobot: 1\ntransport: spl-udp\nspl_udp: {local_transport: "
                          "inproc}\n")
                     .what(),
                 "unknown local transport"));
}

TEST_CASE("a domain whose RTPS ports lie in the ephemeral port range is recognised") {
  using tacit::PortRange;
  const PortRange d0 = tacit::rtps_domain_ports(0);
  CHECK(d0.first == 7400);
  CHECK(d0.last == 7649);
  const PortRange d100 = tacit::rtps_domain_ports(100);
  CHECK(d100.first == 32400);
  CHECK(d100.last == 32649);
  const PortRange d232 = tacit::rtps_domain_ports(232);
  CHECK(d232.first == 65400);
  CHECK(d232.last == 65649);

  const auto linux_default = tacit::parse_port_range("32768\t60999\n");
  REQUIRE(linux_default);
  CHECK(linux_default->first == 32768);
  CHECK(linux_default->last == 60999);
  CHECK_FALSE(tacit::overlaps(d100, *linux_default));
  CHECK(tacit::overlaps(tacit::rtps_domain_ports(101), *linux_default));  // 32650..32899
  CHECK(tacit::overlaps(tacit::rtps_domain_ports(214), *linux_default));  // 60900..61149
  CHECK_FALSE(tacit::overlaps(tacit::rtps_domain_ports(215), *linux_default));
  CHECK_FALSE(tacit::overlaps(d0, *linux_default));

  const auto narrow = tacit::parse_port_range("7500 7500");
  REQUIRE(narrow);
  CHECK(tacit::overlaps(d0, *narrow));

  for (const char* bad :
       {"", "32768", "32768\t", "a b", "60999 32768", "1 70000", "1 2 3", "-1 5", "1\n2"}) {
    INFO(bad);
    CHECK_FALSE(tacit::parse_port_range(bad));
  }
}
