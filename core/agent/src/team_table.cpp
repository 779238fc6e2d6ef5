#include "tacit/core/team_table.hpp"

#include "tacit/core/splitmix64.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace tacit {
namespace {

bool finite_record(const SharedRecord& r) {
  return std::isfinite(r.stamp) && std::isfinite(r.loss) && r.loss >= 0.0 && r.loss <= 1.0 &&
         is_finite(r.pose.position) && std::isfinite(r.pose.heading) && is_finite(r.walk_target) &&
         is_finite(r.ball_position) && is_finite(r.ball_velocity) &&
         std::isfinite(r.ball_confidence) && r.ball_confidence >= 0.0 && r.ball_confidence <= 1.0;
}

/// The order of records of one origin: newer stamp first; equal stamps by their fields, so that
/// every robot keeps the same one of two different records with one stamp (a forger's, or a
/// restarted robot's within 10 ms).
auto order_key(const SharedRecord& r) {
  return std::make_tuple(r.stamp, r.counter, r.pose.position.x, r.pose.position.y, r.pose.heading,
                         r.walk_target.x, r.walk_target.y, r.role, r.fallen, r.penalized, r.restart,
                         r.loss, r.ball_valid, r.ball_position.x, r.ball_position.y,
                         r.ball_velocity.x, r.ball_velocity.y, r.ball_confidence);
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

}  // namespace

bool counter_newer(std::uint8_t a, std::uint8_t b) {
  if (a >= kRecordCounterModulo || b >= kRecordCounterModulo) return false;
  const int d = (a - b + kRecordCounterModulo) % kRecordCounterModulo;
  return d >= 1 && d <= kRecordCounterModulo / 2;
}

TeamEvent event_of(const SharedRecord& r) {
  TeamEvent e;
  e.sender = r.origin;
  e.counter = r.counter;
  e.stamp = r.stamp;
  e.pose = r.pose;
  e.walk_target = r.walk_target;
  e.role = r.role;
  e.fallen = r.fallen;
  e.penalized = r.penalized;
  e.restart = r.restart;
  e.loss = r.loss;
  e.ball_valid = r.ball_valid;
  e.ball_position = r.ball_position;
  e.ball_velocity = r.ball_velocity;
  e.ball_confidence = r.ball_confidence;
  return e;
}

TeamTable::TeamTable(RobotId self, int team_size) : self_(self) {
  if (team_size < 1 || team_size > 31 || self < 1 || self > team_size)
    throw std::invalid_argument("TeamTable: need 1 <= self <= team_size <= 31");
  records_.resize(static_cast<std::size_t>(team_size));
  heard_.resize(static_cast<std::size_t>(team_size));
}

RecordUpdate TeamTable::put(const SharedRecord& r) {
  if (r.origin < 1 || r.origin > team_size() || r.counter >= kRecordCounterModulo ||
      !finite_record(r))
    return RecordUpdate::invalid;
  std::vector<SharedRecord>& held = records_[static_cast<std::size_t>(r.origin - 1)];
  if (!held.empty()) {
    if (held.front() == r) return RecordUpdate::same;
    if (order_key(r) < order_key(held.front())) {
      // Older than the newest: not the robot's record, but it may be the committed one of an
      // auction that runs behind (commit time): keep it in the history if it is new there.
      const auto at = std::find_if(held.begin(), held.end(), [&](const SharedRecord& h) {
        return !(order_key(r) < order_key(h));
      });
      if (at != held.end() && *at == r) return RecordUpdate::stale;
      held.insert(at, r);
      if (held.size() > kRecordHistory) held.pop_back();
      return RecordUpdate::stale;
    }
  }
  held.insert(held.begin(), r);
  if (held.size() > kRecordHistory) held.pop_back();
  return RecordUpdate::applied;
}

RecordUpdate TeamTable::on_direct(const TeamEvent& event) {
  if (event.sender == self_ || event.sender < 1 || event.sender > team_size())
    return RecordUpdate::invalid;
  const RecordUpdate u = put(record_of(event));
  if (u == RecordUpdate::invalid) return u;
  Heard& h = heard_[static_cast<std::size_t>(event.sender - 1)];
  if (event.stamp >= h.stamp) {
    h.stamp = event.stamp;
    h.acks = event.acks;
  }
  if (u == RecordUpdate::stale)
    ++counters_.direct_stale;
  else if (u == RecordUpdate::same)
    ++counters_.direct_same;
  else
    ++counters_.direct_applied;
  return u;
}

RecordUpdate TeamTable::on_relay(const SharedRecord& record) {
  const RecordUpdate u = put(record);
  switch (u) {
    case RecordUpdate::applied:
      ++counters_.relays_applied;
      break;
    case RecordUpdate::same:
      ++counters_.relays_same;
      break;
    case RecordUpdate::stale:
      ++counters_.relays_stale;
      break;
    case RecordUpdate::invalid:
      ++counters_.relays_invalid;
      break;
  }
  return u;
}

void TeamTable::on_own(const SharedRecord& record) {
  if (record.origin != self_) return;
  put(record);
}

const SharedRecord* TeamTable::record(RobotId robot) const {
  if (robot < 1 || robot > team_size()) return nullptr;
  const std::vector<SharedRecord>& r = records_[static_cast<std::size_t>(robot - 1)];
  return r.empty() ? nullptr : &r.front();
}

const SharedRecord* TeamTable::committed(RobotId robot, double at) const {
  if (robot < 1 || robot > team_size()) return nullptr;
  // Newest first: a restart record voids the older ones, also before it is committed itself.
  for (const SharedRecord& r : records_[static_cast<std::size_t>(robot - 1)]) {
    if (r.stamp <= at) return &r;
    if (r.restart) return nullptr;
  }
  return nullptr;
}

const SharedRecord* TeamTable::committed(RobotId robot, double at, double out_at) const {
  const SharedRecord* r = committed(robot, at);
  if (out_at <= at) return r;
  const SharedRecord* newest = committed(robot, out_at);
  return newest && (newest->fallen || newest->penalized) ? newest : r;
}

std::uint8_t held_through(const std::vector<SharedRecord>& history, double horizon) {
  if (history.empty()) return kNoRecord;
  // history[i] is newer than history[i + 1]; a gap between them (counters not consecutive) is a
  // record the origin sent and this robot lacks. It can still be committed while history[i],
  // its successor, is not: while history[i].stamp > horizon. The oldest such gap decides.
  std::uint8_t held = history.front().counter;
  for (std::size_t i = 0; i + 1 < history.size(); ++i) {
    const SharedRecord& newer = history[i];
    const SharedRecord& older = history[i + 1];
    if (newer.restart || newer.stamp <= horizon) break;
    if ((older.counter + 1) % kRecordCounterModulo != newer.counter) held = older.counter;
  }
  return held;
}

std::vector<std::uint8_t> TeamTable::acks(double horizon) const {
  std::vector<std::uint8_t> out(records_.size(), kNoRecord);
  for (std::size_t i = 0; i < records_.size(); ++i) out[i] = held_through(records_[i], horizon);
  return out;
}

TeamTable::Need TeamTable::need_of(const std::vector<SharedRecord>& history, RobotId k) const {
  const SharedRecord& newest = history.front();
  const Heard& h = heard_[static_cast<std::size_t>(k - 1)];
  const std::size_t j = static_cast<std::size_t>(newest.origin - 1);
  if (h.stamp == kNever || j >= h.acks.size()) return {1, 0};  // never heard, or no acks
  const std::uint8_t theirs = h.acks[j];
  if (theirs == newest.counter) return {0, 0};
  // Its acks predate the newest record, or were sent so soon after it that the record may still
  // have been on its way (two robots sending in the same tick).
  if (h.stamp < newest.stamp + kAckLatency) return {1, 0};
  if (theirs == kNoRecord) return {2, 0};
  if (!counter_newer(newest.counter, theirs)) return {0, 0};  // it holds a newer one than ours
  // It holds everything through `theirs` (acks are cumulative, held_through): it lacks the
  // record after it — one of ours if we hold it, else (we lack it too) the newest is our best.
  const std::uint8_t next = static_cast<std::uint8_t>((theirs + 1) % kRecordCounterModulo);
  for (std::size_t i = 0; i < history.size(); ++i)
    if (history[i].counter == next) return {2, i};
  return {2, 0};
}

bool TeamTable::known_to_lack(RobotId origin, RobotId k) const {
  if (origin < 1 || origin > team_size() || k < 1 || k > team_size()) return false;
  if (k == origin || k == self_) return false;
  const std::vector<SharedRecord>& history = records_[static_cast<std::size_t>(origin - 1)];
  return !history.empty() && need_of(history, k).level == 2;
}

int TeamTable::known_lacks(RobotId origin) const {
  int n = 0;
  for (RobotId k = 1; k <= team_size(); ++k) n += known_to_lack(origin, k) ? 1 : 0;
  return n;
}

std::vector<SharedRecord> TeamTable::relays(std::size_t max, OwnRecord own) const {
  struct Candidate {
    int need;
    const SharedRecord* record;
  };
  std::vector<Candidate> candidates;
  std::array<int, kRecordHistory> need{};
  for (const std::vector<SharedRecord>& history : records_) {
    if (history.empty()) continue;
    // The own records go out again with the own next event, which supersedes them (file
    // comment), by the same rule as a teammate's.
    if (history.front().origin == self_ && own == OwnRecord::exclude) continue;
    // One relay per origin (the codec's rule); need[i]: how much the teammates need history[i].
    need.fill(0);
    for (RobotId k = 1; k <= team_size(); ++k) {
      if (k == self_ || k == history.front().origin) continue;
      const Need n = need_of(history, k);
      need[n.index] += n.level;
    }
    // The newest record first while anybody may lack it (it is what the next commits and the
    // striker decision need soonest); a superseded one only when nobody lacks the newest.
    std::size_t best = 0;
    if (need[0] == 0)
      for (std::size_t i = 1; i < history.size(); ++i)
        if (need[i] > need[best]) best = i;
    if (need[best] > 0) candidates.push_back({need[best], &history[best]});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) {
                     if (a.need != b.need) return a.need > b.need;
                     if (a.record->stamp != b.record->stamp)
                       return a.record->stamp > b.record->stamp;
                     return a.record->origin < b.record->origin;
                   });
  std::vector<SharedRecord> out;
  for (const Candidate& c : candidates) {
    if (out.size() >= max) break;
    out.push_back(*c.record);
  }
  return out;
}

std::uint64_t TeamTable::digest(double at, double out_at) const {
  std::uint64_t h = 0;
  for (RobotId robot = 1; robot <= team_size(); ++robot) {
    const SharedRecord* r = committed(robot, at, out_at);
    if (!r) {
      h = hash_combine(h, 0);
      continue;
    }
    h = hash_combine(h, static_cast<std::uint64_t>(r->origin) << 8 | r->counter);
    for (double v : {r->stamp, r->pose.position.x, r->pose.position.y, r->pose.heading, r->loss,
                     r->walk_target.x, r->walk_target.y, r->ball_position.x, r->ball_position.y,
                     r->ball_velocity.x, r->ball_velocity.y, r->ball_confidence})
      h = hash_combine(h, bits(v));
    h = hash_combine(h, static_cast<std::uint64_t>(r->role + 1) << 4 | (r->restart ? 8u : 0u) |
                            (r->fallen ? 4u : 0u) | (r->penalized ? 2u : 0u) |
                            (r->ball_valid ? 1u : 0u));
  }
  return h;
}

}  // namespace tacit
