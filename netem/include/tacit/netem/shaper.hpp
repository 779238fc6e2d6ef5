#pragma once
// The netem shaper: decorates any Channel so it behaves like the paper's constrained radio
// (RoboCup SPL: 1200 packets per team per match, 128-byte payloads, lossy WiFi). Linux netem is
// not available in the target kernel; this is the only channel emulation. See docs/shaper.md.
#include <cstdint>
#include <memory>

#include "tacit/netem/budget_ledger.hpp"
#include "tacit/netem/counters.hpp"
#include "tacit/netem/profile.hpp"
#include "tacit/netem/shaped_channel.hpp"
#include "tacit/transport/channel.hpp"
#include "tacit/transport/clock.hpp"
#include "tacit/transport/transport.hpp"

namespace tacit {

/// Wraps `inner` without knowing the own team/robot id (see ShapedChannelOptions for what that
/// implies). The result is a ShapedChannel (dynamic_cast for the shaper controls).
/// Throws TransportError (null inner) or ShaperProfileError (invalid profile).
std::unique_ptr<Channel> make_shaped_channel(std::unique_ptr<Channel> inner,
                                             const ShaperProfile& profile, const Clock& clock,
                                             std::uint64_t seed);

/// Wraps `inner` with identity and an optional shared ledger. Same errors as above.
std::unique_ptr<ShapedChannel> make_shaped_channel(std::unique_ptr<Channel> inner,
                                                   const ShaperProfile& profile, const Clock& clock,
                                                   std::uint64_t seed,
                                                   const ShapedChannelOptions& options);

/// Opens `config` on `transport` and wraps it, with team and robot id taken from `config`.
/// Throws what open_channel() throws, TransportError or ShaperProfileError.
std::unique_ptr<ShapedChannel> open_shaped_channel(Transport& transport,
                                                   const ChannelConfig& config,
                                                   const ShaperProfile& profile, const Clock& clock,
                                                   std::uint64_t seed,
                                                   TeamBudgetLedger* ledger = nullptr);

}  // namespace tacit
