// BudgetManager, per-robot sharing: the phase φ_i that spreads the team's sends over the match,
// and the priority credit C that bounds how far priority sends may run ahead of the floating
// limit. Robots that always want to send are driven at 10 Hz (ticks of 0.1 s) over the match.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tacit/core/budget.hpp"

using namespace tacit;

namespace {

constexpr double kTick = 0.1;  // s, 10 Hz
constexpr int kTicks = 15000;  // 1500 s: the match (1200 s) and 300 s beyond it

BudgetParams team_of(int n, int budget = 1200) {
  BudgetParams p;
  p.team_size = n;
  p.team_budget = budget;
  return p;
}

std::vector<BudgetManager> robots_of(const BudgetParams& p) {
  std::vector<BudgetManager> robots;
  for (int i = 0; i < p.team_size; ++i) robots.emplace_back(p, i);
  return robots;
}

/// D / S: the time between two normal sends of a saturated robot (S = ⌊B/N⌋ − ρ_n).
double period(const BudgetManager& m) {
  return m.params().match_duration / m.paced();
}

/// The packets robot `m` may have sent by `now` under its floating limit:
/// S·clamp((now − φ_i) / D, 0, 1).
double allowance(const BudgetManager& m, double now) {
  const double x = std::clamp((now - m.phase()) / m.params().match_duration, 0.0, 1.0);
  return m.paced() * x;
}

struct Send {
  double at;
  int robot;
};

/// Every robot wants to send on every tick (`p` of priority); returns the sends in time order.
std::vector<Send> saturate(std::vector<BudgetManager>& robots, Priority p) {
  std::vector<Send> sends;
  for (int tick = 0; tick < kTicks; ++tick) {
    const double now = tick * kTick;
    for (BudgetManager& m : robots) {
      if (m.may_send(now, p, 0)) {
        m.on_sent(now);
        sends.push_back({now, m.robot_index()});
      }
    }
  }
  return sends;
}

std::string validate_message(const BudgetParams& p) {
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("budget phase: φ_i = (i/N)·D/S with one pace S = ⌊B/N⌋ − ρ_n for every robot") {
  const BudgetParams p;  // SPL: B 1200, D 1200 s, N 7, R_n 30
  const std::vector<BudgetManager> robots = robots_of(p);
  for (const BudgetManager& m : robots) {
    const int i = m.robot_index();
    INFO("robot index " << i);
    CHECK(m.normal_reserve() == 5);  // ⌈30 / 7⌉
    CHECK(m.own_quota() == (i < 3 ? 172 : 171));
    CHECK(m.paced() == 166);  // 171 − 5, also for the robots with a share of 172
    CHECK(m.phase() == Approx(static_cast<double>(i) / 7 * 1200.0 / 166).epsilon(1e-12));
    CHECK(m.phase() >= 0.0);
    CHECK(m.phase() < period(m));  // less than one send period behind
  }
  CHECK(robots[0].phase() == 0.0);
  for (std::size_t i = 1; i < robots.size(); ++i) CHECK(robots[i].phase() > robots[i - 1].phase());
}

TEST_CASE("budget phase: the phases are evenly spaced by D/(N·S), equal shares or not") {
  for (int n : {2, 3, 5, 6, 7}) {
    INFO("N " << n);
    const std::vector<BudgetManager> robots = robots_of(team_of(n));
    const double step = period(robots[0]) / n;
    for (const BudgetManager& m : robots) {
      CHECK(m.paced() == robots[0].paced());
      CHECK(m.phase() == Approx(m.robot_index() * step).epsilon(1e-12));
    }
    for (std::size_t i = 1; i < robots.size(); ++i)
      CHECK(robots[i].phase() - robots[i - 1].phase() == Approx(step).epsilon(1e-9));
  }
}

TEST_CASE("budget phase: team sharing and a team of one have no phase") {
  BudgetParams team = team_of(7);
  team.sharing = BudgetSharing::team;
  for (const BudgetManager& m : robots_of(team)) CHECK(m.phase() == 0.0);
  CHECK(BudgetManager(team_of(1), 0).phase() == 0.0);
}

TEST_CASE("budget phase: a saturated robot sends S normal packets over the match") {
  for (int n : {7, 6}) {
    INFO("N " << n);
    std::vector<BudgetManager> robots = robots_of(team_of(n));
    const std::vector<Send> sends = saturate(robots, Priority::normal);
    int total = 0;
    for (const BudgetManager& m : robots) {
      INFO("robot index " << m.robot_index());
      // The phase moves the sends, not their number: the floating limit releases S packets (a
      // share one larger keeps the extra packet in its reserve).
      CHECK(m.own_sent() == m.paced());
      CHECK(m.own_sent() <= m.own_quota());
      total += m.own_sent();
    }
    CHECK(total == static_cast<int>(sends.size()));
    CHECK(total <= 1200);
    // Never ahead of the own floating limit: the k-th send (k from 1) once k − 1 < allowance
    // (up to rounding: at some ticks the allowance is an integer in exact arithmetic).
    std::vector<int> count(static_cast<std::size_t>(n), 0);
    for (const Send& s : sends) {
      const BudgetManager& m = robots[static_cast<std::size_t>(s.robot)];
      CHECK(count[static_cast<std::size_t>(s.robot)] < allowance(m, s.at) + 1e-9);
      ++count[static_cast<std::size_t>(s.robot)];
    }
    // Nothing after the match: robot i's last send is due at φ_i + (S − 1)·D/S < D.
    CHECK(sends.back().at < 1200.0);
  }
}

TEST_CASE("budget phase: saturated priority sends stop at q_i (Σ = B) and never exceed it") {
  std::vector<BudgetManager> robots = robots_of(team_of(7));  // priority_credit = B
  saturate(robots, Priority::priority);
  int total = 0;
  for (const BudgetManager& m : robots) {
    CHECK(m.own_sent() == m.own_quota());
    total += m.own_sent();
  }
  CHECK(total == 1200);
  // Mixed wants (fixed seed): the shares still bound every robot.
  std::vector<BudgetManager> mixed = robots_of(team_of(7));
  std::mt19937_64 g(20240611);
  for (int tick = 0; tick < kTicks; ++tick) {
    const double now = tick * kTick;
    for (BudgetManager& m : mixed) {
      const Priority p = (g() % 4 == 0) ? Priority::priority : Priority::normal;
      if (m.may_send(now, p, 0)) m.on_sent(now);
    }
  }
  total = 0;
  for (const BudgetManager& m : mixed) {
    CHECK(m.own_sent() <= m.own_quota());
    CHECK(m.own_sent() >= m.own_quota() - m.normal_reserve());
    total += m.own_sent();
  }
  CHECK(total <= 1200);
}

TEST_CASE("budget phase: the team's sends are D/(N·S) apart to within a tick") {
  for (int n : {6, 7}) {  // 7: shares of 172 and 171, one pace all the same
    INFO("N " << n);
    // N = 7, B = 1200: S = 166, every robot sends every D/S = 7.23 s, robot i i/N of that
    // behind: the team sends every 1.033 s (D/B = 1 s: the reserves are not spent). At 10 Hz
    // every gap is within one tick of that.
    std::vector<BudgetManager> robots = robots_of(team_of(n));
    const int paced = robots[0].paced();
    const std::vector<Send> sends = saturate(robots, Priority::normal);
    REQUIRE(sends.size() == static_cast<std::size_t>(n * paced));
    const double expected = 1200.0 / (n * paced);
    // Nobody sends at t = 0 (every limit starts closed); robot 0 first, on the next tick.
    REQUIRE(sends.front().robot == 0);
    CHECK(sends.front().at == Approx(kTick));
    double min_gap = 1e9, max_gap = 0.0;
    for (std::size_t k = 1; k < sends.size(); ++k) {
      const double gap = sends[k].at - sends[k - 1].at;
      min_gap = std::min(min_gap, gap);
      max_gap = std::max(max_gap, gap);
      // Round-robin order: robots 0, 1, ..., N − 1, 0, ... (robot i is i/N of a period behind).
      CHECK(sends[k].robot == (sends[k - 1].robot + 1) % n);
    }
    CHECK(min_gap >= expected - kTick - 1e-9);
    CHECK(max_gap <= expected + kTick + 1e-9);
    CHECK(min_gap >= 0.9);  // relative to D/B = 1 s: within [0.9, 1.15]
    CHECK(max_gap <= 1.15);
  }
}

TEST_CASE("budget phase: priority sends stop C packets ahead of the floating limit") {
  for (int credit : {0, 1, 5, 20}) {
    INFO("priority_credit " << credit);
    BudgetParams p = team_of(6);
    p.priority_credit = credit;
    // At t = 0 every robot's allowance is 0: exactly C priority sends; at half a send period
    // past its phase, robot 3's allowance is 1/2: C + 1.
    BudgetManager r0(p, 0), r3(p, 3);
    const double half = r3.phase() + period(r3) / 2;
    int burst0 = 0, burst3 = 0;
    while (r0.may_send(0.0, Priority::priority, 0) && burst0 < 1000) r0.on_sent(0.0), ++burst0;
    while (r3.may_send(half, Priority::priority, 0) && burst3 < 1000) r3.on_sent(half), ++burst3;
    CHECK(burst0 == credit);
    CHECK(burst3 == credit + 1);
    CHECK_FALSE(r0.may_send(0.0, Priority::normal, 0));
  }
}

TEST_CASE("budget phase: a priority burst borrows from the next normal sends") {
  BudgetParams p = team_of(6);
  p.priority_credit = 5;
  BudgetManager m(p, 0);  // phase 0, P = 1200/195 = 6.154 s
  for (int k = 0; k < 5; ++k) {
    REQUIRE(m.may_send(0.0, Priority::priority, 0));
    m.on_sent(0.0);
  }
  CHECK_FALSE(m.may_send(0.0, Priority::priority, 0));
  // The allowance grows past 0 on the next tick: one more priority send, then it waits again.
  CHECK(m.may_send(0.1, Priority::priority, 0));
  m.on_sent(0.1);
  CHECK_FALSE(m.may_send(0.1, Priority::priority, 0));
  CHECK_FALSE(m.may_send(6.1, Priority::priority, 0));  // allowance 0.99 + 5 <= 6 sent
  CHECK(m.may_send(6.2, Priority::priority, 0));        // allowance 1.0075 + 5 > 6
  // A normal send waits until the allowance passes the 6 sent: t > 6·P = 36.92 s.
  CHECK_FALSE(m.may_send(36.9, Priority::normal, 0));
  CHECK(m.may_send(37.0, Priority::normal, 0));
}

TEST_CASE("budget phase: saturated priority sends run at most C + 1 ahead and total S + C") {
  for (int credit : {0, 3, 12}) {
    INFO("priority_credit " << credit);
    BudgetParams p = team_of(7);
    p.priority_credit = credit;
    std::vector<BudgetManager> robots = robots_of(p);
    double most_ahead = -1e9;
    for (int tick = 0; tick < kTicks; ++tick) {
      const double now = tick * kTick;
      for (BudgetManager& m : robots) {
        if (m.may_send(now, Priority::priority, 0)) m.on_sent(now);
        const double ahead = m.own_sent() - allowance(m, now);
        CHECK(ahead < credit + 1 + 1e-9);
        most_ahead = std::max(most_ahead, ahead);
      }
    }
    CHECK(most_ahead >= credit);
    int total = 0;
    for (const BudgetManager& m : robots) {
      CHECK(m.own_sent() == std::min(m.own_quota(), m.paced() + credit));
      total += m.own_sent();
    }
    CHECK(total <= 1200);
  }
}

TEST_CASE("budget phase: team sharing applies the credit to the team's floating limit") {
  BudgetParams p = team_of(7);
  p.sharing = BudgetSharing::team;
  p.priority_credit = 3;
  const BudgetManager m(p, 2);
  // t = 0: L = B = 1200; priority needs 1200 − u > 1197.
  CHECK(m.may_send(0.0, Priority::priority, 2));
  CHECK_FALSE(m.may_send(0.0, Priority::priority, 3));
  CHECK_FALSE(m.may_send(0.0, Priority::normal, 0));
  // B-Human's rule (C = B): priority only stops at the priority reserve R_p = 15.
  p.priority_credit = 1200;
  const BudgetManager b(p, 2);
  CHECK(b.may_send(0.0, Priority::priority, 1184));
  CHECK_FALSE(b.may_send(0.0, Priority::priority, 1185));
}

TEST_CASE("budget phase: validate refuses priority_credit < 0") {
  BudgetParams p;
  p.priority_credit = -1;
  CHECK(validate_message(p).find("priority_credit") != std::string::npos);
  CHECK_THROWS_AS(BudgetManager(p, 0), std::invalid_argument);
  p.priority_credit = 0;
  CHECK(validate_message(p) == "");
  CHECK_NOTHROW(BudgetManager(p, 0));
}

TEST_CASE("budget phase: start packets leave the first paced send where it was") {
  // N = 5, B = 60 (a one-minute demo): q = 12, ρ_n = ⌈1/5⌉ = 1, S = 11, D/S = 5.45 s.
  BudgetParams p = team_of(5, 60);
  p.match_duration = 60.0;
  p.normal_reserve = 1;
  p.priority_reserve = 0;
  for (int start : {0, 1, 3}) {
    INFO("start_packets " << start);
    p.start_packets = start;
    std::vector<BudgetManager> robots = robots_of(p);
    for (BudgetManager& m : robots) {
      CHECK(m.start_packets() == std::min(start, 1));  // at most ρ_n
      // The first record at t = 0 is a priority send (credit 1 by default here: B).
      REQUIRE(m.may_send(0.0, Priority::priority, 0));
      m.on_sent(0.0);
    }
    // Robot i's next normal send: without start packets one period after its phase, with them
    // right after its phase.
    for (BudgetManager& m : robots) {
      const double due = m.phase() + (start == 0 ? period(m) : 0.0);
      CHECK_FALSE(m.may_send(due - kTick, Priority::normal, 0));
      CHECK(m.may_send(due + kTick, Priority::normal, 0));
    }
  }
}

TEST_CASE("budget phase: start packets come out of the reserve, never out of the share") {
  for (int budget : {5, 10, 60, 1200}) {
    INFO("B " << budget);
    BudgetParams p = team_of(5, budget);
    p.normal_reserve = std::max(0, budget * 30 / 1200);
    p.priority_reserve = 0;
    p.start_packets = 1;
    std::vector<BudgetManager> robots = robots_of(p);
    saturate(robots, Priority::normal);
    int total = 0;
    for (const BudgetManager& m : robots) {
      CHECK(m.own_sent() <= m.own_quota());
      CHECK(m.own_sent() == std::min(m.own_quota(), m.paced() + m.start_packets()));
      total += m.own_sent();
    }
    CHECK(total <= budget);
  }
  BudgetParams bad = team_of(5);
  bad.start_packets = -1;
  CHECK(validate_message(bad).find("start_packets") != std::string::npos);
}
