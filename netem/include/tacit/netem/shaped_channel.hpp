#pragma once
// ShapedChannel: a Channel decorator that applies the shaper's stages to one robot's traffic.
// Sender-side stages run in publish(), receiver-side stages on what the inner channel delivered
// (in pump(), which take() and wait() call). docs/shaper.md gives the exact stage order.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tacit/netem/budget_ledger.hpp"
#include "tacit/netem/counters.hpp"
#include "tacit/netem/profile.hpp"
#include "tacit/transport/channel.hpp"
#include "tacit/transport/channel_decorator.hpp"
#include "tacit/transport/clock.hpp"

namespace tacit {

/// Who this shaper belongs to, and the optional shared budget authority.
struct ShapedChannelOptions {
  /// Own team id (stamped on own packets, with `sender`).
  std::optional<std::uint16_t> team;
  /// Own robot id. Known (together with team): publish(payload) is stamped by the shaper (team,
  /// sender, sequence, send time at publish) and sent with publish_packet(); the profile's
  /// partition rows apply. Unknown: publish(payload) is released with inner.publish(payload) (the
  /// inner channel stamps it); profiles with partitions or oversize: truncate are refused because
  /// they need the id (ShaperProfileError).
  std::optional<std::uint16_t> sender;
  /// The count the budget stage checks and adds own sends to: the simulator's GameController
  /// (shared by every robot of the team), or a robot's own view that its packet path adds the
  /// valid teammate packets to (budget_ledger.hpp). Not owned; must outlive the channel. Null:
  /// the shaper's own ledger, which counts this channel's sends only.
  TeamBudgetLedger* ledger = nullptr;
};

class ShapedChannel final : public ChannelDecorator {
 public:
  /// Wraps `inner`. The shaper's start (origin of phase times) is clock.now_ns() here. `seed`
  /// together with the own team/robot ids determines every random decision.
  /// Throws TransportError if inner is null; ShaperProfileError if the profile is invalid or
  /// needs the robot id that options do not give.
  ShapedChannel(std::unique_ptr<Channel> inner, const ShaperProfile& profile, const Clock& clock,
                std::uint64_t seed, const ShapedChannelOptions& options = {});
  ~ShapedChannel() override;

  // --- Channel ---
  /// Sender-side stages (size, send queue, budget, sender-side loss, rate), then the inner
  /// channel. Returns ok (also when the radio lost the packet: it was sent and counted),
  /// payload_too_large, queue_full, over_budget, closed, or the inner channel's status.
  TransportStatus publish(std::span<const std::uint8_t> payload) override;
  /// As publish(), for a fully formed packet (team, sender, sequence, stamp, flags kept).
  TransportStatus publish_packet(const TeamPacket& packet) override;
  /// pump(), then moves up to `max` delivered packets to `out`; receive_stamp_ns is the time the
  /// shaper released the packet (arrival + delay).
  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max = SIZE_MAX) override;
  /// Waits (on the inner channel, at most until the next delayed release) until a packet can be
  /// taken or `timeout` passes on the injected clock. With a clock that does not move while we
  /// wait (ManualClock) it returns after one pump.
  bool wait(std::chrono::nanoseconds timeout) override;
  /// Closes the inner channel; packets still in the send queue or delay line are dropped
  /// (counted dropped_at_close); already released ones can still be taken.
  void close() override;
  /// The application's view: published/publish_failed = publish() results, received/bytes =
  /// packets delivered by take(); own_samples_ignored, inbox_overflow and deserialize_failed from
  /// the inner channel.
  ChannelCounters counters() const override;
  // matched_peers() and backend_name() "netem(<inner>)": ChannelDecorator.

  // --- shaper control ---
  ShaperCounters shaper_counters() const;
  /// Live reload (e.g. on SIGHUP). Validates first and throws ShaperProfileError, keeping the old
  /// profile, when invalid. Keeps budget counts, queues, the start time and loss-chain states
  /// (a chain whose model changes restarts in state 1).
  void set_profile(const ShaperProfile& profile);
  ShaperProfile profile() const;
  /// Overrides reachability of `from_sender` (this robot hears it or not), taking precedence
  /// over the profile's partitions and phases until cleared.
  void set_reachable(std::uint16_t from_sender, bool reachable);
  /// Removes every set_reachable() override: the profile's partitions apply again.
  void clear_reachability_overrides();
  /// Whether a packet from `from_sender` arriving now would pass the partition stage.
  bool is_reachable(std::uint16_t from_sender) const;

  /// Budget packets counted by the ledger (ShapedChannelOptions::ledger; refused sends are not
  /// counted).
  std::uint64_t budget_used() const;
  /// budget_limit() − budget_used(), 0 when used up; TeamBudgetLedger::kUnlimited when the
  /// budget is disabled.
  std::uint64_t budget_remaining() const;
  /// profile.budget.packets, or TeamBudgetLedger::kUnlimited when the budget is disabled.
  std::uint64_t budget_limit() const;

  /// Hands send-queue packets whose serialisation has finished to the inner channel, takes
  /// everything the inner channel delivered through the receiver-side stages, and releases
  /// delayed packets whose time has come. Call it every tick in a lockstep simulation (senders
  /// before receivers). No-op after close().
  void pump();

  /// Earliest pending release (send queue or delay line), if any.
  std::optional<TimeNs> next_release_ns() const;
  /// The clock reading at construction: origin of phase times.
  TimeNs start_ns() const;
  /// Phase in force now (index into profile().phases), -1 for the base values.
  int current_phase() const;
  std::size_t send_queue_size() const;
  std::size_t delay_line_size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tacit
