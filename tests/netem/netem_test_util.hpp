#pragma once
// Shared set-up for the netem tests: N inproc channels on one InprocBus, one ManualClock, each
// wrapped in a shaper with its own identity.
#include <cstdint>
#include <memory>
#include <vector>

#include "tacit/netem/shaper.hpp"
#include "tacit/transport/inproc.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit::test {

inline constexpr TimeNs kMs = 1'000'000;
inline constexpr TimeNs kSec = 1'000'000'000;

struct ShapedTeam {
  ManualClock clock{0};
  InprocBus bus;
  std::unique_ptr<Transport> transport;
  std::vector<std::unique_ptr<ShapedChannel>> robots;

  /// Robots get ids 1..n on team `team`, seeds `seed` each (the shaper mixes in the robot id).
  ShapedTeam(std::size_t n, const ShaperProfile& profile, std::uint64_t seed = 42,
             TeamBudgetLedger* ledger = nullptr, std::uint16_t team = 7,
             std::size_t inbox_capacity = 1u << 20) {
    TransportConfig cfg;
    cfg.backend = "inproc";
    transport = make_transport(cfg, {&clock, &bus});
    for (std::size_t i = 0; i < n; ++i) {
      ChannelConfig c;
      c.topic = "team";
      c.team = team;
      c.sender = static_cast<std::uint16_t>(i + 1);
      c.qos.inbox_capacity = inbox_capacity;
      robots.push_back(open_shaped_channel(*transport, c, profile, clock, seed, ledger));
    }
  }

  ShapedChannel& robot(std::size_t id) { return *robots.at(id - 1); }

  void pump_all() {
    for (auto& r : robots) r->pump();
  }

  /// Everything robot `id` can take now.
  std::vector<ReceivedPacket> take(std::size_t id) {
    std::vector<ReceivedPacket> out;
    robot(id).take(out);
    return out;
  }
};

inline std::vector<std::uint8_t> payload_of(std::uint32_t i, std::size_t size = 16) {
  std::vector<std::uint8_t> p(size);
  for (std::size_t k = 0; k < size; ++k) p[k] = static_cast<std::uint8_t>((i >> (8 * (k % 4))) + k);
  return p;
}

inline ShaperProfile unlimited_profile() {
  ShaperProfile p;
  p.budget.enabled = false;
  return p;
}

}  // namespace tacit::test
