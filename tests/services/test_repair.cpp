// The repair of lost events in mode tacit, end to end: three TeamAgents behind their packet
// paths on shaped inproc channels (the code of tacitd and of the simulator). One event is
// dropped to one receiver by the shaper; the next packets of the others relay the lost record,
// and the receiver's table and shared model of the sender become the others', bit for bit,
// without any packet more than the same run without the loss sends. With a team key, a forged
// packet carrying a relay and a replayed one never reach the table, and are counted.
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "tacit/core/team_agent.hpp"
#include "tacit/netem/shaper.hpp"
#include "tacit/packet_path/packet_path.hpp"
#include "tacit/transport/authenticated_channel.hpp"
#include "tacit/transport/inproc.hpp"

using namespace tacit;

namespace {

constexpr int kTeam = 3;
constexpr std::uint16_t kTeamNumber = 4;
constexpr double kTick = 0.1;  // s: the cognition rate of the simulator

Pose2 start_of(RobotId r) {
  return {{-1.0 * r, 0.25 * r}, 0.0};  // on the codec's 1 cm grid
}

/// One robot: its agent, its shaped channel and its packet path.
struct Robot {
  TeamAgent agent;
  AgentEndpoint endpoint;
  std::unique_ptr<ShapedChannel> channel;
  std::unique_ptr<PacketPath> path;
  Pose2 pose;
  Robot(RobotId r, Transport& transport, const Clock& clock, TeamBudgetLedger& ledger)
      : agent(config_of(r), 100 + static_cast<std::uint64_t>(r)),
        endpoint(agent),
        pose(start_of(r)) {
    ChannelConfig cc;
    cc.topic = "team";
    cc.team = kTeamNumber;
    cc.sender = static_cast<std::uint16_t>(r);
    channel = open_shaped_channel(transport, cc, ShaperProfile{}, clock, 7, &ledger);
    path = std::make_unique<PacketPath>(PacketPathConfig::for_agent(agent.config(), kEventMaxBytes),
                                        *channel, endpoint);
  }
  static AgentConfig config_of(RobotId r) {
    AgentConfig c;
    c.robot = r;
    c.team = kTeamNumber;
    c.team_size = kTeam;
    c.mode = CoordinationMode::tacit;
    c.match_duration = 120.0;
    c.team_budget = 600;  // plenty: what is measured is the repair, not the budget
    c.initial_pose = start_of(r);
    return c;
  }
};

/// A team at 10 Hz on a lossless radio; robots 2 and 3 walk so that they have news.
struct Run {
  ManualClock clock{0};
  InprocBus bus;
  std::unique_ptr<Transport> transport;
  TeamBudgetLedger ledger;
  std::vector<std::unique_ptr<Robot>> robots;
  std::optional<int> dropped_at;  ///< tick of the packet of robot 1 that robot 3 lost

  Run() {
    TransportConfig t;
    t.backend = "inproc";
    transport = make_transport(t, {&clock, &bus});
    for (RobotId r = 1; r <= kTeam; ++r)
      robots.push_back(std::make_unique<Robot>(r, *transport, clock, ledger));
  }

  /// Runs ticks [from, to). With `drop_at`, robot 3 misses the first packet robot 1 sends at or
  /// after that tick.
  void run(int from, int to, std::optional<int> drop_at = std::nullopt) {
    for (int k = from; k < to; ++k) {
      const double now = k * kTick;
      clock.set(static_cast<TimeNs>(k) * 100'000'000);
      for (auto& r : robots) r->channel->pump();
      for (auto& r : robots) r->path->receive(now);
      ShapedChannel& three = *robots[2]->channel;
      three.clear_reachability_overrides();  // the dropped packet was pumped above: hear again
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = *robots[i];
        // Robot 1 stands (it has nothing new to say: the next packets are the others', and they
        // relay its lost record); robots 2 and 3 walk at 0.4 and 0.6 m/s.
        r.pose.position.x += 0.02 * static_cast<double>(i == 0 ? 0 : i + 1);
        PerceptionFrame f;
        f.time = now;
        f.external_pose = ExternalPose{r.pose, 1.0};
        const AgentOutput out = r.agent.tick(now, f, GameState::playing, 0);
        if (!out.event_to_send) continue;
        if (i == 0 && drop_at && k >= *drop_at && !dropped_at) {
          three.set_reachable(1, false);  // robot 3's shaper drops this one at its next pump
          dropped_at = k;
        }
        r.path->send(*out.event_to_send, now);
      }
    }
  }
  const TeamTable& table(RobotId r) const {
    return robots[static_cast<std::size_t>(r - 1)]->agent.table();
  }
};

const TeammateModel* model_of(const TeamAgent& agent, RobotId robot) {
  for (const TeammateModel& m : agent.auction_teammates())
    if (m.robot == robot) return &m;
  return nullptr;
}

}  // namespace

TEST_CASE("a packet the shaper dropped to one receiver is repaired by the others' relays") {
  Run lossy;
  lossy.run(0, 100);  // 10 s: everyone has everyone's records
  // Robot 1's next packet is lost at robot 3 only (robot 1 may not send on the first tick).
  int k = 100;
  while (!lossy.dropped_at && k < 200) {
    lossy.run(k, k + 1, 100);
    ++k;
  }
  REQUIRE(lossy.dropped_at);
  const int t0 = *lossy.dropped_at;
  lossy.run(t0 + 1, t0 + 2);  // the tick in which the others take it
  const SharedRecord* at_2 = lossy.table(2).record(1);
  const SharedRecord* at_3 = lossy.table(3).record(1);
  REQUIRE(at_2);
  REQUIRE(at_3);
  REQUIRE(at_2->stamp == Approx(t0 * kTick).margin(0.011));  // robot 2 heard it
  REQUIRE(at_3->stamp < at_2->stamp);                        // robot 3 did not
  CHECK(lossy.robots[2]->channel->shaper_counters().partitioned == 1);

  // The next packets of robots 1 and 2 relay it: within 3 s robot 3 holds the same record.
  int repaired_at = -1;
  for (int k = t0 + 2; k < t0 + 32 && repaired_at < 0; ++k) {
    lossy.run(k, k + 1);
    const SharedRecord* r2 = lossy.table(2).record(1);
    const SharedRecord* r3 = lossy.table(3).record(1);
    if (r2 && r3 && *r2 == *r3 && r3->stamp >= t0 * kTick - 1e-9) repaired_at = k;
  }
  INFO("dropped at tick " << t0 << ", repaired at tick " << repaired_at);
  REQUIRE(repaired_at > 0);
  CHECK(lossy.table(3).counters().relays_applied >= 1);

  // Once that record is committed (the commit delay of a lossless team), robots 2 and 3 hold the
  // same shared model of robot 1, bit for bit: the bound is 0.
  const double commit = AgentParams{}.commit_delay + 0.2;
  lossy.run(repaired_at + 1, t0 + 1 + static_cast<int>(commit / kTick) + 1);
  const TeammateModel* m2 = model_of(lossy.robots[1]->agent, 1);
  const TeammateModel* m3 = model_of(lossy.robots[2]->agent, 1);
  REQUIRE(m2);
  REQUIRE(m3);
  CHECK(m3->last_event == m2->last_event);
  CHECK(m3->state.pose.position == m2->state.pose.position);
  CHECK(m3->state.pose.heading == m2->state.pose.heading);
  CHECK(m3->state.walk_target == m2->state.walk_target);
  CHECK(m3->state.role == m2->state.role);
  CHECK(lossy.robots[1]->agent.shared_inputs_digest() ==
        lossy.robots[2]->agent.shared_inputs_digest());
  const int end = t0 + 1 + static_cast<int>(commit / kTick) + 1;

  // No extra packet: the same run without the loss sends exactly as many.
  Run clean;
  clean.run(0, end);
  CHECK(lossy.ledger.used() == clean.ledger.used());
}

namespace {

TeamKey key_of(std::uint8_t first) {
  TeamKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i)
    k.bytes[i] = static_cast<std::uint8_t>(first + i);
  return k;
}

}  // namespace

TEST_CASE("with a team key a forged or replayed packet carrying a relay never reaches the table") {
  ManualClock clock(0);
  SystemClock counters;
  InprocBus bus;
  TransportConfig t;
  t.backend = "inproc";
  auto transport = make_transport(t, {&clock, &bus});
  const TeamKey key = key_of(1);
  auto channel_of = [&](std::uint16_t sender, const TeamKey& k) {
    ChannelConfig cc;
    cc.topic = "team";
    cc.team = kTeamNumber;
    cc.sender = sender;
    AuthChannelOptions o;
    o.team = kTeamNumber;
    o.sender = sender;
    return std::make_unique<AuthenticatedChannel>(transport->open_channel(cc), k, counters, o);
  };
  auto receiver = channel_of(1, key);
  TeamAgent agent(Robot::config_of(1), 1);
  AgentEndpoint endpoint(agent);
  PacketPath path(PacketPathConfig::for_agent(agent.config(), kMaxAuthenticatedPayload), *receiver,
                  endpoint);

  // Robot 2's genuine event relays a record of robot 3.
  TeamEvent e;
  e.sender = 2;
  e.stamp = 1.0;
  e.pose = start_of(2);
  SharedRecord relay;
  relay.origin = 3;
  relay.stamp = 0.9;
  relay.pose = start_of(3);
  e.relays = {relay};
  auto genuine = channel_of(2, key);
  REQUIRE(genuine->publish(encode_event(e, kMaxAuthenticatedPayload)) == TransportStatus::ok);
  path.receive(1.0);
  REQUIRE(agent.table().record(3));
  CHECK(agent.table().record(3)->pose.position == start_of(3).position);

  // A forger without the key claims a newer record of robot 3 in a relay: bad MAC, not applied.
  auto forger = channel_of(2, key_of(99));
  TeamEvent forged = e;
  forged.stamp = 1.5;
  forged.relays[0].stamp = 1.4;
  forged.relays[0].pose.position = {3.0, 3.0};
  REQUIRE(forger->publish(encode_event(forged, kMaxAuthenticatedPayload)) == TransportStatus::ok);
  path.receive(1.5);
  CHECK(agent.table().record(3)->pose.position == start_of(3).position);
  CHECK(receiver->auth_counters().rejected_bad_mac == 1);

  // The genuine packet replayed as it was (same counter and tag): rejected, counted, not applied
  // again.
  const std::uint64_t decoded = path.counters().events_decoded;
  TeamPacket replay;
  {
    // Capture robot 2's next genuine packet on a plain listener, then publish it twice.
    ChannelConfig cc;
    cc.topic = "team";
    cc.team = kTeamNumber;
    cc.sender = 9;
    auto listener = transport->open_channel(cc);
    TeamEvent next = e;
    next.stamp = 2.0;
    REQUIRE(genuine->publish(encode_event(next, kMaxAuthenticatedPayload)) == TransportStatus::ok);
    std::vector<ReceivedPacket> got;
    REQUIRE(listener->take(got) == 1);
    replay = got[0].packet;
    path.receive(2.0);  // the genuine copy
    REQUIRE(listener->publish_packet(replay) == TransportStatus::ok);
  }
  path.receive(2.1);
  CHECK(path.counters().events_decoded == decoded + 1);  // the genuine one only
  CHECK(receiver->auth_counters().rejected_duplicate + receiver->auth_counters().rejected_replay ==
        1);
}
