#include <catch2/catch.hpp>

#include <bit>
#include <thread>
#include <vector>

#include "netem_test_util.hpp"

using namespace tacit;
using namespace tacit::test;

TEST_CASE("a clean shaper passes packets through / stamped with identity and time") {
  ShapedTeam team(3, ShaperProfile{});
  team.clock.set(7 * kMs);
  REQUIRE(team.robot(1).publish(payload_of(1)) == TransportStatus::ok);
  REQUIRE(team.robot(1).publish(payload_of(2)) == TransportStatus::ok);
  const auto got = team.take(2);
  REQUIRE(got.size() == 2);
  CHECK(got[0].packet.team == 7);
  CHECK(got[0].packet.sender == 1);
  CHECK(got[0].packet.sequence == 0);
  CHECK(got[1].packet.sequence == 1);
  CHECK(got[0].packet.send_stamp_ns == 7 * kMs);
  CHECK(got[0].receive_stamp_ns == 7 * kMs);
  CHECK(got[0].packet.payload == payload_of(1));
  CHECK(got[0].packet.flags == 0);
  CHECK(team.take(3).size() == 2);
  CHECK(team.take(1).empty());
  CHECK(team.robot(1).backend_name() == "netem(inproc)");
  CHECK(team.robot(1).matched_peers() == 2);
  const ShaperCounters rx = team.robot(2).shaper_counters();
  CHECK(rx.received == 2);
  CHECK(rx.delivered == 2);
  CHECK(rx.delayed == 0);
  CHECK(team.robot(2).counters().received == 2);
}

TEST_CASE("oversized payloads are refused or truncated with the flag / by policy") {
  const std::vector<std::uint8_t> big(200, 0xAB);
  SECTION("refuse") {
    ShapedTeam team(2, ShaperProfile{});
    CHECK(team.robot(1).publish(big) == TransportStatus::payload_too_large);
    CHECK(team.robot(1).shaper_counters().refused_too_large == 1);
    CHECK(team.robot(1).budget_used() == 0);
    CHECK(team.take(2).empty());
  }
  SECTION("truncate") {
    ShaperProfile p;
    p.size.limit_bytes = 100;
    p.size.oversize = OversizePolicy::truncate;
    ShapedTeam team(2, p);
    CHECK(team.robot(1).publish(big) == TransportStatus::ok);
    CHECK(team.robot(1).publish(payload_of(0, 100)) == TransportStatus::ok);
    const auto got = team.take(2);
    REQUIRE(got.size() == 2);
    CHECK(got[0].packet.payload.size() == 100);
    CHECK((got[0].packet.flags & kPacketTruncated) != 0);
    CHECK(got[0].packet.payload == std::vector<std::uint8_t>(100, 0xAB));
    CHECK(got[1].packet.flags == 0);  // exactly at the limit: untouched
    CHECK(team.robot(1).shaper_counters().truncated == 1);
  }
}

TEST_CASE("duplicate and corrupt rates are within 1 % on 100k packets") {
  ShaperProfile p = unlimited_profile();
  p.impairments.duplicate_probability = 0.1;
  p.impairments.corrupt_probability = 0.05;
  ShapedTeam team(2, p);
  const std::size_t n = 100'000;
  std::size_t copies = 0, corrupted = 0, one_bit = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto sent = payload_of(static_cast<std::uint32_t>(i), 32);
    REQUIRE(team.robot(1).publish(sent) == TransportStatus::ok);
    for (const auto& rp : team.take(2)) {
      ++copies;
      REQUIRE(rp.packet.payload.size() == sent.size());
      int flipped = 0;
      for (std::size_t k = 0; k < sent.size(); ++k)
        flipped += std::popcount(static_cast<unsigned>(rp.packet.payload[k] ^ sent[k]));
      if (flipped > 0) ++corrupted;
      if (flipped == 1) ++one_bit;
    }
  }
  const ShaperCounters c = team.robot(2).shaper_counters();
  CHECK(static_cast<double>(copies - n) / n == Approx(0.1).margin(0.01));
  CHECK(c.duplicated == copies - n);
  CHECK(static_cast<double>(corrupted) / static_cast<double>(copies) == Approx(0.05).margin(0.01));
  CHECK(one_bit == corrupted);  // netem flips exactly one bit
  CHECK(c.corrupted == corrupted);
  CHECK(c.delivered == copies);
}

TEST_CASE("partitions: the profile matrix is applied per robot row / overrides live") {
  ShaperProfile p;
  p.impairments.partitions = {{1, 2}};  // robot 2 does not hear robot 1
  ShapedTeam team(3, p);
  REQUIRE(team.robot(1).publish(payload_of(0)) == TransportStatus::ok);
  CHECK(team.take(2).empty());
  CHECK(team.take(3).size() == 1);  // robot 3's row has no cut
  CHECK(team.robot(2).shaper_counters().partitioned == 1);
  CHECK_FALSE(team.robot(2).is_reachable(1));
  CHECK(team.robot(1).is_reachable(2));  // one-way cut: 1 still hears 2

  team.robot(2).set_reachable(1, true);  // override the profile while running
  REQUIRE(team.robot(1).publish(payload_of(1)) == TransportStatus::ok);
  CHECK(team.take(2).size() == 1);
  CHECK(team.take(3).size() == 1);
  team.robot(3).set_reachable(1, false);
  REQUIRE(team.robot(1).publish(payload_of(2)) == TransportStatus::ok);
  CHECK(team.take(3).empty());
  CHECK(team.take(2).size() == 1);
  team.robot(2).clear_reachability_overrides();
  REQUIRE(team.robot(1).publish(payload_of(3)) == TransportStatus::ok);
  CHECK(team.take(2).empty());
  // The budget still counts packets robot 2 could not hear only at the sender.
  CHECK(team.robot(1).budget_used() == 4);
}

TEST_CASE("phases run on the shaper's own time line: clean / blackout / degraded") {
  const ShaperProfile p = parse_shaper_profile(R"(
budget: {enabled: false}
phases:
  - {start_s: 60, loss: {model: bernoulli, probability: 1.0}}
  - {start_s: 90, loss: {model: bernoulli, probability: 0.4}}
)",
                                               "inline");
  ShapedTeam fresh(2, p);  // shapers start at t = 0
  std::size_t in_clean = 0, in_blackout = 0, in_degraded = 0;
  const std::size_t per_phase = 20'000;
  for (std::size_t i = 0; i < 3 * per_phase; ++i) {
    // 20k packets in each phase: [0, 60), [60, 90), [90, 150) seconds.
    const std::size_t phase = i / per_phase;
    const TimeNs base = phase == 0 ? 0 : phase == 1 ? 60 * kSec : 90 * kSec;
    const TimeNs span = phase == 1 ? 30 * kSec : 60 * kSec;
    fresh.clock.set(base +
                    static_cast<TimeNs>(i % per_phase) * (span / static_cast<TimeNs>(per_phase)));
    REQUIRE(fresh.robot(1).publish(payload_of(static_cast<std::uint32_t>(i))) ==
            TransportStatus::ok);
    const std::size_t got = fresh.take(2).size();
    (phase == 0 ? in_clean : phase == 1 ? in_blackout : in_degraded) += got;
  }
  CHECK(in_clean == per_phase);
  CHECK(in_blackout == 0);
  CHECK(static_cast<double>(in_degraded) / per_phase == Approx(0.6).margin(0.01));
  CHECK(fresh.robot(2).current_phase() == 1);
}

TEST_CASE("phase times count from the shaper's first clock reading") {
  ShaperProfile p = unlimited_profile();
  ShaperPhase blackout;
  blackout.start_ns = 10 * kSec;
  LossParams all;
  all.model = LossModel::bernoulli;
  all.probability = 1.0;
  blackout.loss = all;
  p.phases.push_back(blackout);
  ManualClock clock(1000 * kSec);  // the process has been running for a while
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto transport = make_transport(cfg, {&clock, &bus});
  ChannelConfig a, b;
  a.sender = 1;
  b.sender = 2;
  auto tx = open_shaped_channel(*transport, a, p, clock, 3);
  auto rx = open_shaped_channel(*transport, b, p, clock, 3);
  CHECK(rx->start_ns() == 1000 * kSec);
  CHECK(rx->current_phase() == -1);
  std::vector<ReceivedPacket> got;
  REQUIRE(tx->publish(payload_of(0)) == TransportStatus::ok);
  CHECK(rx->take(got) == 1);
  clock.set(1010 * kSec);
  CHECK(rx->current_phase() == 0);
  REQUIRE(tx->publish(payload_of(1)) == TransportStatus::ok);
  CHECK(rx->take(got) == 0);
}

namespace {

struct Trace {
  std::vector<std::uint32_t> sequences;
  std::vector<TimeNs> stamps;
  std::vector<std::vector<std::uint8_t>> payloads;
  bool operator==(const Trace&) const = default;
};

/// A busy impaired run: every stage on, 4 robots; robot 2's delivered sequence.
Trace impaired_run(std::uint64_t seed, bool with_duplicates = true) {
  ShaperProfile p = unlimited_profile();
  p.impairments.loss.model = LossModel::gilbert_elliott;
  p.impairments.loss.gilbert_elliott = {0.05, 0.3, 0.9, 0.02};
  p.impairments.delay = {5 * kMs, 3 * kMs, DelayDistribution::normal, 3.0, true};
  p.impairments.duplicate_probability = with_duplicates ? 0.05 : 0.0;
  p.impairments.corrupt_probability = 0.02;
  ShapedTeam team(4, p, seed);
  Trace t;
  auto collect = [&t](const std::vector<ReceivedPacket>& got) {
    for (const auto& rp : got) {
      t.sequences.push_back(rp.packet.sequence * 8 + rp.packet.sender);
      t.stamps.push_back(rp.receive_stamp_ns);
      t.payloads.push_back(rp.packet.payload);
    }
  };
  for (int i = 0; i < 3000; ++i) {
    team.clock.advance(kMs);
    for (std::size_t r : {1u, 3u, 4u})
      REQUIRE(team.robot(r).publish(payload_of(i)) == TransportStatus::ok);
    collect(team.take(2));
  }
  team.clock.advance(kSec);  // let the last delayed packets out
  collect(team.take(2));
  return t;
}

}  // namespace

TEST_CASE(
    "determinism - the same seed gives the same delivered sequence and another seed another") {
  const Trace a = impaired_run(1234);
  const Trace b = impaired_run(1234);
  const Trace c = impaired_run(1235);
  REQUIRE(a.sequences.size() > 1000);
  CHECK(a == b);
  CHECK_FALSE(a == c);
}

TEST_CASE("stages draw from independent streams: duplicates do not change loss decisions") {
  auto unique_arrivals = [](const Trace& t) {
    std::vector<std::uint32_t> s = t.sequences;
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    return s;
  };
  const Trace with = impaired_run(77, true);
  const Trace without = impaired_run(77, false);
  CHECK(with.sequences.size() > without.sequences.size());
  const auto a = unique_arrivals(with), b = unique_arrivals(without);
  std::vector<std::uint32_t> diff;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(diff));
  CAPTURE(diff);
  CHECK(a == b);
}

TEST_CASE("robots with the same seed still lose independently (identity is mixed in)") {
  ShaperProfile p = unlimited_profile();
  p.impairments.loss.model = LossModel::bernoulli;
  p.impairments.loss.probability = 0.5;
  ShapedTeam team(3, p, 9);  // same seed for all three
  std::vector<bool> at2, at3;
  for (int i = 0; i < 2000; ++i) {
    REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
    at2.push_back(!team.take(2).empty());
    at3.push_back(!team.take(3).empty());
  }
  CHECK(at2 != at3);
}

TEST_CASE("wait() with a manual clock never blocks and reports what can be taken") {
  ShaperProfile p;
  p.impairments.delay.constant_ns = 10 * kMs;
  ShapedTeam team(2, p);
  CHECK_FALSE(team.robot(2).wait(std::chrono::seconds(5)));
  REQUIRE(team.robot(1).publish(payload_of(0)) == TransportStatus::ok);
  CHECK_FALSE(team.robot(2).wait(std::chrono::seconds(5)));  // delayed: not yet
  team.clock.advance(10 * kMs);
  CHECK(team.robot(2).wait(std::chrono::seconds(5)));
  CHECK(team.take(2).size() == 1);
}

TEST_CASE("close drops what is still queued / counts it / and refuses further sends") {
  ShaperProfile p;
  p.impairments.delay.constant_ns = 10 * kMs;
  ShapedTeam team(2, p);
  REQUIRE(team.robot(1).publish(payload_of(0)) == TransportStatus::ok);
  team.robot(2).pump();
  CHECK(team.robot(2).delay_line_size() == 1);
  team.robot(2).close();
  team.robot(2).close();  // idempotent
  CHECK(team.robot(2).shaper_counters().dropped_at_close == 1);
  CHECK(team.robot(2).publish(payload_of(1)) == TransportStatus::closed);
  CHECK(team.robot(2).shaper_counters().refused_closed == 1);
  team.clock.advance(kSec);
  CHECK(team.take(2).empty());
}

TEST_CASE(
    "set-up errors for a null inner channel and for identity-dependent features without identity") {
  ManualClock clock;
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto transport = make_transport(cfg, {&clock, &bus});
  CHECK_THROWS_AS(make_shaped_channel(nullptr, ShaperProfile{}, clock, 1), TransportError);
  ShaperProfile truncate;
  truncate.size.oversize = OversizePolicy::truncate;
  CHECK_THROWS_AS(make_shaped_channel(transport->open_channel({}), truncate, clock, 1),
                  ShaperProfileError);
  ShaperProfile cut;
  cut.impairments.partitions = {{1, 2}};
  CHECK_THROWS_AS(make_shaped_channel(transport->open_channel({}), cut, clock, 1),
                  ShaperProfileError);
  ShaperProfile invalid;
  invalid.impairments.loss.probability = -1;
  CHECK_THROWS_AS(make_shaped_channel(transport->open_channel({}), invalid, clock, 1),
                  ShaperProfileError);
}

TEST_CASE("without identity the inner channel stamps publish(payload)") {
  ManualClock clock(5);
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto transport = make_transport(cfg, {&clock, &bus});
  ChannelConfig a, b;
  a.team = 3;
  a.sender = 4;
  b.team = 3;
  b.sender = 5;
  ShaperProfile p;
  p.impairments.loss.model = LossModel::bernoulli;
  p.impairments.loss.probability = 0.0;
  std::unique_ptr<Channel> tx = make_shaped_channel(transport->open_channel(a), p, clock, 1);
  std::unique_ptr<Channel> rx = make_shaped_channel(transport->open_channel(b), p, clock, 1);
  REQUIRE(dynamic_cast<ShapedChannel*>(tx.get()) != nullptr);
  REQUIRE(tx->publish(payload_of(0)) == TransportStatus::ok);
  REQUIRE(tx->publish(payload_of(1)) == TransportStatus::ok);
  std::vector<ReceivedPacket> got;
  REQUIRE(rx->take(got) == 2);
  CHECK(got[0].packet.team == 3);
  CHECK(got[0].packet.sender == 4);
  CHECK(got[1].packet.sequence == 1);
  CHECK(dynamic_cast<ShapedChannel&>(*tx).budget_used() ==
        2);  // the sends; hearing is not counting
  CHECK(dynamic_cast<ShapedChannel&>(*rx).budget_used() == 0);
}

TEST_CASE("counters_as_list names every counter in a stable order") {
  ShaperCounters c;
  c.sent = 1;
  c.delivered = 2;
  const auto list = counters_as_list(c);
  REQUIRE(list.size() == 20);
  CHECK(list.front().first == "sent");
  CHECK(list.front().second == 1);
  CHECK(list.back().first == "delivered");
  CHECK(list.back().second == 2);
  std::vector<std::string> names;
  for (const auto& [name, value] : list) names.push_back(name);
  for (const char* expected :
       {"refused_over_budget", "refused_too_large", "truncated", "lost_on_send", "lost_on_receive",
        "partitioned", "delayed", "reordered", "duplicated", "corrupted", "queue_overflow"})
    CHECK(std::find(names.begin(), names.end(), expected) != names.end());
}

TEST_CASE("the SPL example profile loses about the 5.9 % its comment states") {
  ShaperProfile p = load_shaper_profile(std::string(TACIT_SHAPER_PROFILE_DIR) + "/spl.yaml");
  p.budget.enabled = false;  // measure the channel, not the budget
  ShapedTeam team(2, p);
  const std::size_t n = 100'000;
  std::size_t got = 0;
  for (std::size_t i = 0; i < n; ++i) {
    team.clock.advance(10 * kMs);
    REQUIRE(team.robot(1).publish(payload_of(static_cast<std::uint32_t>(i))) ==
            TransportStatus::ok);
    got += team.take(2).size();
  }
  team.clock.advance(kSec);
  got += team.take(2).size();
  const double ge_bad = 0.02 / (0.02 + 0.3);
  const double expected = ge_bad * 0.8 + (1 - ge_bad) * 0.01;
  CHECK(1.0 - static_cast<double>(got) / n == Approx(expected).margin(0.01));
}

TEST_CASE("publish and take from two threads keep every count consistent") {
  SteadyClock clock;
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto transport = make_transport(cfg, {&clock, &bus});
  ChannelConfig a, b;
  a.sender = 1;
  b.sender = 2;
  b.qos.inbox_capacity = 1u << 20;
  auto tx = open_shaped_channel(*transport, a, unlimited_profile(), clock, 1);
  auto rx = open_shaped_channel(*transport, b, unlimited_profile(), clock, 1);
  const std::size_t n = 20'000;
  std::size_t received = 0;
  std::thread reader([&] {
    std::vector<ReceivedPacket> got;
    while (received < n) {
      got.clear();
      if (rx->wait(std::chrono::milliseconds(50))) received += rx->take(got);
    }
  });
  for (std::size_t i = 0; i < n; ++i)
    REQUIRE(tx->publish(payload_of(static_cast<std::uint32_t>(i))) == TransportStatus::ok);
  reader.join();
  CHECK(received == n);
  CHECK(rx->shaper_counters().delivered == n);
  CHECK(tx->shaper_counters().sent == n);
}
