#pragma once
// Small helpers shared by the DDS transport tests.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "tacit/transport/transport.hpp"

namespace tacit::test {

/// Domain ids of the DDS tests: every test case takes its own (base + n) so that CTest can run
/// them in parallel. Bases: channel tests 100, process tests 130, scale tests 170, local-topic
/// tests 200 (test_local_dds.cpp, 200..213).
inline std::uint32_t domain_id(std::uint32_t base, std::uint32_t n) {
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
