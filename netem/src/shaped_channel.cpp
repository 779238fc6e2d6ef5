#include "tacit/netem/shaped_channel.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "tacit/netem/delay_model.hpp"
#include "tacit/netem/loss_model.hpp"
#include "tacit/netem/shaper.hpp"
#include "tacit/netem/stream_seed.hpp"
#include "tacit/transport/status.hpp"

namespace tacit {

namespace {

// Stream ids of the independent random streams (one per stage, so enabling one stage never
// shifts another stage's draws).
enum Stream : std::uint64_t {
  kStreamSendLoss = 1,
  kStreamReceiveLoss = 2,
  kStreamDuplicate = 3,
  kStreamCorrupt = 4,
  kStreamDelay = 5,
};

constexpr std::uint32_t kUnknownId = 0xFFFF'FFFFu;

std::uint32_t link_key(const TeamPacket& p) {
  return (static_cast<std::uint32_t>(p.team) << 16) | p.sender;
}

bool profile_has_partitions(const ShaperProfile& p) {
  if (!p.impairments.partitions.empty()) return true;
  return std::any_of(p.phases.begin(), p.phases.end(), [](const ShaperPhase& ph) {
    return ph.partitions && !ph.partitions->empty();
  });
}

void check_profile_for_identity(const ShaperProfile& profile, const ShapedChannelOptions& o) {
  validate_shaper_profile(profile);
  if (profile.size.oversize == OversizePolicy::truncate && !(o.team && o.sender))
    throw ShaperProfileError("<shaper>", 0, "size.oversize",
                             "truncate needs the own team and robot id (ShapedChannelOptions) "
                             "to stamp kPacketTruncated; use open_shaped_channel() or the "
                             "overload with options");
  if (profile_has_partitions(profile) && !o.sender)
    throw ShaperProfileError("<shaper>", 0, "partitions",
                             "partitions need the own robot id (ShapedChannelOptions::sender) "
                             "to pick this robot's row");
}

/// (bytes · 1e9) / rate, with the remainder carried so long runs have no rounding drift.
TimeNs serialisation_ns(std::uint64_t bytes, std::uint64_t rate, std::uint64_t& remainder) {
  const std::uint64_t num = bytes * 1'000'000'000ULL;
  std::uint64_t ns = num / rate;
  remainder += num % rate;
  if (remainder >= rate) {
    ns += remainder / rate;
    remainder %= rate;
  }
  return static_cast<TimeNs>(ns);
}

}  // namespace

struct ShapedChannel::Impl {
  struct SendItem {
    TeamPacket packet;
    TimeNs release_ns = 0;
    bool stamp_by_inner = false;  ///< release with inner.publish(payload)
  };
  struct DelayItem {
    TimeNs release_ns = 0;
    std::uint64_t order = 0;          ///< insertion order: ties release in arrival order
    std::uint64_t arrival_index = 0;  ///< per-link arrival number (for the reordered counter)
    std::uint32_t link = 0;
    TeamPacket packet;
  };
  struct Later {
    bool operator()(const DelayItem& a, const DelayItem& b) const {
      if (a.release_ns != b.release_ns) return a.release_ns > b.release_ns;
      return a.order > b.order;
    }
  };

  Impl(Channel& inner_channel, const ShaperProfile& p, const Clock& c, std::uint64_t seed,
       const ShapedChannelOptions& o)
      : inner(inner_channel), clock(c), options(o), start(c.now_ns()), last_pump(start) {
    if (!options.ledger) options.ledger = &own_ledger;  // counts this robot's sends only
    set(p);
    const std::uint64_t identity =
        (static_cast<std::uint64_t>(o.team ? *o.team : kUnknownId) << 32) |
        (o.sender ? *o.sender : kUnknownId);
    const std::uint64_t base = derive_stream_seed(seed, identity);
    send_loss_rng = Rng(derive_stream_seed(base, kStreamSendLoss));
    receive_loss_rng = Rng(derive_stream_seed(base, kStreamReceiveLoss));
    duplicate_rng = Rng(derive_stream_seed(base, kStreamDuplicate));
    corrupt_rng = Rng(derive_stream_seed(base, kStreamCorrupt));
    delay_rng = Rng(derive_stream_seed(base, kStreamDelay));
  }

  bool stamps_itself() const { return options.team && options.sender; }

  std::uint64_t limit() const {
    return profile.budget.enabled ? profile.budget.packets : TeamBudgetLedger::kUnlimited;
  }

  std::uint64_t used() const { return options.ledger->used(); }

  /// Impairments in force at time t (resolved once per phase, see resolve_phases()).
  const ImpairmentParams& impairments(TimeNs t) const {
    const int index = phase_index_at(profile, t - start);
    return resolved[static_cast<std::size_t>(index + 1)];
  }

  void set(const ShaperProfile& p) {
    profile = p;
    resolved.clear();
    resolved.push_back(profile.impairments);
    for (const ShaperPhase& ph : profile.phases)
      resolved.push_back(impairments_at(profile, ph.start_ns));
  }

  bool reachable(std::uint16_t from, const ImpairmentParams& imp) const {
    if (auto it = overrides.find(from); it != overrides.end()) return it->second;
    if (!options.sender) return true;
    const PartitionLink cut{from, *options.sender};
    return std::find(imp.partitions.begin(), imp.partitions.end(), cut) == imp.partitions.end();
  }

  // Budget: a send is counted before it reaches the radio; refunded if the inner channel refuses.
  bool consume_budget() { return options.ledger->try_consume(limit()); }
  void refund_budget() { options.ledger->refund(); }

  /// Hands one packet to the inner channel. Returns its status; on failure refunds the budget.
  TransportStatus hand_to_inner(const SendItem& item) {
    const TransportStatus st = item.stamp_by_inner ? inner.publish(item.packet.payload)
                                                   : inner.publish_packet(item.packet);
    if (st == TransportStatus::ok) {
      ++counters.handed_to_inner;
    } else {
      ++counters.inner_failed;
      refund_budget();
    }
    return st;
  }

  TransportStatus send(TeamPacket packet, bool stamp_by_inner) {
    const TimeNs now = clock.now_ns();
    pump_at(now);
    auto refuse = [&](TransportStatus st) {
      ++app.publish_failed;
      return st;
    };
    if (closed) {
      ++counters.refused_closed;
      return refuse(TransportStatus::closed);
    }
    // 1. size
    bool truncated = false;
    if (packet.payload.size() > profile.size.limit_bytes) {
      if (profile.size.oversize == OversizePolicy::refuse) {
        ++counters.refused_too_large;
        return refuse(TransportStatus::payload_too_large);
      }
      packet.payload.resize(profile.size.limit_bytes);
      packet.flags |= kPacketTruncated;
      truncated = true;
    }
    // 2. bounded send queue
    if (send_queue.size() >= profile.queue_limit) {
      ++counters.queue_overflow;
      return refuse(TransportStatus::queue_full);
    }
    // 3. team budget (counted as the GameController does: every packet put on the air)
    if (!consume_budget()) {
      ++counters.refused_over_budget;
      return refuse(TransportStatus::over_budget);
    }
    // Accepted: stamp.
    bool stamped = false;
    if (stamp_by_inner && stamps_itself()) {
      packet.team = *options.team;
      packet.sender = *options.sender;
      packet.sequence = next_sequence;
      packet.send_stamp_ns = now;
      stamp_by_inner = false;
      stamped = true;
    }
    SendItem item{std::move(packet), now, stamp_by_inner};
    const ImpairmentParams& imp = impairments(now);
    const std::size_t bytes = item.packet.payload.size();
    // 4. sender-side loss: one draw for all receivers
    bool lost = false;
    if (imp.loss.side == LossSide::sender && imp.loss.model != LossModel::none)
      lost = draw_loss(imp.loss, send_chain, send_loss_rng);
    // 5. rate limit (serialisation time) or straight to the inner channel
    TransportStatus st = TransportStatus::ok;
    if (lost) {
      ++counters.lost_on_send;
    } else if (profile.rate.bytes_per_second > 0) {
      const TimeNs begin = std::max(now, link_free);
      link_free = begin + serialisation_ns(bytes + profile.rate.overhead_bytes,
                                           profile.rate.bytes_per_second, rate_remainder);
      item.release_ns = link_free;
      if (item.release_ns > now) ++counters.rate_delayed;
      send_queue.push_back(std::move(item));
      release_send_queue(now);
    } else if (!send_queue.empty()) {
      // Rate limit switched off while packets wait: keep their order.
      item.release_ns = std::max(now, send_queue.back().release_ns);
      send_queue.push_back(std::move(item));
      release_send_queue(now);
    } else {
      st = hand_to_inner(item);
      if (st != TransportStatus::ok) return refuse(st);
    }
    if (stamped) ++next_sequence;
    ++counters.sent;
    if (truncated) ++counters.truncated;
    ++app.published;
    app.bytes_published += bytes;
    return st;
  }

  void release_send_queue(TimeNs now) {
    while (!send_queue.empty() && send_queue.front().release_ns <= now) {
      hand_to_inner(send_queue.front());
      send_queue.pop_front();
    }
  }

  void arrive(TeamPacket packet, TimeNs arrival, TimeNs now) {
    ++counters.received;
    const ImpairmentParams& imp = impairments(arrival);
    const std::uint32_t link = link_key(packet);
    // 1. partition
    if (!reachable(packet.sender, imp)) {
      ++counters.partitioned;
      return;
    }
    // 2. receiver-side loss, one Markov chain per link
    if (imp.loss.side == LossSide::receiver && imp.loss.model != LossModel::none &&
        draw_loss(imp.loss, receive_chains[link], receive_loss_rng)) {
      ++counters.lost_on_receive;
      return;
    }
    // 3. duplicate (a teammate's packet counts toward the budget only once the receiver has
    // checked it: the packet path, not the radio, notes it in the ledger)
    int copies = 1;
    if (imp.duplicate_probability > 0.0 && duplicate_rng.bernoulli(imp.duplicate_probability)) {
      copies = 2;
      ++counters.duplicated;
    }
    const std::uint64_t arrival_index = ++arrivals[link];
    for (int c = 0; c < copies; ++c) {
      DelayItem item;
      item.packet = (c + 1 == copies) ? std::move(packet) : packet;
      // 4. corrupt: one random bit of the payload (as netem), drawn per copy
      if (imp.corrupt_probability > 0.0 && corrupt_rng.bernoulli(imp.corrupt_probability) &&
          !item.packet.payload.empty()) {
        const auto byte = corrupt_rng.uniform_int(item.packet.payload.size());
        const auto bit = corrupt_rng.uniform_int(8);
        item.packet.payload[byte] ^= static_cast<std::uint8_t>(1u << bit);
        ++counters.corrupted;
      }
      // 5. delay (+ no-reordering constraint per link)
      TimeNs release = arrival + draw_delay(imp.delay, delay_rng);
      TimeNs& last = last_release[link];
      if (!imp.delay.reorder) release = std::max(release, last);
      last = std::max(last, release);
      // The bound counts packets held for a later release; ones already due leave this pump.
      if (release > now && delay_line.size() - due_in_line >= profile.queue_limit) {
        ++counters.receive_queue_overflow;
        continue;
      }
      if (release > arrival) ++counters.delayed;
      if (release <= now) ++due_in_line;
      item.release_ns = release;
      item.order = next_order++;
      item.arrival_index = arrival_index;
      item.link = link;
      delay_line.push_back(std::move(item));
      std::push_heap(delay_line.begin(), delay_line.end(), Later{});
    }
  }

  void release_delay_line(TimeNs now) {
    while (!delay_line.empty() && delay_line.front().release_ns <= now) {
      // The heap's top moved to the back and out (std::priority_queue::top() could only copy it,
      // payload and all).
      std::pop_heap(delay_line.begin(), delay_line.end(), Later{});
      DelayItem item = std::move(delay_line.back());
      delay_line.pop_back();
      std::uint64_t& highest = highest_released[item.link];
      if (item.arrival_index < highest)
        ++counters.reordered;
      else
        highest = item.arrival_index;
      ++counters.delivered;
      ++app.received;
      app.bytes_received += item.packet.payload.size();
      ready.push_back(ReceivedPacket{std::move(item.packet), item.release_ns});
    }
  }

  void pump_at(TimeNs now) {
    if (closed) return;
    release_send_queue(now);
    pulled.clear();
    inner.take(pulled);
    for (ReceivedPacket& rp : pulled) {
      // The inner stamp is when the radio delivered it; it cannot be before our previous pump
      // (we would have taken it then) nor after now. Clamping also guards against an inner
      // channel driven by a different clock.
      const TimeNs arrival = std::clamp(rp.receive_stamp_ns, std::min(last_pump, now), now);
      arrive(std::move(rp.packet), arrival, now);
    }
    pulled.clear();
    last_pump = std::max(last_pump, now);
    release_delay_line(now);
    due_in_line = 0;
  }

  std::optional<TimeNs> next_release() const {
    std::optional<TimeNs> next;
    if (!send_queue.empty()) next = send_queue.front().release_ns;
    if (!delay_line.empty()) {
      const TimeNs t = delay_line.front().release_ns;
      if (!next || t < *next) next = t;
    }
    return next;
  }

  Channel& inner;  ///< owned by the ShapedChannel (ChannelDecorator), which outlives this
  const Clock& clock;
  ShapedChannelOptions options;
  ShaperProfile profile;
  std::vector<ImpairmentParams> resolved;  ///< [0] base, [i + 1] phase i merged over the base
  const TimeNs start;
  TimeNs last_pump;
  mutable std::mutex mutex;
  bool closed = false;

  ShaperCounters counters;
  ChannelCounters app;          ///< the application's view (published / received)
  TeamBudgetLedger own_ledger;  ///< the ledger when the options give none
  std::uint32_t next_sequence = 0;

  Rng send_loss_rng, receive_loss_rng, duplicate_rng, corrupt_rng, delay_rng;
  LossChain send_chain;
  std::map<std::uint32_t, LossChain> receive_chains;
  std::map<std::uint16_t, bool> overrides;

  std::deque<SendItem> send_queue;
  TimeNs link_free = std::numeric_limits<TimeNs>::min();
  std::uint64_t rate_remainder = 0;

  std::vector<DelayItem> delay_line;  ///< a heap by Later (std::push_heap / std::pop_heap)
  std::uint64_t next_order = 0;
  std::size_t due_in_line = 0;  ///< items put in the delay line this pump already due
  std::map<std::uint32_t, std::uint64_t> arrivals;
  std::map<std::uint32_t, std::uint64_t> highest_released;
  std::map<std::uint32_t, TimeNs> last_release;
  std::deque<ReceivedPacket> ready;
  std::vector<ReceivedPacket> pulled;
};

ShapedChannel::ShapedChannel(std::unique_ptr<Channel> inner, const ShaperProfile& profile,
                             const Clock& clock, std::uint64_t seed,
                             const ShapedChannelOptions& options)
    : ChannelDecorator(std::move(inner), "netem") {
  check_profile_for_identity(profile, options);
  impl_ = std::make_unique<Impl>(this->inner(), profile, clock, seed, options);
}

ShapedChannel::~ShapedChannel() = default;

TransportStatus ShapedChannel::publish(std::span<const std::uint8_t> payload) {
  std::lock_guard lock(impl_->mutex);
  TeamPacket packet;
  packet.payload.assign(payload.begin(), payload.end());
  return impl_->send(std::move(packet), /*stamp_by_inner=*/true);
}

TransportStatus ShapedChannel::publish_packet(const TeamPacket& packet) {
  std::lock_guard lock(impl_->mutex);
  return impl_->send(packet, /*stamp_by_inner=*/false);
}

std::size_t ShapedChannel::take(std::vector<ReceivedPacket>& out, std::size_t max) {
  std::lock_guard lock(impl_->mutex);
  impl_->pump_at(impl_->clock.now_ns());
  std::size_t n = 0;
  while (n < max && !impl_->ready.empty()) {
    out.push_back(std::move(impl_->ready.front()));
    impl_->ready.pop_front();
    ++n;
  }
  return n;
}

bool ShapedChannel::wait(std::chrono::nanoseconds timeout) {
  const Clock& clock = impl_->clock;
  const TimeNs begin = clock.now_ns();
  const TimeNs span = std::max<TimeNs>(0, timeout.count());
  const TimeNs deadline = span > std::numeric_limits<TimeNs>::max() - begin
                              ? std::numeric_limits<TimeNs>::max()
                              : begin + span;
  for (;;) {
    TimeNs now = 0;
    std::optional<TimeNs> next;
    {
      std::lock_guard lock(impl_->mutex);
      now = clock.now_ns();
      impl_->pump_at(now);
      if (!impl_->ready.empty()) return true;
      if (impl_->closed) return false;
      next = impl_->next_release();
    }
    if (now >= deadline) return false;
    TimeNs slice = deadline - now;
    if (next && *next > now) slice = std::min(slice, *next - now);
    const bool got = impl_->inner.wait(std::chrono::nanoseconds(slice));
    const TimeNs after = clock.now_ns();
    if (got) continue;
    if (after == now) {
      // The clock did not move while the inner channel waited (a manual clock, lockstep):
      // waiting longer cannot change anything. One last pump for packets that just arrived.
      std::lock_guard lock(impl_->mutex);
      impl_->pump_at(clock.now_ns());
      return !impl_->ready.empty();
    }
    if (after - now < slice) {
      // The inner channel does not block (e.g. inproc on a real clock): sleep in small steps.
      std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<TimeNs>(slice, 1'000'000)));
    }
  }
}

void ShapedChannel::close() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->closed) return;
  impl_->pump_at(impl_->clock.now_ns());
  impl_->closed = true;
  impl_->counters.dropped_at_close += impl_->send_queue.size() + impl_->delay_line.size();
  impl_->send_queue.clear();
  impl_->delay_line.clear();
  impl_->inner.close();
}

ChannelCounters ShapedChannel::counters() const {
  ChannelCounters app;
  {
    std::lock_guard lock(impl_->mutex);
    app = impl_->app;
  }
  return with_inner_counters(app);
}

ShaperCounters ShapedChannel::shaper_counters() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counters;
}

void ShapedChannel::set_profile(const ShaperProfile& profile) {
  check_profile_for_identity(profile, impl_->options);  // throws before anything changes
  std::lock_guard lock(impl_->mutex);
  impl_->pump_at(impl_->clock.now_ns());
  impl_->set(profile);
}

ShaperProfile ShapedChannel::profile() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->profile;
}

void ShapedChannel::set_reachable(std::uint16_t from_sender, bool reachable) {
  std::lock_guard lock(impl_->mutex);
  impl_->pump_at(impl_->clock.now_ns());  // packets already delivered keep the old verdict
  impl_->overrides[from_sender] = reachable;
}

void ShapedChannel::clear_reachability_overrides() {
  std::lock_guard lock(impl_->mutex);
  impl_->pump_at(impl_->clock.now_ns());
  impl_->overrides.clear();
}

bool ShapedChannel::is_reachable(std::uint16_t from_sender) const {
  std::lock_guard lock(impl_->mutex);
  return impl_->reachable(from_sender, impl_->impairments(impl_->clock.now_ns()));
}

std::uint64_t ShapedChannel::budget_used() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->used();
}

std::uint64_t ShapedChannel::budget_remaining() const {
  std::lock_guard lock(impl_->mutex);
  const std::uint64_t limit = impl_->limit();
  if (limit == TeamBudgetLedger::kUnlimited) return TeamBudgetLedger::kUnlimited;
  const std::uint64_t used = impl_->used();
  return used >= limit ? 0 : limit - used;
}

std::uint64_t ShapedChannel::budget_limit() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->limit();
}

void ShapedChannel::pump() {
  std::lock_guard lock(impl_->mutex);
  impl_->pump_at(impl_->clock.now_ns());
}

std::optional<TimeNs> ShapedChannel::next_release_ns() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->next_release();
}

TimeNs ShapedChannel::start_ns() const {
  return impl_->start;
}

int ShapedChannel::current_phase() const {
  std::lock_guard lock(impl_->mutex);
  return phase_index_at(impl_->profile, impl_->clock.now_ns() - impl_->start);
}

std::size_t ShapedChannel::send_queue_size() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->send_queue.size();
}

std::size_t ShapedChannel::delay_line_size() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->delay_line.size();
}

std::unique_ptr<Channel> make_shaped_channel(std::unique_ptr<Channel> inner,
                                             const ShaperProfile& profile, const Clock& clock,
                                             std::uint64_t seed) {
  return std::make_unique<ShapedChannel>(std::move(inner), profile, clock, seed,
                                         ShapedChannelOptions{});
}

std::unique_ptr<ShapedChannel> make_shaped_channel(std::unique_ptr<Channel> inner,
                                                   const ShaperProfile& profile, const Clock& clock,
                                                   std::uint64_t seed,
                                                   const ShapedChannelOptions& options) {
  return std::make_unique<ShapedChannel>(std::move(inner), profile, clock, seed, options);
}

std::unique_ptr<ShapedChannel> open_shaped_channel(Transport& transport,
                                                   const ChannelConfig& config,
                                                   const ShaperProfile& profile, const Clock& clock,
                                                   std::uint64_t seed, TeamBudgetLedger* ledger) {
  ShapedChannelOptions options;
  options.team = config.team;
  options.sender = config.sender;
  options.ledger = ledger;
  check_profile_for_identity(profile, options);  // fail before opening anything
  return std::make_unique<ShapedChannel>(transport.open_channel(config), profile, clock, seed,
                                         options);
}

}  // namespace tacit
