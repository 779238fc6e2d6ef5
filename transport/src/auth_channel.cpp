#include <sodium.h>

#include <algorithm>
#include <cstring>

#include "tacit/transport/authenticated_channel.hpp"

namespace tacit {

namespace {

constexpr char kMacContext[] = "tacit-team-v1";

void put_le16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

void put_le64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t get_le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint32_t sender_key(std::uint16_t team, std::uint16_t sender) {
  return (static_cast<std::uint32_t>(team) << 16) | sender;
}

}  // namespace

struct AuthenticatedChannel::MacState {
  crypto_auth_hmacsha256_state keyed;  ///< after init(key) and update(context)
  ~MacState() { sodium_memzero(&keyed, sizeof keyed); }

  /// The truncated tag of (team, sender, counter, payload).
  void tag(std::uint16_t team, std::uint16_t sender, std::uint64_t counter,
           std::span<const std::uint8_t> payload, std::uint8_t out[kAuthTagBytes]) const {
    crypto_auth_hmacsha256_state s = keyed;
    std::uint8_t header[12];
    put_le16(header, team);
    put_le16(header + 2, sender);
    put_le64(header + 4, counter);
    crypto_auth_hmacsha256_update(&s, header, sizeof header);
    crypto_auth_hmacsha256_update(&s, payload.data(), payload.size());
    std::uint8_t full[crypto_auth_hmacsha256_BYTES];
    crypto_auth_hmacsha256_final(&s, full);
    std::memcpy(out, full, kAuthTagBytes);
    sodium_memzero(&s, sizeof s);
  }
};

std::vector<std::pair<std::string, std::uint64_t>> counters_as_list(const AuthCounters& c) {
  return {
      {"sent", c.sent},
      {"refused_too_large", c.refused_too_large},
      {"inner_failed", c.inner_failed},
      {"received", c.received},
      {"accepted", c.accepted},
      {"accepted_late", c.accepted_late},
      {"rejected_too_short", c.rejected_too_short},
      {"rejected_bad_mac", c.rejected_bad_mac},
      {"rejected_skew", c.rejected_skew},
      {"rejected_duplicate", c.rejected_duplicate},
      {"rejected_replay", c.rejected_replay},
      {"rejected_table_full", c.rejected_table_full},
  };
}

AuthenticatedChannel::AuthenticatedChannel(std::unique_ptr<Channel> inner, const TeamKey& key,
                                           const Clock& counter_clock,
                                           const AuthChannelOptions& options)
    : ChannelDecorator(std::move(inner), "auth"), counter_clock_(counter_clock), options_(options) {
  if (sodium_init() < 0) throw TransportError("authenticated channel: libsodium failed to start");
  mac_ = std::make_unique<MacState>();
  crypto_auth_hmacsha256_init(&mac_->keyed, key.bytes.data(), key.bytes.size());
  crypto_auth_hmacsha256_update(&mac_->keyed, reinterpret_cast<const unsigned char*>(kMacContext),
                                sizeof kMacContext - 1);
}

AuthenticatedChannel::~AuthenticatedChannel() = default;

TransportStatus AuthenticatedChannel::publish(std::span<const std::uint8_t> payload) {
  TeamPacket packet;
  packet.team = options_.team;
  packet.sender = options_.sender;
  packet.payload.assign(payload.begin(), payload.end());
  return sign_and_publish(std::move(packet), false);
}

TransportStatus AuthenticatedChannel::publish_packet(const TeamPacket& packet) {
  return sign_and_publish(packet, true);
}

TransportStatus AuthenticatedChannel::sign_and_publish(TeamPacket packet, bool as_packet) {
  const std::size_t n = packet.payload.size();
  std::unique_lock lock(mutex_);
  if (n > kMaxAuthenticatedPayload) {
    ++counters_.refused_too_large;
    ++app_counters_.publish_failed;
    return TransportStatus::payload_too_large;
  }
  const TimeNs now = counter_clock_.now_ns();
  std::uint64_t counter = now > 0 ? static_cast<std::uint64_t>(now) / 1000 : 0;
  if (sent_any_ && counter <= last_counter_) counter = last_counter_ + 1;
  last_counter_ = counter;
  sent_any_ = true;
  packet.payload.resize(n + kAuthTrailerBytes);
  put_le64(packet.payload.data() + n, counter);
  mac_->tag(packet.team, packet.sender, counter,
            std::span<const std::uint8_t>(packet.payload.data(), n),
            packet.payload.data() + n + kAuthCounterBytes);
  lock.unlock();
  const TransportStatus status =
      as_packet ? inner().publish_packet(packet) : inner().publish(packet.payload);
  lock.lock();
  if (status == TransportStatus::ok) {
    ++counters_.sent;
    ++app_counters_.published;
    app_counters_.bytes_published += n;
  } else {
    ++counters_.inner_failed;
    ++app_counters_.publish_failed;
  }
  return status;
}

bool AuthenticatedChannel::verify(ReceivedPacket& received) {
  TeamPacket& p = received.packet;
  ++counters_.received;
  if (p.payload.size() < kAuthTrailerBytes) {
    ++counters_.rejected_too_short;
    return false;
  }
  const std::size_t n = p.payload.size() - kAuthTrailerBytes;
  const std::uint64_t counter = get_le64(p.payload.data() + n);
  std::uint8_t expected[kAuthTagBytes];
  mac_->tag(p.team, p.sender, counter, std::span<const std::uint8_t>(p.payload.data(), n),
            expected);
  if (sodium_memcmp(expected, p.payload.data() + n + kAuthCounterBytes, kAuthTagBytes) != 0) {
    ++counters_.rejected_bad_mac;
    return false;
  }
  if (options_.max_skew_ns > 0) {
    const TimeNs now = counter_clock_.now_ns();
    const std::uint64_t now_us = now > 0 ? static_cast<std::uint64_t>(now) / 1000 : 0;
    const std::uint64_t skew_us = counter > now_us ? counter - now_us : now_us - counter;
    if (skew_us > static_cast<std::uint64_t>(options_.max_skew_ns / 1000)) {
      ++counters_.rejected_skew;
      return false;
    }
  }
  const std::uint32_t key = sender_key(p.team, p.sender);
  auto it = windows_.find(key);
  if (it == windows_.end()) {
    if (windows_.size() >= options_.max_senders) {
      ++counters_.rejected_table_full;
      return false;
    }
    it = windows_.emplace(key, ReplayWindow{}).first;
  }
  switch (it->second.record(counter)) {
    case WindowPosition::seen:
      ++counters_.rejected_duplicate;
      return false;
    case WindowPosition::behind:
      ++counters_.rejected_replay;
      return false;
    case WindowPosition::in_window_new:
      ++counters_.accepted_late;
      break;
    case WindowPosition::first:
    case WindowPosition::ahead:
      break;
  }
  p.payload.resize(n);
  ++counters_.accepted;
  ++app_counters_.received;
  app_counters_.bytes_received += n;
  return true;
}

void AuthenticatedChannel::pump(std::size_t max) {
  scratch_.clear();
  inner().take(scratch_, max);
  for (ReceivedPacket& r : scratch_)
    if (verify(r)) pending_.push_back(std::move(r));
  scratch_.clear();
}

std::size_t AuthenticatedChannel::take(std::vector<ReceivedPacket>& out, std::size_t max) {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (;;) {
    while (n < max && !pending_.empty()) {
      out.push_back(std::move(pending_.front()));
      pending_.pop_front();
      ++n;
    }
    if (n >= max) break;
    const std::uint64_t before = counters_.received;
    pump(max - n);
    if (counters_.received == before) break;  // the inner channel had nothing more
  }
  return n;
}

bool AuthenticatedChannel::wait(std::chrono::nanoseconds timeout) {
  {
    std::lock_guard lock(mutex_);
    if (!pending_.empty()) return true;
  }
  const bool ready = inner().wait(timeout);
  std::lock_guard lock(mutex_);
  if (ready) pump(SIZE_MAX);
  return !pending_.empty();
}

void AuthenticatedChannel::close() {
  inner().close();
}

ChannelCounters AuthenticatedChannel::counters() const {
  ChannelCounters app;
  {
    std::lock_guard lock(mutex_);
    app = app_counters_;
  }
  return with_inner_counters(app);
}

AuthCounters AuthenticatedChannel::auth_counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

std::size_t AuthenticatedChannel::sender_count() const {
  std::lock_guard lock(mutex_);
  return windows_.size();
}

}  // namespace tacit
