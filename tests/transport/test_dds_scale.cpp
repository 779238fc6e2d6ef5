// Many participants on one host (a team of 7 + simulator + tools = 12), unicast-only discovery,
// and no shared-memory files left behind by Fast DDS.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "dds_test_util.hpp"
#include "payload_pattern.hpp"
#include "peer_process.hpp"
#include "tacit/transport/transport.hpp"

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::channel_config;
using tacit::test::dds_config;
using tacit::test::Peer;
using tacit::test::PeerArgs;

namespace {

constexpr std::uint32_t kBase = 44;  // domains 44..46
std::uint32_t domain(std::uint32_t n) {
  return tacit::test::domain_id(kBase, n);
}

/// Names in /dev/shm a vendor leaves for shared memory (Fast DDS data sharing and SHM
/// transport, Cyclone's iceoryx).
std::set<std::string> vendor_shm_files() {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("fast_datasharing", 0) == 0 || n.rfind("fastrtps", 0) == 0 ||
        n.rfind("iceoryx", 0) == 0 || n.rfind("iox", 0) == 0)
      names.insert(n);
  }
  return names;
}

std::set<std::string> new_entries(const std::set<std::string>& before,
                                  const std::set<std::string>& after) {
  std::set<std::string> out;
  for (const auto& n : after)
    if (!before.count(n)) out.insert(n);
  return out;
}

/// This process publishes a pattern packet every 50 ms on its own thread and records the
/// senders it hears, until stopped.
class LocalMesh {
 public:
  LocalMesh(Channel& ch, std::uint16_t sender) : ch_(ch), sender_(sender) {
    thread_ = std::thread([this] { run(); });
  }
  ~LocalMesh() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::set<std::uint16_t> senders() const {
    std::lock_guard lock(mutex_);
    return senders_;
  }
  std::size_t bad() const { return bad_; }

 private:
  void run() {
    std::uint32_t seq = 0;
    auto last = std::chrono::steady_clock::now() - 1s;
    std::vector<ReceivedPacket> got;
    while (!stop_) {
      if (std::chrono::steady_clock::now() - last >= 50ms) {
        if (ch_.publish(tacit::test::pattern_payload(sender_, seq, kMaxTeamPayload)) ==
            TransportStatus::ok)
          ++seq;
        last = std::chrono::steady_clock::now();
      }
      if (!ch_.wait(5ms)) continue;
      got.clear();
      ch_.take(got);
      std::lock_guard lock(mutex_);
      for (const auto& r : got) {
        senders_.insert(r.packet.sender);
        if (r.packet.payload !=
            tacit::test::pattern_payload(r.packet.sender, r.packet.sequence, kMaxTeamPayload))
          ++bad_;
      }
    }
  }

  Channel& ch_;
  const std::uint16_t sender_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::set<std::uint16_t> senders_;
  std::atomic<std::size_t> bad_{0};
};

/// Runs `local` (sender 0) plus one mesh peer per entry of `peers` (senders 1..n) and checks
/// that every participant hears every other one.
void check_mesh(const std::string& local, const std::vector<std::string>& peers, std::uint32_t dom,
                bool multicast) {
  const auto shm_before = vendor_shm_files();
  const int n = static_cast<int>(peers.size());
  SteadyClock clock;
  auto cfg = dds_config(local, dom);
  cfg.allow_multicast = multicast;
  auto t = make_transport(cfg, {&clock, nullptr});
  auto ch = t->open_channel(channel_config(1, 0));

  std::vector<std::unique_ptr<Peer>> procs;
  for (int i = 0; i < n; ++i) {
    PeerArgs a;
    a.transport = peers[static_cast<std::size_t>(i)];
    a.domain = dom;
    a.mode = "mesh";
    a.team = 1;
    a.sender = static_cast<std::uint16_t>(i + 1);
    a.no_multicast = !multicast;
    a.expect_peers = n;  // distinct senders: everyone but itself
    a.interval_us = 50000;
    a.timeout_ms = 90000;
    procs.push_back(std::make_unique<Peer>(a));
  }
  for (auto& p : procs) REQUIRE(p->ready());
  LocalMesh mesh(*ch, 0);

  const auto deadline = std::chrono::steady_clock::now() + 60s;
  for (int i = 0; i < n; ++i) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    INFO("peer " << i + 1 << " (" << peers[static_cast<std::size_t>(i)]
                 << ") error: " << procs[static_cast<std::size_t>(i)]->error());
    REQUIRE(procs[static_cast<std::size_t>(i)]->wait_for("HEARD_ALL", std::max(left, 0ms)));
  }
  REQUIRE(tacit::test::eventually([&] { return static_cast<int>(mesh.senders().size()) == n; },
                                  20000ms));
  mesh.stop();
  CHECK(mesh.bad() == 0);
  CHECK(ch->matched_peers() == n);

  std::set<std::uint16_t> expected;
  for (int i = 0; i <= n; ++i) expected.insert(static_cast<std::uint16_t>(i));
  for (int i = 0; i < n; ++i) {
    auto& p = *procs[static_cast<std::size_t>(i)];
    const auto r = p.stop_and_result();
    INFO("peer " << i + 1 << " error: " << p.error() << " result: " << r.dump());
    REQUIRE(r.contains("heard_all"));
    CHECK(r["heard_all"] == true);
    CHECK(r["bad_payloads"] == 0);
    auto heard = r["senders"].get<std::set<std::uint16_t>>();
    heard.insert(static_cast<std::uint16_t>(i + 1));
    CHECK(heard == expected);
  }
  procs.clear();
  ch.reset();
  t.reset();
  CHECK(new_entries(shm_before, vendor_shm_files()).empty());
}

/// The backends built in, in a fixed order.
std::vector<std::string> built_backends() {
  std::vector<std::string> b;
#ifdef TACIT_HAVE_CYCLONEDDS
  b.push_back("cyclonedds");
#endif
#ifdef TACIT_HAVE_FASTDDS
  b.push_back("fastdds");
#endif
  return b;
}

/// `n` peers, the first half on one backend and the rest on the other (all on the one backend
/// when only one is built).
std::vector<std::string> split_peers(std::size_t n, bool first_is_cyclone) {
  auto b = built_backends();
  if (!first_is_cyclone) std::reverse(b.begin(), b.end());
  std::vector<std::string> peers;
  for (std::size_t i = 0; i < n; ++i) peers.push_back(b[(i < n / 2) ? 0 : b.size() - 1]);
  return peers;
}

}  // namespace

TEST_CASE("12 participants on one host (6 + 6 of the two vendors) all hear each other") {
  // This process on the first backend, 5 more on it and 6 on the other one.
  const auto b = built_backends();
  check_mesh(b.front(), split_peers(11, true), domain(0), true);
}

TEST_CASE("12 participants without multicast (unicast discovery) all hear each other") {
  const auto b = built_backends();
  check_mesh(b.back(), split_peers(11, false), domain(1), false);
}

#ifdef TACIT_HAVE_FASTDDS
TEST_CASE("fastdds leaves no shared-memory files in /dev/shm / also when killed") {
  const auto before = vendor_shm_files();
  {
    SteadyClock clock;
    auto t = make_transport(dds_config("fastdds", domain(2)), {&clock, nullptr});
    auto ch = t->open_channel(channel_config(1, 1, true));
    PeerArgs a;
    a.transport = "fastdds";
    a.domain = domain(2);
    a.mode = "echo";
    a.team = 1;
    a.sender = 2;
    a.reliable = true;
    Peer peer(a);
    REQUIRE(peer.ready());
    REQUIRE(tacit::test::eventually([&] { return ch->matched_peers() == 1; }));
    // Traffic both ways, so that any per-endpoint segment would exist by now.
    std::vector<ReceivedPacket> got;
    REQUIRE(tacit::test::eventually([&] {
      ch->publish(std::vector<std::uint8_t>{1, 2, 3});
      if (ch->wait(50ms)) ch->take(got);
      return !got.empty();
    }));
    CHECK(new_entries(before, vendor_shm_files()).empty());
    peer.process().kill();  // SIGKILL: no destructor runs in the peer
    CHECK(peer.process().wait(0ms) == tacit::ExitStatus::signaled(9));
  }
  CHECK(new_entries(before, vendor_shm_files()).empty());
}
#endif
