// TeamTable (mode tacit's shared records): newest stamp per origin wins, equal stamps resolved the
// same way on every robot, relays never overwrite newer records, commit time and restarts, acks,
// the choice of relays, the digest, serial counters and event_of.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tacit/core/team_table.hpp"

using namespace tacit;

namespace {

/// A record of `origin` with every field set (so that copies are compared in full).
SharedRecord rec(RobotId origin, std::uint8_t counter, double stamp, double x = 1.0) {
  SharedRecord r;
  r.origin = origin;
  r.counter = counter;
  r.stamp = stamp;
  r.pose = {{x, -0.5 * origin}, 0.25};
  r.walk_target = {x + 0.5, 0.75};
  r.role = 2;
  r.ball_valid = true;
  r.ball_position = {1.5, -0.25};
  r.ball_velocity = {0.1, 0.0};
  r.ball_confidence = 0.8;
  return r;
}

/// The direct event a teammate sends for `r`, with `acks` (empty: it tells nothing).
TeamEvent direct(const SharedRecord& r, std::vector<std::uint8_t> acks = {}) {
  TeamEvent e = event_of(r);
  e.acks = std::move(acks);
  return e;
}

std::vector<RobotId> origins(const std::vector<SharedRecord>& records) {
  std::vector<RobotId> out;
  for (const SharedRecord& r : records) out.push_back(r.origin);
  return out;
}

constexpr std::uint8_t N = kNoRecord;

}  // namespace

TEST_CASE("team table: the constructor takes 1 <= self <= team_size <= 31 only") {
  CHECK_THROWS_AS(TeamTable(0, 5), std::invalid_argument);
  CHECK_THROWS_AS(TeamTable(6, 5), std::invalid_argument);
  CHECK_THROWS_AS(TeamTable(1, 0), std::invalid_argument);
  CHECK_THROWS_AS(TeamTable(1, 32), std::invalid_argument);
  CHECK_NOTHROW(TeamTable(31, 31));
  const TeamTable t(3, 5);
  CHECK(t.self() == 3);
  CHECK(t.team_size() == 5);
  for (RobotId r = 0; r <= 6; ++r) CHECK(t.record(r) == nullptr);
  CHECK(t.acks(0.0) == std::vector<std::uint8_t>(5, kNoRecord));
  CHECK(t.relays(7).empty());
}

TEST_CASE("team table: the newest stamp per origin wins / an older direct event is stale") {
  TeamTable t(1, 3);
  CHECK(t.on_direct(direct(rec(2, 1, 10.0))) == RecordUpdate::applied);
  CHECK(t.on_direct(direct(rec(2, 2, 11.0))) == RecordUpdate::applied);
  CHECK(t.on_direct(direct(rec(2, 3, 10.5))) == RecordUpdate::stale);  // reordered
  REQUIRE(t.record(2) != nullptr);
  CHECK(*t.record(2) == rec(2, 2, 11.0));
  CHECK(t.record(3) == nullptr);
  CHECK(t.counters().direct_applied == 2);
  CHECK(t.counters().direct_stale == 1);
  CHECK(t.counters().relays_applied == 0);
}

TEST_CASE("team table: a relay never overwrites a newer direct record / a newer one repairs it") {
  TeamTable t(1, 3);
  REQUIRE(t.on_direct(direct(rec(2, 5, 20.0))) == RecordUpdate::applied);
  CHECK(t.on_relay(rec(2, 4, 19.0)) == RecordUpdate::stale);
  CHECK(*t.record(2) == rec(2, 5, 20.0));
  CHECK(t.on_relay(rec(2, 5, 20.0)) == RecordUpdate::same);  // what we hold: a duplicate
  CHECK(t.on_relay(rec(2, 6, 21.0)) == RecordUpdate::applied);
  CHECK(*t.record(2) == rec(2, 6, 21.0));
  // The direct event of the record the relay brought first is not newer: stale, not applied.
  CHECK(t.on_direct(direct(rec(2, 5, 20.0))) == RecordUpdate::stale);
  CHECK(*t.record(2) == rec(2, 6, 21.0));
  const TeamTableCounters& c = t.counters();
  CHECK(c.direct_applied == 1);
  CHECK(c.direct_stale == 1);
  CHECK(c.relays_applied == 1);
  CHECK(c.relays_same == 1);
  CHECK(c.relays_stale == 1);
  CHECK(c.relays_invalid == 0);
}

TEST_CASE("team table: a relayed record of the own robot older than the own one is stale") {
  TeamTable t(2, 3);
  t.on_own(rec(2, 7, 30.0));
  REQUIRE(t.record(2) != nullptr);
  CHECK(*t.record(2) == rec(2, 7, 30.0));
  CHECK(t.on_relay(rec(2, 6, 29.0)) == RecordUpdate::stale);
  CHECK(*t.record(2) == rec(2, 7, 30.0));
  // on_own with another origin changes nothing.
  t.on_own(rec(3, 1, 31.0));
  CHECK(t.record(3) == nullptr);
}

TEST_CASE("team table: two records with one stamp resolve to the same one in either order") {
  // Same origin, stamp and counter; they differ in one field only (the pose, then the role).
  const SharedRecord a = rec(3, 4, 12.0, 1.0);
  const SharedRecord b = rec(3, 4, 12.0, 2.0);
  SharedRecord c = rec(3, 4, 12.0, 1.0);
  c.role = 5;
  for (const auto& [x, y] : {std::pair{a, b}, std::pair{a, c}, std::pair{b, c}}) {
    TeamTable first(1, 4), second(2, 4), third(4, 4);
    first.on_relay(x);
    first.on_relay(y);
    second.on_relay(y);
    second.on_relay(x);
    third.on_direct(direct(y));  // direct and relay mixed
    third.on_relay(x);
    REQUIRE(first.record(3) != nullptr);
    REQUIRE(second.record(3) != nullptr);
    REQUIRE(third.record(3) != nullptr);
    CHECK(*first.record(3) == *second.record(3));
    CHECK(*first.record(3) == *third.record(3));
    CHECK(first.digest(12.0) == second.digest(12.0));
  }
  // Which one: the larger in the fixed field order (counter before pose before role).
  TeamTable t(1, 4);
  t.on_relay(b);
  CHECK(t.on_relay(a) == RecordUpdate::stale);
  CHECK(*t.record(3) == b);
  SharedRecord higher_counter = a;
  higher_counter.counter = 5;
  CHECK(t.on_relay(higher_counter) == RecordUpdate::applied);
  CHECK(*t.record(3) == higher_counter);
}

TEST_CASE("team table: invalid records and events change nothing") {
  TeamTable t(1, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(t.on_relay(rec(0, 1, 1.0)) == RecordUpdate::invalid);
  CHECK(t.on_relay(rec(4, 1, 1.0)) == RecordUpdate::invalid);
  CHECK(t.on_relay(rec(2, kRecordCounterModulo, 1.0)) == RecordUpdate::invalid);
  CHECK(t.on_relay(rec(2, 1, nan)) == RecordUpdate::invalid);
  CHECK(t.on_relay(rec(2, 1, inf)) == RecordUpdate::invalid);
  SharedRecord bad = rec(2, 1, 1.0);
  bad.pose.heading = nan;
  CHECK(t.on_relay(bad) == RecordUpdate::invalid);
  bad = rec(2, 1, 1.0);
  bad.walk_target.y = inf;
  CHECK(t.on_relay(bad) == RecordUpdate::invalid);
  bad = rec(2, 1, 1.0);
  bad.ball_velocity.x = nan;
  CHECK(t.on_relay(bad) == RecordUpdate::invalid);
  CHECK(t.counters().relays_invalid == 8);
  // Direct events of ourselves, of robot 0 or from outside the team.
  CHECK(t.on_direct(direct(rec(1, 1, 1.0))) == RecordUpdate::invalid);
  CHECK(t.on_direct(direct(rec(0, 1, 1.0))) == RecordUpdate::invalid);
  CHECK(t.on_direct(direct(rec(4, 1, 1.0))) == RecordUpdate::invalid);
  CHECK(t.on_direct(direct(rec(2, 15, 1.0))) == RecordUpdate::invalid);
  for (RobotId r = 1; r <= 3; ++r) CHECK(t.record(r) == nullptr);
  CHECK(t.counters().direct_applied == 0);
  CHECK(t.counters().direct_stale == 0);
  CHECK(t.acks(0.0) == std::vector<std::uint8_t>(3, kNoRecord));
  // An invalid direct event does not count as hearing its sender (its acks are not taken):
  // robot 3 is still "never heard" for robot 2's record (need 1, relayed).
  TeamTable u(1, 3);
  u.on_direct(direct(rec(2, 1, 5.0)));
  u.on_direct(direct(rec(3, kRecordCounterModulo, 6.0), {N, 1, 0}));
  CHECK(origins(u.relays(7)) == std::vector<RobotId>{2});
}

TEST_CASE("team table: committed() is the newest record stamped at or before the time") {
  TeamTable t(1, 3);
  // kRecordHistory + 1 records, stamps 10, 20, ...: the oldest falls out of the history.
  const int n = static_cast<int>(kRecordHistory) + 1;
  const auto counter = [](int k) { return static_cast<std::uint8_t>(k % kRecordCounterModulo); };
  for (int k = 1; k <= n; ++k) t.on_direct(direct(rec(2, counter(k), 10.0 * k)));
  const double newest = 10.0 * n;
  REQUIRE(t.committed(2, newest) != nullptr);
  CHECK(*t.committed(2, newest) == rec(2, counter(n), newest));
  CHECK(*t.committed(2, 1e9) == rec(2, counter(n), newest));
  CHECK(*t.committed(2, newest - 0.01) == rec(2, counter(n - 1), newest - 10.0));
  CHECK(*t.committed(2, 30.0) == rec(2, counter(3), 30.0));
  CHECK(*t.committed(2, 20.0) == rec(2, counter(2), 20.0));
  CHECK(t.committed(2, 19.99) == nullptr);  // stamp 10 fell out of the history
  CHECK(t.committed(2, 10.0) == nullptr);
  CHECK(t.committed(3, 1e9) == nullptr);
  CHECK(t.committed(0, 1e9) == nullptr);
  CHECK(t.committed(4, 1e9) == nullptr);
}

TEST_CASE(
    "team table: an older record arriving late is kept for committed() but not as the record") {
  TeamTable t(1, 3);
  t.on_direct(direct(rec(2, 3, 30.0)));
  CHECK(t.on_relay(rec(2, 1, 10.0)) == RecordUpdate::stale);
  CHECK(t.on_relay(rec(2, 1, 10.0)) == RecordUpdate::stale);  // again: still stale
  CHECK(t.on_direct(direct(rec(2, 2, 20.0))) == RecordUpdate::stale);
  CHECK(*t.record(2) == rec(2, 3, 30.0));
  CHECK(*t.committed(2, 25.0) == rec(2, 2, 20.0));
  CHECK(*t.committed(2, 15.0) == rec(2, 1, 10.0));
  CHECK(t.committed(2, 9.0) == nullptr);
  // A record older than the whole (full) history is not kept.
  for (int k = 4; k < static_cast<int>(kRecordHistory) + 1; ++k)
    t.on_relay(rec(2, static_cast<std::uint8_t>(k % kRecordCounterModulo), 10.0 * k));
  t.on_relay(rec(2, 0, 5.0));
  CHECK(*t.committed(2, 12.0) == rec(2, 1, 10.0));
  CHECK(t.committed(2, 9.0) == nullptr);
}

TEST_CASE("team table: a restart record voids the older ones until it is committed itself") {
  TeamTable t(1, 3);
  t.on_direct(direct(rec(2, 1, 10.0)));
  t.on_direct(direct(rec(2, 2, 11.0)));
  SharedRecord restart = rec(2, 0, 12.0);
  restart.restart = true;
  CHECK(t.on_direct(direct(restart)) == RecordUpdate::applied);
  CHECK(*t.record(2) == restart);
  CHECK(t.committed(2, 11.5) == nullptr);  // not yet committed: robot 2 counts as unheard
  CHECK(t.committed(2, 10.0) == nullptr);
  REQUIRE(t.committed(2, 12.0) != nullptr);
  CHECK(*t.committed(2, 12.0) == restart);
  t.on_direct(direct(rec(2, 1, 13.0)));
  CHECK(*t.committed(2, 12.5) == restart);
  CHECK(*t.committed(2, 13.0) == rec(2, 1, 13.0));
  CHECK(t.committed(2, 11.9) == nullptr);
  // A pre-restart record relayed late is behind the restart: still void.
  CHECK(t.on_relay(rec(2, 3, 11.5)) == RecordUpdate::stale);
  CHECK(t.committed(2, 11.9) == nullptr);
  // The digest sees robot 2 as unheard before the restart is committed.
  TeamTable never(1, 3);
  CHECK(t.digest(11.9) == never.digest(11.9));
  CHECK(t.digest(12.0) != never.digest(12.0));
}

TEST_CASE("team table: a record that reports its robot out is committed from out_at") {
  TeamTable t(1, 3);
  t.on_direct(direct(rec(2, 1, 10.0)));
  SharedRecord fallen = rec(2, 2, 11.0);
  fallen.fallen = true;
  t.on_direct(direct(fallen));
  // Before the roles' or the striker's commit time reaches it, out_at does.
  CHECK(*t.committed(2, 10.5) == rec(2, 1, 10.0));
  CHECK(*t.committed(2, 10.5, 11.0) == fallen);
  CHECK(*t.committed(2, 10.5, 10.9) == rec(2, 1, 10.0));  // not yet stamped at out_at
  CHECK(*t.committed(2, 10.5, 10.0) == rec(2, 1, 10.0));  // out_at <= at: committed(at)
  CHECK(t.digest(10.5, 11.0) != t.digest(10.5));
  CHECK(t.digest(10.5, 10.9) == t.digest(10.5));
  // A newer record that reports it up again: out_at's newest is not out, committed(at) counts.
  t.on_direct(direct(rec(2, 3, 12.0)));
  CHECK(*t.committed(2, 10.5, 12.0) == rec(2, 1, 10.0));
  CHECK(*t.committed(2, 11.5, 12.0) == fallen);
  // Penalised counts as out; an ordinary record newer than `at` does not.
  TeamTable p(1, 3);
  p.on_direct(direct(rec(3, 1, 10.0)));
  SharedRecord penalized = rec(3, 2, 11.0);
  penalized.penalized = true;
  p.on_direct(direct(penalized));
  CHECK(*p.committed(3, 10.5, 11.0) == penalized);
  TeamTable q(1, 3);
  q.on_direct(direct(rec(3, 1, 10.0)));
  q.on_direct(direct(rec(3, 2, 11.0)));
  CHECK(*q.committed(3, 10.5, 11.0) == rec(3, 1, 10.0));
  // A restart record that is not committed voids the older ones for out_at too.
  SharedRecord restart = rec(2, 0, 13.0);
  restart.restart = true;
  t.on_direct(direct(restart));
  CHECK(t.committed(2, 12.5, 12.9) == nullptr);
}

TEST_CASE("team table: acks name the counter held of each robot (own entry included)") {
  TeamTable t(2, 4);
  t.on_own(rec(2, 9, 5.0));
  t.on_direct(direct(rec(1, 3, 4.0)));
  t.on_relay(rec(4, 14, 4.5));
  CHECK(t.acks(0.0) == std::vector<std::uint8_t>{3, 9, N, 14});
  t.on_relay(rec(4, 0, 6.0));  // counter wrapped
  t.on_relay(rec(1, 2, 3.0));  // stale: the ack keeps the newest
  CHECK(t.acks(0.0) == std::vector<std::uint8_t>{3, 9, N, 0});
}

TEST_CASE("team table: acks are cumulative - a gap that can still be committed is asked for") {
  // held_through on one origin's history (newest first).
  CHECK(held_through({}, 0.0) == N);
  CHECK(held_through({rec(2, 5, 12.0), rec(2, 4, 11.0), rec(2, 3, 10.0)}, 0.0) == 5);
  // Counter 4 lost: its successor (stamp 12) is younger than the horizon, so it may still be
  // committed and the ack names 3; once the horizon passes 12 it no longer matters.
  CHECK(held_through({rec(2, 5, 12.0), rec(2, 3, 10.0)}, 11.9) == 3);
  CHECK(held_through({rec(2, 5, 12.0), rec(2, 3, 10.0)}, 12.0) == 5);
  // The oldest gap that matters decides; a gap behind a restart record does not count.
  CHECK(held_through({rec(2, 9, 14.0), rec(2, 7, 12.0), rec(2, 5, 10.0)}, 0.0) == 5);
  CHECK(held_through({rec(2, 9, 14.0), rec(2, 7, 12.0), rec(2, 5, 10.0)}, 12.0) == 7);
  SharedRecord restart = rec(2, 0, 12.0);
  restart.restart = true;
  CHECK(held_through({rec(2, 1, 13.0), restart, rec(2, 7, 10.0)}, 0.0) == 1);
  // Across the wrap of the counter: 14 then 0 are consecutive.
  CHECK(held_through({rec(2, 0, 12.0), rec(2, 14, 11.0)}, 0.0) == 0);
  CHECK(held_through({rec(2, 1, 12.0), rec(2, 14, 11.0)}, 0.0) == 14);

  TeamTable t(1, 3);
  t.on_direct(direct(rec(2, 3, 10.0)));
  t.on_direct(direct(rec(2, 5, 12.0)));
  CHECK(t.acks(5.0)[1] == 3);
  CHECK(t.acks(12.0)[1] == 5);
  t.on_relay(rec(2, 4, 11.0));  // repaired
  CHECK(t.acks(5.0)[1] == 5);
}

TEST_CASE("team table: a teammate whose ack names a gap gets the record after it relayed") {
  // Self 1 holds robot 2's records 3, 4, 5; robot 3 (acks sent at 13, after all of them) names
  // counter c for robot 2.
  const auto relayed_for = [](std::uint8_t c) {
    TeamTable t(1, 3);
    for (std::uint8_t k = 3; k <= 5; ++k) t.on_direct(direct(rec(2, k, 7.0 + k), {N, k, N}));
    t.on_direct(direct(rec(3, 0, 13.0), {N, c, 0}));
    std::vector<SharedRecord> out;
    for (const SharedRecord& r : t.relays(7))
      if (r.origin == 2) out.push_back(r);
    return out;
  };
  REQUIRE(relayed_for(3).size() == 1);
  CHECK(relayed_for(3).front() == rec(2, 4, 11.0));  // it lacks 4 (it may hold 5)
  REQUIRE(relayed_for(4).size() == 1);
  CHECK(relayed_for(4).front() == rec(2, 5, 12.0));
  CHECK(relayed_for(5).empty());
  REQUIRE(relayed_for(1).size() == 1);  // the record after 1 is not held here: the newest
  CHECK(relayed_for(1).front() == rec(2, 5, 12.0));
  // The newest first while anybody may lack it: robot 4 (never heard) may lack record 5, so
  // record 5 goes out although robot 3 lacks record 4.
  {
    TeamTable t(1, 4);
    for (std::uint8_t k = 3; k <= 5; ++k) t.on_direct(direct(rec(2, k, 7.0 + k), {N, k, N, N}));
    t.on_direct(direct(rec(3, 0, 13.0), {N, 3, 0, N}));
    bool newest = false;
    for (const SharedRecord& r : t.relays(7))
      if (r.origin == 2) newest = r == rec(2, 5, 12.0);
    CHECK(newest);
  }
  // A known lack of any record the team may still commit counts for its origin (known_lacks):
  // robot 3 lacks robot 2's record 4, then 5, then holds them all.
  TeamTable origin(2, 3);
  for (std::uint8_t k = 3; k <= 5; ++k) origin.on_own(rec(2, k, 7.0 + k));
  origin.on_direct(direct(rec(3, 0, 13.0), {N, 3, 0}));
  CHECK(origin.known_lacks(2) == 1);
  CHECK(origin.known_to_lack(2, 3));
  CHECK_FALSE(origin.known_to_lack(2, 1));  // never heard: it may lack, not known to
  CHECK_FALSE(origin.known_to_lack(2, 2));  // the origin itself
  CHECK_FALSE(origin.known_to_lack(2, 4));  // outside the team
  origin.on_direct(direct(rec(3, 1, 14.0), {N, 4, 1}));
  CHECK(origin.known_lacks(2) == 1);
  origin.on_direct(direct(rec(3, 2, 15.0), {N, 5, 2}));
  CHECK(origin.known_lacks(2) == 0);
  // Acks sent within kAckLatency of the newest record tell nothing yet.
  origin.on_own(rec(2, 6, 15.1));
  origin.on_direct(direct(rec(3, 3, 15.2), {N, 5, 3}));
  CHECK(origin.known_lacks(2) == 0);
}

TEST_CASE("team table: the own newest record goes out again while a teammate may lack it") {
  const auto own_relayed = [](std::vector<std::uint8_t> acks2, std::vector<std::uint8_t> acks3,
                              OwnRecord own) {
    TeamTable t(1, 3);
    t.on_own(rec(1, 2, 10.0));
    t.on_direct(direct(rec(2, 0, 11.0), std::move(acks2)));
    t.on_direct(direct(rec(3, 0, 11.5), std::move(acks3)));
    for (const SharedRecord& r : t.relays(7, own))
      if (r.origin == 1) return true;
    return false;
  };
  CHECK(own_relayed({1, 0, N}, {2, 0, 0}, OwnRecord::include));        // 2 lacks it
  CHECK(own_relayed({2, 0, 0}, {N, 0, 0}, OwnRecord::include));        // 3 lacks it
  CHECK(own_relayed({2, 0, 0}, {}, OwnRecord::include));               // 3 sent no acks: may lack
  CHECK_FALSE(own_relayed({2, 0, 0}, {2, 0, 0}, OwnRecord::include));  // both hold it
  CHECK_FALSE(own_relayed({1, 0, N}, {2, 0, 0}, OwnRecord::exclude));  // the repair check
}

TEST_CASE("team table: an older own record a teammate lacks goes out again, not the newest") {
  // Own records 0, 1, 2 (sent within the commit delay); robot 2 holds 0 but lost 1, robot 3 holds
  // all: the own next event repairs robot 2 with record 1 (the newest it holds already).
  TeamTable t(1, 3);
  for (std::uint8_t k = 0; k <= 2; ++k) t.on_own(rec(1, k, 10.0 + 0.5 * k));
  t.on_direct(direct(rec(2, 0, 12.0), {0, 0, N}));
  t.on_direct(direct(rec(3, 0, 12.0), {2, 0, 0}));
  std::optional<SharedRecord> own;
  for (const SharedRecord& r : t.relays(7, OwnRecord::include))
    if (r.origin == 1) own = r;
  REQUIRE(own);
  CHECK(*own == rec(1, 1, 10.5));
}

TEST_CASE("team table: who holds / lacks / may lack a record decides whether it is relayed") {
  // Team of 3, self 1: for robot 2's record (counter 5, stamp 10) the only other teammate is 3.
  const SharedRecord r2 = rec(2, 5, 10.0);
  const auto relays_with = [&](bool hear3, double stamp3, std::vector<std::uint8_t> acks3) {
    TeamTable t(1, 3);
    t.on_own(rec(1, 0, 10.0));
    t.on_direct(direct(r2, {N, 5, N}));
    if (hear3) t.on_direct(direct(rec(3, 0, stamp3), std::move(acks3)));
    std::vector<RobotId> out = origins(t.relays(7));
    std::erase(out, 3);  // robot 3's own record (robot 2 may lack it) is not the point here
    return out;
  };
  const std::vector<RobotId> relayed{2}, not_relayed{};
  CHECK(relays_with(false, 0.0, {}) == relayed);              // 3 never heard: may lack
  CHECK(relays_with(true, 11.0, {}) == relayed);              // 3 sent no acks: may lack
  CHECK(relays_with(true, 11.0, {N, 5, 0}) == not_relayed);   // 3 holds it
  CHECK(relays_with(true, 9.0, {N, 5, 0}) == not_relayed);    // holds it (acks older, same counter)
  CHECK(relays_with(true, 11.0, {N, 4, 0}) == relayed);       // after the stamp, older: lacks
  CHECK(relays_with(true, 11.0, {N, N, 0}) == relayed);       // after the stamp, none: lacks
  CHECK(relays_with(true, 9.0, {N, 4, 0}) == relayed);        // acks predate the record: may lack
  CHECK(relays_with(true, 11.0, {N, 6, 0}) == not_relayed);   // holds a newer one than ours
  CHECK(relays_with(true, 11.0, {N, 13, 0}) == relayed);      // 13 is 7 behind 5 mod 15: older
  CHECK(relays_with(true, 11.0, {N, 12, 0}) == not_relayed);  // 12 is 7 ahead of 5: newer
  CHECK(relays_with(true, 11.0, {N}) == relayed);             // acks too short: may lack
}

TEST_CASE("team table: relays go out by need = 2 known lacks + possible lacks") {
  // Team of 5, self 1. Robot j's event (counter j, stamp 10 + (j-2)/10) carries acks; for the
  // record of j, teammate k > j sent its acks after j's stamp (it lacks it: known), k < j before
  // (it may lack it).
  TeamTable t(1, 5);
  t.on_own(rec(1, 1, 10.0));
  //                                            acks of robots 1..5
  t.on_direct(direct(rec(2, 2, 10.0), {1, 2, N, N, N}));
  t.on_direct(direct(rec(3, 3, 10.1), {1, 2, 3, N, N}));
  t.on_direct(direct(rec(4, 4, 10.2), {1, N, 3, 4, N}));
  t.on_direct(direct(rec(5, 5, 10.3), {1, 1, 3, 4, 5}));
  // record 2: k=3 holds, k=4 lacks (none), k=5 lacks (older counter 1)  -> need 4 (2 lacks)
  // record 3: k=2 may lack (acks predate), k=4 and k=5 hold               -> need 1
  // record 4: k=2 and k=3 may lack, k=5 holds                             -> need 2
  // record 5: k=2, 3, 4 may lack                                          -> need 3 (3 lacks)
  // Record 2 (two known lacks) goes before record 5 (three possible lacks).
  CHECK(origins(t.relays(7)) == std::vector<RobotId>{2, 5, 4, 3});
  CHECK(origins(t.relays(2)) == std::vector<RobotId>{2, 5});
  CHECK(t.relays(0).empty());
  // Never the own record, even when nobody holds it.
  for (const SharedRecord& r : t.relays(7)) CHECK(r.origin != 1);
  // The records relayed are the newest held, as held.
  const std::vector<SharedRecord> all = t.relays(7);
  REQUIRE(all.size() == 4);
  CHECK(all[0] == *t.record(2));
  CHECK(all[1] == *t.record(5));
}

TEST_CASE("team table: equal needs go by newer stamp then lower origin / need 0 is not sent") {
  SECTION("newer stamp first") {
    TeamTable t(1, 4);
    t.on_direct(direct(rec(2, 1, 5.0)));
    t.on_direct(direct(rec(3, 1, 6.0)));
    // 2: k=3 (no acks) and k=4 (never heard) may lack -> 2; 3: k=2, k=4 -> 2.
    CHECK(origins(t.relays(7)) == std::vector<RobotId>{3, 2});
  }
  SECTION("same stamp: lower origin first, whatever the arrival order") {
    TeamTable t(1, 4);
    t.on_direct(direct(rec(4, 1, 5.0)));
    t.on_direct(direct(rec(3, 1, 5.0)));
    t.on_direct(direct(rec(2, 1, 5.0)));
    CHECK(origins(t.relays(7)) == std::vector<RobotId>{2, 3, 4});
  }
  SECTION("everybody holds everything: nothing to relay") {
    TeamTable t(1, 3);
    t.on_own(rec(1, 7, 5.0));
    t.on_direct(direct(rec(2, 8, 5.1), {7, 8, 9}));
    t.on_direct(direct(rec(3, 9, 5.2), {7, 8, 9}));
    CHECK(t.relays(7).empty());
  }
  SECTION("a record the table got through a relay is relayed too") {
    TeamTable t(1, 3);
    t.on_relay(rec(2, 4, 5.0));
    t.on_direct(direct(rec(3, 1, 6.0), {N, 3, 1}));  // 3 lacks 2's counter 4 (holds 3)
    CHECK(origins(t.relays(7)) == std::vector<RobotId>{2, 3});
  }
}

TEST_CASE("team table: equal committed records give equal digests / one difference changes it") {
  // Robot 1 sent its record itself; robot 2 heard it directly; robot 3 through a relay.
  const SharedRecord r1 = rec(1, 2, 7.0), r2 = rec(2, 3, 7.1), r3 = rec(3, 4, 7.2);
  TeamTable a(1, 3), b(2, 3), c(3, 3);
  a.on_own(r1);
  a.on_direct(direct(r2, {2, 3, N}));
  a.on_relay(r3);
  b.on_own(r2);
  b.on_direct(direct(r1));
  b.on_direct(direct(r3));
  c.on_own(r3);
  c.on_relay(r1);
  c.on_relay(r2);
  CHECK(a.digest(8.0) == b.digest(8.0));
  CHECK(a.digest(8.0) == c.digest(8.0));
  CHECK(a.digest(7.15) == c.digest(7.15));  // r3 not committed yet on either
  CHECK(a.digest(7.15) != a.digest(8.0));
  // A newer record not committed yet does not change the digest at 8.
  b.on_direct(direct(rec(3, 5, 9.0)));
  CHECK(b.digest(8.0) == a.digest(8.0));
  CHECK(b.digest(9.0) != a.digest(9.0));
  // Records that differ in any single field give different digests.
  const auto with = [&](const SharedRecord& changed) {
    TeamTable t(1, 3);
    t.on_own(r1);
    t.on_direct(direct(r2));
    t.on_relay(changed);
    return t.digest(8.0);
  };
  const std::uint64_t base = with(r3);
  CHECK(base == a.digest(8.0));
  std::vector<SharedRecord> variants(15, r3);
  variants[0].counter = 5;
  variants[1].stamp = 7.19;
  variants[2].pose.position.x += 0.01;
  variants[3].pose.position.y += 0.01;
  variants[4].pose.heading += 0.01;
  variants[5].walk_target.x += 0.01;
  variants[6].walk_target.y += 0.01;
  variants[7].role = 3;
  variants[8].fallen = true;
  variants[9].penalized = true;
  variants[10].ball_position.y += 0.01;
  variants[11].ball_confidence = 0.5;
  variants[12].ball_velocity.x += 0.05;
  variants[13].ball_valid = false;
  variants[14].restart = true;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    INFO("variant " << i);
    CHECK(with(variants[i]) != base);
  }
}

TEST_CASE("team table: counter_newer is serial arithmetic modulo 15") {
  REQUIRE(kRecordCounterModulo == 15);
  CHECK(counter_newer(1, 0));
  CHECK(counter_newer(7, 0));
  CHECK_FALSE(counter_newer(8, 0));
  CHECK(counter_newer(0, 14));  // wrapped
  CHECK(counter_newer(6, 14));
  CHECK_FALSE(counter_newer(7, 14));
  CHECK_FALSE(counter_newer(14, 0));
  CHECK_FALSE(counter_newer(kNoRecord, 0));
  CHECK_FALSE(counter_newer(0, kNoRecord));
  CHECK_FALSE(counter_newer(16, 3));
  CHECK_FALSE(counter_newer(3, 200));
  // Of two different counters exactly one is newer; no counter is newer than itself.
  for (std::uint8_t a = 0; a < kRecordCounterModulo; ++a) {
    CHECK_FALSE(counter_newer(a, a));
    for (std::uint8_t b = 0; b < kRecordCounterModulo; ++b) {
      if (a == b) continue;
      INFO("a " << int(a) << " b " << int(b));
      CHECK(counter_newer(a, b) != counter_newer(b, a));
      const int ahead = (a - b + 15) % 15;
      CHECK(counter_newer(a, b) == (ahead >= 1 && ahead <= 7));
    }
  }
}

TEST_CASE("team table: event_of carries the record's fields and nothing else") {
  SharedRecord r = rec(4, 11, 42.5);
  r.fallen = true;
  r.penalized = true;
  r.restart = true;
  const TeamEvent e = event_of(r);
  CHECK(e.sender == 4);
  CHECK(e.counter == 11);
  CHECK(e.stamp == 42.5);
  CHECK(e.pose == r.pose);
  CHECK(e.walk_target == r.walk_target);
  CHECK(e.role == r.role);
  CHECK(e.fallen);
  CHECK(e.penalized);
  CHECK(e.restart);
  CHECK(e.ball_valid);
  CHECK(e.ball_position == r.ball_position);
  CHECK(e.ball_velocity == r.ball_velocity);
  CHECK(e.ball_confidence == r.ball_confidence);
  CHECK(e.obstacles.empty());
  CHECK(e.velocity == Vec2{});
  CHECK(e.pose_confidence == 0.0);
  CHECK(e.ball_age == 0.0);
  CHECK(e.acks.empty());
  CHECK(e.relays.empty());
  CHECK(e.reasons == kReasonNone);
  CHECK(record_of(e) == r);
  SharedRecord no_ball = rec(2, 0, 1.0);
  no_ball.ball_valid = false;
  no_ball.ball_position = {};
  no_ball.ball_velocity = {};
  no_ball.ball_confidence = 0.0;
  CHECK(record_of(event_of(no_ball)) == no_ball);
}
