// The inproc backend's local channels: delivery rules, robot filter, bounds, counters, config
// errors. Deterministic: synchronous delivery, a manual clock, no threads.
#include <catch2/catch.hpp>

#include "local_samples.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;
using tacit::test::full_perception;
using tacit::test::full_role;
using tacit::test::full_status;
using tacit::test::same;

namespace {

struct Fixture {
  ManualClock clock{1000};
  InprocBus bus;
  std::unique_ptr<Transport> transport;
  Fixture() {
    TransportConfig c;
    c.backend = "inproc";
    transport = make_transport(c, {&clock, &bus});
  }
  std::unique_ptr<LocalChannel> open(std::uint8_t pub, std::uint8_t sub,
                                     std::optional<std::uint16_t> robot = std::nullopt,
                                     std::size_t inbox = 256) {
    LocalChannelConfig c;
    c.publish = pub;
    c.subscribe = sub;
    c.perception_robot = robot;
    c.inbox_capacity = inbox;
    return transport->open_local(c);
  }
};

}  // namespace

TEST_CASE("inproc local round trip of each type keeps every field") {
  Fixture f;
  auto sim = f.open(kLocalPerception, kLocalRole | kLocalStatus);
  auto daemon = f.open(kLocalRole | kLocalStatus, kLocalPerception, 3);
  CHECK(sim->backend_name() == "inproc");
  CHECK(f.bus.local_channel_count() == 2);

  const auto p = full_perception(3, 1);
  const auto r = full_role(3, 2);
  const auto s = full_status(3, 3);
  REQUIRE(sim->publish(p) == TransportStatus::ok);
  REQUIRE(daemon->publish(r) == TransportStatus::ok);
  REQUIRE(daemon->publish(s) == TransportStatus::ok);

  REQUIRE(daemon->wait(std::chrono::seconds(10)));
  std::vector<local::PerceptionInput> ps;
  std::vector<local::RoleOutput> rs;
  std::vector<local::RobotStatus> ss;
  REQUIRE(daemon->take(ps) == 1);
  REQUIRE(sim->take(rs) == 1);
  REQUIRE(sim->take(ss) == 1);
  CHECK(same(ps[0], p));
  CHECK(same(rs[0], r));
  CHECK(same(ss[0], s));
  CHECK(ps[0].obstacles.size() == local::kMaxObstacles);
  CHECK(ss[0].rejects.size() == local::kMaxCauses);

  // Not subscribed: nothing arrives; the publisher never hears itself.
  CHECK(sim->take(ps) == 0);
  CHECK(daemon->take(rs) == 0);
  CHECK(daemon->take(ss) == 0);
  CHECK_FALSE(daemon->wait(std::chrono::seconds(10)));  // returns at once, nothing waiting

  CHECK(sim->counters().published == 1);
  CHECK(daemon->counters().published == 2);
  CHECK(daemon->counters().received == 1);
  CHECK(sim->counters().received == 2);
}

TEST_CASE("inproc local perception filter keeps only the daemon's robot") {
  Fixture f;
  auto sim = f.open(kLocalPerception, 0);
  auto robot2 = f.open(0, kLocalPerception, 2);
  auto robot5 = f.open(0, kLocalPerception, 5);
  auto all = f.open(0, kLocalPerception);
  for (std::uint16_t robot : {2, 5, 5, 9})
    REQUIRE(sim->publish(full_perception(robot, robot)) == TransportStatus::ok);

  std::vector<local::PerceptionInput> got2, got5, got_all;
  CHECK(robot2->take(got2) == 1);
  CHECK(robot5->take(got5) == 2);
  CHECK(all->take(got_all) == 4);
  CHECK(got2[0].robot == 2);
  CHECK(got5[0].robot == 5);
  CHECK(got5[1].robot == 5);
  CHECK(robot2->counters().perception_other_robot == 3);
  CHECK(robot2->counters().received == 1);
  CHECK(robot5->counters().perception_other_robot == 2);
  CHECK(all->counters().perception_other_robot == 0);
}

TEST_CASE("inproc local refuses oversize samples and sends nothing") {
  Fixture f;
  auto a = f.open(kLocalPerception | kLocalRole | kLocalStatus, 0);
  auto b = f.open(0, kLocalPerception | kLocalRole | kLocalStatus);

  auto p = full_perception(1, 0);
  p.balls.push_back({});
  CHECK(a->publish(p) == TransportStatus::payload_too_large);
  p = full_perception(1, 0);
  p.obstacles.push_back({});
  CHECK(a->publish(p) == TransportStatus::payload_too_large);
  p = full_perception(1, 0);
  p.landmarks.push_back({});
  CHECK(a->publish(p) == TransportStatus::payload_too_large);

  auto r = full_role(1, 0);
  r.team.push_back({});
  CHECK(a->publish(r) == TransportStatus::payload_too_large);
  r = full_role(1, 0);
  r.mode.push_back('x');
  CHECK(a->publish(r) == TransportStatus::payload_too_large);

  auto s = full_status(1, 0);
  s.teammates.push_back({});
  CHECK(a->publish(s) == TransportStatus::payload_too_large);
  s = full_status(1, 0);
  s.rejects.push_back({"x", 1});
  CHECK(a->publish(s) == TransportStatus::payload_too_large);
  s = full_status(1, 0);
  s.rejects[3].cause.push_back('x');
  CHECK(a->publish(s) == TransportStatus::payload_too_large);
  s = full_status(1, 0);
  s.backend.push_back('x');
  CHECK(a->publish(s) == TransportStatus::payload_too_large);
  s = full_status(1, 0);
  s.backend[2] = '\0';  // would be cut by a C string
  CHECK(a->publish(s) == TransportStatus::invalid_argument);

  CHECK(a->counters().publish_failed == 10);
  CHECK(a->counters().published == 0);
  std::vector<local::PerceptionInput> ps;
  std::vector<local::RoleOutput> rs;
  std::vector<local::RobotStatus> ss;
  CHECK(b->take(ps) + b->take(rs) + b->take(ss) == 0);
  CHECK(b->counters().received == 0);

  // Exactly at the bounds is fine.
  CHECK(a->publish(full_perception(1, 0)) == TransportStatus::ok);
  CHECK(a->publish(full_role(1, 0)) == TransportStatus::ok);
  CHECK(a->publish(full_status(1, 0)) == TransportStatus::ok);
}

TEST_CASE("inproc local refuses topics not opened for publish and publishing after close") {
  Fixture f;
  auto a = f.open(kLocalRole, kLocalPerception);
  auto b = f.open(kLocalPerception, kLocalRole | kLocalStatus);
  CHECK(a->publish(full_perception(1, 0)) == TransportStatus::invalid_argument);
  CHECK(a->publish(full_status(1, 0)) == TransportStatus::invalid_argument);
  CHECK(a->counters().publish_failed == 2);
  std::vector<local::RobotStatus> ss;
  CHECK(b->take(ss) == 0);

  REQUIRE(b->publish(full_perception(1, 0)) == TransportStatus::ok);
  a->close();
  a->close();  // idempotent
  CHECK(f.bus.local_channel_count() == 1);
  CHECK(a->publish(full_role(1, 0)) == TransportStatus::closed);
  CHECK(a->counters().publish_failed == 3);
  // Taken before close: still there. After close nothing more arrives.
  REQUIRE(b->publish(full_perception(1, 1)) == TransportStatus::ok);
  std::vector<local::PerceptionInput> ps;
  CHECK(a->take(ps) == 1);
  CHECK(ps[0].stamp_ns == full_perception(1, 0).stamp_ns);
  CHECK(a->counters().received == 1);
}

TEST_CASE("inproc local keeps order and counts inbox overflow") {
  Fixture f;
  auto a = f.open(kLocalStatus, 0);
  auto b = f.open(0, kLocalStatus, std::nullopt, 5);
  for (std::uint32_t k = 0; k < 8; ++k)
    REQUIRE(a->publish(full_status(1, k)) == TransportStatus::ok);
  std::vector<local::RobotStatus> ss;
  CHECK(b->take(ss, 2) == 2);
  CHECK(b->take(ss) == 3);
  REQUIRE(ss.size() == 5);
  for (std::uint32_t k = 0; k < 5; ++k) CHECK(ss[k].stamp_ns == full_status(1, k).stamp_ns);
  CHECK(b->counters().received == 5);
  CHECK(b->counters().inbox_overflow == 3);
}

TEST_CASE("inproc local 200 samples in a burst all arrive in order") {
  Fixture f;
  auto sim = f.open(kLocalPerception, 0);
  auto daemon = f.open(0, kLocalPerception, 4);
  for (std::uint32_t k = 0; k < 200; ++k)
    REQUIRE(sim->publish(full_perception(4, k)) == TransportStatus::ok);
  std::vector<local::PerceptionInput> ps;
  REQUIRE(daemon->take(ps) == 200);
  for (std::uint32_t k = 0; k < 200; ++k) CHECK(ps[k].stamp_ns == full_perception(4, k).stamp_ns);
}

TEST_CASE("inproc local channels coexist with team channels on one bus") {
  Fixture f;
  ChannelConfig team;
  team.sender = 1;
  auto t1 = f.transport->open_channel(team);
  team.sender = 2;
  auto t2 = f.transport->open_channel(team);
  auto a = f.open(kLocalRole, 0);
  auto b = f.open(0, kLocalRole);
  REQUIRE(t1->publish(std::vector<std::uint8_t>{1, 2}) == TransportStatus::ok);
  REQUIRE(a->publish(full_role(1, 0)) == TransportStatus::ok);
  std::vector<ReceivedPacket> packets;
  std::vector<local::RoleOutput> rs;
  CHECK(t2->take(packets) == 1);
  CHECK(b->take(rs) == 1);
  CHECK(f.bus.channel_count("tacit_team") == 2);
  CHECK(f.bus.local_channel_count() == 2);
}

TEST_CASE("inproc local bad configs are refused with a message naming the field") {
  Fixture f;
  LocalChannelConfig c;
  c.publish = 8;
  CHECK_THROWS_WITH(f.transport->open_local(c), Catch::Contains("publish has bits"));
  c = {};
  c.subscribe = 0x80;
  CHECK_THROWS_WITH(f.transport->open_local(c), Catch::Contains("subscribe has bits"));
  c = {};
  c.history_depth = 0;
  CHECK_THROWS_WITH(f.transport->open_local(c), Catch::Contains("history_depth"));
  c = {};
  c.inbox_capacity = 0;
  CHECK_THROWS_WITH(f.transport->open_local(c), Catch::Contains("inbox_capacity"));
  c = {};
  c.perception_robot = 3;
  c.subscribe = kLocalRole;
  CHECK_THROWS_WITH(f.transport->open_local(c), Catch::Contains("perception_robot"));
  CHECK(f.bus.local_channel_count() == 0);
}

namespace {
class NoLocalTransport final : public Transport {
 public:
  std::unique_ptr<Channel> open_channel(const ChannelConfig&) override { return nullptr; }
  std::string backend_name() const override { return "stub"; }
};
}  // namespace

TEST_CASE("a backend without local topics throws naming itself") {
  NoLocalTransport t;
  CHECK_THROWS_AS(t.open_local({}), TransportError);
  CHECK_THROWS_WITH(t.open_local({}), "local topics not supported by backend stub");
}

TEST_CASE("assignment_digest is FNV-1a over robot and role bytes") {
  // FNV-1a 32 of the bytes {0x01, 0x00, 0x02}: computed independently.
  std::uint32_t h = 2166136261U;
  for (std::uint8_t b : {std::uint8_t{1}, std::uint8_t{0}, std::uint8_t{2}}) {
    h ^= b;
    h *= 16777619U;
  }
  CHECK(local::assignment_digest({{1, 2}}) == h);
  CHECK(local::assignment_digest({}) == 2166136261U);
  CHECK(local::assignment_digest({{1, 2}, {2, 1}}) != local::assignment_digest({{2, 1}, {1, 2}}));
}
