#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "netem_test_util.hpp"
#include "tacit/netem/delay_model.hpp"

using namespace tacit;
using namespace tacit::test;

namespace {

struct Moments {
  double mean = 0;
  double sd = 0;
  std::size_t n = 0;
};

/// Robot 1 publishes `n` packets 1 ms apart; robot 2's delays (release − send) in ns.
std::vector<double> run_delays(const ShaperProfile& profile, std::size_t n,
                               std::uint64_t seed = 42) {
  ShapedTeam team(2, profile, seed);
  std::vector<double> delays;
  delays.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    team.clock.advance(kMs);
    REQUIRE(team.robot(1).publish(payload_of(static_cast<std::uint32_t>(i))) ==
            TransportStatus::ok);
    if (i % 256 == 0)
      for (const auto& rp : team.take(2))
        delays.push_back(static_cast<double>(rp.receive_stamp_ns - rp.packet.send_stamp_ns));
  }
  team.clock.advance(3600 * kSec);
  for (const auto& rp : team.take(2))
    delays.push_back(static_cast<double>(rp.receive_stamp_ns - rp.packet.send_stamp_ns));
  return delays;
}

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.n = v.size();
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  m.mean = s / static_cast<double>(v.size());
  for (double x : v) s2 += (x - m.mean) * (x - m.mean);
  m.sd = std::sqrt(s2 / static_cast<double>(v.size()));
  return m;
}

ShaperProfile with_delay(TimeNs constant, TimeNs jitter, DelayDistribution d, double shape = 3.0) {
  ShaperProfile p = unlimited_profile();
  p.queue_limit = 1'000'000;
  p.impairments.delay.constant_ns = constant;
  p.impairments.delay.jitter_ns = jitter;
  p.impairments.delay.distribution = d;
  p.impairments.delay.pareto_shape = shape;
  return p;
}

}  // namespace

TEST_CASE("constant delay is exact and counted") {
  ShapedTeam team(2, with_delay(20 * kMs, 0, DelayDistribution::uniform));
  team.clock.set(5 * kMs);
  REQUIRE(team.robot(1).publish(payload_of(1)) == TransportStatus::ok);
  team.clock.set(24 * kMs);
  CHECK(team.take(2).empty());
  CHECK(team.robot(2).delay_line_size() == 1);
  REQUIRE(team.robot(2).next_release_ns() == 25 * kMs);
  team.clock.set(30 * kMs);  // taken late: the stamp is still the release time
  const auto got = team.take(2);
  REQUIRE(got.size() == 1);
  CHECK(got[0].receive_stamp_ns == 25 * kMs);
  CHECK(got[0].packet.send_stamp_ns == 5 * kMs);
  CHECK(team.robot(2).shaper_counters().delayed == 1);
}

TEST_CASE("delay mean and standard deviation are within 5 % for uniform / normal and pareto") {
  const TimeNs constant = 50 * kMs, jitter = 10 * kMs;
  const std::size_t n = 100'000;
  SECTION("uniform: sd = jitter / sqrt(3)") {
    const Moments m =
        moments(run_delays(with_delay(constant, jitter, DelayDistribution::uniform), n));
    REQUIRE(m.n == n);
    CHECK(m.mean == Approx(50e6).epsilon(0.05));
    CHECK(m.sd == Approx(10e6 / std::sqrt(3.0)).epsilon(0.05));
  }
  SECTION("normal: sd = jitter") {
    const Moments m =
        moments(run_delays(with_delay(constant, jitter, DelayDistribution::normal), n));
    REQUIRE(m.n == n);
    CHECK(m.mean == Approx(50e6).epsilon(0.05));
    CHECK(m.sd == Approx(10e6).epsilon(0.05));
  }
  SECTION("pareto (shape 5, finite variance and kurtosis): sd = jitter") {
    const Moments m =
        moments(run_delays(with_delay(constant, jitter, DelayDistribution::pareto, 5.0), n));
    REQUIRE(m.n == n);
    CHECK(m.mean == Approx(50e6).epsilon(0.05));
    CHECK(m.sd == Approx(10e6).epsilon(0.05));
  }
}

TEST_CASE("paretonormal is netem's quantile mix: mean = delay / sd as integrated") {
  // Standard deviation of 0.25·z(u) + 0.75·p(u), computed by the midpoint rule on [0, 1).
  const double shape = 5.0;
  const double mean_p = shape / (shape - 1),
               sd_p = std::sqrt(shape / ((shape - 1) * (shape - 1) * (shape - 2)));
  const int grid = 200'000;
  double s2 = 0, s1 = 0;
  for (int i = 0; i < grid; ++i) {
    const double u = (i + 0.5) / grid;
    // Normal quantile by bisection on erfc (independent of the library's Boost path).
    double lo = -10, hi = 10;
    for (int k = 0; k < 50; ++k) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < u ? lo : hi) = mid;
    }
    const double zq = 0.5 * (lo + hi);
    const double pq = (std::pow(1.0 - u, -1.0 / shape) - mean_p) / sd_p;
    const double v = 0.25 * zq + 0.75 * pq;
    s1 += v;
    s2 += v * v;
  }
  const double expected_sd = std::sqrt(s2 / grid - (s1 / grid) * (s1 / grid));
  REQUIRE(expected_sd < 1.0);
  REQUIRE(expected_sd > 0.8);
  const Moments m = moments(
      run_delays(with_delay(50 * kMs, 10 * kMs, DelayDistribution::paretonormal, shape), 100'000));
  CHECK(m.mean == Approx(50e6).epsilon(0.05));
  CHECK(m.sd == Approx(expected_sd * 10e6).epsilon(0.05));
}

TEST_CASE("without reordering a packet is never released before an earlier one of its sender") {
  ShaperProfile p = with_delay(20 * kMs, 15 * kMs, DelayDistribution::normal);
  p.impairments.delay.reorder = false;
  ShapedTeam team(3, p);
  std::vector<std::uint32_t> seq_from_1, seq_from_3;
  TimeNs last_stamp = 0;
  for (int i = 0; i < 5000; ++i) {
    team.clock.advance(kMs);
    REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
    REQUIRE(team.robot(3).publish(payload_of(i)) == TransportStatus::ok);
    for (const auto& rp : team.take(2)) {
      (rp.packet.sender == 1 ? seq_from_1 : seq_from_3).push_back(rp.packet.sequence);
      CHECK(rp.receive_stamp_ns >= last_stamp);  // take() hands them out in release order
      last_stamp = rp.receive_stamp_ns;
    }
  }
  team.clock.advance(kSec);
  for (const auto& rp : team.take(2))
    (rp.packet.sender == 1 ? seq_from_1 : seq_from_3).push_back(rp.packet.sequence);
  REQUIRE(seq_from_1.size() == 5000);
  REQUIRE(seq_from_3.size() == 5000);
  for (std::uint32_t i = 0; i < 5000; ++i) {
    CHECK(seq_from_1[i] == i);
    CHECK(seq_from_3[i] == i);
  }
  CHECK(team.robot(2).shaper_counters().reordered == 0);
}

TEST_CASE("with reordering allowed / jitter reorders packets and the counter sees it") {
  ShaperProfile p = with_delay(20 * kMs, 15 * kMs, DelayDistribution::normal);
  p.impairments.delay.reorder = true;
  ShapedTeam team(2, p);
  std::vector<std::uint32_t> seqs;
  for (int i = 0; i < 5000; ++i) {
    team.clock.advance(kMs);
    REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
    for (const auto& rp : team.take(2)) seqs.push_back(rp.packet.sequence);
  }
  team.clock.advance(kSec);
  for (const auto& rp : team.take(2)) seqs.push_back(rp.packet.sequence);
  REQUIRE(seqs.size() == 5000);
  std::uint64_t inversions = 0;
  std::uint32_t highest = 0;
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    if (i > 0 && seqs[i] < highest) ++inversions;
    highest = std::max(highest, seqs[i]);
  }
  CHECK(inversions > 100);
  CHECK(team.robot(2).shaper_counters().reordered == inversions);
}

TEST_CASE("rate limit: throughput equals the configured rate within 2 % over a long run") {
  ShaperProfile p = unlimited_profile();
  p.rate.bytes_per_second = 10'000;
  p.rate.overhead_bytes = 28;
  p.queue_limit = 100;
  ShapedTeam team(2, p);
  const std::size_t payload_size = 100;  // 128 bytes on the air: 12.8 ms per packet
  std::uint64_t bytes = 0, delivered = 0, queue_full = 0;
  const TimeNs run = 1000 * kSec;
  for (TimeNs t = 0; t < run; t += 10 * kMs) {  // offered: 12.8 kB/s > 10 kB/s
    team.clock.set(t);
    const auto st = team.robot(1).publish(payload_of(static_cast<std::uint32_t>(t), payload_size));
    if (st == TransportStatus::queue_full)
      ++queue_full;
    else
      REQUIRE(st == TransportStatus::ok);
    team.robot(1).pump();
    for (const auto& rp : team.take(2)) {
      bytes += rp.packet.payload.size() + p.rate.overhead_bytes;
      ++delivered;
    }
  }
  const double throughput = static_cast<double>(bytes) / (static_cast<double>(run) / 1e9);
  CHECK(throughput == Approx(10'000.0).epsilon(0.02));
  CHECK(delivered > 70'000);
  CHECK(queue_full > 0);
  const ShaperCounters c = team.robot(1).shaper_counters();
  CHECK(c.queue_overflow == queue_full);
  CHECK(c.rate_delayed > 0);
}

TEST_CASE("rate limit releases packets at their serialisation times / queue bounded") {
  ShaperProfile p = unlimited_profile();
  p.rate.bytes_per_second = 1000;  // 1 byte per ms
  p.rate.overhead_bytes = 10;
  p.queue_limit = 5;
  ShapedTeam team(2, p);
  for (int i = 0; i < 5; ++i)
    REQUIRE(team.robot(1).publish(payload_of(i, 40)) == TransportStatus::ok);  // 50 ms each
  CHECK(team.robot(1).publish(payload_of(5, 40)) == TransportStatus::queue_full);
  CHECK(team.robot(1).send_queue_size() == 5);
  CHECK(team.robot(1).shaper_counters().queue_overflow == 1);
  CHECK(team.robot(1).budget_used() == 5);  // queue_full consumed no budget
  std::vector<TimeNs> stamps;
  for (TimeNs t = kMs; t <= 300 * kMs; t += kMs) {
    team.clock.set(t);
    team.pump_all();
    for (const auto& rp : team.take(2)) stamps.push_back(rp.receive_stamp_ns);
  }
  REQUIRE(stamps.size() == 5);
  for (std::size_t i = 0; i < 5; ++i) CHECK(stamps[i] == static_cast<TimeNs>(i + 1) * 50 * kMs);
}

TEST_CASE("a phase can change the delay while running") {
  ShaperProfile p = unlimited_profile();
  p.impairments.delay.constant_ns = 10 * kMs;
  ShaperPhase slow;
  slow.start_ns = 1 * kSec;
  DelayParams d;
  d.constant_ns = 200 * kMs;
  slow.delay = d;
  p.phases.push_back(slow);
  ShapedTeam team(2, p);
  REQUIRE(team.robot(1).publish(payload_of(0)) == TransportStatus::ok);
  team.clock.set(2 * kSec);
  REQUIRE(team.robot(1).publish(payload_of(1)) == TransportStatus::ok);
  team.clock.set(3 * kSec);
  const auto got = team.take(2);
  REQUIRE(got.size() == 2);
  CHECK(got[0].receive_stamp_ns == 10 * kMs);
  CHECK(got[1].receive_stamp_ns == 2 * kSec + 200 * kMs);
}

TEST_CASE("the receiver's delay line is bounded by queue_limit and overflow is counted") {
  ShaperProfile p = unlimited_profile();
  p.queue_limit = 10;
  p.impairments.delay.constant_ns = kSec;
  ShapedTeam team(2, p);
  for (int i = 0; i < 15; ++i) {
    team.clock.advance(kMs);
    REQUIRE(team.robot(1).publish(payload_of(i)) == TransportStatus::ok);
    team.robot(2).pump();
  }
  CHECK(team.robot(2).delay_line_size() == 10);
  CHECK(team.robot(2).shaper_counters().receive_queue_overflow == 5);
  team.clock.advance(2 * kSec);
  const auto got = team.take(2);
  REQUIRE(got.size() == 10);
  CHECK(got.back().packet.sequence == 9);
}

TEST_CASE("wait() on a real clock returns as soon as a packet can be taken") {
  SteadyClock clock;
  InprocBus bus;
  TransportConfig cfg;
  cfg.backend = "inproc";
  auto transport = make_transport(cfg, {&clock, &bus});
  ChannelConfig a, b;
  a.sender = 1;
  b.sender = 2;
  ShaperProfile p;
  p.impairments.delay.constant_ns = 2 * kMs;
  auto tx = open_shaped_channel(*transport, a, p, clock, 1);
  auto rx = open_shaped_channel(*transport, b, p, clock, 1);
  CHECK_FALSE(rx->wait(std::chrono::milliseconds(1)));  // nothing sent
  REQUIRE(tx->publish(payload_of(0)) == TransportStatus::ok);
  // The packet is held 2 ms by the shaper; wait() sleeps until its release, not the timeout.
  CHECK(rx->wait(std::chrono::seconds(10)));
  std::vector<ReceivedPacket> got;
  CHECK(rx->take(got) == 1);
  CHECK(got[0].receive_stamp_ns - got[0].packet.send_stamp_ns >= 2 * kMs);
}
