#pragma once
// Per-sender duplicate / replay detection on packet numbers (pure logic: no crypto, no I/O).
//
// SequenceWindow: one sender's sliding window over a number space of `bits` bits with serial
// (RFC 1982) arithmetic: the highest number seen plus a bitmap of the 64 numbers below it. It
// says where a number falls (first, ahead, in the window and new, already seen, behind the
// window); the caller decides what "behind" means. The authenticated channel treats it as a
// replay (its counters never go back); SequenceFilter, for teams without a key, as a restart.
//
// SequenceFilter: the per-sender table for unauthenticated teams, on TeamPacket::sequence (32
// bits, restarts at 0 when the sender's channel is re-created). Rules (docs/reliability.md,
// "Authenticated team packets" → "Without a key"):
//   - ahead of the highest number: accepted (a jump over lost packets included);
//   - in the window, not seen: accepted late (reordered);
//   - already seen: rejected as a duplicate (network or shaper duplicate, or a replay);
//   - not ahead, but restarted: accepted and counted as a restart, the window starts again at
//     this number. "Restarted" is any of: (a) behind the window; (b) sent after the sender's
//     newest packet (send_stamp_ns greater) although numbered lower: a daemon restart on the
//     same boot (the monotonic stamp went on, the sequence started again); (c) received more than
//     restart_gap_ns after the sender's last accepted packet: a reboot (the stamp started again
//     too) — a network duplicate does not arrive that late.
// Without a key nothing better is possible: an old packet replayed by anyone is accepted as a
// "restart". Use a team key (AuthenticatedChannel) where that matters.
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tacit/transport/clock.hpp"
#include "tacit/transport/packet.hpp"

namespace tacit {

/// Where a number falls relative to a SequenceWindow.
enum class WindowPosition : std::uint8_t {
  first,          ///< nothing recorded yet
  ahead,          ///< newer than the highest recorded number
  in_window_new,  ///< older than the highest, within the window, not recorded
  seen,           ///< recorded already (equal to the highest or marked in the window)
  behind,         ///< older than the window (or exactly half the number space away)
};

const char* to_string(WindowPosition p);

class SequenceWindow {
 public:
  /// Numbers below the highest that the window remembers (the bitmap).
  static constexpr std::uint64_t kSize = 64;

  /// A window over numbers modulo 2^bits. Precondition: 2 <= bits <= 64 (clamped otherwise).
  /// Numbers passed in are reduced modulo 2^bits.
  explicit SequenceWindow(unsigned bits = 64);

  /// Where `number` falls. Serial arithmetic: `number` is ahead when (number − highest) mod 2^bits
  /// is in [1, 2^(bits−1)); behind by d when (highest − number) mod 2^bits = d, d >= kSize or
  /// d = 2^(bits−1).
  WindowPosition classify(std::uint64_t number) const;

  /// Records `number` and returns where it fell before: first / ahead → it becomes the highest
  /// (the window slides); in_window_new → marked; seen and behind → nothing changes.
  WindowPosition record(std::uint64_t number);

  /// Forgets everything, then records `number` as the only number seen (a sender restart).
  void reset(std::uint64_t number);

  bool empty() const { return !has_highest_; }
  /// Highest number recorded; 0 when empty().
  std::uint64_t highest() const { return highest_; }
  unsigned bits() const { return bits_; }

 private:
  std::uint64_t mask() const;
  unsigned bits_;
  bool has_highest_ = false;
  std::uint64_t highest_ = 0;
  std::uint64_t seen_ = 0;  ///< bit i: highest − i recorded (bit 0 = the highest itself)
};

/// The replay window of the authenticated channel: the kSize highest counters accepted from one
/// sender, for counters that are unique and increasing but not dense (µs of a clock: two packets
/// sent 10 ms apart are 10 000 apart, so a bitmap over the numbers below the highest would span
/// only 64 µs). A counter above the highest is ahead; one of the kept counters is seen; one
/// between the lowest and the highest kept, not kept, is in the window (reordered); one below the
/// lowest kept is behind (a replay, or a packet overtaken by kSize later ones). No wrap-around:
/// 64-bit counters of µs do not wrap.
class ReplayWindow {
 public:
  static constexpr std::size_t kSize = 64;

  WindowPosition classify(std::uint64_t counter) const;
  /// Records `counter` when it is first / ahead / in_window_new (the lowest kept counter is
  /// dropped when kSize are kept) and returns where it fell before; seen and behind change
  /// nothing.
  WindowPosition record(std::uint64_t counter);
  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  /// Highest counter recorded; 0 when empty().
  std::uint64_t highest() const { return count_ ? kept_[count_ - 1] : 0; }
  /// Lowest counter still kept; 0 when empty().
  std::uint64_t lowest() const { return count_ ? kept_[0] : 0; }

 private:
  std::array<std::uint64_t, kSize> kept_{};  ///< ascending, count_ valid entries
  std::size_t count_ = 0;
};

/// What SequenceFilter::check() decided for one packet.
enum class SequenceDecision : std::uint8_t {
  accept_first,       ///< first packet of this sender
  accept,             ///< ahead of the sender's highest sequence
  accept_late,        ///< within the window, not seen before (reordered)
  accept_restart,     ///< the sender restarted (see the rules above); window starts again
  reject_duplicate,   ///< seen already within the window
  reject_table_full,  ///< a new sender while max_senders senders are tracked
};

const char* to_string(SequenceDecision d);
/// Whether the packet should be passed on (every accept_* value).
bool is_accepted(SequenceDecision d);

struct SequenceFilterOptions {
  /// Most (team, sender) pairs tracked; a packet of one more sender is rejected
  /// (reject_table_full). Bounds the memory a flood of invented sender ids can take.
  std::size_t max_senders = 1024;
  /// A packet not ahead of the sender's highest, received more than this after the sender's
  /// last accepted packet, is a restart (rule c). <= 0 disables rule c.
  TimeNs restart_gap_ns = 2'000'000'000;
};

/// Counters of a SequenceFilter. Monotonic.
struct SequenceFilterCounters {
  std::uint64_t checked = 0;              ///< check() calls
  std::uint64_t accepted = 0;             ///< every accept_* decision
  std::uint64_t first = 0;                ///< accept_first
  std::uint64_t late = 0;                 ///< accept_late
  std::uint64_t restarts = 0;             ///< accept_restart (all rules)
  std::uint64_t restarts_behind = 0;      ///< ... by rule (a): behind the window
  std::uint64_t restarts_stamp = 0;       ///< ... by rule (b): newer send stamp
  std::uint64_t restarts_gap = 0;         ///< ... by rule (c): long silence
  std::uint64_t rejected_duplicate = 0;   ///< reject_duplicate
  std::uint64_t rejected_table_full = 0;  ///< reject_table_full
};

/// Every counter as (name, value), names as the struct fields, in declaration order.
std::vector<std::pair<std::string, std::uint64_t>> counters_as_list(
    const SequenceFilterCounters& c);

/// Per-(team, sender) duplicate filter on TeamPacket::sequence for teams without a key. Not
/// thread-safe: one receive path owns it.
class SequenceFilter {
 public:
  explicit SequenceFilter(const SequenceFilterOptions& options = {});

  /// Decides on `packet` (team, sender, sequence, send_stamp_ns) received at `receive_ns` (the
  /// receiver's clock, e.g. ReceivedPacket::receive_stamp_ns), records it when accepted and
  /// counts the decision. Never throws.
  SequenceDecision check(const TeamPacket& packet, TimeNs receive_ns);

  /// Forgets one sender (e.g. it left the team). No-op when unknown.
  void forget(std::uint16_t team, std::uint16_t sender);
  std::size_t sender_count() const { return senders_.size(); }
  const SequenceFilterCounters& counters() const { return counters_; }
  const SequenceFilterOptions& options() const { return options_; }

 private:
  struct Sender {
    SequenceWindow window{32};
    TimeNs highest_stamp_ns = 0;  ///< send stamp of the packet with the highest sequence
    TimeNs last_accept_ns = 0;    ///< receiver's clock at the last accepted packet
  };
  SequenceFilterOptions options_;
  std::unordered_map<std::uint32_t, Sender> senders_;
  SequenceFilterCounters counters_;
};

}  // namespace tacit
