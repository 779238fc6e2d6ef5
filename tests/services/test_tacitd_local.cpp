// The daemon's local interface over an inproc transport: perception in (conversion, merging,
// rejects by cause, the match clock), role and status out, and the discovery hold of DaemonCore.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>
#include <cmath>
#include <memory>

#include "tacit/daemon/agent_config.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/daemon/daemon_core.hpp"
#include "tacit/daemon/local_io.hpp"
#include "tacit/daemon/shaped_link.hpp"
#include "tacit/transport/inproc.hpp"

using namespace tacit;

namespace {

struct LocalBus {
  ManualClock clock;
  InprocBus bus;
  std::unique_ptr<Transport> transport = make_inproc_transport({}, {&clock, &bus});
  std::unique_ptr<LocalChannel> open(std::uint8_t publish, std::uint8_t subscribe) {
    LocalChannelConfig c;
    c.publish = publish;
    c.subscribe = subscribe;
    return transport->open_local(c);
  }
};

local::PerceptionInput sample(int robot, double t) {
  local::PerceptionInput p;
  p.robot = static_cast<std::uint16_t>(robot);
  p.match_time = t;
  p.odom_dx = 0.1F;
  p.odom_dtheta = static_cast<float>(M_PI / 2);
  p.balls.push_back({1.0F, 0.5F});
  p.game_state = 3;
  p.team_packets_used = 7;
  return p;
}

}  // namespace

TEST_CASE("perception samples become one merged frame with composed odometry") {
  LocalBus b;
  auto out = b.open(kLocalPerception, 0);
  auto in = b.open(0, kLocalPerception);
  LocalPerceptionSource source(*in, 1);
  CHECK(source.needs_input());
  source.poll(0.0);
  CHECK_FALSE(source.clock_reference().has_value());
  CHECK_FALSE(source.latest(0.0).has_value());

  REQUIRE(out->publish(sample(1, 1.0)) == TransportStatus::ok);
  local::PerceptionInput second = sample(1, 1.1);
  second.balls = {{2.0F, 0.0F}};
  REQUIRE(out->publish(second) == TransportStatus::ok);
  REQUIRE(out->publish(sample(2, 1.1)) == TransportStatus::ok);  // another robot's
  source.poll(5.0);
  REQUIRE(source.clock_reference().has_value());
  CHECK(source.clock_reference()->match_time == Approx(1.1));
  CHECK(source.clock_reference()->steady_seconds == 5.0);
  CHECK(source.game_state() == GameState::playing);
  CHECK(source.team_packets_used() == 7);
  CHECK(source.frames_used() == 2);
  CHECK(source.rejects().at("perception.other_robot") == 1);

  const std::optional<PerceptionFrame> f = source.latest(1.2);
  REQUIRE(f.has_value());
  CHECK(f->time == 1.2);
  // 0.1 forward, turn left 90 degrees, then 0.1 forward (now along +y of the first frame).
  CHECK(f->odometry.dx == Approx(0.1));
  CHECK(f->odometry.dy == Approx(0.1));
  CHECK(std::abs(f->odometry.dtheta) == Approx(M_PI).margin(1e-5));  // +-pi
  REQUIRE(f->balls.size() == 1);
  CHECK(f->balls[0].relative.x == Approx(2.0));  // the newest observations
  CHECK_FALSE(source.latest(1.3).has_value());   // consumed
}

TEST_CASE("unusable perception samples are rejected and counted by cause") {
  LocalBus b;
  auto out = b.open(kLocalPerception, 0);
  auto in = b.open(0, kLocalPerception);
  LocalPerceptionSource source(*in, 1);
  local::PerceptionInput nan_time = sample(1, 0.0);
  nan_time.match_time = std::nan("");
  local::PerceptionInput bad_state = sample(1, 1.0);
  bad_state.game_state = 9;
  local::PerceptionInput bad_kind = sample(1, 2.0);
  bad_kind.obstacles.push_back({1.0F, 1.0F, 7, false, 0.0F});
  bad_kind.obstacles.push_back({1.0F, 1.0F, 1, true, 0.5F});
  local::PerceptionInput back = sample(1, 1.5);  // earlier than the accepted 2.0
  for (const auto& s : {nan_time, bad_state, bad_kind, back})
    REQUIRE(out->publish(s) == TransportStatus::ok);
  source.poll(0.0);
  const auto r = source.rejects();
  CHECK(r.at("perception.bad_time") == 1);
  CHECK(r.at("perception.bad_game_state") == 1);
  CHECK(r.at("perception.bad_obstacle_kind") == 1);
  CHECK(r.at("perception.time_went_backwards") == 1);
  CHECK(source.frames_used() == 1);
  const auto f = source.latest(2.0);
  REQUIRE(f.has_value());
  REQUIRE(f->obstacles.size() == 1);
  CHECK(f->obstacles[0].kind == ObstacleKind::opponent);
  REQUIRE(f->obstacles[0].facing.has_value());
}

TEST_CASE("one sample with a far match time is rejected - the clock does not jump") {
  LocalBus b;
  auto out = b.open(kLocalPerception, 0);
  auto in = b.open(0, kLocalPerception);
  LocalPerceptionSource source(*in, 1);
  // 30 Hz samples on the match clock, one of them stamped 1e9 s (a broken or forged frame).
  double t = 10.0;
  for (int k = 0; k < 60; ++k, t += 1.0 / 30) {
    REQUIRE(out->publish(sample(1, k == 20 ? 1e9 : t)) == TransportStatus::ok);
    source.poll(t);  // steady time runs with the match time
  }
  const auto r = source.rejects();
  CHECK(r.at("perception.time_jump") == 1);
  CHECK(r.count("perception.time_went_backwards") == 0);
  CHECK(r.count("perception.time_base_adopted") == 0);
  CHECK(source.frames_used() == 59);  // every genuine one
  REQUIRE(source.clock_reference());
  CHECK(source.clock_reference()->match_time == Approx(t - 1.0 / 30));
}

TEST_CASE("a sustained new time base is adopted after 10 samples over a second") {
  LocalBus b;
  auto out = b.open(kLocalPerception, 0);
  auto in = b.open(0, kLocalPerception);
  LocalPerceptionSource source(*in, 1);
  for (int k = 0; k < 10; ++k) {
    REQUIRE(out->publish(sample(1, 100.0 + k * 0.1)) == TransportStatus::ok);
    source.poll(k * 0.1);
  }
  // From steady 1.0 s on the samples say 500 s and go on from there (a new GameController).
  int adopted_after = -1;
  for (int k = 0; k < 20 && adopted_after < 0; ++k) {
    REQUIRE(out->publish(sample(1, 500.0 + k * 0.12)) == TransportStatus::ok);
    source.poll(1.0 + k * 0.12);
    if (source.clock_reference()->match_time >= 500.0) adopted_after = k;
  }
  // Samples 0..8 are rejected; the 10th of the new base, 1.08 s after the first, is adopted.
  CHECK(adopted_after == 9);
  const auto r = source.rejects();
  CHECK(r.at("perception.time_jump") == 9);
  CHECK(r.at("perception.time_base_adopted") == 1);
}

TEST_CASE("samples for other robots dropped by the channel filter are counted") {
  LocalBus b;
  auto out = b.open(kLocalPerception, 0);
  LocalChannelConfig c;
  c.subscribe = kLocalPerception;
  c.perception_robot = 1;
  auto in = b.transport->open_local(c);
  LocalPerceptionSource source(*in, 1);
  for (int k = 0; k < 500; ++k) REQUIRE(out->publish(sample(999, 1.0)) == TransportStatus::ok);
  source.poll(0.0);
  CHECK(source.rejects().at("perception.other_robot") == 500);
  CHECK(source.frames_used() == 0);
}

TEST_CASE("role and status go out on the local topics with the team view and its digest") {
  LocalBus b;
  auto daemon_side = b.open(kLocalRole | kLocalStatus, 0);
  auto tool_side = b.open(0, kLocalRole | kLocalStatus);
  LocalOutputSink sink(*daemon_side, 4, "event-elvd-and-more", "cyclonedds");
  RoleReport report{3.5, 2, 1, {1.0, -1.0}, {{1, 0}, {2, 1}, {3, 2}}};
  sink.publish_role(report);
  DaemonStatus s;
  s.robot = 2;
  s.role = 1;
  s.body = BodyState::penalized;
  s.events_sent = 9;
  s.budget_used = 20;
  s.budget_remaining = 1180;
  s.teammates = {{1, 0.5}, {3, -1.0}};
  s.team_roles = report.team_roles;
  s.rejects = {{"packet.truncated", 2}, {"perception.ball", 3}};
  s.game_controller = GameControllerLink::lost;
  s.gc_message_budget = 37;
  sink.publish_status(s);

  std::vector<local::RoleOutput> roles;
  std::vector<local::RobotStatus> statuses;
  REQUIRE(tool_side->take(roles) == 1);
  REQUIRE(tool_side->take(statuses) == 1);
  CHECK(roles[0].robot == 2);
  CHECK(roles[0].role == 1);
  CHECK(roles[0].team.size() == 3);
  CHECK(roles[0].mode == "event-elvd-and-m");  // cut to 16 characters
  const local::RobotStatus& st = statuses[0];
  CHECK(st.team == 4);
  CHECK(st.body == 2);
  CHECK(local::body_name(st.body) == "penalized");
  CHECK(st.packets_sent == 9);
  CHECK(st.team_packets_used == 20);
  CHECK(st.budget_remaining == 1180);
  REQUIRE(st.teammates.size() == 2);
  CHECK(st.teammates[1].age_s == -1.0F);
  CHECK(st.assignment_digest == local::assignment_digest(roles[0].team));
  CHECK(st.packets_rejected == 2);
  CHECK(st.perception_rejected == 3);
  CHECK(st.rejects.size() == 2);
  CHECK(st.game_controller == 3);
  CHECK(local::game_controller_name(st.game_controller) == "lost");
  CHECK(st.gc_message_budget == 37);
  CHECK(sink.refused().empty());
}

TEST_CASE("a starting daemon holds its events until discovery matched the team or 3 s passed") {
  ManualClock clock;
  InprocBus bus;
  auto cfg = [](int robot) {
    return parse_daemon_config("team: 5\nrobot: " + std::to_string(robot) +
                                   "\nteam_size: 3\ntransport: cyclonedds\nmode: perfect\n"
                                   "perception: static\n",
                               "robot.yaml");
  };
  const DaemonConfig c1 = cfg(1);
  ShapedLink link(c1, TransportContext{&clock, &bus});
  const DaemonConfig c2 = cfg(2);
  ShapedLink other(c2, TransportContext{&clock, &bus});  // robot 3 never shows up
  StaticPoseSource source(c1.initial_pose);
  LogRoleSink sink;
  DaemonCore core(to_agent_config(c1), 1, link.channel(), link, source, sink);
  for (int i = 0; i <= 120; ++i) {
    core.step(i / 30.0);
    clock.advance(33'333'333);
    if (i == 80) {  // 2.67 s: still waiting for robot 3
      CHECK(core.counters().events_published == 0);
      CHECK(core.counters().sends_held_for_discovery > 0);
    }
  }
  CHECK(core.counters().events_published > 0);  // after the 3 s grace
}

TEST_CASE("with a team key, forged and replayed packets never reach the agent and are counted") {
  char tmpl[] = "/tmp/tacit-key-XXXXXX";
  const int fd = mkstemp(tmpl);
  REQUIRE(fd >= 0);
  const std::string key_hex(64, 'a');
  REQUIRE(write(fd, key_hex.data(), key_hex.size()) == 64);
  close(fd);
  REQUIRE(chmod(tmpl, 0600) == 0);
  auto cfg = [&](int robot) {
    return parse_daemon_config("team: 5\nrobot: " + std::to_string(robot) +
                                   "\nteam_size: 2\ntransport: cyclonedds\nmode: perfect\n"
                                   "perception: static\nteam_key_file: " +
                                   std::string(tmpl) + "\n",
                               "robot.yaml");
  };
  ManualClock clock;
  InprocBus bus;
  const DaemonConfig c1 = cfg(1), c2 = cfg(2);
  ShapedLink l1(c1, TransportContext{&clock, &bus}), l2(c2, TransportContext{&clock, &bus});
  CHECK(l1.max_payload() == 112);
  StaticPoseSource s1(c1.initial_pose), s2(c2.initial_pose);
  LogRoleSink sink1, sink2;
  DaemonCore r1(to_agent_config(c1), 1, l1.channel(), l1, s1, sink1, l1.max_payload());
  DaemonCore r2(to_agent_config(c2), 2, l2.channel(), l2, s2, sink2, l2.max_payload());
  // An attacker on the radio: hears everything, knows no key, claims to be robot 2.
  auto raw_transport = make_inproc_transport({}, {&clock, &bus});
  ChannelConfig cc;
  cc.team = 5;
  cc.sender = 2;
  auto attacker = raw_transport->open_channel(cc);
  ChannelConfig listen = cc;
  listen.sender = 9;
  auto listener = raw_transport->open_channel(listen);

  r2.step(0.0);  // robot 2's genuine event
  std::vector<ReceivedPacket> captured;
  REQUIRE(listener->take(captured) == 1);
  r1.step(0.0);
  CHECK(r1.counters().events_decoded == 1);
  // Replay the captured packet as is, then forge one with a payload of our own.
  REQUIRE(attacker->publish_packet(captured[0].packet) == TransportStatus::ok);
  TeamEvent forged;
  forged.sender = 2;
  REQUIRE(attacker->publish(encode_event(forged, 112)) == TransportStatus::ok);
  TeamPacket flipped = captured[0].packet;
  flipped.payload[3] ^= 0x01;
  REQUIRE(attacker->publish_packet(flipped) == TransportStatus::ok);
  clock.advance(33'333'333);
  r1.step(1 / 30.0);
  CHECK(r1.counters().events_decoded == 1);  // nothing new got through
  std::map<std::string, std::uint64_t> auth;
  for (const auto& [name, n] : l1.auth_counters()) auth[name] = n;
  CHECK(auth["rejected_duplicate"] + auth["rejected_replay"] == 1);
  CHECK(auth["rejected_bad_mac"] == 2);
  unlink(tmpl);
}

namespace {

/// A local channel with `n` perception samples the DDS vendor could not deserialize (the inproc
/// bus has none); everything else is the wrapped channel's.
class UndeserializableLocalChannel final : public LocalChannel {
 public:
  UndeserializableLocalChannel(LocalChannel& inner, std::uint64_t n) : inner_(inner), n_(n) {}
  TransportStatus publish(const local::PerceptionInput& s) override { return inner_.publish(s); }
  TransportStatus publish(const local::RoleOutput& s) override { return inner_.publish(s); }
  TransportStatus publish(const local::RobotStatus& s) override { return inner_.publish(s); }
  std::size_t take(std::vector<local::PerceptionInput>& out, std::size_t max) override {
    return inner_.take(out, max);
  }
  std::size_t take(std::vector<local::RoleOutput>& out, std::size_t max) override {
    return inner_.take(out, max);
  }
  std::size_t take(std::vector<local::RobotStatus>& out, std::size_t max) override {
    return inner_.take(out, max);
  }
  bool wait(std::chrono::nanoseconds timeout) override { return inner_.wait(timeout); }
  void close() override { inner_.close(); }
  LocalCounters counters() const override {
    LocalCounters c = inner_.counters();
    c.deserialize_failed = n_;
    return c;
  }
  std::string backend_name() const override { return inner_.backend_name(); }

 private:
  LocalChannel& inner_;
  std::uint64_t n_;
};

}  // namespace

TEST_CASE("perception samples that did not deserialize are counted as a perception reject") {
  LocalBus b;
  auto in = b.open(0, kLocalPerception);
  CHECK(in->counters().deserialize_failed == 0);  // inproc: never
  UndeserializableLocalChannel channel(*in, 42);
  LocalPerceptionSource source(channel, 1);
  source.poll(0.0);
  CHECK(source.rejects().at("perception.deserialize_failed") == 42);
}
