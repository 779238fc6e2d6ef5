#pragma once
// Starting tacit-transport-peer (tests/transport/peer) from a test and reading its report.
// The ChildProcess destructor always ends and reaps the peer, also when a REQUIRE fails: it
// closes the peer's stdin (its "stop"), waits up to 3 s, then SIGKILLs it.
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tacit/process/child_process.hpp"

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
  nlohmann::json j{{"transport", a.transport},
                   {"domain", a.domain},
                   {"mode", a.mode},
                   {"team", a.team},
                   {"sender", a.sender},
                   {"reliable", a.reliable},
                   {"no_multicast", a.no_multicast},
                   {"wait_go", a.wait_go},
                   {"count", a.count},
                   {"size", a.size},
                   {"expect_peers", a.expect_peers},
                   {"interval_us", a.interval_us},
                   {"timeout_ms", a.timeout_ms}};
  if (!a.vendor_xml.empty()) j["vendor_xml"] = a.vendor_xml;
  return {TACIT_TRANSPORT_PEER, j.dump()};
}

/// How a peer runs: stdin and stdout connected to the test, stderr the test's.
inline ChildOptions peer_options() {
  ChildOptions o;
  o.stdin_from = ChildOptions::Input::pipe;
  o.stdout_to = ChildOptions::Output::pipe;
  o.grace = std::chrono::milliseconds(3000);
  return o;
}

/// A running peer.
class Peer {
 public:
  explicit Peer(const PeerArgs& args) : process_(peer_argv(args), peer_options()) {}
  /// Any peer executable speaking the same "PEER ..." protocol (e.g. tacit-local-peer).
  explicit Peer(const std::vector<std::string>& argv) : process_(argv, peer_options()) {}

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
