#include "tacit/transport/sequence_window.hpp"

#include <algorithm>

namespace tacit {

const char* to_string(WindowPosition p) {
  switch (p) {
    case WindowPosition::first:
      return "first";
    case WindowPosition::ahead:
      return "ahead";
    case WindowPosition::in_window_new:
      return "in_window_new";
    case WindowPosition::seen:
      return "seen";
    case WindowPosition::behind:
      return "behind";
  }
  return "unknown";
}

SequenceWindow::SequenceWindow(unsigned bits) : bits_(std::clamp(bits, 2u, 64u)) {}

std::uint64_t SequenceWindow::mask() const {
  return bits_ >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits_) - 1;
}

WindowPosition SequenceWindow::classify(std::uint64_t number) const {
  if (!has_highest_) return WindowPosition::first;
  const std::uint64_t m = mask();
  const std::uint64_t half = std::uint64_t{1} << (bits_ - 1);
  const std::uint64_t forward = (number - highest_) & m;
  if (forward == 0) return WindowPosition::seen;
  if (forward < half) return WindowPosition::ahead;
  const std::uint64_t back = (highest_ - number) & m;  // in [1, half]
  if (back >= kSize || back == half) return WindowPosition::behind;
  return (seen_ >> back) & 1u ? WindowPosition::seen : WindowPosition::in_window_new;
}

WindowPosition SequenceWindow::record(std::uint64_t number) {
  number &= mask();
  const WindowPosition position = classify(number);
  switch (position) {
    case WindowPosition::first:
      reset(number);
      break;
    case WindowPosition::ahead: {
      const std::uint64_t forward = (number - highest_) & mask();
      seen_ = forward >= kSize ? 1u : (seen_ << forward) | 1u;
      highest_ = number;
      break;
    }
    case WindowPosition::in_window_new:
      seen_ |= std::uint64_t{1} << ((highest_ - number) & mask());
      break;
    case WindowPosition::seen:
    case WindowPosition::behind:
      break;
  }
  return position;
}

void SequenceWindow::reset(std::uint64_t number) {
  has_highest_ = true;
  highest_ = number & mask();
  seen_ = 1u;
}

WindowPosition ReplayWindow::classify(std::uint64_t counter) const {
  if (count_ == 0) return WindowPosition::first;
  if (counter > kept_[count_ - 1]) return WindowPosition::ahead;
  if (counter < kept_[0]) return WindowPosition::behind;
  const auto end = kept_.begin() + static_cast<std::ptrdiff_t>(count_);
  return std::binary_search(kept_.begin(), end, counter) ? WindowPosition::seen
                                                         : WindowPosition::in_window_new;
}

WindowPosition ReplayWindow::record(std::uint64_t counter) {
  const WindowPosition position = classify(counter);
  if (position == WindowPosition::seen || position == WindowPosition::behind) return position;
  auto end = kept_.begin() + static_cast<std::ptrdiff_t>(count_);
  auto at = std::lower_bound(kept_.begin(), end, counter);
  if (count_ == kSize) {
    // Drop the lowest: shift [1, at) down by one and put the counter just below `at`.
    std::move(kept_.begin() + 1, at, kept_.begin());
    *(at - 1) = counter;
    return position;
  }
  std::move_backward(at, end, end + 1);
  *at = counter;
  ++count_;
  return position;
}

const char* to_string(SequenceDecision d) {
  switch (d) {
    case SequenceDecision::accept_first:
      return "accept_first";
    case SequenceDecision::accept:
      return "accept";
    case SequenceDecision::accept_late:
      return "accept_late";
    case SequenceDecision::accept_restart:
      return "accept_restart";
    case SequenceDecision::reject_duplicate:
      return "reject_duplicate";
    case SequenceDecision::reject_table_full:
      return "reject_table_full";
  }
  return "unknown";
}

bool is_accepted(SequenceDecision d) {
  return d == SequenceDecision::accept_first || d == SequenceDecision::accept ||
         d == SequenceDecision::accept_late || d == SequenceDecision::accept_restart;
}

std::vector<std::pair<std::string, std::uint64_t>> counters_as_list(
    const SequenceFilterCounters& c) {
  return {
      {"checked", c.checked},
      {"accepted", c.accepted},
      {"first", c.first},
      {"late", c.late},
      {"restarts", c.restarts},
      {"restarts_behind", c.restarts_behind},
      {"restarts_stamp", c.restarts_stamp},
      {"restarts_gap", c.restarts_gap},
      {"rejected_duplicate", c.rejected_duplicate},
      {"rejected_table_full", c.rejected_table_full},
  };
}

SequenceFilter::SequenceFilter(const SequenceFilterOptions& options) : options_(options) {}

void SequenceFilter::forget(std::uint16_t team, std::uint16_t sender) {
  senders_.erase((static_cast<std::uint32_t>(team) << 16) | sender);
}

SequenceDecision SequenceFilter::check(const TeamPacket& packet, TimeNs receive_ns) {
  ++counters_.checked;
  const std::uint32_t key = (static_cast<std::uint32_t>(packet.team) << 16) | packet.sender;
  auto it = senders_.find(key);
  if (it == senders_.end()) {
    if (senders_.size() >= options_.max_senders) {
      ++counters_.rejected_table_full;
      return SequenceDecision::reject_table_full;
    }
    Sender& s = senders_[key];
    s.window.reset(packet.sequence);
    s.highest_stamp_ns = packet.send_stamp_ns;
    s.last_accept_ns = receive_ns;
    ++counters_.accepted;
    ++counters_.first;
    return SequenceDecision::accept_first;
  }
  Sender& s = it->second;
  const WindowPosition position = s.window.classify(packet.sequence);
  SequenceDecision decision = SequenceDecision::accept;
  if (position == WindowPosition::ahead || position == WindowPosition::first) {
    s.window.record(packet.sequence);
    s.highest_stamp_ns = packet.send_stamp_ns;
  } else {
    // Not ahead: a restart (rules a, b, c), else late or a duplicate.
    const bool behind = position == WindowPosition::behind;
    const bool newer_stamp = packet.send_stamp_ns > s.highest_stamp_ns;
    const bool long_gap =
        options_.restart_gap_ns > 0 && receive_ns - s.last_accept_ns > options_.restart_gap_ns;
    if (behind || newer_stamp || long_gap) {
      ++(behind        ? counters_.restarts_behind
         : newer_stamp ? counters_.restarts_stamp
                       : counters_.restarts_gap);
      ++counters_.restarts;
      s.window.reset(packet.sequence);
      s.highest_stamp_ns = packet.send_stamp_ns;
      decision = SequenceDecision::accept_restart;
    } else if (position == WindowPosition::in_window_new) {
      s.window.record(packet.sequence);
      ++counters_.late;
      decision = SequenceDecision::accept_late;
    } else {
      ++counters_.rejected_duplicate;
      return SequenceDecision::reject_duplicate;
    }
  }
  s.last_accept_ns = std::max(s.last_accept_ns, receive_ns);
  ++counters_.accepted;
  return decision;
}

}  // namespace tacit
