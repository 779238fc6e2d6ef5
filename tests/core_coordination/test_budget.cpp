// BudgetManager: the floating limit, the reserves, and a simulated match (7 robots, 1200 packets,
// 20 minutes) where every robot wants to send far too often, with exact and lagging views of
// the team's usage.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "tacit/core/budget.hpp"

using namespace tacit;

namespace {

BudgetParams spl(BudgetSharing sharing) {
  BudgetParams p;
  p.sharing = sharing;
  return p;
}

double unit(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

enum class View { exact_sequential, exact_simultaneous, lagging };

struct SimResult {
  int total = 0;
  std::vector<int> per_robot;
  int max_total_seen = 0;
  bool spread_ok = true;  // usage stayed under the floating curve (+ priority sends + slack)
};

/// 12000 ticks of 0.1 s. Each tick every robot wants to send; the want is priority with
/// probability `p_priority`. Views:
///  exact_sequential   robots decide one after another (a different one first each tick), each
///                     seeing the true team count;
///  exact_simultaneous all decide from the count at the start of the tick;
///  lagging            each robot knows its own sends plus the packets it heard: every packet of
///                     a teammate reaches it with probability 1 − loss, one tick late.
SimResult simulate(const BudgetParams& params, View view, double p_priority, double loss,
                   std::uint64_t seed) {
  const int n = params.team_size;
  std::vector<BudgetManager> robots;
  for (int i = 0; i < n; ++i) robots.emplace_back(params, i);
  std::vector<int> heard(static_cast<std::size_t>(n), 0);     // packets of others heard
  std::vector<int> arriving(static_cast<std::size_t>(n), 0);  // heard next tick
  std::mt19937_64 g(seed);
  SimResult r;
  r.per_robot.assign(static_cast<std::size_t>(n), 0);
  int priority_sent = 0;
  const double d = params.match_duration;
  for (int tick = 0; tick < 12000; ++tick) {
    const double now = tick / 10.0;
    for (int i = 0; i < n; ++i) {
      heard[static_cast<std::size_t>(i)] += arriving[static_cast<std::size_t>(i)];
      arriving[static_cast<std::size_t>(i)] = 0;
    }
    const int start_total = r.total;
    std::vector<int> senders;
    for (int k = 0; k < n; ++k) {
      const int i = (tick + k) % n;  // a different robot decides first every tick
      const Priority p = unit(g) < p_priority ? Priority::priority : Priority::normal;
      BudgetManager& b = robots[static_cast<std::size_t>(i)];
      int known = 0;
      switch (view) {
        case View::exact_sequential:
          known = r.total;
          break;
        case View::exact_simultaneous:
          known = start_total;
          break;
        case View::lagging:
          known = b.own_sent() + heard[static_cast<std::size_t>(i)];
          break;
      }
      if (!b.may_send(now, p, known)) continue;
      b.on_sent(now);
      ++r.total;
      ++r.per_robot[static_cast<std::size_t>(i)];
      if (p == Priority::priority) ++priority_sent;
      senders.push_back(i);
    }
    for (int s : senders) {
      for (int j = 0; j < n; ++j) {
        if (j != s && unit(g) >= loss) ++arriving[static_cast<std::size_t>(j)];
      }
    }
    r.max_total_seen = std::max(r.max_total_seen, r.total);
    // Normal sends keep the usage under the floating curve: u(t) <= (B − R)·t/D + priority
    // sends so far + one packet per robot (the send that crosses the curve).
    const double reserve = params.sharing == BudgetSharing::team ? params.normal_reserve
                                                                 : n * robots[0].normal_reserve();
    const double curve = (params.team_budget - reserve) * std::min(1.0, now / d);
    if (view != View::lagging && r.total > curve + priority_sent + n) r.spread_ok = false;
  }
  return r;
}

}  // namespace

TEST_CASE("team floating limit: B-Human's 1200·r + 30·(1 − r) and the priority reserve") {
  const BudgetManager b(spl(BudgetSharing::team), 0);
  CHECK(b.own_quota() == 1200);
  CHECK(b.normal_reserve() == 30);
  CHECK(b.floating_limit(0.0) == 1200.0);
  CHECK(b.floating_limit(1200.0) == 30.0);
  CHECK(b.floating_limit(600.0) == Approx(615.0));
  CHECK(b.remaining_fraction(-5.0) == 1.0);
  CHECK(b.remaining_fraction(5000.0) == 0.0);
  // t = 0: remaining 1200 is not above the limit 1200.
  CHECK_FALSE(b.may_send(0.0, Priority::normal, 0));
  // t = 10 s: limit 30 + 1170·(1190/1200) = 1190.25.
  CHECK(b.may_send(10.0, Priority::normal, 9));
  CHECK_FALSE(b.may_send(10.0, Priority::normal, 10));
  // Priority: allowed while more than 15 remain, at any time.
  CHECK(b.may_send(0.0, Priority::priority, 1184));
  CHECK_FALSE(b.may_send(0.0, Priority::priority, 1185));
  // End of the match: normal sends stop at the 30 reserve.
  CHECK(b.may_send(1200.0, Priority::normal, 1169));
  CHECK_FALSE(b.may_send(1200.0, Priority::normal, 1170));
}

TEST_CASE("per-robot shares: integer quotas summing to the budget / own curve") {
  int sum = 0;
  for (int i = 0; i < 7; ++i) {
    const BudgetManager b(spl(BudgetSharing::per_robot), i);
    CHECK(b.own_quota() == (i < 3 ? 172 : 171));
    CHECK(b.normal_reserve() == 5);  // ⌈30 / 7⌉
    sum += b.own_quota();
  }
  CHECK(sum == 1200);
  BudgetManager b(spl(BudgetSharing::per_robot), 0);
  // Priority sends may use the whole own share, and not one more.
  for (int k = 0; k < 172; ++k) {
    REQUIRE(b.may_send(0.0, Priority::priority, b.own_sent()));
    b.on_sent(0.0);
  }
  CHECK_FALSE(b.may_send(0.0, Priority::priority, b.own_sent()));
  CHECK_FALSE(b.may_send(1200.0, Priority::normal, b.own_sent()));
  // The team count as known: nothing once the team is known to be out of budget.
  const BudgetManager c(spl(BudgetSharing::per_robot), 1);
  CHECK(c.may_send(600.0, Priority::priority, 1199));
  CHECK_FALSE(c.may_send(600.0, Priority::priority, 1200));
}

TEST_CASE("BudgetManager rejects bad parameters and input") {
  BudgetParams p;
  p.team_budget = 0;
  CHECK_THROWS_AS(BudgetManager(p, 0), std::invalid_argument);
  p = BudgetParams{};
  p.priority_reserve = 40;  // > normal reserve
  CHECK_THROWS_AS(BudgetManager(p, 0), std::invalid_argument);
  p = BudgetParams{};
  p.match_duration = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(BudgetManager(p, 0), std::invalid_argument);
  CHECK_THROWS_AS(BudgetManager(BudgetParams{}, 7), std::invalid_argument);
  CHECK_THROWS_AS(BudgetManager(BudgetParams{}, -1), std::invalid_argument);
  const BudgetManager b(BudgetParams{}, 0);
  CHECK_THROWS_AS(b.may_send(std::numeric_limits<double>::infinity(), Priority::normal, 0),
                  std::invalid_argument);
  CHECK_THROWS_AS(b.may_send(1.0, Priority::normal, -1), std::invalid_argument);
  CHECK(to_string(BudgetSharing::team) == "team");
  CHECK(to_string(BudgetSharing::per_robot) == "per_robot");
}

TEST_CASE("simulated match / exact view / decisions in turn: never above B − R_p / budget used") {
  // Guarantee: with the true count at every decision, team sharing stops at B − R_p = 1185.
  const SimResult team = simulate(spl(BudgetSharing::team), View::exact_sequential, 0.01, 0.0, 1);
  CHECK(team.max_total_seen <= 1185);
  // The demand is far above the budget: normal sends use it down to the normal reserve
  // (B − R_n = 1170); the reserve is left for priority events late in the match.
  CHECK(team.total >= 1170);
  CHECK(team.spread_ok);
  // Per-robot shares: never above B, each robot within its share.
  const SimResult share =
      simulate(spl(BudgetSharing::per_robot), View::exact_sequential, 0.01, 0.0, 2);
  CHECK(share.max_total_seen <= 1200);
  for (int i = 0; i < 7; ++i)
    CHECK(share.per_robot[static_cast<std::size_t>(i)] <= (i < 3 ? 172 : 171));
  CHECK(share.total >= 1200 - 7 * 5);  // at most the per-robot normal reserves stay unused
  CHECK(share.spread_ok);
}

TEST_CASE("simulated match / exact view / all robots deciding at once: bound B − R_p − 1 + N") {
  // Every want is a priority want: all 7 robots send every tick while more than 15 remain; the
  // last such tick starts at 1183 used (17 remain) and ends at 1190 = B − R_p − 1 + N − 1.
  const SimResult team = simulate(spl(BudgetSharing::team), View::exact_simultaneous, 1.0, 0.0, 3);
  CHECK(team.total == 1190);
  CHECK(team.max_total_seen <= 1200 - 15 - 1 + 7);
  const SimResult mixed =
      simulate(spl(BudgetSharing::team), View::exact_simultaneous, 0.01, 0.0, 4);
  CHECK(mixed.max_total_seen <= 1200);
  CHECK(mixed.spread_ok);
  const SimResult share =
      simulate(spl(BudgetSharing::per_robot), View::exact_simultaneous, 1.0, 0.0, 5);
  CHECK(share.total == 1200);  // each robot spends exactly its share, never more
}

TEST_CASE("simulated match / lagging view (50% loss): per-robot shares keep the bound") {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const SimResult share = simulate(spl(BudgetSharing::per_robot), View::lagging, 0.01, 0.5, seed);
    CHECK(share.max_total_seen <= 1200);
    for (int i = 0; i < 7; ++i) {
      CHECK(share.per_robot[static_cast<std::size_t>(i)] <= (i < 3 ? 172 : 171));
    }
    CHECK(share.total >= 1200 - 7 * 5);
    // Not even hearing anything changes that.
    const SimResult deaf = simulate(spl(BudgetSharing::per_robot), View::lagging, 0.01, 1.0, seed);
    CHECK(deaf.max_total_seen <= 1200);
  }
}

TEST_CASE("simulated match / lagging view: the team floating limit alone overspends") {
  // This is why per_robot is the default: with 50% of the packets unheard every robot believes
  // the team has spent far less than it has, and the team limit gives no bound.
  const SimResult team = simulate(spl(BudgetSharing::team), View::lagging, 0.01, 0.5, 21);
  CHECK(team.total > 1200);
  // With no loss (one tick of lag only) the lag is at most one tick of sends: the priority
  // reserve (15 >= 7 − 1) absorbs it.
  const SimResult small_lag = simulate(spl(BudgetSharing::team), View::lagging, 0.01, 0.0, 22);
  CHECK(small_lag.max_total_seen <= 1200);
}

TEST_CASE("budget: the GameController's count stops normal sends at the reserve, all at zero") {
  for (BudgetSharing sharing : {BudgetSharing::team, BudgetSharing::per_robot}) {
    BudgetManager m(spl(sharing), 0);
    // At the end of the match, so the floating limits allow everything the report leaves.
    const double t = 1200.0;
    REQUIRE(m.may_send(t, Priority::normal, 0));
    m.set_reported_remaining(31);  // just above R_n = 30
    CHECK(m.may_send(t, Priority::normal, 0));
    m.set_reported_remaining(30);  // at the normal reserve
    CHECK_FALSE(m.may_send(t, Priority::normal, 0));
    CHECK(m.may_send(t, Priority::priority, 0));
    m.set_reported_remaining(15);  // at the priority reserve: the margin for N − 1 teammates
    CHECK_FALSE(m.may_send(t, Priority::priority, 0));
    m.set_reported_remaining(0);
    CHECK_FALSE(m.may_send(t, Priority::normal, 0));
    CHECK_FALSE(m.may_send(t, Priority::priority, 0));
    // Without a priority reserve priority sends go on to zero, and not one further.
    BudgetParams p = spl(sharing);
    p.priority_reserve = 0;
    BudgetManager z(p, 0);
    z.set_reported_remaining(2);
    CHECK(z.may_send(t, Priority::priority, 0));
    z.on_sent(t);  // b = 1: own sends since the report are subtracted
    CHECK(z.reported_remaining() == 1);
    CHECK(z.may_send(t, Priority::priority, 0));
    z.on_sent(t);
    CHECK(z.reported_remaining() == 0);
    CHECK_FALSE(z.may_send(t, Priority::priority, 0));
    // The GameController gone: the mode's own rule alone.
    z.clear_reported_remaining();
    CHECK_FALSE(z.reported_remaining());
    CHECK(z.may_send(t, Priority::priority, 0));
  }
}

TEST_CASE("budget: team sharing takes the team's usage from the GameController's count") {
  BudgetManager m(spl(BudgetSharing::team), 0);
  // Halfway: L = 30 + 1170 · 0.5 = 615. Heard counts say 100 used; the GameController counted
  // 700 (the lost packets too): 500 left, below the limit, so normal sends wait.
  CHECK(m.may_send(600.0, Priority::normal, 100));
  m.set_reported_remaining(500);
  CHECK_FALSE(m.may_send(600.0, Priority::normal, 100));
  m.clear_reported_remaining();
  CHECK(m.may_send(600.0, Priority::normal, 100));
}

TEST_CASE("budget: overtime extensions follow from the GameController's budget") {
  BudgetManager m(spl(BudgetSharing::per_robot), 2);
  CHECK(m.own_quota() == 172);  // 1200 = 7 · 171 + 3: robots 0..2 hold one more
  m.set_reported_remaining(100);
  CHECK(m.extension() == 0);
  // One extra minute: +60; meanwhile 2 messages were sent by the team (58 seen).
  m.set_reported_remaining(158);
  CHECK(m.extension() == 60);
  CHECK(m.total_budget() == 1260);
  CHECK(m.total_duration() == Approx(1260.0));
  CHECK(m.own_quota() == 180);  // 1260 / 7
  // Falling reports (messages sent) add nothing.
  m.set_reported_remaining(150);
  CHECK(m.extension() == 60);
  m.clear_reported_remaining();
  CHECK(m.extension() == 60);  // kept
}
