// Role overlap and agreement on synthetic traces with exactly known answers.
#include <array>
#include <catch2/catch.hpp>
#include <optional>
#include <vector>

#include "tacit/soccer/metrics.hpp"

using namespace tacit;
using namespace tacit::soccer;

namespace {

constexpr RoleId G = to_role_id(Role::goalie);
constexpr RoleId S = to_role_id(Role::striker);
constexpr RoleId D1 = to_role_id(Role::defender1);
constexpr RoleId J = to_role_id(Role::jolly);
constexpr std::array<bool, 3> ALL{true, true, true};

struct Tick {
  double dt;
  bool playing;
  std::array<RoleId, 3> roles;
  std::array<bool, 3> on_field;
  std::array<bool, 3> active;
  std::array<RoleId, 9> assignments;
};

void add(RoleTrace& t, const Tick& k) {
  t.add_tick(k.dt, k.playing, k.roles, k.on_field, k.active, k.assignments);
}

/// Every robot computed the same assignment `a` (for robots 1..3).
std::array<RoleId, 9> same(RoleId a, RoleId b, RoleId c) {
  return {a, b, c, a, b, c, a, b, c};
}

}  // namespace

TEST_CASE("overlap counts time with >= 2 holders once / only while playing") {
  RoleTrace t(3);
  // 0.5 s: all distinct (no overlap).
  add(t, {0.5, true, {G, S, D1}, ALL, ALL, same(G, S, D1)});
  // 1.5 s: robots 2 and 3 both striker.
  add(t, {1.5, true, {G, S, S}, ALL, ALL, same(G, S, D1)});
  // 2 s: all three strikers: still counted once (2 s), not twice.
  add(t, {2.0, true, {S, S, S}, ALL, ALL, same(G, S, D1)});
  // 10 s not playing with overlap: ignored entirely.
  add(t, {10.0, false, {S, S, S}, ALL, ALL, same(G, S, D1)});
  // 1 s: robot 3 penalised while also "striker": does not count.
  Tick pen{1.0, true, {G, S, S}, {true, true, false}, {true, true, false}, same(G, S, D1)};
  add(t, pen);
  // 1 s: two jolly + a fallen striker: jolly overlaps, striker does not.
  Tick fallen{1.0, true, {J, J, S}, {true, true, true}, {true, true, false}, same(G, S, D1)};
  add(t, fallen);
  const RoleMetrics m = compute_role_metrics(t);
  REQUIRE(m.playing_seconds == Approx(6.0));
  REQUIRE(m.overlap_seconds[static_cast<std::size_t>(Role::striker)] == Approx(3.5));
  REQUIRE(m.overlap_seconds[static_cast<std::size_t>(Role::jolly)] == Approx(1.0));
  REQUIRE(m.overlap_seconds[static_cast<std::size_t>(Role::goalie)] == 0.0);
  // 6 s of play = 0.1 min: 3.5 s -> 35 s/min, 1 s -> 10 s/min; total 45.
  REQUIRE(m.overlap_s_per_min[static_cast<std::size_t>(Role::striker)] == Approx(35.0));
  REQUIRE(m.overlap_s_per_min[static_cast<std::size_t>(Role::jolly)] == Approx(10.0));
  REQUIRE(m.overlap_total_s_per_min == Approx(45.0));
  REQUIRE(m.agreement == Approx(1.0));
}

TEST_CASE("agreement: all active agents computed the same team assignment") {
  RoleTrace t(3);
  // 1 s: agree.
  add(t, {1.0, true, {G, S, D1}, ALL, ALL, same(G, S, D1)});
  // 2 s: robot 3 computed a different assignment.
  add(t, {2.0, true, {G, S, D1}, ALL, ALL, {G, S, D1, G, S, D1, G, D1, S}});
  // 3 s: robot 3 disagrees but is fallen (not active): agreement.
  Tick f{3.0,
         true,
         {G, S, D1},
         {true, true, true},
         {true, true, false},
         {G, S, D1, G, S, D1, G, D1, S}};
  add(t, f);
  // 4 s: only robot 1 active: trivially agreement.
  Tick one{4.0,
           true,
           {G, S, D1},
           {true, false, false},
           {true, false, false},
           {G, S, D1, G, G, G, S, S, S}};
  add(t, one);
  // Not playing, disagreeing: ignored.
  add(t, {5.0, false, {G, S, D1}, ALL, ALL, {G, S, D1, S, G, D1, G, D1, S}});
  const RoleMetrics m = compute_role_metrics(t);
  REQUIRE(m.playing_seconds == Approx(10.0));
  REQUIRE(m.agreement_seconds == Approx(8.0));
  REQUIRE(m.agreement == Approx(0.8));
}

TEST_CASE("no role and empty traces") {
  RoleTrace t(2);
  const RoleMetrics empty = compute_role_metrics(t);
  REQUIRE(empty.playing_seconds == 0.0);
  REQUIRE(empty.overlap_total_s_per_min == 0.0);
  REQUIRE(empty.agreement == 1.0);
  const std::array<RoleId, 2> none{kNoRole, kNoRole};
  const std::array<bool, 2> yes{true, true};
  const std::array<RoleId, 4> a{kNoRole, kNoRole, kNoRole, kNoRole};
  t.add_tick(1.0, true, none, yes, yes, a);
  const RoleMetrics m = compute_role_metrics(t);
  REQUIRE(m.playing_seconds == 1.0);
  REQUIRE(m.overlap_total_s_per_min == 0.0);  // two robots without a role do not overlap
}

TEST_CASE("nearest is striker: the fraction of playing time the nearest field player is striker") {
  RoleTrace t(3);
  const std::array<RoleId, 9> a = same(G, S, D1);
  // 2 s: robot 2 nearest and striker; 1 s: robot 3 nearest but defender; 1 s: nobody nearest
  // (not counted); 5 s not playing (not counted).
  t.add_tick(2.0, true, std::array<RoleId, 3>{G, S, D1}, ALL, ALL, a, 2);
  t.add_tick(1.0, true, std::array<RoleId, 3>{G, S, D1}, ALL, ALL, a, 3);
  t.add_tick(1.0, true, std::array<RoleId, 3>{G, S, D1}, ALL, ALL, a, 0);
  t.add_tick(5.0, false, std::array<RoleId, 3>{G, D1, S}, ALL, ALL, a, 3);
  const RoleMetrics m = compute_role_metrics(t);
  CHECK(m.nearest_seconds == 3.0);
  CHECK(m.nearest_striker_seconds == 2.0);
  CHECK(m.nearest_is_striker == Approx(2.0 / 3.0));
  CHECK(t.nearest_to_ball(1) == 3);
  CHECK(compute_role_metrics(RoleTrace(2)).nearest_is_striker == 0.0);  // nothing: 0
  REQUIRE_THROWS_AS(t.add_tick(1.0, true, std::array<RoleId, 3>{G, S, D1}, ALL, ALL, a, 4),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(t.add_tick(1.0, true, std::array<RoleId, 3>{G, S, D1}, ALL, ALL, a, -1),
                    std::invalid_argument);
}

TEST_CASE("striker split and 10 s windows below 0.9 agreement") {
  RoleTrace t(3);
  const std::array<RoleId, 3> roles{G, S, D1};
  // Robot 3 names itself striker (a striker split); robot 2 swaps defender1 and jolly only.
  const std::array<RoleId, 9> striker_split{G, S, D1, G, S, D1, G, D1, S};
  const std::array<RoleId, 9> other_split{G, S, D1, G, S, J, G, S, D1};
  // Window 1 (10 s): 1.5 s split (agreement 0.85 < 0.9): split; 1 s of it about the striker.
  add(t, {8.5, true, roles, ALL, ALL, same(G, S, D1)});
  add(t, {1.0, true, roles, ALL, ALL, striker_split});
  add(t, {0.5, true, roles, ALL, ALL, other_split});
  // Not playing: no window time, whatever the views.
  add(t, {30.0, false, roles, ALL, ALL, striker_split});
  // Window 2 (10 s): exactly 1 s split (agreement 0.9, not below): not split. Robot 3 fallen
  // for 2 s while naming another striker: not active, no split.
  add(t, {1.0, true, roles, ALL, ALL, other_split});
  add(t, {2.0, true, roles, ALL, {true, true, false}, striker_split});
  add(t, {7.0, true, roles, ALL, ALL, same(G, S, D1)});
  // Window 3 in 300 ticks of 1/30 s, 40 of them split (agreement 0.867): split.
  for (int k = 0; k < 300; ++k)
    add(t, {1.0 / 30.0, true, roles, ALL, ALL, k < 40 ? striker_split : same(G, S, D1)});
  // 5 s more, all split: a shorter last window is dropped.
  add(t, {5.0, true, roles, ALL, ALL, striker_split});
  const RoleMetrics m = compute_role_metrics(t);
  CHECK(m.playing_seconds == Approx(35.0));
  CHECK(m.windows == 3);
  CHECK(m.split_windows == 2);
  CHECK(m.split_windows_fraction == Approx(2.0 / 3.0));
  CHECK(m.striker_split_seconds == Approx(1.0 + 40.0 / 30.0 + 5.0));
  CHECK(m.striker_split == Approx((1.0 + 40.0 / 30.0 + 5.0) / 35.0));
  CHECK(m.agreement_seconds == Approx(35.0 - 1.5 - 1.0 - 40.0 / 30.0 - 5.0));
  const RoleMetrics none = compute_role_metrics(RoleTrace(2));
  CHECK(none.windows == 0);
  CHECK(none.split_windows_fraction == 0.0);
  CHECK(none.striker_split == 0.0);
}

TEST_CASE("team silence: play in gaps of more than 2 s between team packets, each gap whole") {
  RoleTrace t(2);
  const std::array<RoleId, 2> r{G, S};
  const std::array<bool, 2> yes{true, true};
  const std::array<RoleId, 4> a{G, S, G, S};
  const auto tick = [&](double dt, bool playing, bool sent) {
    t.add_tick(dt, playing, r, yes, yes, a, 0, std::nullopt, sent ? 1 : 0);
  };
  // 3 s before the first packet (a silence, whole), a packet, 2 s of gap (not more than 2 s:
  // no silence), a packet, then 30 ticks of 0.1 s: a 3 s gap, whole, with 5 s of stoppage in
  // it that do not count, and a last packet.
  for (int k = 0; k < 30; ++k) tick(0.1, true, false);
  tick(0.1, true, true);
  for (int k = 0; k < 20; ++k) tick(0.1, true, false);
  tick(0.1, true, true);
  for (int k = 0; k < 15; ++k) tick(0.1, true, false);
  tick(5.0, false, false);
  for (int k = 0; k < 15; ++k) tick(0.1, true, false);
  tick(0.1, true, true);
  const RoleMetrics m = compute_role_metrics(t);
  CHECK(m.playing_seconds == Approx(8.3));
  CHECK(m.silence_seconds == Approx(6.0));
  CHECK(m.team_silence == Approx(6.0 / 8.3));
  CHECK_THROWS_AS(t.add_tick(0.1, true, r, yes, yes, a, 0, std::nullopt, -1),
                  std::invalid_argument);
  CHECK(compute_role_metrics(RoleTrace(2)).team_silence == 0.0);
}

TEST_CASE("bad trace input is refused") {
  REQUIRE_THROWS_AS(RoleTrace(0), std::invalid_argument);
  REQUIRE_THROWS_AS(RoleTrace(8), std::invalid_argument);
  RoleTrace t(2);
  const std::array<RoleId, 2> r{G, S};
  const std::array<bool, 2> yes{true, true};
  const std::array<RoleId, 4> a{G, S, G, S};
  REQUIRE_THROWS_AS(t.add_tick(0.0, true, r, yes, yes, a), std::invalid_argument);
  REQUIRE_THROWS_AS(t.add_tick(1.0, true, std::span<const RoleId>(r.data(), 1), yes, yes, a),
                    std::invalid_argument);
  const std::array<RoleId, 2> bad{G, 42};
  REQUIRE_THROWS_WITH(t.add_tick(1.0, true, bad, yes, yes, a), Catch::Contains("invalid role"));
  REQUIRE(t.ticks() == 0);
  t.add_tick(1.0, true, r, yes, yes, a);
  REQUIRE(t.role(0, 2) == S);
  REQUIRE(t.assigned(0, 2, 1) == G);
  REQUIRE_THROWS_AS(t.role(1, 1), std::out_of_range);
  REQUIRE_THROWS_AS(t.role(0, 3), std::out_of_range);
}
