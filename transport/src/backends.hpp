#pragma once
// Private: factory functions of the vendor backends, each defined in its own source file so
// that vendor headers stay inside one translation unit per vendor, and the checks both DDS
// backends share (defined in factory.cpp, no vendor headers).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tacit/transport/transport.hpp"

namespace tacit::detail {

#ifdef TACIT_HAVE_CYCLONEDDS
std::unique_ptr<Transport> make_cyclonedds_transport(const TransportConfig& config,
                                                     const TransportContext& context);
#endif
#ifdef TACIT_HAVE_FASTDDS
std::unique_ptr<Transport> make_fastdds_transport(const TransportConfig& config,
                                                  const TransportContext& context);
#endif

std::unique_ptr<Transport> make_spl_udp_transport(const TransportConfig& config,
                                                  const TransportContext& context);

/// Largest DDS domain id whose RTPS ports (7400 + 250·d + offsets) still fit in 16 bits.
inline constexpr std::uint32_t kMaxDdsDomainId = 232;

/// Participant indexes / ids a host may use for unicast discovery (Cyclone's
/// MaxAutoParticipantIndex + 1, Fast DDS's maxInitialPeersRange). Enough for a team of 7, a
/// simulator, tools and headroom; see docs/dds-interop.md.
inline constexpr std::uint32_t kDdsParticipantsPerHost = 32;

/// Checks the fields of `config` both DDS backends rely on: domain_id <= kMaxDdsDomainId,
/// interface_address and every entry of peers a dotted-quad IPv4 address. Throws TransportError
/// whose message starts with `backend` and names the bad field; returns normally otherwise.
void validate_dds_config(const TransportConfig& config, const char* backend);

/// True if `text` is a dotted-quad IPv4 address (inet_pton AF_INET).
bool is_ipv4_address(const std::string& text);

/// Reads the whole file `path` (a vendor XML). Throws TransportError starting with `backend` if
/// it does not exist, cannot be read or is empty.
std::string read_vendor_file(const std::string& path, const char* backend);

/// Checks a ChannelConfig for a DDS backend: topic non-empty, at most 200 characters of
/// [A-Za-z0-9_/], history_depth in 1..10000, inbox_capacity >= 1. Throws TransportError starting
/// with `backend` and naming the bad field.
void validate_channel_config(const ChannelConfig& config, const char* backend);

/// The bounded inbox of a DDS channel, shared by both backends. push() is called from the
/// vendor's listener threads, take()/wait() from the application; all members are thread-safe.
///
/// Own echoes are told by the writer, never by the ids: the vendors deliver a participant's own
/// writes to its own readers, so the backend passes from_own_writer = true for a sample whose
/// publication handle is this channel's own writer; such a sample is dropped and counted in
/// own_samples_ignored. Every other sample is filed even when its team+sender equal the
/// channel's own (another writer claiming our robot id: a forger, a second robot with our
/// number, another channel of this process); rejecting those is the packet path's job
/// (unexpected_sender, docs/reliability.md). Beyond `capacity` samples are dropped and counted
/// as overflow. Receive stamps come from the injected clock at push time.
class ReceiveQueue {
 public:
  ReceiveQueue(const Clock& clock, std::size_t capacity) : clock_(clock), capacity_(capacity) {}

  /// Files one packet taken from the vendor; `from_own_writer`: it was written by this
  /// channel's own writer (its publication handle is the writer's instance handle). Ignored (not
  /// counted) after close().
  void push(TeamPacket&& packet, bool from_own_writer) {
    {
      std::lock_guard lock(mutex_);
      if (closed_) return;
      if (from_own_writer) {
        ++own_samples_ignored_;
        return;
      }
      // The IDL bound, enforced here too: Fast DDS 2.9's generated deserializer does not (a
      // foreign writer can send 60 000 bytes). Both backends' readers refuse such samples
      // before (deserialize_failed: Cyclone's deserializer, Fast DDS's CheckedType); this is
      // the contract's last check: such a sample never reaches the application.
      if (packet.payload.size() > kMaxTeamPayload) {
        ++oversize_dropped_;
        return;
      }
      if (inbox_.size() >= capacity_) {
        ++inbox_overflow_;
        return;
      }
      ++received_;
      bytes_received_ += packet.payload.size();
      inbox_.push_back(ReceivedPacket{std::move(packet), clock_.now_ns()});
    }
    cv_.notify_all();
  }

  /// Moves up to `max` packets to the end of `out`; returns how many. Never blocks for long.
  std::size_t take(std::vector<ReceivedPacket>& out, std::size_t max) {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    while (n < max && !inbox_.empty()) {
      out.push_back(std::move(inbox_.front()));
      inbox_.pop_front();
      ++n;
    }
    return n;
  }

  /// Blocks until a packet is waiting, the queue is closed or `timeout` passes; returns whether a
  /// packet is waiting.
  bool wait(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return closed_ || !inbox_.empty(); });
    return !inbox_.empty();
  }

  /// Stops accepting packets and wakes every waiter. Packets already queued can still be taken.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  /// Copies the receive-side counters into `c` (received, own_samples_ignored, inbox_overflow,
  /// bytes_received); the other fields are left as they are.
  void fill_counters(ChannelCounters& c) const {
    std::lock_guard lock(mutex_);
    c.received = received_;
    c.own_samples_ignored = own_samples_ignored_;
    c.inbox_overflow = inbox_overflow_;
    c.bytes_received = bytes_received_;
    c.oversize_dropped = oversize_dropped_;
  }

 private:
  const Clock& clock_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool closed_ = false;
  std::deque<ReceivedPacket> inbox_;
  std::uint64_t received_ = 0;
  std::uint64_t own_samples_ignored_ = 0;
  std::uint64_t inbox_overflow_ = 0;
  std::uint64_t bytes_received_ = 0;
  std::uint64_t oversize_dropped_ = 0;
};

}  // namespace tacit::detail
