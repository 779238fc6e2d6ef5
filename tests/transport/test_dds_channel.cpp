// DDS backends inside one process: configuration (code and vendor XML), the Channel contract
// (statuses, counters, own samples, inbox bound) with real participants on loopback.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <thread>

#include "dds_test_util.hpp"
#include "payload_pattern.hpp"
#include "tacit/transport/transport.hpp"
#ifdef TACIT_HAVE_CYCLONEDDS
#include "tacit/transport/cyclonedds_config.hpp"
#endif

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::channel_config;
using tacit::test::dds_config;

namespace {

constexpr std::uint32_t kBase = 10;  // domains 10..27 (n = 0..17)
std::uint32_t domain(std::uint32_t n) {
  return tacit::test::domain_id(kBase, n);
}

std::string deploy_file(const std::string& name) {
  return std::string(TACIT_DEPLOY_DDS_DIR) + "/" + name;
}

/// A file in the test's temporary directory with `content`; removed by the destructor.
struct TempFile {
  std::filesystem::path path;
  TempFile(const std::string& name, const std::string& content)
      : path(std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()))) {
    std::ofstream(path) << content;
  }
  ~TempFile() { std::filesystem::remove(path); }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const TransportError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// Two channels (senders 1 and 2 of team 3) on one transport: delivery both ways through the
/// vendor's local path, own samples dropped and counted, the size limit, close().
void check_channel_contract(const std::string& backend, std::uint32_t dom,
                            const std::string& vendor_xml = "") {
  SteadyClock clock;
  auto cfg = dds_config(backend, dom);
  cfg.vendor_xml = vendor_xml;
  auto t = make_transport(cfg, {&clock, nullptr});
  REQUIRE(t->backend_name() == backend);
  auto a = t->open_channel(channel_config(3, 1, true));
  auto b = t->open_channel(channel_config(3, 2, true));
  CHECK(a->backend_name() == backend);
  REQUIRE(
      tacit::test::eventually([&] { return a->matched_peers() == 1 && b->matched_peers() == 1; }));

  const auto full = tacit::test::pattern_payload(1, 4, 128);  // sequence 4: the 128-byte one
  REQUIRE(full.size() == kMaxTeamPayload);
  const TimeNs before = clock.now_ns();
  REQUIRE(a->publish(full) == TransportStatus::ok);
  REQUIRE(a->publish(std::vector<std::uint8_t>{}) == TransportStatus::ok);
  CHECK(a->publish(std::vector<std::uint8_t>(kMaxTeamPayload + 1, 7)) ==
        TransportStatus::payload_too_large);
  TeamPacket too_big;
  too_big.payload.assign(129, 1);
  CHECK(a->publish_packet(too_big) == TransportStatus::payload_too_large);

  std::vector<ReceivedPacket> got;
  REQUIRE(tacit::test::collect(*b, got, 2) == 2);
  CHECK(got[0].packet.team == 3);
  CHECK(got[0].packet.sender == 1);
  CHECK(got[0].packet.sequence == 0);
  CHECK(got[1].packet.sequence == 1);  // refused publishes do not use a sequence number
  CHECK(got[0].packet.payload == full);
  CHECK(got[1].packet.payload.empty());
  CHECK(got[0].packet.send_stamp_ns >= before);
  CHECK(got[0].receive_stamp_ns >= got[0].packet.send_stamp_ns);

  // publish_packet keeps flags, sequence and stamp as given.
  TeamPacket replay;
  replay.team = 3;
  replay.sender = 9;
  replay.sequence = 77;
  replay.send_stamp_ns = 123456789;
  replay.flags = kPacketTruncated;
  replay.payload = {1, 2, 3};
  REQUIRE(b->publish_packet(replay) == TransportStatus::ok);
  std::vector<ReceivedPacket> at_a;
  REQUIRE(tacit::test::collect(*a, at_a, 1) == 1);
  CHECK(at_a[0].packet.sender == 9);
  CHECK(at_a[0].packet.sequence == 77);
  CHECK(at_a[0].packet.send_stamp_ns == 123456789);
  CHECK(at_a[0].packet.flags == kPacketTruncated);
  CHECK(at_a[0].packet.payload == replay.payload);
  // The own-sample filter looks at which writer wrote the sample, not at its team+sender: b
  // wrote sender 9, and b's reader still drops that sample as its own.
  REQUIRE(tacit::test::eventually([&] { return b->counters().own_samples_ignored == 1; }));

  // a's own two samples come back to a's reader and are dropped there, counted.
  REQUIRE(tacit::test::eventually([&] { return a->counters().own_samples_ignored == 2; }));
  std::vector<ReceivedPacket> none;
  CHECK(a->take(none) == 0);
  CHECK(b->take(none) == 0);
  const auto ca = a->counters();
  CHECK(ca.published == 2);
  CHECK(ca.publish_failed == 2);
  CHECK(ca.bytes_published == kMaxTeamPayload);
  CHECK(ca.received == 1);
  const auto cb = b->counters();
  CHECK(cb.received == 2);
  CHECK(cb.own_samples_ignored == 1);
  CHECK(cb.bytes_received == kMaxTeamPayload);
  CHECK(cb.published == 1);

  a->close();
  a->close();  // idempotent
  CHECK(a->publish(full) == TransportStatus::closed);
  CHECK(a->matched_peers() == 0);
  CHECK(a->counters().publish_failed == 3);
  CHECK_FALSE(a->wait(1ms));
  REQUIRE(tacit::test::eventually([&] { return b->matched_peers() == 0; }));
}

/// Two channels of team 1 with the same sender 2 on one transport (a second robot configured with
/// our number, a forger, a tool): each delivers the other's packets although they carry its own
/// team+sender, while its own writes, handed back by the vendor, are still dropped and counted.
/// Own echoes are told by the writer (publication handle), not by the ids.
void check_own_id_from_another_writer(const std::string& backend, std::uint32_t dom) {
  SteadyClock clock;
  auto t = make_transport(dds_config(backend, dom), {&clock, nullptr});
  auto a = t->open_channel(channel_config(1, 2, true));
  auto b = t->open_channel(channel_config(1, 2, true));
  // Each sees the other's writer and reader as a peer: same ids, other endpoints.
  REQUIRE(
      tacit::test::eventually([&] { return a->matched_peers() == 1 && b->matched_peers() == 1; }));

  for (std::uint8_t i = 0; i < 2; ++i)
    REQUIRE(a->publish(std::vector<std::uint8_t>{0xA0, i}) == TransportStatus::ok);
  for (std::uint8_t i = 0; i < 3; ++i)
    REQUIRE(b->publish(std::vector<std::uint8_t>{0xB0, i}) == TransportStatus::ok);
  // publish_packet with ids of nobody in particular: still b's own writer, so still b's echo.
  TeamPacket other_ids = make_team_packet(4, 5, 77, clock.now_ns(), std::vector<std::uint8_t>{9});
  REQUIRE(b->publish_packet(other_ids) == TransportStatus::ok);

  std::vector<ReceivedPacket> at_a;
  REQUIRE(tacit::test::collect(*a, at_a, 4) == 4);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(at_a[k].packet.team == 1);
    CHECK(at_a[k].packet.sender == 2);
    CHECK(at_a[k].packet.sequence == k);
    CHECK(at_a[k].packet.payload == std::vector<std::uint8_t>{0xB0, static_cast<std::uint8_t>(k)});
  }
  CHECK(at_a[3].packet.sender == 5);
  std::vector<ReceivedPacket> at_b;
  REQUIRE(tacit::test::collect(*b, at_b, 2) == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(at_b[k].packet.team == 1);
    CHECK(at_b[k].packet.sender == 2);
    CHECK(at_b[k].packet.payload == std::vector<std::uint8_t>{0xA0, static_cast<std::uint8_t>(k)});
  }

  // Each channel's own writes came back to its own reader and were dropped there, counted.
  REQUIRE(tacit::test::eventually([&] {
    return a->counters().own_samples_ignored == 2 && b->counters().own_samples_ignored == 4;
  }));
  std::this_thread::sleep_for(200ms);  // nothing else is on its way
  std::vector<ReceivedPacket> none;
  CHECK(a->take(none) == 0);
  CHECK(b->take(none) == 0);
  const auto ca = a->counters();
  CHECK(ca.received == 4);
  CHECK(ca.own_samples_ignored == 2);
  CHECK(ca.published == 2);
  const auto cb = b->counters();
  CHECK(cb.received == 2);
  CHECK(cb.own_samples_ignored == 4);
  CHECK(cb.published == 4);
}

void check_inbox_bound(const std::string& backend, std::uint32_t dom) {
  SteadyClock clock;
  auto t = make_transport(dds_config(backend, dom), {&clock, nullptr});
  auto a = t->open_channel(channel_config(1, 1, true));
  auto small = channel_config(1, 2, true);
  small.qos.inbox_capacity = 3;
  auto b = t->open_channel(small);
  REQUIRE(tacit::test::eventually([&] { return a->matched_peers() == 1; }));
  for (std::uint8_t i = 0; i < 5; ++i)
    REQUIRE(a->publish(std::vector<std::uint8_t>{i}) == TransportStatus::ok);
  REQUIRE(tacit::test::eventually([&] { return b->counters().inbox_overflow == 2; }));
  CHECK(b->counters().received == 3);
  std::vector<ReceivedPacket> got;
  CHECK(b->take(got, 2) == 2);
  CHECK(b->take(got) == 1);
  CHECK(got[0].packet.payload == std::vector<std::uint8_t>{0});
  CHECK(got[2].packet.payload == std::vector<std::uint8_t>{2});
}

void check_bad_setup(const std::string& backend, std::uint32_t dom) {
  SteadyClock clock;
  auto cfg = dds_config(backend, dom);
  cfg.domain_id = 233;
  CHECK(contains(error_of([&] { make_transport(cfg, {&clock, nullptr}); }), "domain_id 233"));
  cfg = dds_config(backend, dom);
  cfg.interface_address = "lo";
  CHECK(contains(error_of([&] {
                   make_transport(cfg, {&clock, nullptr});
                 }),
                 "interface_address 'lo' is not an IPv4 address"));
  cfg = dds_config(backend, dom);
  cfg.peers = {"10.0.0.1", "host:7400"};
  CHECK(contains(error_of([&] { make_transport(cfg, {&clock, nullptr}); }), "peer 'host:7400'"));

  auto t = make_transport(dds_config(backend, dom), {&clock, nullptr});
  auto cc = channel_config(1, 1);
  cc.topic = "";
  CHECK(contains(error_of([&] { t->open_channel(cc); }), "empty topic name"));
  cc = channel_config(1, 1);
  cc.topic = "bad topic";
  CHECK(contains(error_of([&] { t->open_channel(cc); }), "outside [A-Za-z0-9_/]"));
  cc = channel_config(1, 1);
  cc.qos.history_depth = 0;
  CHECK(contains(error_of([&] { t->open_channel(cc); }), "history_depth 0"));
  cc = channel_config(1, 1);
  cc.qos.inbox_capacity = 0;
  CHECK(contains(error_of([&] { t->open_channel(cc); }), "inbox_capacity"));
  // Still usable after refusals.
  CHECK(t->open_channel(channel_config(1, 1)) != nullptr);
}

void check_vendor_xml_errors(const std::string& backend, std::uint32_t dom,
                             const std::string& valid_but_wrong) {
  SteadyClock clock;
  auto cfg = dds_config(backend, dom);
  cfg.vendor_xml = "/nonexistent/tacit-" + backend + ".xml";
  CHECK(contains(error_of([&] {
                   make_transport(cfg, {&clock, nullptr});
                 }),
                 "cannot open vendor_xml '/nonexistent/tacit-" + backend + ".xml'"));

  TempFile empty("tacit-empty-" + backend + ".xml", "  \n");
  cfg.vendor_xml = empty.path.string();
  CHECK(contains(error_of([&] { make_transport(cfg, {&clock, nullptr}); }), "is empty"));

  TempFile broken("tacit-broken-" + backend + ".xml", "<not-xml <<< ");
  cfg.vendor_xml = broken.path.string();
  CHECK_FALSE(error_of([&] { make_transport(cfg, {&clock, nullptr}); }).empty());

  TempFile wrong("tacit-wrong-" + backend + ".xml", valid_but_wrong);
  cfg.vendor_xml = wrong.path.string();
  CHECK_FALSE(error_of([&] { make_transport(cfg, {&clock, nullptr}); }).empty());
}

}  // namespace

#ifdef TACIT_HAVE_CYCLONEDDS

TEST_CASE("cyclonedds config XML for the defaults: loopback / SPDP multicast / no shared memory") {
  CHECK(cyclonedds_config_xml(TransportConfig{}) ==
        "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
        "address=\"127.0.0.1\" multicast=\"true\"/></Interfaces>"
        "<AllowMulticast>spdp</AllowMulticast></General><Discovery>"
        "<ParticipantIndex>none</ParticipantIndex>"
        "<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex></Discovery>"
        "<SharedMemory><Enable>false</Enable></SharedMemory></Domain></CycloneDDS>");
}

TEST_CASE("cyclonedds config XML without multicast: unicast peers / participant index auto") {
  TransportConfig c;
  c.interface_address = "192.168.7.2";
  c.allow_multicast = false;
  c.shared_memory = true;
  c.peers = {"192.168.7.3", "192.168.7.4"};
  CHECK(cyclonedds_config_xml(c) ==
        "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
        "address=\"192.168.7.2\" multicast=\"false\"/></Interfaces>"
        "<AllowMulticast>false</AllowMulticast></General><Discovery>"
        "<ParticipantIndex>auto</ParticipantIndex>"
        "<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex><Peers>"
        "<Peer address=\"192.168.7.2\"/><Peer address=\"192.168.7.3\"/>"
        "<Peer address=\"192.168.7.4\"/></Peers></Discovery>"
        "<SharedMemory><Enable>true</Enable></SharedMemory></Domain></CycloneDDS>");
  c.peers = {"192.168.7.3\"/><Evil/>"};
  CHECK_THROWS_AS(cyclonedds_config_xml(c), TransportError);
}

TEST_CASE("cyclonedds: channel contract on one transport") {
  check_channel_contract("cyclonedds", domain(0));
}

TEST_CASE("cyclonedds: deploy/dds/cyclonedds.xml loads and works") {
  check_channel_contract("cyclonedds", domain(1), deploy_file("cyclonedds.xml"));
}

TEST_CASE("cyclonedds: another writer's packets with our own team+sender are delivered") {
  check_own_id_from_another_writer("cyclonedds", domain(7));
}

TEST_CASE("cyclonedds: inbox bound and overflow counter") {
  check_inbox_bound("cyclonedds", domain(2));
}

TEST_CASE("cyclonedds: bad configuration is a TransportError") {
  check_bad_setup("cyclonedds", domain(3));
}

TEST_CASE("cyclonedds: missing or invalid vendor_xml is a TransportError") {
  check_vendor_xml_errors("cyclonedds", domain(4),
                          "<CycloneDDS><Domain id=\"any\"><NoSuchElement/></Domain></CycloneDDS>");
}

TEST_CASE("cyclonedds: a second transport on the same domain in one process is refused") {
  SteadyClock clock;
  auto first = make_transport(dds_config("cyclonedds", domain(5)), {&clock, nullptr});
  CHECK(contains(error_of([&] {
                   make_transport(dds_config("cyclonedds", domain(5)), {&clock, nullptr});
                 }),
                 "already exists in this process"));
  first.reset();
  // Once the first is gone the domain can be created again.
  CHECK(make_transport(dds_config("cyclonedds", domain(5)), {&clock, nullptr}) != nullptr);
}

TEST_CASE("cyclonedds: channels may outlive their transport") {
  SteadyClock clock;
  auto t = make_transport(dds_config("cyclonedds", domain(6)), {&clock, nullptr});
  auto a = t->open_channel(channel_config(1, 1));
  auto b = t->open_channel(channel_config(1, 2));
  t.reset();
  REQUIRE(tacit::test::eventually([&] { return a->matched_peers() == 1; }));
  REQUIRE(a->publish(std::vector<std::uint8_t>{5}) == TransportStatus::ok);
  std::vector<ReceivedPacket> got;
  CHECK(tacit::test::collect(*b, got, 1) == 1);
}

#endif  // TACIT_HAVE_CYCLONEDDS

#ifdef TACIT_HAVE_FASTDDS

TEST_CASE("fastdds: channel contract on one transport") {
  check_channel_contract("fastdds", domain(10));
}

TEST_CASE("fastdds: deploy/dds/fastdds.xml loads and works") {
  check_channel_contract("fastdds", domain(11), deploy_file("fastdds.xml"));
}

TEST_CASE("fastdds: another writer's packets with our own team+sender are delivered") {
  check_own_id_from_another_writer("fastdds", domain(15));
}

TEST_CASE("fastdds: inbox bound and overflow counter") {
  check_inbox_bound("fastdds", domain(12));
}

TEST_CASE("fastdds: bad configuration is a TransportError") {
  check_bad_setup("fastdds", domain(13));
}

TEST_CASE("fastdds: missing or invalid vendor_xml is a TransportError") {
  // Valid Fast DDS XML, but without the participant profile "tacit_participant".
  check_vendor_xml_errors(
      "fastdds", domain(14),
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
      "  <participant profile_name=\"someone_else\"><rtps><name>x</name></rtps></participant>\n"
      "</profiles>\n");
}

TEST_CASE("fastdds: channels may outlive their transport") {
  SteadyClock clock;
  auto t = make_transport(dds_config("fastdds", domain(16)), {&clock, nullptr});
  auto a = t->open_channel(channel_config(1, 1));
  auto b = t->open_channel(channel_config(1, 2));
  t.reset();
  REQUIRE(tacit::test::eventually([&] { return a->matched_peers() == 1; }));
  REQUIRE(a->publish(std::vector<std::uint8_t>{5}) == TransportStatus::ok);
  std::vector<ReceivedPacket> got;
  CHECK(tacit::test::collect(*b, got, 1) == 1);
}

#endif  // TACIT_HAVE_FASTDDS

#ifdef TACIT_HAVE_FASTDDS
TEST_CASE(
    "fastdds: a vendor_xml can be loaded again and a second file with the same profile wins") {
  SteadyClock clock;
  auto cfg = dds_config("fastdds", domain(17));
  cfg.vendor_xml = deploy_file("fastdds.xml");
  { auto t = make_transport(cfg, {&clock, nullptr}); }
  { auto t = make_transport(cfg, {&clock, nullptr}); }
  std::ifstream in(deploy_file("fastdds.xml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TempFile copy("tacit-copy-fastdds.xml", text);
  cfg.vendor_xml = copy.path.string();
  const std::string err = error_of([&] { auto t = make_transport(cfg, {&clock, nullptr}); });
  INFO(err);
  CHECK(err.empty());
}
#endif
