// tacit-local-peer: one local channel (Transport::open_local) in its own process, for the
// multi-process local-topic tests (tests/transport/test_local_dds.cpp).
// Usage: tacit-local-peer '<json>' with the members of Options below as keys, e.g.
//   tacit-local-peer '{"transport":"fastdds","domain":201,"mode":"echo"}'
// Output (stdout, one line each, flushed): "PEER READY", "PEER SENT <n>", "PEER RESULT <json>",
// or "PEER ERROR <message>" (exit status 2). A closed stdin means "stop".
//
// A sample whose stamp_ns is -1 is a probe (handshake, see the test); probes are echoed like
// other samples in echo mode and never counted as data.
//
// Modes:
//   echo   publish and subscribe all three topics; republish every sample taken, unchanged, on
//          its own topic, until stdin closes or timeout_ms passes. (A channel never receives its
//          own writes, so echoes are not echoed again.)
//   burst  publish perception probes (robot robots[0]) every 20 ms until a status sample
//          arrives (the test heard a probe: perception is matched both ways), then publish
//          count perception samples back to back, robot robots[k % robots.size()] and stamp_ns
//          k, print "PEER SENT <n>", and linger until stdin closes (reliable repairs go on).
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "local_samples.hpp"
#include "tacit/transport/transport.hpp"

namespace {

using namespace std::chrono_literals;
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

struct Options {
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;
  std::string mode = "echo";
  std::uint32_t count = 200;
  std::vector<std::uint16_t> robots{1};
  std::uint32_t history_depth = 8;
  std::uint32_t timeout_ms = 30000;
};

int run(const Options& o) {
  tacit::SteadyClock clock;
  tacit::TransportConfig tc;
  tc.backend = o.transport;
  tc.domain_id = o.domain;
  auto transport = tacit::make_transport(tc, {&clock, nullptr});
  tacit::LocalChannelConfig lc;
  lc.history_depth = o.history_depth;
  lc.inbox_capacity = 4096;
  constexpr std::uint8_t kAll = tacit::kLocalPerception | tacit::kLocalRole | tacit::kLocalStatus;
  if (o.mode == "echo") {
    lc.publish = kAll;
    lc.subscribe = kAll;
  } else {
    lc.publish = tacit::kLocalPerception;
    lc.subscribe = tacit::kLocalStatus;
  }
  auto channel = transport->open_local(lc);
  say("READY");

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(o.timeout_ms);
  auto timed_out = [&] { return std::chrono::steady_clock::now() >= deadline; };
  std::uint64_t echoed = 0, echo_failed = 0, sent = 0, send_failed = 0, probes = 0;
  std::vector<tacit::local::PerceptionInput> ps;
  std::vector<tacit::local::RoleOutput> rs;
  std::vector<tacit::local::RobotStatus> ss;
  auto count_status = [&](TransportStatus st) {
    if (st == TransportStatus::ok) {
      ++echoed;
    } else {
      ++echo_failed;
    }
  };

  if (o.mode == "echo") {
    while (!timed_out() && !stdin_closed()) {
      if (!channel->wait(20ms)) continue;
      ps.clear();
      rs.clear();
      ss.clear();
      channel->take(ps);
      channel->take(rs);
      channel->take(ss);
      for (const auto& s : ps) count_status(channel->publish(s));
      for (const auto& s : rs) count_status(channel->publish(s));
      for (const auto& s : ss) count_status(channel->publish(s));
    }
  } else {
    bool acked = false;
    while (!acked) {
      if (timed_out()) throw tacit::TransportError("timeout waiting for the test's status ack");
      tacit::local::PerceptionInput probe;
      probe.robot = o.robots.front();
      probe.stamp_ns = -1;
      if (channel->publish(probe) == TransportStatus::ok) ++probes;
      if (channel->wait(20ms) && channel->take(ss) > 0) acked = true;
    }
    for (std::uint32_t k = 0; k < o.count; ++k) {
      auto p = tacit::test::full_perception(o.robots[k % o.robots.size()], k);
      p.stamp_ns = k;
      if (channel->publish(p) == TransportStatus::ok) {
        ++sent;
      } else {
        ++send_failed;
      }
    }
    say("SENT " + std::to_string(sent));
    while (!timed_out() && !stdin_closed()) std::this_thread::sleep_for(10ms);
  }

  const auto c = channel->counters();
  nlohmann::json result;
  result["mode"] = o.mode;
  result["backend"] = channel->backend_name();
  result["received"] = c.received;
  result["published"] = c.published;
  result["publish_failed"] = c.publish_failed;
  result["inbox_overflow"] = c.inbox_overflow;
  result["echoed"] = echoed;
  result["echo_failed"] = echo_failed;
  result["sent"] = sent;
  result["send_failed"] = send_failed;
  result["probes"] = probes;
  result["timed_out"] = timed_out();
  channel->close();
  say("RESULT " + result.dump());
  return 0;
}

/// Options from the JSON argument; unknown keys and wrong types are errors.
Options parse_options(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  if (!j.is_object()) throw std::invalid_argument("the argument must be a JSON object");
  const std::set<std::string> known{"transport", "domain",        "mode",      "count",
                                    "robots",    "history_depth", "timeout_ms"};
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) throw std::invalid_argument("unknown option '" + key + "'");
  Options o;
  o.transport = j.value("transport", o.transport);
  o.domain = j.value("domain", o.domain);
  o.mode = j.value("mode", o.mode);
  o.count = j.value("count", o.count);
  o.robots = j.value("robots", o.robots);
  o.history_depth = j.value("history_depth", o.history_depth);
  o.timeout_ms = j.value("timeout_ms", o.timeout_ms);
  if (o.robots.empty()) throw std::invalid_argument("robots must not be empty");
  if (o.mode != "echo" && o.mode != "burst")
    throw std::invalid_argument("unknown mode '" + o.mode + "'");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fputs("usage: tacit-local-peer '<json options>' (see the source's header)\n", stderr);
    return 2;
  }
  try {
    return run(parse_options(argv[1]));
  } catch (const std::exception& e) {
    say(std::string("ERROR ") + e.what());
    return 2;
  }
}
