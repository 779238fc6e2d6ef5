// tacitd's GameController link (services/tacitd game_controller_input.hpp) on loopback: control
// data in, refused datagrams counted by cause, a flood capped per tick, live → lost → fallback,
// the return data out; and DaemonCore under the GameController's penalty and budget.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <variant>

#include "tacit/core/game_controller.hpp"
#include "tacit/daemon/agent_config.hpp"
#include "tacit/daemon/config.hpp"
#include "tacit/daemon/daemon_core.hpp"
#include "tacit/daemon/game_controller_input.hpp"
#include "tacit/daemon/shaped_link.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/local_types.hpp"

namespace {

/// A UDP socket on 127.0.0.1 (kernel-chosen port) that sends to and receives from the link.
struct Peer {
  int fd = -1;
  std::uint16_t port = 0;
  Peer() {
    fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  ~Peer() { ::close(fd); }
  void send(std::uint16_t to_port, const std::vector<std::uint8_t>& bytes) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(to_port);
    REQUIRE(::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a),
                     sizeof a) == static_cast<ssize_t>(bytes.size()));
  }
  std::vector<std::uint8_t> receive() const {
    std::vector<std::uint8_t> b(512);
    const ssize_t n = ::recv(fd, b.data(), b.size(), 0);
    b.resize(n < 0 ? 0 : static_cast<std::size_t>(n));
    return b;
  }
};

tacit::GcControlData control(std::uint8_t team, tacit::GcState state, std::uint16_t budget) {
  tacit::GcControlData d;
  d.state = state;
  d.teams[0].team_number = 99;
  d.teams[1].team_number = team;
  d.teams[1].message_budget = budget;
  return d;
}

/// The link on 127.0.0.1, kernel-chosen port (no collision between parallel tests); the
/// return data goes to `return_port` on 127.0.0.1.
tacit::GameControllerConfig link_config(std::uint16_t return_port) {
  tacit::GameControllerConfig c;
  c.enabled = true;
  c.address = "127.0.0.1";
  c.port = 0;
  c.return_port = return_port;
  c.timeout = 2.0;
  return c;
}

}  // namespace

TEST_CASE("gc link: the link states by name, as the status topic numbers them") {
  using tacit::GameControllerLink;
  CHECK(tacit::to_string(GameControllerLink::off) == "off");
  CHECK(tacit::to_string(GameControllerLink::waiting) == "waiting");
  CHECK(tacit::to_string(GameControllerLink::live) == "live");
  CHECK(tacit::to_string(GameControllerLink::lost) == "lost");
  CHECK(tacit::local::game_controller_name(2) == "live");
  CHECK(tacit::local::game_controller_name(4) == "unknown");
  CHECK(tacit::DaemonStatus{}.game_controller == GameControllerLink::off);
  CHECK(tacit::local::RobotStatus{}.game_controller == 0);
  CHECK(tacit::local::RobotStatus{}.gc_message_budget == -1);
}

TEST_CASE("gc link: control data of our team is used, refused datagrams are counted by cause") {
  Peer gc;
  tacit::GameControllerInput in(link_config(gc.port), 7, 3);
  CHECK(in.status(0.0) == tacit::GameControllerLink::waiting);
  auto good = tacit::serialize_gc_control_data(control(7, tacit::GcState::ready, 1100));
  auto v15 = good;
  v15[tacit::gc_offset::version] = 15;
  auto header = good;
  header[0] = 'X';
  gc.send(in.local_port(), std::vector<std::uint8_t>(good.begin(), good.begin() + 40));
  gc.send(in.local_port(), std::vector<std::uint8_t>(200, 0));
  gc.send(in.local_port(), v15);
  gc.send(in.local_port(), header);
  gc.send(in.local_port(), tacit::serialize_gc_control_data(control(8, tacit::GcState::set, 5)));
  gc.send(in.local_port(), good);
  ::usleep(20000);
  in.poll(1.0);
  const auto r = in.rejects();
  CHECK(r.at("gc.bad_length") == 2);
  CHECK(r.at("gc.bad_version") == 1);
  CHECK(r.at("gc.bad_header") == 1);
  CHECK(r.at("gc.other_team") == 1);
  CHECK(in.accepted() == 1);
  REQUIRE(in.view(1.0));
  CHECK(in.view(1.0)->state == tacit::GameState::ready);
  CHECK(in.view(1.0)->message_budget == 1100);
  CHECK(in.status(1.0) == tacit::GameControllerLink::live);
  // No control data for longer than the timeout: lost, and the perception's state counts again.
  in.poll(3.5);
  CHECK(in.status(3.5) == tacit::GameControllerLink::lost);
  CHECK_FALSE(in.view(3.5));
  CHECK(in.losses() == 1);
  CHECK(tacit::effective_game_state(in.view(1.0), tacit::GameState::set) ==
        tacit::GameState::ready);
  CHECK(tacit::effective_game_state(in.view(3.5), tacit::GameState::set) == tacit::GameState::set);
  CHECK(tacit::effective_game_state(std::nullopt, std::nullopt) == tacit::GameState::playing);
}

TEST_CASE("gc link: standby maps to initial and our player's penalty is seen") {
  auto d = control(7, tacit::GcState::standby, 10);
  d.teams[1].players[2].penalty = 5;
  const auto v = tacit::view_for(d, 7, 3);
  REQUIRE(v);
  CHECK(v->state == tacit::GameState::initial);
  CHECK(v->penalized);
  CHECK_FALSE(tacit::view_for(d, 7, 2)->penalized);
  CHECK_FALSE(tacit::view_for(d, 6, 3));
}

TEST_CASE("gc link: a flood is read at most max_packets_per_tick per poll") {
  Peer gc;
  auto cfg = link_config(gc.port);
  cfg.max_packets_per_tick = 32;
  tacit::GameControllerInput in(cfg, 7, 3);
  const std::vector<std::uint8_t> junk(118, 0xAB);
  for (int i = 0; i < 2000; ++i) gc.send(in.local_port(), junk);
  ::usleep(20000);
  const auto t0 = std::chrono::steady_clock::now();
  in.poll(1.0);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  CHECK(in.rejects().at("gc.bad_header") == 32);
  CHECK(in.capped_polls() == 1);
  CHECK(ms < 5.0);  // 32 recvfrom calls: a median of 40 us here (docs/tacitd.md)
}

TEST_CASE("gc link: return data goes to the GameController's address at the configured rate") {
  Peer gc;
  tacit::GameControllerInput in(link_config(gc.port), 7, 3);
  tacit::GcReturnData r;
  r.player_num = 3;
  r.team_num = 7;
  r.pose = {1000.0f, -500.0f, 0.5f};
  CHECK_FALSE(in.maybe_send_return(0.0, r));  // no GameController known yet
  gc.send(in.local_port(),
          tacit::serialize_gc_control_data(control(7, tacit::GcState::playing, 1)));
  ::usleep(20000);
  in.poll(0.1);
  CHECK(in.maybe_send_return(0.1, r));
  CHECK_FALSE(in.maybe_send_return(0.6, r));  // 1 Hz by default
  CHECK(in.maybe_send_return(1.2, r));
  ::usleep(20000);
  const auto got = tacit::parse_gc_return_data(gc.receive());
  REQUIRE(std::holds_alternative<tacit::GcReturnData>(got));
  CHECK(std::get<tacit::GcReturnData>(got).player_num == 3);
  CHECK(std::get<tacit::GcReturnData>(got).pose[0] == 1000.0f);
  CHECK(in.returns_sent() == 2);
}

namespace {
struct NullSink final : tacit::OutputSink {
  void publish_role(const tacit::RoleReport&) override {}
  void publish_status(const tacit::DaemonStatus&) override {}
};
}  // namespace

TEST_CASE("gc in the core: its penalty holds the role, its budget at zero stops every send") {
  tacit::ManualClock clock;
  tacit::InprocBus bus;
  const tacit::DaemonConfig c = tacit::parse_daemon_config(
      "team: 7\nrobot: 2\nteam_size: 2\ntransport: cyclonedds\nmode: perfect\n", "gc.yaml");
  tacit::ShapedLink link(c, tacit::TransportContext{&clock, &bus});
  tacit::StaticPoseSource source(c.initial_pose);
  NullSink sink;
  tacit::DaemonCore core(tacit::to_agent_config(c), 1, link.channel(), link, source, sink,
                         link.max_payload(), &link.ledger());
  tacit::GameControllerView v;
  v.state = tacit::GameState::playing;
  v.message_budget = 0;
  core.set_game_controller(v);
  for (int i = 0; i < 30; ++i) {
    core.step(i / 30.0, tacit::GameState::playing);
    clock.advance(33'333'333);
  }
  CHECK(core.counters().events_published == 0);
  CHECK(core.agent().counters().sends_held_by_budget == 30);  // the agent held them, not the path
  CHECK(core.counters().sends_held_for_discovery == 0);
  CHECK(core.status(1.0).budget_remaining == 0);
  CHECK(core.status(1.0).gc_message_budget == 0);
  // The GameController gone: the daemon's own budget again (perfect mode sends every tick; the
  // teammate is absent, so the path holds the sends until the discovery grace of 3 s ends).
  core.set_game_controller(std::nullopt);
  for (int i = 30; i < 150; ++i) {
    core.step(i / 30.0, tacit::GameState::playing);
    clock.advance(33'333'333);
  }
  CHECK(core.counters().events_published > 0);
  CHECK(core.status(5.0).gc_message_budget == -1);
  v.message_budget = 500;
  v.penalized = true;
  core.set_game_controller(v);
  core.step(5.1, tacit::GameState::playing);
  CHECK(core.status(5.1).body == tacit::BodyState::penalized);
}
