// SequenceWindow (serial arithmetic, bitmap, wrap-around) and SequenceFilter (per-sender
// duplicate detection and restart rules for teams without a key).
#include <catch2/catch.hpp>
#include <random>
#include <set>

#include "tacit/transport/sequence_window.hpp"

using namespace tacit;

namespace {

TeamPacket packet(std::uint16_t team, std::uint16_t sender, std::uint32_t sequence, TimeNs stamp) {
  TeamPacket p;
  p.team = team;
  p.sender = sender;
  p.sequence = sequence;
  p.send_stamp_ns = stamp;
  return p;
}

constexpr TimeNs kMs = 1'000'000;

}  // namespace

TEST_CASE("SequenceWindow classifies first ahead seen in-window and behind exactly") {
  SequenceWindow w(32);
  CHECK(w.empty());
  CHECK(w.classify(100) == WindowPosition::first);
  CHECK(w.record(100) == WindowPosition::first);
  CHECK(w.highest() == 100);
  CHECK(w.classify(100) == WindowPosition::seen);
  CHECK(w.classify(101) == WindowPosition::ahead);
  CHECK(w.classify(99) == WindowPosition::in_window_new);
  CHECK(w.classify(100 - 63) == WindowPosition::in_window_new);  // last slot of the window
  CHECK(w.classify(100 - 64) == WindowPosition::behind);         // first one outside
  CHECK(w.classify(0) == WindowPosition::behind);

  CHECK(w.record(97) == WindowPosition::in_window_new);
  CHECK(w.classify(97) == WindowPosition::seen);
  CHECK(w.record(97) == WindowPosition::seen);
  CHECK(w.highest() == 100);

  // Sliding by 3: 97 is now 6 below the highest and still remembered; 100 too.
  CHECK(w.record(103) == WindowPosition::ahead);
  CHECK(w.highest() == 103);
  CHECK(w.classify(100) == WindowPosition::seen);
  CHECK(w.classify(97) == WindowPosition::seen);
  CHECK(w.classify(98) == WindowPosition::in_window_new);
  CHECK(w.classify(102) == WindowPosition::in_window_new);

  // Sliding by exactly 64 forgets everything below the new highest.
  CHECK(w.record(103 + 64) == WindowPosition::ahead);
  CHECK(w.classify(103 + 64) == WindowPosition::seen);
  CHECK(w.classify(104) == WindowPosition::in_window_new);  // 63 below
  CHECK(w.classify(103) == WindowPosition::behind);         // 64 below

  // Sliding by 63 keeps the old highest in the last slot.
  SequenceWindow v(64);
  v.record(10);
  v.record(10 + 63);
  CHECK(v.classify(10) == WindowPosition::seen);
  CHECK(v.classify(11) == WindowPosition::in_window_new);
  CHECK(v.classify(9) == WindowPosition::behind);
}

TEST_CASE("SequenceWindow wraps around 2^32 with serial arithmetic") {
  SequenceWindow w(32);
  w.record(0xFFFF'FFFEu);
  CHECK(w.classify(0xFFFF'FFFFu) == WindowPosition::ahead);
  CHECK(w.classify(0) == WindowPosition::ahead);
  CHECK(w.record(0xFFFF'FFFFu) == WindowPosition::ahead);
  CHECK(w.record(1) == WindowPosition::ahead);  // jumps over 0
  CHECK(w.highest() == 1);
  CHECK(w.classify(0) == WindowPosition::in_window_new);
  CHECK(w.classify(0xFFFF'FFFFu) == WindowPosition::seen);
  CHECK(w.classify(0xFFFF'FFFEu) == WindowPosition::seen);
  CHECK(w.classify(0xFFFF'FFFDu) == WindowPosition::in_window_new);
  CHECK(w.classify(1u - 64u) == WindowPosition::behind);  // 0xFFFFFFC1
  CHECK(w.classify(1u - 63u) == WindowPosition::in_window_new);

  // Numbers are reduced modulo 2^32: 2^32 + 1 is 1.
  CHECK(w.classify((std::uint64_t{1} << 32) + 1) == WindowPosition::seen);

  // Half the number space away is behind; one less is ahead.
  SequenceWindow h(32);
  h.record(0);
  CHECK(h.classify(0x7FFF'FFFFu) == WindowPosition::ahead);
  CHECK(h.classify(0x8000'0000u) == WindowPosition::behind);
  CHECK(h.classify(0x8000'0001u) == WindowPosition::behind);  // 2^31 − 1 below
}

TEST_CASE("SequenceWindow wraps around 2^64") {
  SequenceWindow w(64);
  const std::uint64_t top = ~std::uint64_t{0};
  w.record(top - 1);
  CHECK(w.record(top) == WindowPosition::ahead);
  CHECK(w.record(2) == WindowPosition::ahead);
  CHECK(w.classify(top) == WindowPosition::seen);
  CHECK(w.classify(top - 1) == WindowPosition::seen);
  CHECK(w.classify(0) == WindowPosition::in_window_new);
  CHECK(w.classify(1) == WindowPosition::in_window_new);
  CHECK(w.classify(2 - 64) == WindowPosition::behind);
}

TEST_CASE("SequenceWindow bits are clamped and reset starts again") {
  SequenceWindow narrow(1);
  CHECK(narrow.bits() == 2);
  SequenceWindow wide(99);
  CHECK(wide.bits() == 64);

  SequenceWindow w(32);
  for (std::uint32_t i = 0; i < 10; ++i) w.record(i);
  w.reset(3);
  CHECK(w.highest() == 3);
  CHECK(w.classify(3) == WindowPosition::seen);
  CHECK(w.classify(2) == WindowPosition::in_window_new);  // forgotten by the reset
  CHECK(w.classify(4) == WindowPosition::ahead);
  CHECK(std::string(to_string(WindowPosition::in_window_new)) == "in_window_new");
}

TEST_CASE("SequenceFilter rejects duplicates and accepts reordered and skipped packets") {
  SequenceFilter f;
  TimeNs now = 0;
  CHECK(f.check(packet(1, 2, 0, 100), now) == SequenceDecision::accept_first);
  CHECK(f.check(packet(1, 2, 0, 100), now) == SequenceDecision::reject_duplicate);
  CHECK(f.check(packet(1, 2, 2, 102), now) == SequenceDecision::accept);
  CHECK(f.check(packet(1, 2, 1, 101), now) == SequenceDecision::accept_late);
  CHECK(f.check(packet(1, 2, 1, 101), now) == SequenceDecision::reject_duplicate);
  CHECK(f.check(packet(1, 2, 2, 102), now) == SequenceDecision::reject_duplicate);
  CHECK(f.check(packet(1, 2, 50, 150), now) == SequenceDecision::accept);  // 47 lost
  // Same sender id in another team is another sender.
  CHECK(f.check(packet(3, 2, 0, 100), now) == SequenceDecision::accept_first);
  CHECK(f.sender_count() == 2);

  const auto& c = f.counters();
  CHECK(c.checked == 8);
  CHECK(c.accepted == 5);
  CHECK(c.first == 2);
  CHECK(c.late == 1);
  CHECK(c.rejected_duplicate == 3);
  CHECK(c.restarts == 0);
  CHECK(is_accepted(SequenceDecision::accept_restart));
  CHECK_FALSE(is_accepted(SequenceDecision::reject_duplicate));
}

TEST_CASE("SequenceFilter counts a sender far behind its window as a restart") {
  SequenceFilter f;
  for (std::uint32_t i = 0; i < 100; ++i)
    REQUIRE(is_accepted(f.check(packet(1, 4, i, 1000 + i), 10 * kMs)));
  // Restarted on another boot (smaller stamps), received soon: only rule (a) can tell.
  CHECK(f.check(packet(1, 4, 0, 5), 11 * kMs) == SequenceDecision::accept_restart);
  CHECK(f.check(packet(1, 4, 1, 6), 11 * kMs) == SequenceDecision::accept);
  CHECK(f.check(packet(1, 4, 1, 6), 11 * kMs) == SequenceDecision::reject_duplicate);
  CHECK(f.counters().restarts == 1);
  CHECK(f.counters().restarts_behind == 1);
}

TEST_CASE("SequenceFilter counts a lower sequence with a later send stamp as a restart") {
  SequenceFilter f;
  for (std::uint32_t i = 0; i < 10; ++i)
    REQUIRE(is_accepted(f.check(packet(1, 4, i, 1000 + i), 0)));
  // A duplicate and a reordered copy keep their old stamps: no restart.
  CHECK(f.check(packet(1, 4, 5, 1005), 1 * kMs) == SequenceDecision::reject_duplicate);
  // The daemon restarted on the same boot: sequence 0 again, stamps went on.
  CHECK(f.check(packet(1, 4, 0, 2000), 1 * kMs) == SequenceDecision::accept_restart);
  // Every following packet is new, although the numbers were seen before the restart.
  for (std::uint32_t i = 1; i < 10; ++i)
    CHECK(f.check(packet(1, 4, i, 2000 + i), 1 * kMs) == SequenceDecision::accept);
  CHECK(f.check(packet(1, 4, 9, 2009), 1 * kMs) == SequenceDecision::reject_duplicate);
  CHECK(f.counters().restarts_stamp == 1);
  CHECK(f.counters().restarts == 1);
  CHECK(f.counters().rejected_duplicate == 2);
}

TEST_CASE("SequenceFilter counts a lower sequence after a long silence as a restart") {
  SequenceFilterOptions o;
  o.restart_gap_ns = 2000 * kMs;
  SequenceFilter f(o);
  for (std::uint32_t i = 0; i < 10; ++i) REQUIRE(is_accepted(f.check(packet(1, 4, i, 900 + i), 0)));
  // Rebooted: sequence and stamp both started again. Within the gap it looks like a duplicate.
  CHECK(f.check(packet(1, 4, 0, 5), 1500 * kMs) == SequenceDecision::reject_duplicate);
  CHECK(f.check(packet(1, 4, 0, 5), 2001 * kMs) == SequenceDecision::accept_restart);
  CHECK(f.check(packet(1, 4, 1, 6), 2001 * kMs) == SequenceDecision::accept);
  CHECK(f.counters().restarts_gap == 1);

  // Rule (c) off: the same sequence stays a duplicate however late.
  SequenceFilterOptions off;
  off.restart_gap_ns = 0;
  SequenceFilter g(off);
  for (std::uint32_t i = 0; i < 10; ++i) REQUIRE(is_accepted(g.check(packet(1, 4, i, 900 + i), 0)));
  CHECK(g.check(packet(1, 4, 0, 5), 3'600'000 * kMs) == SequenceDecision::reject_duplicate);
  CHECK(g.counters().restarts == 0);
}

TEST_CASE("SequenceFilter bounds its sender table") {
  SequenceFilterOptions o;
  o.max_senders = 2;
  SequenceFilter f(o);
  CHECK(f.check(packet(1, 1, 0, 1), 0) == SequenceDecision::accept_first);
  CHECK(f.check(packet(1, 2, 0, 1), 0) == SequenceDecision::accept_first);
  CHECK(f.check(packet(1, 3, 0, 1), 0) == SequenceDecision::reject_table_full);
  CHECK(f.check(packet(1, 1, 1, 2), 0) == SequenceDecision::accept);  // known senders go on
  f.forget(1, 2);
  f.forget(9, 9);  // unknown: no-op
  CHECK(f.sender_count() == 1);
  CHECK(f.check(packet(1, 3, 0, 1), 0) == SequenceDecision::accept_first);
  CHECK(f.counters().rejected_table_full == 1);

  const auto list = counters_as_list(f.counters());
  REQUIRE(list.size() == 10);
  CHECK(list.front().first == "checked");
  CHECK(list.front().second == 5);
  CHECK(list.back().first == "rejected_table_full");
  CHECK(list.back().second == 1);
  CHECK(std::string(to_string(SequenceDecision::reject_table_full)) == "reject_table_full");
}

TEST_CASE("SequenceWindow matches a reference model over 8-bit numbers with many wraps") {
  // Reference: the highest number and the set of recorded numbers less than 64 below it,
  // classified by the definition in sequence_window.hpp. 8 bits: the space wraps every 256.
  SequenceWindow w(8);
  bool has = false;
  unsigned highest = 0;
  std::set<unsigned> seen;
  auto back_of = [&](unsigned n) { return (highest - n) & 0xFFu; };
  auto reference = [&](unsigned n) {
    if (!has) return WindowPosition::first;
    const unsigned forward = (n - highest) & 0xFFu;
    if (forward == 0) return WindowPosition::seen;
    if (forward < 128) return WindowPosition::ahead;
    const unsigned back = back_of(n);
    if (back >= 64 || back == 128) return WindowPosition::behind;
    return seen.count(n) ? WindowPosition::seen : WindowPosition::in_window_new;
  };
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> step(-80, 90);
  unsigned cursor = 0;
  for (int i = 0; i < 20000; ++i) {
    cursor = (cursor + static_cast<unsigned>(step(rng))) & 0xFFu;
    const unsigned n = (i % 97 == 0) ? static_cast<unsigned>(rng() & 0xFFu) : cursor;
    const WindowPosition expected = reference(n);
    INFO("step " << i << ": number " << n << ", highest " << highest);
    REQUIRE(w.classify(n) == expected);
    REQUIRE(w.record(n) == expected);
    if (expected == WindowPosition::first || expected == WindowPosition::ahead) {
      has = true;
      highest = n;
      for (auto it = seen.begin(); it != seen.end();)
        it = back_of(*it) >= 64 ? seen.erase(it) : ++it;
      seen.insert(n);
    } else if (expected == WindowPosition::in_window_new) {
      seen.insert(n);
    }
    REQUIRE(w.highest() == highest);
  }
}

TEST_CASE("ReplayWindow keeps the 64 highest counters whatever their spacing") {
  ReplayWindow w;
  CHECK(w.empty());
  CHECK(w.classify(5) == WindowPosition::first);
  CHECK(w.record(1'000'000) == WindowPosition::first);
  CHECK(w.classify(999'999) == WindowPosition::behind);  // below everything kept
  CHECK(w.record(1'030'000) == WindowPosition::ahead);   // 30 ms later
  CHECK(w.record(1'010'000) == WindowPosition::in_window_new);
  CHECK(w.record(1'010'000) == WindowPosition::seen);
  CHECK(w.record(1'000'000) == WindowPosition::seen);
  CHECK(w.size() == 3);
  for (std::uint64_t i = 1; i <= 61; ++i)
    REQUIRE(w.record(1'030'000 + i * 10'000) == WindowPosition::ahead);
  CHECK(w.size() == 64);
  CHECK(w.lowest() == 1'000'000);
  CHECK(w.classify(1'000'001) == WindowPosition::in_window_new);
  // One more: 1 000 000 drops out and becomes a replay.
  CHECK(w.record(2'000'000) == WindowPosition::ahead);
  CHECK(w.size() == 64);
  CHECK(w.lowest() == 1'010'000);
  CHECK(w.classify(1'000'000) == WindowPosition::behind);
  CHECK(w.classify(1'005'000) == WindowPosition::behind);
  CHECK(w.classify(1'020'000) == WindowPosition::in_window_new);
  // A reordered counter in a full window: kept, the lowest dropped.
  CHECK(w.record(1'020'000) == WindowPosition::in_window_new);
  CHECK(w.lowest() == 1'020'000);
  CHECK(w.classify(1'010'000) == WindowPosition::behind);
  CHECK(w.highest() == 2'000'000);
}

TEST_CASE("ReplayWindow matches a reference model of the 64 highest accepted counters") {
  ReplayWindow w;
  std::set<std::uint64_t> kept;  // reference
  auto reference = [&](std::uint64_t c) {
    if (kept.empty()) return WindowPosition::first;
    if (c > *kept.rbegin()) return WindowPosition::ahead;
    if (c < *kept.begin()) return WindowPosition::behind;
    return kept.count(c) ? WindowPosition::seen : WindowPosition::in_window_new;
  };
  std::mt19937_64 rng(5);
  std::uint64_t clock = 1'000'000;
  for (int i = 0; i < 20000; ++i) {
    clock += rng() % 20'000;
    // Mostly fresh counters, some reordered / duplicated / replayed ones from the recent past.
    const std::uint64_t c = (rng() % 3 == 0) ? clock - rng() % 400'000 : clock;
    const WindowPosition expected = reference(c);
    INFO("step " << i << ": counter " << c);
    REQUIRE(w.classify(c) == expected);
    REQUIRE(w.record(c) == expected);
    if (expected == WindowPosition::first || expected == WindowPosition::ahead ||
        expected == WindowPosition::in_window_new) {
      kept.insert(c);
      if (kept.size() > ReplayWindow::kSize) kept.erase(kept.begin());
    }
    REQUIRE(w.size() == kept.size());
    REQUIRE(w.lowest() == *kept.begin());
    REQUIRE(w.highest() == *kept.rbegin());
  }
}
