#pragma once
// The team table of mode tacit: the newest shared record (SharedRecord, world_types.hpp) of every
// robot of the team, and what each teammate last said it holds (the acks of its events).
//
// Records arrive in a robot's own event (direct) or in a teammate's relay of it. The newest stamp
// per origin wins (equal stamps: the larger record in a fixed field order, so every robot keeps
// the same one), hence a relay never overwrites a newer direct event, and every robot that has
// heard the same newest record of robot j — directly or through any relay — holds the same copy
// bit for bit. Coordinating on the table alone is what makes the assignment the same on every
// robot after a loss is repaired.
//
// Commit time: the auction need not use a record the moment it arrives. committed(j, t) is the
// newest record of j stamped at or before t (the table keeps the last kRecordHistory records
// of each robot): an auction that runs on committed(·, now − D) gives the relays D seconds to
// repair a loss before anybody acts on the record, so robots that lost an event and got it
// back through a relay within D never coordinate on different inputs. A restart record (the
// first event of a robot that started again, SharedRecord::restart) voids every older record
// at once: the restarted robot does not know them, so nobody coordinates on them — until its
// restart record is committed, the robot counts as unheard everywhere.
//
// Acks are cumulative (held_through): for each origin, the counter of the newest record held such
// that no record of that origin is missing between it and the oldest one that can still be
// committed. An origin's events number its records consecutively (counter = event number
// modulo kRecordCounterModulo), so a gap in the counters held is a lost record; while its
// successor is younger than the commit delay the lost record may still be the one the team
// commits, and the ack names the record before the gap, which asks the teammates for it.
//
// Which records to relay in the own next event (relays()): for each teammate j whose records this
// robot holds and each other teammate k (k ≠ j, k ≠ self), k
//   - holds them:          its last acks name j's newest counter (or a newer one);
//   - lacks one (known):   its last acks were sent more than kAckLatency after j's newest record
//                          and name an older counter a (serial arithmetic modulo
//                          kRecordCounterModulo): it lacks j's record a + 1 — relayed if this
//                          robot holds it, else j's newest;
//   - may lack the newest: k was never heard, or its last acks were sent before the record or
//                          too soon after it (the record may have been on its way).
// A record's need = 2·(known lacks) + (possible lacks); the codec carries one record per origin:
// the newest while anybody lacks or may lack it (the next commits and the striker decision need
// it soonest), else the superseded one of the largest need (ties: the newer); records with need
// 0 are not relayed; the rest go out by need (descending), then newer stamp, then lower origin.
//
// The own records, too (OwnRecord::include), by the same rule: the own next event supersedes
// the newest, but the team commits it for D after that event, so a teammate that lost it needs
// it still. Sending it once more with its successor repairs every teammate that hears the
// successor directly; when the acks ask for an older own record (two own events within D), that
// one goes instead.
#include <cstdint>
#include <optional>
#include <vector>

#include "tacit/core/world_types.hpp"

namespace tacit {

/// What the table did with a record.
enum class RecordUpdate : std::uint8_t {
  applied,  ///< newer than the one held (or the first): it is the robot's record now
  same,     ///< the record held already (a duplicate relay)
  stale,    ///< older than the one held: ignored
  invalid,  ///< origin outside 1..team_size, a counter >= kRecordCounterModulo, or non-finite
};

/// Records kept per robot (the newest first) for committed(): the records of the largest commit
/// delay (2.5 s + 12 s at full loss) of a robot that sends one event per second (the claim rate
/// limit), and their gaps, which the acks ask for (held_through).
inline constexpr std::size_t kRecordHistory = 16;
/// s: acks sent this soon after a record may not have seen it yet (see the file comment).
inline constexpr double kAckLatency = 0.2;

/// Whether TeamTable::relays() may name this robot's own newest record.
enum class OwnRecord : std::uint8_t { exclude, include };

/// Counters of a TeamTable. Monotonic.
struct TeamTableCounters {
  std::uint64_t direct_applied = 0;
  std::uint64_t direct_stale = 0;  ///< a direct event older than a record held (a relay was ahead)
  std::uint64_t direct_same = 0;   ///< a direct event whose record a relay brought already
  std::uint64_t relays_applied = 0;  ///< a relay repaired a record (it was newer than ours)
  std::uint64_t relays_same = 0;
  std::uint64_t relays_stale = 0;
  std::uint64_t relays_invalid = 0;
};

class TeamTable {
 public:
  /// Throws std::invalid_argument unless 1 <= self <= team_size <= 31.
  TeamTable(RobotId self, int team_size);

  /// A teammate's decoded event: its record (record_of) and its acks. Own or foreign-robot
  /// events are `invalid`. The relays inside are not applied here (on_relay).
  RecordUpdate on_direct(const TeamEvent& event);
  /// One relayed record. A record of this robot itself is `stale` if older than the own one.
  RecordUpdate on_relay(const SharedRecord& record);
  /// This robot's own record: the event it sent, as its teammates decode it.
  void on_own(const SharedRecord& record);

  /// The newest record held of `robot` (1..team_size), or nullptr.
  const SharedRecord* record(RobotId robot) const;
  /// The newest record of `robot` stamped at or before `at`, or nullptr (none kept).
  const SharedRecord* committed(RobotId robot, double at) const;
  /// Who plays the ball takes a robot out of play sooner than it commits anything else: the
  /// newest record of `robot` stamped at or before `out_at` if that one reports it fallen or
  /// penalised, else committed(robot, at). Precondition: out_at >= at (else it is committed()).
  const SharedRecord* committed(RobotId robot, double at, double out_at) const;
  /// The own event's acks: entry k = held_through(robot k+1's records, horizon), kNoRecord if
  /// none. `horizon` is the oldest commit time still to come (now − D): a lost record whose
  /// successor is stamped at or before it can no longer be committed, so it is not asked for.
  std::vector<std::uint8_t> acks(double horizon) const;
  /// Up to `max` records to relay, best first (file comment).
  /// With OwnRecord::include (the own next event, which supersedes them) this robot's own
  /// records are candidates too, by the same rule.
  std::vector<SharedRecord> relays(std::size_t max, OwnRecord own = OwnRecord::exclude) const;
  /// Teammates whose last acks were sent after the newest record of `origin` and say they lack
  /// one of its records the team may still commit (they lost it and nobody repaired it yet):
  /// the newest, or an older one (file comment, "lacks one"). 0 without a record.
  int known_lacks(RobotId origin) const;
  /// Whether teammate `k` is one of those known_lacks(origin) counts (false for k = origin, for
  /// this robot, and outside 1..team_size).
  bool known_to_lack(RobotId origin, RobotId k) const;
  /// A hash of committed(j, at) for every robot j (origin order): two tables with equal digests
  /// give the auction the same records (up to hash collisions). For measuring how often robots'
  /// inputs differ.
  std::uint64_t digest(double at) const { return digest(at, at); }
  /// The same of committed(j, at, out_at).
  std::uint64_t digest(double at, double out_at) const;

  RobotId self() const { return self_; }
  int team_size() const { return static_cast<int>(records_.size()); }
  const TeamTableCounters& counters() const { return counters_; }

 private:
  struct Heard {
    double stamp = kNever;           ///< stamp of the teammate's last event heard
    std::vector<std::uint8_t> acks;  ///< its acks then (empty: it sent none)
  };
  /// What teammate k needs of one origin's records (`history`, newest first): level 0 nothing,
  /// 1 it may lack the newest, 2 it lacks history[index] (file comment).
  struct Need {
    int level;
    std::size_t index;
  };
  RecordUpdate put(const SharedRecord& record);
  Need need_of(const std::vector<SharedRecord>& history, RobotId k) const;

  RobotId self_;
  /// index robot − 1: the newest kRecordHistory records, newest first
  std::vector<std::vector<SharedRecord>> records_;
  std::vector<Heard> heard_;  ///< index robot − 1
  TeamTableCounters counters_;
};

/// The event a record stands for in δ: its fields, nothing else (no obstacles, zero velocity,
/// pose confidence and ball age). Every robot builds the shared model of robot j from this.
TeamEvent event_of(const SharedRecord& record);

/// The cumulative ack of one origin's records (`history`, newest first): the counter of the
/// newest record such that this robot holds every record of that origin from there back to
/// the oldest one that can still be committed after `horizon` (a gap — counters not
/// consecutive — whose successor is stamped after `horizon` stops it); kNoRecord if empty.
/// Records before a restart record do not count.
std::uint8_t held_through(const std::vector<SharedRecord>& history, double horizon);

/// Whether counter `a` is newer than `b` (serial arithmetic modulo kRecordCounterModulo: a is
/// 1..7 steps ahead of b). False if either is kNoRecord or out of range.
bool counter_newer(std::uint8_t a, std::uint8_t b);

}  // namespace tacit
