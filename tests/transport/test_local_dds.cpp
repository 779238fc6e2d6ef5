// The local (unshaped) topics over real DDS: the Cyclone DDS and Fast DDS backends of
// Transport::open_local(), in one process and against tacit-local-peer in another process, for
// every vendor pair in both directions. Loopback only; every test case has its own domain id.
//
// Probes: samples with stamp_ns == -1 are handshake probes (both directions matched on a topic
// once a probe comes back); they are never counted as data.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "dds_test_util.hpp"
#include "local_samples.hpp"
#include "peer_process.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::dds_config;
using tacit::test::full_perception;
using tacit::test::full_role;
using tacit::test::full_status;
using tacit::test::Peer;
using tacit::test::same;

namespace {

constexpr std::uint32_t kBase = 70;  // domains 70..83
std::uint32_t domain(std::uint32_t n) {
  return tacit::test::domain_id(kBase, n);
}

constexpr std::uint8_t kAll = kLocalPerception | kLocalRole | kLocalStatus;

std::vector<std::string> local_peer_argv(const nlohmann::json& options) {
  return {TACIT_LOCAL_PEER, options.dump()};
}

bool has_backend(const std::string& name) {
#ifndef TACIT_HAVE_CYCLONEDDS
  if (name == "cyclonedds") return false;
#endif
#ifndef TACIT_HAVE_FASTDDS
  if (name == "fastdds") return false;
#endif
  (void)name;
  return true;
}

template <class T>
bool is_probe(const T& s) {
  return s.stamp_ns == -1;
}

template <class T>
void drop_probes(std::vector<T>& v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](const T& s) { return is_probe(s); }), v.end());
}

/// Publishes probes of type T until one comes back (through an echo peer). True on success.
template <class T>
bool handshake(LocalChannel& ch, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<T> got;
  while (std::chrono::steady_clock::now() < deadline) {
    T probe;
    probe.stamp_ns = -1;
    if (ch.publish(probe) != TransportStatus::ok) return false;
    if (ch.wait(50ms) && ch.take(got) > 0) return true;
  }
  return false;
}

/// Takes samples of all three types until `done` holds or `timeout` passes.
struct Collected {
  std::vector<local::PerceptionInput> perception;
  std::vector<local::RoleOutput> roles;
  std::vector<local::RobotStatus> status;
  void take_all(LocalChannel& ch) {
    ch.take(perception);
    ch.take(roles);
    ch.take(status);
    drop_probes(perception);
    drop_probes(roles);
    drop_probes(status);
  }
};

/// This process (backend `here`) publishes n full samples of each type through an echo peer
/// (backend `there`) and checks every echo: exactly n per type, in order, every field equal.
void check_echo(const std::string& here, const std::string& there, std::uint32_t dom) {
  if (!has_backend(here) || !has_backend(there)) return;
  INFO("here " << here << ", peer " << there << ", domain " << dom);
  SteadyClock clock;
  auto t = make_transport(dds_config(here, dom), {&clock, nullptr});
  LocalChannelConfig lc;
  lc.publish = kAll;
  lc.subscribe = kAll;
  auto ch = t->open_local(lc);
  CHECK(ch->backend_name() == here);

  Peer peer(local_peer_argv({{"transport", there}, {"domain", dom}, {"mode", "echo"}}));
  REQUIRE(peer.ready());
  REQUIRE(handshake<local::PerceptionInput>(*ch, 20000ms));
  REQUIRE(handshake<local::RoleOutput>(*ch, 20000ms));
  REQUIRE(handshake<local::RobotStatus>(*ch, 20000ms));
  std::this_thread::sleep_for(300ms);  // late probe echoes
  Collected drained;
  drained.take_all(*ch);

  constexpr std::uint32_t n = 5;
  for (std::uint32_t k = 0; k < n; ++k) {
    REQUIRE(ch->publish(full_perception(static_cast<std::uint16_t>(k + 1), k)) ==
            TransportStatus::ok);
    REQUIRE(ch->publish(full_role(static_cast<std::uint16_t>(k + 1), k)) == TransportStatus::ok);
    REQUIRE(ch->publish(full_status(static_cast<std::uint16_t>(k + 1), k)) == TransportStatus::ok);
  }
  Collected got;
  tacit::test::eventually(
      [&] {
        ch->wait(20ms);
        got.take_all(*ch);
        return got.perception.size() >= n && got.roles.size() >= n && got.status.size() >= n;
      },
      20000ms);
  std::this_thread::sleep_for(300ms);  // anything extra (an own sample, a duplicate) shows now
  got.take_all(*ch);
  REQUIRE(got.perception.size() == n);
  REQUIRE(got.roles.size() == n);
  REQUIRE(got.status.size() == n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto robot = static_cast<std::uint16_t>(k + 1);
    CHECK(same(got.perception[k], full_perception(robot, k)));
    CHECK(same(got.roles[k], full_role(robot, k)));
    CHECK(same(got.status[k], full_status(robot, k)));
  }
  CHECK(got.perception[n - 1].landmarks.size() == local::kMaxLandmarks);
  CHECK(got.roles[n - 1].mode.size() == local::kMaxNameLength);
  CHECK(got.status[n - 1].rejects.back().cause.size() == local::kMaxCauseLength);

  const auto result = peer.stop_and_result();
  INFO(result.dump() << " " << peer.error());
  CHECK(result.value("backend", "") == there);
  CHECK(result.value("echo_failed", -1) == 0);
  CHECK(ch->counters().publish_failed == 0);
}

/// A peer (backend `there`) bursts `count` perception samples back to back, robots cycling
/// through {2, 2, 5, 9}; this process (backend `here`) reads them with an unfiltered channel and
/// one filtered to robot 2. With history_depth >= count: every sample arrives, in order. With a
/// smaller depth (keep-last is allowed to replace samples a slow reader has not taken yet):
/// what arrives is in order, without duplicates, and includes the last sample.
void check_burst(const std::string& here, const std::string& there, std::uint32_t dom,
                 std::uint32_t depth, std::uint32_t count) {
  if (!has_backend(here) || !has_backend(there)) return;
  INFO("here " << here << ", peer " << there << ", domain " << dom << ", depth " << depth);
  const std::vector<std::uint16_t> robots{2, 2, 5, 9};
  SteadyClock clock;
  auto t = make_transport(dds_config(here, dom), {&clock, nullptr});
  LocalChannelConfig lc;
  lc.publish = kLocalStatus;
  lc.subscribe = kLocalPerception;
  lc.history_depth = depth;
  lc.inbox_capacity = 4096;
  auto all = t->open_local(lc);
  lc.publish = 0;
  lc.perception_robot = 2;
  auto only2 = t->open_local(lc);

  Peer peer(local_peer_argv({{"transport", there},
                             {"domain", dom},
                             {"mode", "burst"},
                             {"count", count},
                             {"robots", robots},
                             {"history_depth", depth}}));
  REQUIRE(peer.ready());
  // Ack (a status sample) once both readers heard a probe, until the peer reports its burst.
  std::vector<local::PerceptionInput> got_all, got2;
  REQUIRE(tacit::test::eventually(
      [&] {
        all->take(got_all);
        only2->take(got2);
        return !got_all.empty() && !got2.empty();
      },
      20000ms));
  std::optional<std::string> sent;
  const auto deadline = std::chrono::steady_clock::now() + 20000ms;
  while (!sent && std::chrono::steady_clock::now() < deadline) {
    local::RobotStatus ack;
    ack.stamp_ns = -1;
    REQUIRE(all->publish(ack) == TransportStatus::ok);
    sent = peer.wait_for("SENT ", 50ms);
  }
  REQUIRE(sent);
  REQUIRE(std::stoul(*sent) == count);

  auto last_of = [&](const std::vector<local::PerceptionInput>& v) {
    return v.empty() ? std::int64_t{-1} : v.back().stamp_ns;
  };
  std::int64_t last2 = -1;
  for (std::uint32_t k = 0; k < count; ++k)
    if (robots[k % robots.size()] == 2) last2 = k;
  tacit::test::eventually(
      [&] {
        all->wait(20ms);
        all->take(got_all);
        only2->take(got2);
        drop_probes(got_all);
        drop_probes(got2);
        return last_of(got_all) == count - 1 && last_of(got2) == last2;
      },
      20000ms);
  std::this_thread::sleep_for(200ms);
  all->take(got_all);
  only2->take(got2);
  drop_probes(got_all);
  drop_probes(got2);

  auto check_in_order = [&](const std::vector<local::PerceptionInput>& v, bool robot2_only) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto k = static_cast<std::uint32_t>(v[i].stamp_ns);
      if (i > 0) REQUIRE(v[i].stamp_ns > v[i - 1].stamp_ns);
      auto expected = full_perception(robots[k % robots.size()], k);
      expected.stamp_ns = k;
      REQUIRE(same(v[i], expected));
      if (robot2_only) REQUIRE(v[i].robot == 2);
    }
  };
  check_in_order(got_all, false);
  check_in_order(got2, true);
  REQUIRE(last_of(got_all) == count - 1);
  REQUIRE(last_of(got2) == last2);
  const std::uint64_t n2 = static_cast<std::uint64_t>(
      std::count_if(got_all.begin(), got_all.end(), [](const auto& p) { return p.robot == 2; }));
  if (depth >= count) {
    CHECK(got_all.size() == count);
    CHECK(got2.size() == count / 2);
    CHECK(only2->counters().perception_other_robot == count / 2);
  } else {
    CHECK(got2.size() >= 1);
    CHECK(only2->counters().perception_other_robot >= 1);
    (void)n2;
  }
  CHECK(all->counters().perception_other_robot == 0);
  CHECK(all->counters().inbox_overflow == 0);
  const auto result = peer.stop_and_result();
  INFO(result.dump() << " " << peer.error());
  CHECK(result.value("send_failed", -1) == 0);
}

/// In one process: two channels on one participant exchange every type; a channel never hears
/// itself; oversize and not-opened topics are refused and nothing is sent.
void check_in_process(const std::string& backend, std::uint32_t dom) {
  if (!has_backend(backend)) return;
  SteadyClock clock;
  auto t = make_transport(dds_config(backend, dom), {&clock, nullptr});
  LocalChannelConfig lc;
  lc.publish = kAll;
  lc.subscribe = kAll;
  auto a = t->open_local(lc);
  lc.publish = kLocalRole;
  auto b = t->open_local(lc);
  // Team channels coexist on the same participant.
  ChannelConfig team;
  auto team_channel = t->open_channel(team);

  // b only hears a; a hears nothing of itself.
  Collected got_b, got_a;
  REQUIRE(tacit::test::eventually(
      [&] {
        REQUIRE(a->publish(full_perception(3, 7)) == TransportStatus::ok);
        std::this_thread::sleep_for(20ms);
        got_b.take_all(*b);
        return !got_b.perception.empty();
      },
      10000ms));
  REQUIRE(a->publish(full_role(3, 7)) == TransportStatus::ok);
  REQUIRE(a->publish(full_status(3, 7)) == TransportStatus::ok);
  REQUIRE(tacit::test::eventually(
      [&] {
        got_b.take_all(*b);
        return !got_b.roles.empty() && !got_b.status.empty();
      },
      10000ms));
  CHECK(same(got_b.perception.back(), full_perception(3, 7)));
  CHECK(same(got_b.roles.back(), full_role(3, 7)));
  CHECK(same(got_b.status.back(), full_status(3, 7)));
  REQUIRE(tacit::test::eventually(
      [&] {
        REQUIRE(b->publish(full_role(4, 8)) == TransportStatus::ok);
        std::this_thread::sleep_for(20ms);
        got_a.take_all(*a);
        return !got_a.roles.empty();
      },
      10000ms));
  std::this_thread::sleep_for(200ms);
  got_a.take_all(*a);
  got_b.take_all(*b);
  CHECK(got_a.perception.empty());
  CHECK(got_a.status.empty());
  for (const auto& r : got_a.roles) CHECK(same(r, full_role(4, 8)));
  for (const auto& r : got_b.roles) CHECK(same(r, full_role(3, 7)));  // b never hears itself

  // Refusals: nothing reaches b.
  const auto b_received = b->counters().received;
  auto p = full_perception(3, 0);
  p.obstacles.push_back({});
  CHECK(a->publish(p) == TransportStatus::payload_too_large);
  auto r = full_role(3, 0);
  r.mode += "x";
  CHECK(a->publish(r) == TransportStatus::payload_too_large);
  auto s = full_status(3, 0);
  s.rejects.front().cause += "x";
  CHECK(a->publish(s) == TransportStatus::payload_too_large);
  CHECK(b->publish(full_status(3, 0)) == TransportStatus::invalid_argument);
  CHECK(a->counters().publish_failed == 3);
  CHECK(b->counters().publish_failed == 1);
  std::this_thread::sleep_for(300ms);
  CHECK(b->counters().received == b_received);

  a->close();
  CHECK(a->publish(full_role(3, 0)) == TransportStatus::closed);
  CHECK_FALSE(a->wait(10ms));
}

}  // namespace

TEST_CASE("local cyclonedds in one process: exchange - no self-delivery - refusals") {
  check_in_process("cyclonedds", domain(0));
}
TEST_CASE("local fastdds in one process: exchange - no self-delivery - refusals") {
  check_in_process("fastdds", domain(1));
}

TEST_CASE("local round trip of every type cyclonedds to cyclonedds") {
  check_echo("cyclonedds", "cyclonedds", domain(2));
}
TEST_CASE("local round trip of every type fastdds to fastdds") {
  check_echo("fastdds", "fastdds", domain(3));
}
TEST_CASE("local round trip of every type cyclonedds here and fastdds peer") {
  check_echo("cyclonedds", "fastdds", domain(4));
}
TEST_CASE("local round trip of every type fastdds here and cyclonedds peer") {
  check_echo("fastdds", "cyclonedds", domain(5));
}

TEST_CASE("local burst of 200 all arrive in order with the robot filter cyclonedds to cyclonedds") {
  check_burst("cyclonedds", "cyclonedds", domain(6), 256, 200);
}
TEST_CASE("local burst of 200 all arrive in order with the robot filter fastdds to fastdds") {
  check_burst("fastdds", "fastdds", domain(7), 256, 200);
}
TEST_CASE(
    "local burst of 200 all arrive in order with the robot filter fastdds peer to cyclonedds") {
  check_burst("cyclonedds", "fastdds", domain(8), 256, 200);
}
TEST_CASE(
    "local burst of 200 all arrive in order with the robot filter cyclonedds peer to fastdds") {
  check_burst("fastdds", "cyclonedds", domain(9), 256, 200);
}
TEST_CASE("local burst of 200 at keep-last 8 arrives in order and ends with the last cyclonedds") {
  check_burst("cyclonedds", "fastdds", domain(10), 8, 200);
}
TEST_CASE("local burst of 200 at keep-last 8 arrives in order and ends with the last fastdds") {
  check_burst("fastdds", "cyclonedds", domain(11), 8, 200);
}

#ifdef TACIT_FOREIGN_PUBLISHER
namespace {

/// A plain Cyclone C program (no tacit library, idlc types only) publishes 5 frames for robot 4
/// and 5 for robot 6; a daemon-like channel of backend `here` filtered to robot 4 takes its 5.
void check_foreign_publisher(const std::string& here, std::uint32_t dom) {
  if (!has_backend(here)) return;
  INFO("here " << here << ", domain " << dom);
  SteadyClock clock;
  auto t = make_transport(dds_config(here, dom), {&clock, nullptr});
  LocalChannelConfig lc;
  lc.subscribe = kLocalPerception;
  lc.perception_robot = 4;
  auto ch = t->open_local(lc);
  const std::string config = std::string("file://") + TACIT_DEPLOY_DDS_DIR + "/cyclonedds.xml";
  for (int robot : {6, 4}) {
    Peer pub(std::vector<std::string>{TACIT_FOREIGN_PUBLISHER, std::to_string(dom),
                                      std::to_string(robot), "5", config});
    const auto sent = pub.wait_for("SENT ", 30000ms);
    INFO(pub.error());
    REQUIRE(sent);
    CHECK(*sent == "5");
  }
  std::vector<local::PerceptionInput> got;
  tacit::test::eventually(
      [&] {
        ch->wait(20ms);
        ch->take(got);
        return got.size() >= 5;
      },
      5000ms);
  REQUIRE(got.size() == 5);
  for (std::size_t k = 0; k < got.size(); ++k) {
    CHECK(got[k].robot == 4);
    CHECK(got[k].stamp_ns == static_cast<std::int64_t>(k));
    REQUIRE(got[k].balls.size() == 1);
    CHECK(got[k].balls[0].x == 1.5F);
    CHECK(got[k].balls[0].y == -0.25F);
    REQUIRE(got[k].landmarks.size() == 1);
    CHECK(got[k].landmarks[0].id == 3);
    CHECK(got[k].obstacles.empty());
    CHECK(got[k].game_state == 3);
    CHECK(got[k].team_packets_used == -1);
  }
  CHECK(ch->counters().perception_other_robot == 5);
}

}  // namespace

TEST_CASE("a plain Cyclone C publisher feeds a cyclonedds local channel") {
  check_foreign_publisher("cyclonedds", domain(12));
}
TEST_CASE("a plain Cyclone C publisher feeds a fastdds local channel") {
  check_foreign_publisher("fastdds", domain(13));
}
#endif
