// tacit-transport-peer: one channel in its own process, for the multi-process transport tests.
// Usage: tacit-transport-peer '<json>' with the members of Options below as keys, e.g.
//   tacit-transport-peer '{"transport":"fastdds","domain":140,"mode":"echo","sender":2}'
// (a JSON argument rather than flags keeps CLI11, 10-20 s per TU, out of this test helper).
// Output (stdout, one line each, flushed): "PEER READY", "PEER MATCHED <n>", "PEER SENT <n>",
// "PEER HEARD_ALL", "PEER RESULT <json>", or "PEER ERROR <message>" (exit status 2).
// A closed stdin means "stop".
//
// Modes:
//   echo  republish every packet from another sender (publish_packet: our team/sender, their
//         sequence, send stamp, flags and payload) until stdin closes or timeout_ms passes.
//   send  wait for expect_peers matched peers (and with wait_go for a line "GO" on stdin),
//         publish count pattern packets (tacit::test::pattern_payload) every interval_us,
//         print "PEER SENT <n>", then linger until stdin closes (reliable repairs go on).
//   count wait for peers, then receive until count packets arrived (or timeout), checking each
//         payload against the pattern of its sender and sequence.
//   mesh  publish a pattern packet every interval_us; print HEARD_ALL once packets from
//         expect_peers distinct senders arrived; run until stdin closes or timeout.
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "payload_pattern.hpp"
#include "tacit/transport/transport.hpp"

namespace {

using namespace std::chrono_literals;
using tacit::ReceivedPacket;
using tacit::TransportStatus;

void say(const std::string& line) {
  std::fputs(("PEER " + line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

/// True once stdin is closed (EOF) or has an error; never blocks.
bool stdin_closed() {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return false;
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return true;
  char buf[256];
  return ::read(STDIN_FILENO, buf, sizeof buf) <= 0;
}

/// Waits until a line "GO" arrives on stdin; false on EOF or when `deadline` passes.
bool wait_for_go(std::chrono::steady_clock::time_point deadline) {
  std::string line;
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, 10) <= 0) continue;
    char c = 0;
    if (::read(STDIN_FILENO, &c, 1) <= 0) return false;
    if (c != '\n') {
      line += c;
      continue;
    }
    if (line == "GO") return true;
    line.clear();
  }
  return false;
}

struct Options {
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;
  std::string topic = "tacit_team";
  std::uint16_t team = 1;
  std::uint16_t sender = 2;
  std::string mode = "echo";
  bool reliable = false;
  bool no_multicast = false;
  bool wait_go = false;
  std::string vendor_xml;
  std::uint32_t count = 10;
  std::size_t size = tacit::kMaxTeamPayload;
  int expect_peers = 1;
  std::uint32_t interval_us = 2000;
  std::uint32_t timeout_ms = 20000;
};

int run(const Options& o) {
  tacit::SteadyClock clock;
  tacit::TransportConfig tc;
  tc.backend = o.transport;
  tc.domain_id = o.domain;
  tc.allow_multicast = !o.no_multicast;
  tc.vendor_xml = o.vendor_xml;
  auto transport = tacit::make_transport(tc, {&clock, nullptr});
  tacit::ChannelConfig cc;
  cc.topic = o.topic;
  cc.team = o.team;
  cc.sender = o.sender;
  cc.qos.reliable = o.reliable;
  cc.qos.history_depth = o.reliable ? 256 : 16;
  cc.qos.inbox_capacity = 4096;
  auto channel = transport->open_channel(cc);
  say("READY");

  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::milliseconds(o.timeout_ms);
  auto timed_out = [&] { return std::chrono::steady_clock::now() >= deadline; };

  auto wait_peers = [&] {
    while (channel->matched_peers() < o.expect_peers) {
      if (timed_out()) throw tacit::TransportError("timeout waiting for matched peers");
      std::this_thread::sleep_for(5ms);
    }
    say("MATCHED " + std::to_string(channel->matched_peers()));
  };

  nlohmann::json result;
  std::vector<ReceivedPacket> got;
  std::uint64_t bad = 0;
  std::set<std::uint16_t> senders;
  std::uint64_t echoed = 0, echo_failed = 0, sent = 0, send_failed = 0;

  if (o.mode == "echo") {
    while (!timed_out() && !stdin_closed()) {
      if (!channel->wait(20ms)) continue;
      got.clear();
      channel->take(got);
      for (const auto& r : got) {
        tacit::TeamPacket echo = r.packet;
        echo.team = o.team;
        echo.sender = o.sender;
        senders.insert(r.packet.sender);
        if (channel->publish_packet(echo) == TransportStatus::ok) {
          ++echoed;
        } else {
          ++echo_failed;
        }
      }
    }
  } else if (o.mode == "send") {
    wait_peers();
    if (o.wait_go && !wait_for_go(deadline)) throw tacit::TransportError("no GO on stdin");
    for (std::uint32_t i = 0; i < o.count; ++i) {
      const auto payload = tacit::test::pattern_payload(o.sender, i, o.size);
      if (channel->publish(payload) == TransportStatus::ok) {
        ++sent;
      } else {
        ++send_failed;
      }
      if (o.interval_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(o.interval_us));
    }
    say("SENT " + std::to_string(sent));
    // Until stopped: "HEARD <n>" each time the count of packets received changes, so a test can
    // tell that its own packets reached this process.
    std::uint64_t heard = 0;
    while (!timed_out() && !stdin_closed()) {
      const auto received = channel->counters().received;
      if (received != heard) say("HEARD " + std::to_string(heard = received));
      std::this_thread::sleep_for(10ms);
    }
  } else if (o.mode == "count" || o.mode == "mesh") {
    const bool mesh = o.mode == "mesh";
    if (!mesh) wait_peers();
    std::uint64_t received = 0;
    std::uint32_t next_send = 0;
    auto last_send = std::chrono::steady_clock::time_point{};
    bool heard_all = false;
    while (!timed_out()) {
      if (mesh) {
        if (stdin_closed()) break;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_send >= std::chrono::microseconds(o.interval_us)) {
          const auto payload = tacit::test::pattern_payload(o.sender, next_send, o.size);
          if (channel->publish(payload) == TransportStatus::ok) {
            ++sent;
            ++next_send;
          } else {
            ++send_failed;
          }
          last_send = now;
        }
      } else if (received >= o.count) {
        break;
      }
      if (!channel->wait(5ms)) continue;
      got.clear();
      channel->take(got);
      for (const auto& r : got) {
        ++received;
        senders.insert(r.packet.sender);
        if (r.packet.payload !=
            tacit::test::pattern_payload(r.packet.sender, r.packet.sequence, o.size))
          ++bad;
      }
      if (mesh && !heard_all && static_cast<int>(senders.size()) >= o.expect_peers) {
        heard_all = true;
        say("HEARD_ALL");
      }
    }
    result["heard_all"] = heard_all;
  } else {
    throw tacit::TransportError("unknown mode '" + o.mode + "'");
  }

  const auto c = channel->counters();
  result["mode"] = o.mode;
  result["backend"] = channel->backend_name();
  result["received"] = c.received;
  result["own_samples_ignored"] = c.own_samples_ignored;
  result["inbox_overflow"] = c.inbox_overflow;
  result["published"] = c.published;
  result["publish_failed"] = c.publish_failed;
  result["bytes_received"] = c.bytes_received;
  result["echoed"] = echoed;
  result["echo_failed"] = echo_failed;
  result["sent"] = sent;
  result["send_failed"] = send_failed;
  result["bad_payloads"] = bad;
  result["senders"] = senders;
  result["matched_peers"] = channel->matched_peers();
  result["timed_out"] = timed_out();
  channel->close();
  say("RESULT " + result.dump());
  return 0;
}

/// Options from the JSON argument; unknown keys and wrong types are errors.
Options parse_options(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  if (!j.is_object()) throw std::invalid_argument("the argument must be a JSON object");
  const std::set<std::string> known{"transport",    "domain",      "topic",     "team",
                                    "sender",       "mode",        "reliable",  "no_multicast",
                                    "wait_go",      "vendor_xml",  "count",     "size",
                                    "expect_peers", "interval_us", "timeout_ms"};
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) throw std::invalid_argument("unknown option '" + key + "'");
  Options o;
  o.transport = j.value("transport", o.transport);
  o.domain = j.value("domain", o.domain);
  o.topic = j.value("topic", o.topic);
  o.team = j.value("team", o.team);
  o.sender = j.value("sender", o.sender);
  o.mode = j.value("mode", o.mode);
  o.reliable = j.value("reliable", o.reliable);
  o.no_multicast = j.value("no_multicast", o.no_multicast);
  o.wait_go = j.value("wait_go", o.wait_go);
  o.vendor_xml = j.value("vendor_xml", o.vendor_xml);
  o.count = j.value("count", o.count);
  o.size = j.value("size", o.size);
  o.expect_peers = j.value("expect_peers", o.expect_peers);
  o.interval_us = j.value("interval_us", o.interval_us);
  o.timeout_ms = j.value("timeout_ms", o.timeout_ms);
  if (o.size > tacit::kMaxTeamPayload) throw std::invalid_argument("size over 128");
  const std::set<std::string> modes{"echo", "send", "count", "mesh"};
  if (!modes.count(o.mode)) throw std::invalid_argument("unknown mode '" + o.mode + "'");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fputs("usage: tacit-transport-peer '<json options>' (see the source's header)\n", stderr);
    return 2;
  }
  try {
    return run(parse_options(argv[1]));
  } catch (const std::exception& e) {
    say(std::string("ERROR ") + e.what());
    return 2;
  }
}
