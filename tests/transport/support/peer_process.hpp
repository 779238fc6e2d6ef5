#pragma once
// Starting tacit-transport-peer (tests/transport/peer) from a test and reading its report.
// The ChildProcess destructor always ends and reaps the peer, also when a REQUIRE fails.
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tacit/bench/child_process.hpp"

namespace tacit::test {

/// Command line of one peer; see tests/transport/peer/transport_peer.cpp for the modes.
struct PeerArgs {
  std::string transport = "cyclonedds";
  std::uint32_t domain = 0;
  std::string mode = "echo";
  std::uint16_t team = 1;
  std::uint16_t sender = 2;
  bool reliable = false;
  bool no_multicast = false;
  bool wait_go = false;
  std::string vendor_xml;
  std::uint32_t count = 10;
  std::size_t size = 128;
  int expect_peers = 1;
  std::uint32_t interval_us = 2000;
  std::uint32_t timeout_ms = 30000;
};

inline std::vector<std::string> peer_argv(const PeerArgs& a) {
  std::vector<std::string> v{TACIT_TRANSPORT_PEER,
                             "--transport",
                             a.transport,
                             "--domain",
                             std::to_string(a.domain),
                             "--mode",
                             a.mode,
                             "--team",
                             std::to_string(a.team),
                             "--sender",
                             std::to_string(a.sender),
                             "--count",
                             std::to_string(a.count),
                             "--size",
                             std::to_string(a.size),
                             "--expect-peers",
                             std::to_string(a.expect_peers),
                             "--interval-us",
                             std::to_string(a.interval_us),
                             "--timeout-ms",
                             std::to_string(a.timeout_ms)};
  if (a.reliable) v.push_back("--reliable");
  if (a.no_multicast) v.push_back("--no-multicast");
  if (a.wait_go) v.push_back("--wait-go");
  if (!a.vendor_xml.empty()) {
    v.push_back("--vendor-xml");
    v.push_back(a.vendor_xml);
  }
  return v;
}

/// A running peer.
class Peer {
 public:
  explicit Peer(const PeerArgs& args) : process_(peer_argv(args)) {}

  ChildProcess& process() { return process_; }

  /// Waits for "PEER READY"; false on timeout, exit or "PEER ERROR".
  bool ready(std::chrono::milliseconds timeout = std::chrono::milliseconds(15000)) {
    return wait_for("READY", timeout).has_value();
  }

  /// Waits for the line "PEER <word>..." and returns what follows the word; nullopt on
  /// timeout, exit, or a "PEER ERROR" line (whose text is kept in error()).
  std::optional<std::string> wait_for(const std::string& word, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      auto line = process_.wait_for_line("PEER ", std::max(left, std::chrono::milliseconds(0)));
      if (!line) return std::nullopt;
      if (line->rfind("ERROR", 0) == 0) {
        error_ = *line;
        return std::nullopt;
      }
      if (line->rfind(word, 0) == 0) return line->substr(word.size());
    }
  }

  /// Closes the peer's stdin (its "stop") and parses its RESULT line. Empty object (and
  /// error() set) if no result arrives within `timeout`.
  nlohmann::json stop_and_result(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(15000)) {
    process_.close_stdin();
    auto text = wait_for("RESULT ", timeout);
    if (!text) return nlohmann::json::object();
    return nlohmann::json::parse(*text);
  }

  const std::string& error() const { return error_; }

 private:
  ChildProcess process_;
  std::string error_;
};

}  // namespace tacit::test
