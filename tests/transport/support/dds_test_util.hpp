#pragma once
// Small helpers shared by the DDS transport tests.
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tacit/transport/transport.hpp"

namespace tacit::test {

/// Domain ids of the DDS tests: every test case takes its own (base + n) so that CTest can run
/// them in parallel. Bases: channel tests 10 (10..27), process tests 30 (30..43), scale tests 44
/// (44..46), DDS Security tests 50 (50..55), local-topic tests 70 (70..83), deserialization tests
/// 84 (84..89). The daemon tests use 61..69 (test_team_up; 68 and 69 the spl-udp cases, whose
/// team, GameController and return UDP ports are 61000 + 100·k + domain) and 90..96
/// (test_tacitd_process), the hostile-input tests 58 and 59 (test_hostile).
///
/// Every id is at most kMaxTestDomain: the RTPS well-known ports of domain d start at
/// 7400 + 250·d, and above d = 100 they fall into Linux's ephemeral range (32768..60999). There a
/// participant of another test can hold such a port as its own ephemeral socket and then receives
/// this domain's discovery traffic; DDSI does not carry the domain id, so the participants match
/// across domains. That is the likely cause of a CI failure in which test_dds_scale matched 16
/// peers where 11 were expected, while a second scale test ran at the same time one domain higher.
inline constexpr std::uint32_t kMaxTestDomain = 100;

inline std::uint32_t domain_id(std::uint32_t base, std::uint32_t n) {
  if (base + n > kMaxTestDomain)
    throw std::logic_error("test domain id " + std::to_string(base + n) +
                           " is above 100: its ports are in the ephemeral range");
  return base + n;
}

/// Polls `done` every 5 ms until it returns true or `timeout` passes; returns its last value.
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

inline TransportConfig dds_config(const std::string& backend, std::uint32_t domain) {
  TransportConfig c;
  c.backend = backend;
  c.domain_id = domain;
  return c;
}

inline ChannelConfig channel_config(std::uint16_t team, std::uint16_t sender,
                                    bool reliable = false) {
  ChannelConfig c;
  c.team = team;
  c.sender = sender;
  c.qos.reliable = reliable;
  c.qos.history_depth = reliable ? 256 : 16;
  return c;
}

/// Takes everything until `n` packets have been collected in `out` or `timeout` passes.
inline std::size_t collect(Channel& ch, std::vector<ReceivedPacket>& out, std::size_t n,
                           std::chrono::milliseconds timeout = std::chrono::milliseconds(20000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    if (ch.wait(std::chrono::milliseconds(20))) ch.take(out);
  }
  return out.size();
}

}  // namespace tacit::test
