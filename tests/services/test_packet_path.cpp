// PacketPath on an inproc bus with a manual clock: what reaches the endpoint, what is rejected and
// under which cause, what counts for the budget, what send() publishes and tells the endpoint, and
// the discovery hold. Packets are built with the codec and published raw (publish_packet), so the
// test chooses team, sender and sequence number.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tacit/core/codec.hpp"
#include "tacit/netem/budget_ledger.hpp"
#include "tacit/packet_path/packet_path.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;

namespace {

constexpr std::uint16_t kTeam = 5;

/// Records everything the path hands it.
struct Recorder final : PacketEndpoint {
  struct Sent {
    TeamEvent event;
    bool accepted;
    double now;
  };
  std::vector<TeamEvent> events;
  std::vector<Sent> sent;
  int state_requests = 0;
  void on_event(const TeamEvent& event) override { events.push_back(event); }
  void on_event_sent(const TeamEvent& as_sent, bool accepted, double now) override {
    sent.push_back({as_sent, accepted, now});
  }
  void request_team_state() override { ++state_requests; }
  bool exchanges_hellos() const override { return false; }
};

PacketPathConfig config_3() {
  PacketPathConfig c;
  c.team = kTeam;
  c.robot = 1;
  c.team_size = 3;
  return c;
}

/// Robot 1 of a team of 3 on an inproc bus: `own` is its channel (what the path takes from and
/// publishes to), `raw` another channel on the topic for publishing packets as they are.
struct Rig {
  ManualClock clock;
  InprocBus bus;
  std::unique_ptr<Transport> transport;
  std::unique_ptr<Channel> own, raw;
  Recorder endpoint;
  TeamBudgetLedger ledger;
  std::unique_ptr<PacketPath> path;
  std::uint32_t next_sequence = 100;

  /// `own_sender`: the sender id the own channel stamps (and whose echo it drops itself).
  explicit Rig(const PacketPathConfig& config = config_3(), bool with_ledger = false,
               std::uint16_t own_sender = 1) {
    TransportConfig t;
    t.backend = "inproc";
    transport = make_transport(t, {&clock, &bus});
    own = open(own_sender);
    raw = open(2);
    path = std::make_unique<PacketPath>(config, *own, endpoint, with_ledger ? &ledger : nullptr);
  }
  std::unique_ptr<Channel> open(std::uint16_t sender) {
    ChannelConfig c;
    c.topic = "team";
    c.team = kTeam;
    c.sender = sender;
    return transport->open_channel(c);
  }
  /// Publishes `payload` as a packet of (team, sender) with a fresh sequence number.
  void publish(std::uint16_t sender, const std::vector<std::uint8_t>& payload,
               std::uint16_t team = kTeam) {
    publish_numbered(sender, next_sequence++, payload, team);
  }
  void publish_numbered(std::uint16_t sender, std::uint32_t sequence,
                        const std::vector<std::uint8_t>& payload, std::uint16_t team = kTeam) {
    REQUIRE(raw->publish_packet(make_team_packet(team, sender, sequence, clock.now_ns(),
                                                 payload)) == TransportStatus::ok);
  }
  const PacketPathCounters& counters() const { return path->counters(); }
  std::uint64_t rejects(const std::string& cause) const {
    const auto it = counters().rejects.find(cause);
    return it == counters().rejects.end() ? 0 : it->second;
  }
};

/// A teammate's event stamped `stamp` (values off the codec's grid: the decoded one differs).
TeamEvent event_from(RobotId sender, double stamp) {
  TeamEvent e;
  e.sender = sender;
  e.stamp = stamp;
  e.reasons = kReasonPeriodic;
  e.pose = {{1.234567, -0.512345}, 0.3};
  e.pose_confidence = 0.77;
  e.walk_target = {0.5, 0.25};
  e.role = 3;
  e.ball_valid = true;
  e.ball_position = {2.004, 1.001};
  e.ball_confidence = 0.9;
  e.counter = 4;
  return e;
}

SharedRecord record(RobotId origin, double stamp) {
  SharedRecord r;
  r.origin = origin;
  r.counter = 2;
  r.stamp = stamp;
  r.pose = {{-1.0, 0.5}, 0.0};
  r.role = 1;
  return r;
}

std::vector<std::uint8_t> payload(const TeamEvent& e) {
  return encode_event(e);
}

}  // namespace

TEST_CASE("packet path: a teammate's event reaches the endpoint as decoded") {
  Rig rig;
  const TeamEvent e = event_from(2, 10.0);
  rig.publish(2, payload(e));
  rig.path->receive(10.0);
  REQUIRE(rig.endpoint.events.size() == 1);
  const TeamEvent& got = rig.endpoint.events[0];
  const TeamEvent expected = quantize_event(e);
  CHECK(got.sender == 2);
  CHECK(got.stamp == expected.stamp);
  CHECK(got.pose == expected.pose);
  CHECK(got.ball_position == expected.ball_position);
  CHECK(encode_event(got) == payload(e));
  const PacketPathCounters& c = rig.counters();
  CHECK(c.packets_taken == 1);
  CHECK(c.events_decoded == 1);
  CHECK(c.budget_heard == 0);  // no ledger
  CHECK(c.rejects.empty());
  CHECK(c.relay_rejects == 0);
  CHECK(c.heard_from == std::set<int>{2});
  CHECK(c.last_heard.at(2) == 10.0);
  CHECK(rig.path->unheard_teammates() == "3");
}

TEST_CASE("packet path: packets of another team are rejected as other_team") {
  Rig rig;
  rig.publish(2, payload(event_from(2, 10.0)), 6);
  rig.publish(2, payload(event_from(2, 10.0)), 0);
  rig.path->receive(10.0);
  CHECK(rig.endpoint.events.empty());
  CHECK(rig.rejects("other_team") == 2);
  CHECK(rig.counters().rejects.size() == 1);
  CHECK(rig.counters().packets_taken == 2);
  CHECK(rig.counters().events_decoded == 0);
  CHECK(rig.counters().heard_from.empty());
}

TEST_CASE("packet path: sender 0 and senders above team_size are unexpected_sender") {
  Rig rig;
  for (std::uint16_t sender : {0, 4, 31, 65535}) {
    TeamEvent e = event_from(2, 10.0);
    rig.publish(sender, payload(e));
  }
  rig.path->receive(10.0);
  CHECK(rig.endpoint.events.empty());
  CHECK(rig.rejects("unexpected_sender") == 4);
  CHECK(rig.counters().rejects.size() == 1);
  CHECK(rig.counters().events_decoded == 0);
}

TEST_CASE("packet path: a packet that claims the own robot id is unexpected_sender") {
  // The inproc channel drops the echo of its own (team, sender) itself; stamped with another id,
  // it lets a packet claiming robot 1 through (a forger, or a second robot with our number).
  Rig rig(config_3(), false, 9);
  TeamEvent e = event_from(1, 10.0);
  rig.publish(1, payload(e));
  rig.path->receive(10.0);
  CHECK(rig.counters().packets_taken == 1);
  CHECK(rig.endpoint.events.empty());
  CHECK(rig.rejects("unexpected_sender") == 1);
}

TEST_CASE("packet path: invented senders never occupy the sequence filter") {
  // The filter holds team_size senders. 1000 packets of 1000 invented ids must not fill it.
  Rig rig;
  const std::vector<std::uint8_t> p = payload(event_from(2, 10.0));
  for (int k = 0; k < 1000; ++k) rig.publish(static_cast<std::uint16_t>(k == 0 ? 0 : 3 + k), p);
  rig.path->receive(10.0);
  CHECK(rig.rejects("unexpected_sender") == 1000);
  rig.publish(2, payload(event_from(2, 10.0)));
  rig.publish(3, payload(event_from(3, 10.0)));
  rig.path->receive(10.0);
  REQUIRE(rig.endpoint.events.size() == 2);
  CHECK(rig.endpoint.events[0].sender == 2);
  CHECK(rig.endpoint.events[1].sender == 3);
  CHECK(rig.rejects("duplicate") == 0);
  CHECK(rig.counters().rejects.size() == 1);
  CHECK(rig.path->unheard_teammates().empty());
}

TEST_CASE("packet path: a packet seen already (same sequence) is a duplicate") {
  Rig rig;
  const std::vector<std::uint8_t> p = payload(event_from(2, 10.0));
  rig.publish_numbered(2, 7, p);
  rig.publish_numbered(2, 7, p);
  rig.path->receive(10.0);
  CHECK(rig.endpoint.events.size() == 1);
  CHECK(rig.rejects("duplicate") == 1);
  rig.publish_numbered(2, 7, p);  // again, one tick later
  rig.publish_numbered(2, 8, p);  // the next number: a new packet (same payload)
  rig.publish_numbered(3, 7, payload(event_from(3, 10.0)));  // another sender's 7
  rig.path->receive(10.1);
  CHECK(rig.endpoint.events.size() == 3);
  CHECK(rig.rejects("duplicate") == 2);
  CHECK(rig.counters().events_decoded == 3);
}

TEST_CASE("packet path: undecodable payloads are rejected by the decode status name") {
  Rig rig;
  const std::vector<std::uint8_t> good = payload(event_from(2, 10.0));
  std::vector<std::uint8_t> bad_version = good;
  bad_version[0] = 1;
  std::vector<std::uint8_t> trailing = good;
  trailing.push_back(0);
  std::vector<std::uint8_t> truncated = good;
  truncated.resize(kEventStreamOffset + 2);
  const std::vector<std::uint8_t> empty;
  const std::vector<std::uint8_t> garbage(40, 0xFF);
  struct Case {
    const std::vector<std::uint8_t>* bytes;
    const char* status;
  };
  const std::vector<Case> cases = {{&bad_version, "bad_version"},
                                   {&trailing, "trailing_bytes"},
                                   {&truncated, "truncated"},
                                   {&empty, "truncated"},
                                   {&garbage, "bad_version"}};
  for (const Case& c : cases) {
    REQUIRE(to_string(decode_event(*c.bytes).status) == c.status);
    rig.publish(2, *c.bytes);
  }
  rig.path->receive(10.0);
  CHECK(rig.endpoint.events.empty());
  CHECK(rig.rejects("bad_version") == 2);
  CHECK(rig.rejects("trailing_bytes") == 1);
  CHECK(rig.rejects("truncated") == 2);
  CHECK(rig.counters().rejects.size() == 3);
  CHECK(rig.counters().events_decoded == 0);
  CHECK(rig.counters().heard_from.empty());
  // The payload's own sender byte must be the packet's sender.
  rig.publish(2, payload(event_from(3, 10.0)));
  rig.path->receive(10.0);
  CHECK(rig.endpoint.events.empty());
  CHECK(rig.rejects("sender_mismatch") == 1);
}

TEST_CASE(
    "packet path: events stamped more than max_lead_s ahead or max_lag_s behind now are refused") {
  Rig rig;  // max_lead_s 2, max_lag_s 30
  const double now = 100.0;
  rig.publish(2, payload(event_from(2, 101.9)));  // ahead, within the lead
  rig.publish(2, payload(event_from(2, 102.1)));  // too far ahead
  rig.publish(2, payload(event_from(2, 70.1)));   // behind, within the lag
  rig.publish(2, payload(event_from(2, 69.9)));   // too old
  rig.publish(3, payload(event_from(3, 250.0)));
  rig.path->receive(now);
  REQUIRE(rig.endpoint.events.size() == 2);
  CHECK(rig.endpoint.events[0].stamp == Approx(101.9));
  CHECK(rig.endpoint.events[1].stamp == Approx(70.1));
  CHECK(rig.rejects("stamp_window") == 3);
  CHECK(rig.counters().heard_from == std::set<int>{2});
  // Other windows from the config.
  PacketPathConfig c = config_3();
  c.max_lead_s = 0.0;
  c.max_lag_s = 1.0;
  Rig tight(c);
  tight.publish(2, payload(event_from(2, 100.0)));
  tight.publish(2, payload(event_from(2, 100.01)));
  tight.publish(2, payload(event_from(2, 99.5)));
  tight.publish(2, payload(event_from(2, 98.9)));
  tight.path->receive(now);
  CHECK(tight.endpoint.events.size() == 2);
  CHECK(tight.rejects("stamp_window") == 2);
}

TEST_CASE("packet path: rejected packets move neither the duplicate window nor the loss estimate") {
  Rig rig;
  // Robot 2's genuine packets 100..109, then its packet 105 replayed: a duplicate.
  for (std::uint32_t k = 0; k < 10; ++k)
    rig.publish_numbered(2, 100 + k, payload(event_from(2, 10.0 + 0.1 * k)));
  rig.path->receive(11.0);
  REQUIRE(rig.endpoint.events.size() == 10);
  CHECK(rig.path->receive_loss() == 0.0);
  // Garbage with robot 2's id and far-away sequence numbers (each would be "ahead" by
  // thousands, or "behind" the window: a restart), an event of robot 2 stamped far in the
  // future, and one whose sender byte is robot 3's.
  std::vector<std::uint8_t> garbage(40, 0xFF);
  for (std::uint32_t k = 0; k < 20; ++k) rig.publish_numbered(2, 5000 + 977 * k, garbage);
  rig.publish_numbered(2, 90000, payload(event_from(2, 500.0)));
  rig.publish_numbered(2, 3, payload(event_from(3, 11.0)));
  rig.path->receive(11.1);
  CHECK(rig.endpoint.events.size() == 10);
  CHECK(rig.rejects("stamp_window") == 1);
  CHECK(rig.rejects("sender_mismatch") == 1);
  CHECK(rig.path->receive_loss() == 0.0);  // no sequence gap counted
  CHECK(rig.counters().sender_restarts == 0);
  // The replay of 105 is still a duplicate; robot 2's next genuine packet (110) is accepted and
  // shows no loss.
  rig.publish_numbered(2, 105, payload(event_from(2, 10.5)));
  rig.publish_numbered(2, 110, payload(event_from(2, 11.2)));
  rig.path->receive(11.2);
  CHECK(rig.rejects("duplicate") == 1);
  REQUIRE(rig.endpoint.events.size() == 11);
  CHECK(rig.endpoint.events.back().stamp == Approx(11.2));
  CHECK(rig.path->receive_loss() == 0.0);
  CHECK(rig.counters().sender_restarts == 0);
  // Robot 2's old payload renumbered far ahead (a replay no filter without a key can refuse) and
  // the same payload behind the window (taken as a restart): the event is not newer than the
  // newest heard, so the next genuine packet still shows no loss.
  rig.publish_numbered(2, 60000, payload(event_from(2, 10.3)));
  rig.publish_numbered(2, 1, payload(event_from(2, 10.4)));
  rig.path->receive(11.3);
  rig.publish_numbered(2, 111, payload(event_from(2, 11.3)));
  rig.path->receive(11.4);
  CHECK(rig.endpoint.events.back().stamp == Approx(11.3));
  CHECK(rig.path->receive_loss() == 0.0);
}

TEST_CASE("packet path: the loss estimate starts at the assumed loss and follows the gaps") {
  PacketPathConfig c = config_3();
  c.assumed_loss = 0.06;
  Rig rig(c);
  CHECK(rig.path->receive_loss() == Approx(0.06));  // nothing measured yet
  // Ten packets of robot 2 without a gap: the prior's weight falls by kLossMemory per packet.
  for (std::uint32_t k = 0; k < 10; ++k)
    rig.publish_numbered(2, 100 + k, payload(event_from(2, 10.0 + 0.1 * k)));
  rig.path->receive(11.0);
  const double after_ten = 0.06 * std::pow(PacketPath::kLossMemory, 10);
  CHECK(rig.path->receive_loss() == Approx(after_ten));
  // Two packets lost (112 follows 109): the estimate rises by what a memory of packets with two
  // losses in it gives.
  rig.publish_numbered(2, 112, payload(event_from(2, 11.1)));
  rig.path->receive(11.2);
  CHECK(rig.path->receive_loss() > after_ten + 0.05);
  // A config outside [0, 1] is refused.
  c.assumed_loss = 1.5;
  CHECK_THROWS_AS(c.validate(), std::invalid_argument);
  c.assumed_loss = -0.1;
  CHECK_THROWS_AS(c.validate(), std::invalid_argument);
  // The agent's settings carry it.
  AgentConfig agent;
  agent.params.assumed_loss = 0.2;
  CHECK(PacketPathConfig::for_agent(agent, kEventMaxBytes).assumed_loss == 0.2);
}

TEST_CASE("packet path: relays of a foreign origin or stamped ahead are removed from the event") {
  Rig rig;
  const double now = 100.0;
  TeamEvent e = event_from(2, now);
  e.relays = {record(1, 99.0), record(3, now + 5.0), record(4, 99.0), record(7, 98.0)};
  const TeamEvent sent = quantize_event(e);
  REQUIRE(sent.relays.size() == 4);  // the codec carries them all
  rig.publish(2, payload(e));
  TeamEvent f = event_from(3, now);
  f.relays = {record(2, now + 1.9)};  // ahead, within the lead: kept
  rig.publish(3, payload(f));
  rig.path->receive(now);
  REQUIRE(rig.endpoint.events.size() == 2);
  REQUIRE(rig.endpoint.events[0].relays.size() == 1);
  CHECK(rig.endpoint.events[0].relays[0] == sent.relays[0]);
  REQUIRE(rig.endpoint.events[1].relays.size() == 1);
  CHECK(rig.endpoint.events[1].relays[0].origin == 2);
  CHECK(rig.counters().relay_rejects == 3);
  CHECK(rig.counters().events_decoded == 2);
  CHECK(rig.counters().rejects.empty());
}

TEST_CASE("packet path: the heard ledger counts accepted events only") {
  Rig rig(config_3(), true);
  const double now = 50.0;
  rig.publish(2, payload(event_from(2, now)));              // accepted
  rig.publish(2, {0xFF, 0x00, 0x01});                       // garbage
  rig.publish(2, payload(event_from(2, now)), 9);           // other team
  rig.publish(9, payload(event_from(2, now)));              // not a teammate
  rig.publish_numbered(3, 1, payload(event_from(3, now)));  // accepted
  rig.publish_numbered(3, 1, payload(event_from(3, now)));  // duplicate
  rig.publish(3, payload(event_from(3, now + 10.0)));       // stamp window
  rig.publish(3, payload(event_from(2, now)));              // sender byte differs
  rig.path->receive(now);
  CHECK(rig.endpoint.events.size() == 2);
  CHECK(rig.counters().packets_taken == 8);
  CHECK(rig.ledger.heard() == 2);
  CHECK(rig.ledger.used() == 2);
  CHECK(rig.counters().budget_heard == 2);
  std::uint64_t rejected = 0;
  for (const auto& [cause, n] : rig.counters().rejects) rejected += n;
  CHECK(rejected == 6);
  // Garbage only: nothing changes.
  rig.publish(2, {});
  rig.publish(3, std::vector<std::uint8_t>(kEventMaxBytes, 0x02));
  rig.path->receive(now + 0.1);
  CHECK(rig.ledger.used() == 2);
  CHECK(rig.counters().budget_heard == 2);
}

TEST_CASE("packet path: send() publishes and tells the endpoint the event as decoded") {
  Rig rig;
  std::unique_ptr<Channel> third = rig.open(3);  // every teammate matched: no discovery hold
  TeamEvent e = event_from(1, 20.0);
  rig.path->receive(20.0);
  rig.path->send(e, 20.0);
  REQUIRE(rig.endpoint.sent.size() == 1);
  const Recorder::Sent& s = rig.endpoint.sent[0];
  CHECK(s.accepted);
  CHECK(s.now == 20.0);
  const TeamEvent q = quantize_event(e);
  CHECK(s.event.pose == q.pose);
  CHECK(s.event.pose.position.x != e.pose.position.x);  // quantised: 1.23, not 1.234567
  CHECK(s.event.ball_position == q.ball_position);
  CHECK(encode_event(s.event) == encode_event(e));
  CHECK(rig.counters().events_published == 1);
  CHECK(rig.counters().encode_errors == 0);
  CHECK(rig.counters().sends_held_for_discovery == 0);
  std::vector<ReceivedPacket> got;
  REQUIRE(rig.raw->take(got) == 1);
  CHECK(got[0].packet.team == kTeam);
  CHECK(got[0].packet.sender == 1);
  CHECK(got[0].packet.payload == encode_event(e));
  REQUIRE(third->take(got) == 1);
}

TEST_CASE("packet path: send() encodes at max_payload and reports what fits") {
  PacketPathConfig c = config_3();
  c.max_payload = 40;
  Rig rig(c);
  std::unique_ptr<Channel> third = rig.open(3);
  TeamEvent e = event_from(1, 20.0);
  for (int k = 0; k < 10; ++k) e.obstacles.push_back({{0.1 * k, -1.0}, 0.5, 0.1 * k});
  rig.path->receive(20.0);
  rig.path->send(e, 20.0);
  REQUIRE(rig.endpoint.sent.size() == 1);
  CHECK(rig.endpoint.sent[0].accepted);
  const TeamEvent q = quantize_event(e, 40);
  CHECK(rig.endpoint.sent[0].event.obstacles.size() == q.obstacles.size());
  CHECK(q.obstacles.size() < e.obstacles.size());
  std::vector<ReceivedPacket> got;
  REQUIRE(rig.raw->take(got) == 1);
  CHECK(got[0].packet.payload.size() <= 40);
  CHECK(got[0].packet.payload == encode_event(e, 40));
}

TEST_CASE("packet path: an event the codec refuses is an encode error and not sent") {
  Rig rig;
  std::unique_ptr<Channel> third = rig.open(3);
  rig.path->receive(20.0);
  TeamEvent nan_pose = event_from(1, 20.0);
  nan_pose.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  TeamEvent bad_role = event_from(1, 20.0);
  bad_role.role = 15;
  rig.path->send(nan_pose, 20.0);
  rig.path->send(bad_role, 20.0);
  REQUIRE(rig.endpoint.sent.size() == 2);
  CHECK_FALSE(rig.endpoint.sent[0].accepted);
  CHECK(std::isnan(rig.endpoint.sent[0].event.pose.position.x));  // the event as given
  CHECK_FALSE(rig.endpoint.sent[1].accepted);
  CHECK(rig.endpoint.sent[1].event.role == 15);
  CHECK(rig.counters().encode_errors == 2);
  CHECK(rig.counters().events_published == 0);
  std::vector<ReceivedPacket> got;
  CHECK(rig.raw->take(got) == 0);
  // The path goes on: the next good event is sent.
  rig.path->send(event_from(1, 20.1), 20.1);
  CHECK(rig.endpoint.sent.back().accepted);
  CHECK(rig.counters().events_published == 1);
}

TEST_CASE("packet path: without every teammate matched sends are held until the grace time") {
  Rig rig;  // robots 1 and 2 on the bus: one of the two teammates missing
  const TeamEvent e = event_from(1, 0.0);
  for (double t : {0.0, 1.0, 2.9}) {
    rig.path->receive(t);
    rig.path->send(e, t);
  }
  REQUIRE(rig.endpoint.sent.size() == 3);
  for (const Recorder::Sent& s : rig.endpoint.sent) {
    CHECK_FALSE(s.accepted);
    CHECK(s.event.pose.position.x == e.pose.position.x);  // held: the event as given
  }
  CHECK(rig.counters().sends_held_for_discovery == 3);
  CHECK(rig.counters().events_published == 0);
  std::vector<ReceivedPacket> got;
  CHECK(rig.raw->take(got) == 0);
  rig.path->receive(kDiscoveryGraceSeconds);
  rig.path->send(e, kDiscoveryGraceSeconds);
  CHECK(rig.endpoint.sent.back().accepted);
  CHECK(rig.counters().events_published == 1);
  CHECK(rig.counters().sends_held_for_discovery == 3);
  CHECK(rig.raw->take(got) == 1);
}

TEST_CASE("packet path: with every teammate matched sends wait the settle time") {
  PacketPathConfig c = config_3();
  c.discovery_settle_s = 1.0;
  Rig rig(c);
  std::unique_ptr<Channel> third = rig.open(3);
  const TeamEvent e = event_from(1, 10.0);
  rig.path->receive(10.0);  // all matched since 10
  rig.path->send(e, 10.0);
  rig.path->receive(10.5);
  rig.path->send(e, 10.5);
  rig.path->receive(11.0);
  rig.path->send(e, 11.0);
  REQUIRE(rig.endpoint.sent.size() == 3);
  CHECK_FALSE(rig.endpoint.sent[0].accepted);
  CHECK_FALSE(rig.endpoint.sent[1].accepted);
  CHECK(rig.endpoint.sent[2].accepted);
  CHECK(rig.counters().sends_held_for_discovery == 2);
  CHECK(rig.counters().events_published == 1);
}

TEST_CASE("packet path: a teammate leaving before the settle time restarts the wait") {
  PacketPathConfig c = config_3();
  c.discovery_settle_s = 1.0;
  Rig rig(c);
  std::unique_ptr<Channel> third = rig.open(3);
  const TeamEvent e = event_from(1, 0.0);
  rig.path->receive(0.0);
  rig.path->send(e, 0.0);
  third->close();
  rig.path->receive(0.5);  // robot 3 gone: not all matched
  rig.path->send(e, 0.5);
  rig.path->receive(1.5);
  rig.path->send(e, 1.5);
  CHECK(rig.counters().sends_held_for_discovery == 3);
  rig.path->receive(kDiscoveryGraceSeconds);  // the grace time ends the hold regardless
  rig.path->send(e, kDiscoveryGraceSeconds);
  CHECK(rig.endpoint.sent.back().accepted);
  CHECK(rig.counters().events_published == 1);
}

TEST_CASE("packet path: a negative settle time counts as 0") {
  PacketPathConfig c = config_3();
  c.discovery_settle_s = 5.0;
  Rig rig(c);
  std::unique_ptr<Channel> third = rig.open(3);
  rig.path->set_discovery_settle(-2.0);
  CHECK(rig.path->config().discovery_settle_s == 0.0);
  rig.path->receive(0.0);
  rig.path->send(event_from(1, 0.0), 0.0);
  CHECK(rig.endpoint.sent.back().accepted);
  CHECK(rig.counters().sends_held_for_discovery == 0);
}

TEST_CASE("packet path: a bad config is refused naming the field") {
  const auto message = [](const PacketPathConfig& c) -> std::string {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  CHECK(message(config_3()) == "");
  PacketPathConfig c = config_3();
  c.robot = 4;
  CHECK(message(c).find("robot") != std::string::npos);
  c = config_3();
  c.team_size = 32;
  c.robot = 1;
  CHECK(message(c).find("team_size") != std::string::npos);
  c = config_3();
  c.max_payload = kEventMinBytes - 1;
  CHECK(message(c).find("max_payload") != std::string::npos);
  c = config_3();
  c.max_lead_s = -0.1;
  CHECK(message(c).find("max_lead_s") != std::string::npos);
  c = config_3();
  c.max_lag_s = std::numeric_limits<double>::infinity();
  CHECK(message(c).find("max_lag_s") != std::string::npos);
  c = config_3();
  c.discovery_settle_s = -1.0;
  CHECK(message(c).find("discovery_settle_s") != std::string::npos);
  ManualClock clock;
  InprocBus bus;
  TransportConfig t;
  t.backend = "inproc";
  auto transport = make_transport(t, {&clock, &bus});
  auto channel = transport->open_channel(ChannelConfig{});
  Recorder endpoint;
  c = config_3();
  c.robot = 0;
  CHECK_THROWS_AS(PacketPath(c, *channel, endpoint), std::invalid_argument);
}
