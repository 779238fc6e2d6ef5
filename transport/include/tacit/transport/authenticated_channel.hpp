#pragma once
// AuthenticatedChannel: a Channel decorator that signs what it publishes with the team key and
// passes up only packets that carry a valid tag and a fresh counter. Stack in a daemon:
//   application → AuthenticatedChannel → ShapedChannel (netem: the radio) → DDS
// so a packet the shaper corrupts or truncates fails the tag check here.
//
// Wire format: the trailer lives inside the 128-byte payload (its cost is bytes of the SPL
// budget unit, docs/reliability.md "Authenticated team packets"):
//   payload' = payload (<= 112 B) ‖ counter (8 B, little endian) ‖ tag (8 B)
//   tag      = HMAC-SHA-256(key, "tacit-team-v1" ‖ team (2 B LE) ‖ sender (2 B LE) ‖ counter ‖
//              payload) cut to its first 8 bytes (libsodium crypto_auth_hmacsha256)
// counter  = the counter clock's reading in µs (SystemClock: wall time, so it keeps increasing
//            across a daemon restart and a reboot), or last counter + 1 when the clock has not
//            moved on. TeamPacket::sequence, send_stamp_ns and flags are NOT covered (the
//            backends and the shaper set them); team and sender are.
// Receiving (take / wait), in order, each reject counted by cause:
//   too short for a trailer → rejected_too_short; tag wrong (foreign key, forged, corrupted,
//   truncated) → rejected_bad_mac; |counter − counter clock| > max_skew_ns (when enabled) →
//   rejected_skew; per-sender window (ReplayWindow: the 64 highest counters accepted): counter
//   kept → rejected_duplicate, below the lowest kept → rejected_replay; a new sender while
//   max_senders are tracked → rejected_table_full. Only authenticated packets create a window.
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tacit/transport/channel.hpp"
#include "tacit/transport/channel_decorator.hpp"
#include "tacit/transport/clock.hpp"
#include "tacit/transport/sequence_window.hpp"
#include "tacit/transport/team_key.hpp"

namespace tacit {

inline constexpr std::size_t kAuthCounterBytes = 8;
inline constexpr std::size_t kAuthTagBytes = 8;
/// Bytes the authentication takes from every payload.
inline constexpr std::size_t kAuthTrailerBytes = kAuthCounterBytes + kAuthTagBytes;
/// Largest application payload of an authenticated channel (128 − 16 = 112): the codec's
/// max_bytes (encode_event(event, kMaxAuthenticatedPayload)).
inline constexpr std::size_t kMaxAuthenticatedPayload = kMaxTeamPayload - kAuthTrailerBytes;

struct AuthChannelOptions {
  /// Own team and robot id: the MAC covers them, so they must equal what the inner channel
  /// stamps on publish(payload) (its ChannelConfig, or ShapedChannelOptions); otherwise every
  /// receiver rejects our packets as bad_mac.
  std::uint16_t team = 0;
  std::uint16_t sender = 0;
  /// A received counter farther than this from the counter clock (in either direction) is
  /// rejected (rejected_skew). Only meaningful when every robot's counter clock is synchronised
  /// (NTP/chrony); it is what protects a receiver that has just restarted (empty windows) from
  /// replays of old captures. 0 disables the check.
  TimeNs max_skew_ns = 0;
  /// Most senders tracked (one window each); packets of one more are rejected.
  std::size_t max_senders = 1024;
};

/// Per-cause counters. Monotonic.
struct AuthCounters {
  // --- publish ---
  std::uint64_t sent = 0;               ///< signed and accepted by the inner channel
  std::uint64_t refused_too_large = 0;  ///< payload over kMaxAuthenticatedPayload
  std::uint64_t inner_failed = 0;       ///< the inner channel returned anything but ok
  // --- take ---
  std::uint64_t received = 0;             ///< packets taken from the inner channel
  std::uint64_t accepted = 0;             ///< passed up (trailer stripped)
  std::uint64_t accepted_late = 0;        ///< ... of which reordered within the window
  std::uint64_t rejected_too_short = 0;   ///< payload shorter than the trailer
  std::uint64_t rejected_bad_mac = 0;     ///< foreign key, forged, corrupted or truncated
  std::uint64_t rejected_skew = 0;        ///< counter too far from our clock (max_skew_ns)
  std::uint64_t rejected_duplicate = 0;   ///< counter seen already (network duplicate or replay)
  std::uint64_t rejected_replay = 0;      ///< counter older than the sender's window
  std::uint64_t rejected_table_full = 0;  ///< one sender more than max_senders
};

/// Every counter as (name, value), names as the struct fields, in declaration order.
std::vector<std::pair<std::string, std::uint64_t>> counters_as_list(const AuthCounters& c);

class AuthenticatedChannel final : public ChannelDecorator {
 public:
  /// Wraps `inner`. `counter_clock` gives the send counters (µs) and the skew check's "now";
  /// use a SystemClock in a daemon. The key is copied (wiped at destruction).
  /// Throws TransportError if inner is null or libsodium cannot be initialised.
  AuthenticatedChannel(std::unique_ptr<Channel> inner, const TeamKey& key,
                       const Clock& counter_clock, const AuthChannelOptions& options);
  ~AuthenticatedChannel() override;

  // --- Channel ---
  /// Appends counter and tag, then inner.publish(). Returns payload_too_large for a payload
  /// over kMaxAuthenticatedPayload (nothing sent), else the inner channel's status.
  TransportStatus publish(std::span<const std::uint8_t> payload) override;
  /// As publish(), for a formed packet: the tag covers packet.team and packet.sender (not
  /// options), the trailer is appended to packet.payload, then inner.publish_packet().
  TransportStatus publish_packet(const TeamPacket& packet) override;
  /// Moves up to `max` accepted packets (trailer stripped, other fields as received) to `out`.
  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max = SIZE_MAX) override;
  /// Waits on the inner channel and checks what arrived; true when an accepted packet can be
  /// taken. May return false before `timeout` when everything that arrived was rejected.
  bool wait(std::chrono::nanoseconds timeout) override;
  void close() override;
  /// The application's view: published/publish_failed = publish() results, bytes without the
  /// trailer, received/bytes_received = accepted packets; own_samples_ignored, inbox_overflow
  /// and deserialize_failed from the inner channel.
  ChannelCounters counters() const override;
  // matched_peers() and backend_name() "auth(<inner>)": ChannelDecorator.

  AuthCounters auth_counters() const;
  /// Senders with a window.
  std::size_t sender_count() const;

 private:
  TransportStatus sign_and_publish(TeamPacket packet, bool as_packet);
  /// Checks one packet; on acceptance strips the trailer and returns true. Lock held.
  bool verify(ReceivedPacket& received);
  /// Takes everything the inner channel has (up to max) through verify() into pending_.
  void pump(std::size_t max);

  const Clock& counter_clock_;
  AuthChannelOptions options_;
  /// HMAC state after the key and the context string; copied for every packet.
  struct MacState;
  std::unique_ptr<MacState> mac_;
  mutable std::mutex mutex_;
  std::uint64_t last_counter_ = 0;
  bool sent_any_ = false;
  std::unordered_map<std::uint32_t, ReplayWindow> windows_;
  std::deque<ReceivedPacket> pending_;
  std::vector<ReceivedPacket> scratch_;
  AuthCounters counters_;
  ChannelCounters app_counters_;
};

}  // namespace tacit
