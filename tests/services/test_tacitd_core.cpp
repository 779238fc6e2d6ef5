// DaemonCore in one process: two robots on an inproc bus with a manual clock exchange events
// through their shaped links; bad packets on the topic are counted, never applied.
#include <catch2/catch.hpp>

#include <functional>
#include <initializer_list>
#include <memory>

#include "tacit/daemon/agent_config.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/daemon/daemon_core.hpp"
#include "tacit/daemon/shaped_link.hpp"
#include "tacit/transport/inproc.hpp"

namespace {

tacit::DaemonConfig robot_config(int robot, const std::string& extra = "") {
  return tacit::parse_daemon_config("team: 5\nrobot: " + std::to_string(robot) +
                                        "\nteam_size: 2\ntransport: cyclonedds\nmode: perfect\n"
                                        "initial_pose: {x: " +
                                        std::to_string(-1.0 * robot) + ", y: 0.5}\n" + extra,
                                    "robot.yaml");
}

struct CollectSink final : tacit::OutputSink {
  std::vector<tacit::RoleReport> roles;
  int statuses = 0;
  void publish_role(const tacit::RoleReport& r) override { roles.push_back(r); }
  void publish_status(const tacit::DaemonStatus&) override { ++statuses; }
};

struct Robot {
  tacit::DaemonConfig config;
  tacit::ShapedLink link;
  tacit::StaticPoseSource source;
  CollectSink sink;
  tacit::DaemonCore core;
  Robot(const tacit::DaemonConfig& c, tacit::InprocBus& bus, const tacit::Clock& clock)
      : config(c),
        link(c, tacit::TransportContext{&clock, &bus}),
        source(c.initial_pose),
        core(tacit::to_agent_config(c), c.effective_seed(), link.channel(), link, source, sink,
             link.max_payload(), &link.ledger()) {}
};

/// Steps the cores in order at 30 Hz, `ticks` ticks from t = 0, advancing the manual clock after
/// each tick; `after(t)` (optional) runs after each tick.
void step_team(tacit::ManualClock& clock, std::initializer_list<tacit::DaemonCore*> cores,
               int ticks, const std::function<void(double)>& after = {}) {
  for (int i = 0; i < ticks; ++i) {
    const double t = i / 30.0;
    for (tacit::DaemonCore* c : cores) c->step(t);
    if (after) after(t);
    clock.advance(33'333'333);
  }
}

}  // namespace

TEST_CASE("two daemon cores hear each other's events and report roles") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  Robot r1(robot_config(1), bus, clock);
  Robot r2(robot_config(2), bus, clock);
  step_team(clock, {&r1.core, &r2.core}, 30);
  // perfect mode sends every tick; the inproc bus delivers synchronously and the built-in SPL
  // profile neither loses nor delays. A core takes its inbox before it sends: r2 (stepping second)
  // hears r1's event of the same round, r1 hears r2's of the round before, so r1 misses the last.
  CHECK(r1.core.ticks() == 30);
  CHECK(r1.core.counters().events_published == 30);
  CHECK(r2.core.counters().events_published == 30);
  CHECK(r1.core.counters().events_decoded == 29);
  CHECK(r2.core.counters().events_decoded == 30);
  CHECK(r1.core.counters().heard_from == std::set<int>{2});
  CHECK(r2.core.counters().heard_from == std::set<int>{1});
  CHECK(r1.core.counters().rejects.empty());
  CHECK(r1.core.agent().counters().events_applied > 0);
  REQUIRE(r1.sink.roles.size() == 30);
  CHECK(r1.sink.roles.back().robot == 1);
  CHECK(r1.core.role() == tacit::to_role_id(tacit::Role::goalie));
  CHECK(r2.core.role() != tacit::kNoRole);
  CHECK(r2.core.role() != r1.core.role());
  // Budget: each shaper counted its own 30 sends plus what it heard.
  CHECK(r1.link.used() == 59);
  CHECK(r2.link.used() == 60);
  CHECK(r1.core.status(1.0).budget_used == 59);
  CHECK(r1.core.status(1.0).events_sent == 30);
  // Consistent inputs: robot 1's model of itself is, bit for bit, robot 2's model of robot 1 —
  // both built from the decoded event (millimetres, 10 ms stamps), not from robot 1's own values.
  const tacit::TeammateModel& mine = r1.core.agent().self_as_seen();
  const tacit::TeammateModel& theirs = r2.core.agent().teammates()[0];
  REQUIRE(theirs.robot == 1);
  CHECK(mine.last_event == theirs.last_event);
  CHECK(mine.time == theirs.time);
  CHECK(mine.state.pose.position == theirs.state.pose.position);
  CHECK(mine.state.pose.heading == theirs.state.pose.heading);
  CHECK(mine.state.walk_target == theirs.state.walk_target);
  CHECK(mine.state.pose_confidence == theirs.state.pose_confidence);
}

TEST_CASE("garbage and foreign-team and forged packets are counted and not applied") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  Robot r1(robot_config(1), bus, clock);
  auto raw_transport = tacit::make_inproc_transport({}, {&clock, &bus});
  tacit::ChannelConfig cc;
  cc.team = 5;
  cc.sender = 2;
  auto raw = raw_transport->open_channel(cc);
  tacit::ChannelConfig other = cc;
  other.team = 6;
  auto foreign = raw_transport->open_channel(other);

  const std::vector<std::uint8_t> garbage = {0x7f, 1, 2, 3};
  REQUIRE(raw->publish(garbage) == tacit::TransportStatus::ok);
  const std::vector<std::uint8_t> short_one = {tacit::kCodecVersion};  // nothing else
  REQUIRE(raw->publish(short_one) == tacit::TransportStatus::ok);
  tacit::TeamEvent forged;
  forged.sender = 3;  // the packet says robot 2
  REQUIRE(raw->publish(tacit::encode_event(forged)) == tacit::TransportStatus::ok);
  tacit::TeamEvent fine;
  fine.sender = 2;
  REQUIRE(foreign->publish(tacit::encode_event(fine)) == tacit::TransportStatus::ok);
  REQUIRE(raw->publish(tacit::encode_event(fine)) == tacit::TransportStatus::ok);

  REQUIRE_NOTHROW(r1.core.step(0.0));
  const auto& c = r1.core.counters();
  CHECK(c.packets_taken == 5);
  CHECK(c.rejects.at("other_team") == 1);
  CHECK(c.rejects.at("bad_version") == 1);
  CHECK(c.rejects.at("truncated") == 1);
  CHECK(c.rejects.at("sender_mismatch") == 1);  // the payload's sender byte is not the packet's
  CHECK(c.events_decoded == 1);
  CHECK(c.heard_from == std::set<int>{2});
}

namespace {

/// Perception that arrives on some ticks only: a fallen robot's frame, then nothing new.
struct SparseSource final : tacit::PerceptionSource {
  std::optional<tacit::PerceptionFrame> next;
  std::optional<tacit::PerceptionFrame> latest(double now) override {
    std::optional<tacit::PerceptionFrame> f = std::move(next);
    next.reset();
    if (f) f->time = now;
    return f;
  }
};

}  // namespace

TEST_CASE("the body state holds between perception frames and the status reports it") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  const tacit::DaemonConfig c = robot_config(1);
  tacit::ShapedLink link(c, tacit::TransportContext{&clock, &bus});
  SparseSource source;
  CollectSink sink;
  tacit::DaemonCore core(tacit::to_agent_config(c), c.effective_seed(), link.channel(), link,
                         source, sink, link.max_payload(), &link.ledger());
  Robot mate(robot_config(2), bus, clock);  // so that discovery does not hold robot 1's events
  auto step = [&](double t) {
    core.step(t);
    mate.core.step(t);
  };
  auto frame = [&c](bool fallen, bool penalized) {
    tacit::PerceptionFrame f;
    f.external_pose = tacit::ExternalPose{c.initial_pose, 1.0};
    f.fallen = fallen;
    f.penalized = penalized;
    return f;
  };
  for (int i = 0; i < 5; ++i) {
    source.next = frame(false, false);
    step(0.1 * i);
  }
  CHECK(core.status(0.4).body == tacit::BodyState::active);
  CHECK(core.role() != tacit::kNoRole);

  source.next = frame(true, false);
  step(0.5);
  // Ticks without a new frame: still fallen (no flicker back to "up"), so no role.
  for (int i = 6; i < 14; ++i) {
    step(0.1 * i);
    CHECK(core.agent().local_model().self.fallen);
    CHECK(core.status(0.1 * i).body == tacit::BodyState::fallen);
    CHECK(core.role() == tacit::kNoRole);
  }
  source.next = frame(true, true);
  step(1.4);
  step(1.5);
  CHECK(core.status(1.5).body == tacit::BodyState::penalized);
  CHECK(tacit::to_string(core.status(1.5).body) == "penalized");

  source.next = frame(false, false);  // up and playing again
  step(1.6);
  step(1.7);
  step(1.8);
  CHECK(core.status(1.8).body == tacit::BodyState::active);
  CHECK_FALSE(core.agent().local_model().self.fallen);
  CHECK(core.role() != tacit::kNoRole);
}

namespace {

/// A channel whose reader has not matched one teammate's writer yet: everything that teammate
/// sends before `until_ns` is lost here, while matched_peers() already counts every peer — the
/// asymmetric discovery seen between Fast DDS and Cyclone DDS (daemon_core.hpp,
/// kUnheardTeammateSeconds in packet_path.hpp).
class LateMatchChannel final : public tacit::Channel {
 public:
  LateMatchChannel(tacit::Channel& inner, const tacit::Clock& clock, std::uint16_t deaf_to,
                   tacit::TimeNs until_ns)
      : inner_(inner), clock_(clock), deaf_to_(deaf_to), until_ns_(until_ns) {}
  tacit::TransportStatus publish(std::span<const std::uint8_t> payload) override {
    return inner_.publish(payload);
  }
  tacit::TransportStatus publish_packet(const tacit::TeamPacket& packet) override {
    return inner_.publish_packet(packet);
  }
  std::size_t take(std::vector<tacit::ReceivedPacket>& out, std::size_t max) override {
    std::vector<tacit::ReceivedPacket> got;
    inner_.take(got, max);
    std::size_t n = 0;
    for (tacit::ReceivedPacket& p : got) {
      if (p.packet.sender == deaf_to_ && clock_.now_ns() < until_ns_) {
        ++lost;
        continue;
      }
      out.push_back(std::move(p));
      ++n;
    }
    return n;
  }
  bool wait(std::chrono::nanoseconds timeout) override { return inner_.wait(timeout); }
  int matched_peers() const override { return inner_.matched_peers(); }
  void close() override { inner_.close(); }
  tacit::ChannelCounters counters() const override { return inner_.counters(); }
  std::string backend_name() const override { return "late-match(" + inner_.backend_name() + ")"; }
  int lost = 0;

 private:
  tacit::Channel& inner_;
  const tacit::Clock& clock_;
  std::uint16_t deaf_to_;
  tacit::TimeNs until_ns_;
};

/// Mode event: a robot standing still sends its hello and then nothing (tacit's repair would
/// make it send again, and its teammates relay what one of them missed).
tacit::DaemonConfig event_mode_config(int robot, int team_size) {
  return tacit::parse_daemon_config("team: 5\nrobot: " + std::to_string(robot) +
                                        "\nteam_size: " + std::to_string(team_size) +
                                        "\ntransport: cyclonedds\nmode: event\n"
                                        "initial_pose: {x: " +
                                        std::to_string(-1.0 * robot) + ", y: 0.5}\n",
                                    "robot.yaml");
}

}  // namespace

TEST_CASE("a matched teammate never heard from: the daemon asks the team once and hears it") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  // Robot 1's reader misses everything robot 3 sends in the first 1.5 s (its hello and its role
  // change).
  const tacit::DaemonConfig c1 = event_mode_config(1, 3);
  tacit::ShapedLink link1(c1, tacit::TransportContext{&clock, &bus});
  LateMatchChannel late(link1.channel(), clock, 3, 1'500'000'000);
  tacit::StaticPoseSource source1(c1.initial_pose);
  CollectSink sink1;
  tacit::DaemonCore r1(tacit::to_agent_config(c1), c1.effective_seed(), late, link1, source1, sink1,
                       link1.max_payload(), &link1.ledger());
  Robot r2(event_mode_config(2, 3), bus, clock);
  Robot r3(event_mode_config(3, 3), bus, clock);
  double heard_3_at = -1.0;
  step_team(clock, {&r1, &r2.core, &r3.core}, 6 * 30, [&](double t) {
    if (heard_3_at < 0 && r1.counters().heard_from.count(3) != 0) heard_3_at = t;
  });
  INFO("robot 3's packets lost at robot 1: " << late.lost);
  REQUIRE(late.lost > 0);  // robot 3 did send in the first 1.5 s
  CHECK(r1.counters().unheard_hellos == 1);
  CHECK(r1.counters().silence_hellos == 0);
  // Everyone is matched from the first tick: robot 1 asks at 2 s (robot 1: no stagger) and robot
  // 3's answer arrives on a later tick.
  CHECK(heard_3_at > 2.0);
  CHECK(heard_3_at < 2.5);
  CHECK(r1.counters().heard_from == std::set<int>{2, 3});
  // The others heard everyone: they never ask.
  CHECK(r2.core.counters().unheard_hellos == 0);
  CHECK(r3.core.counters().unheard_hellos == 0);
}

TEST_CASE("a teammate that is not matched is not asked for: no hello for a missing robot") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  Robot r1(event_mode_config(1, 3), bus, clock);
  Robot r2(event_mode_config(2, 3), bus, clock);  // robot 3 never starts
  step_team(clock, {&r1.core, &r2.core}, 6 * 30);
  CHECK(r1.core.counters().heard_from == std::set<int>{2});
  CHECK(r1.core.counters().unheard_hellos == 0);
  CHECK(r2.core.counters().unheard_hellos == 0);
}

TEST_CASE(
    "the discovery settle holds the first events until the team has been matched long enough") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  Robot r1(robot_config(1), bus, clock);  // mode perfect: wants to send on every tick
  Robot r2(robot_config(2), bus, clock);
  r1.core.set_discovery_settle(1.5);
  step_team(clock, {&r1.core, &r2.core}, 60);
  // Matched from the first tick (t = 0), so ticks 0..44 (t < 1.5 s) are held, 45..59 sent.
  CHECK(r1.core.counters().sends_held_for_discovery == 45);
  CHECK(r1.core.counters().events_published == 15);
  // Robot 2 (no settle, the DaemonCore default) sent on every tick.
  CHECK(r2.core.counters().sends_held_for_discovery == 0);
  CHECK(r2.core.counters().events_published == 60);
}

namespace {

/// The daemon's team channel with `deserialize_failed` samples the DDS vendor could not
/// deserialize (the inproc bus has none); everything else is the wrapped channel's.
class UndeserializableChannel final : public tacit::Channel {
 public:
  explicit UndeserializableChannel(tacit::Channel& inner) : inner_(inner) {}
  tacit::TransportStatus publish(std::span<const std::uint8_t> payload) override {
    return inner_.publish(payload);
  }
  tacit::TransportStatus publish_packet(const tacit::TeamPacket& packet) override {
    return inner_.publish_packet(packet);
  }
  std::size_t take(std::vector<tacit::ReceivedPacket>& out, std::size_t max) override {
    return inner_.take(out, max);
  }
  bool wait(std::chrono::nanoseconds timeout) override { return inner_.wait(timeout); }
  int matched_peers() const override { return inner_.matched_peers(); }
  void close() override { inner_.close(); }
  tacit::ChannelCounters counters() const override {
    tacit::ChannelCounters c = inner_.counters();
    c.deserialize_failed = deserialize_failed;
    return c;
  }
  std::string backend_name() const override { return inner_.backend_name(); }
  std::uint64_t deserialize_failed = 0;

 private:
  tacit::Channel& inner_;
};

}  // namespace

TEST_CASE("team samples that did not deserialize are a packet reject in the status") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  const tacit::DaemonConfig c = robot_config(1);
  tacit::ShapedLink link(c, tacit::TransportContext{&clock, &bus});
  UndeserializableChannel channel(link.channel());
  tacit::StaticPoseSource source(c.initial_pose);
  CollectSink sink;
  tacit::DaemonCore core(tacit::to_agent_config(c), c.effective_seed(), channel, link, source, sink,
                         link.max_payload(), &link.ledger());
  core.step(0.0);
  CHECK(core.status(0.0).rejects.count("packet.deserialize_failed") == 0);  // non-zero only
  channel.deserialize_failed = 1165;
  CHECK(core.status(0.1).rejects.at("packet.deserialize_failed") == 1165);
}
