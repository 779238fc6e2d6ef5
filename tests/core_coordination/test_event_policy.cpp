// Event reasons, priorities, debounce, and the fixed-rate baseline.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tacit/core/event_policy.hpp"

using namespace tacit;

namespace {

EventSnapshot snap(double t) {
  EventSnapshot s;
  s.time = t;
  s.game_state = GameState::playing;
  s.role = 1;
  s.ball_valid = true;
  return s;
}

}  // namespace

TEST_CASE("reason priorities and names") {
  for (EventReason r :
       {kReasonGameState, kReasonFallen, kReasonPenalized, kReasonRecovered, kReasonBallFound}) {
    CHECK(priority_of(r) == Priority::priority);
  }
  for (EventReason r : {kReasonPeriodic, kReasonBallLost, kReasonRoleChange, kReasonModelDrift,
                        kReasonBallMoved, kReasonNone}) {
    CHECK(priority_of(r) == Priority::normal);
  }
  CHECK(priority_of_mask(kReasonRoleChange | kReasonFallen) == Priority::priority);
  CHECK(priority_of_mask(kReasonRoleChange | kReasonModelDrift) == Priority::normal);
  CHECK(priority_of_mask(0) == Priority::normal);
  CHECK(describe_reasons(0) == "none");
  CHECK(describe_reasons(kReasonBallFound | kReasonRecovered) == "ball_found|recovered");
  CHECK(describe_reasons(kReasonStriker | kReasonRepair) == "striker|repair");
  CHECK(priority_of(kReasonStriker) == Priority::priority);
  CHECK(priority_of(kReasonRepair) == Priority::normal);
  CHECK(describe_reasons(1u << 14) == "unknown");
  CHECK(to_string(Priority::priority) == "priority");
}

TEST_CASE("detect_events: every transition") {
  const EventParams p;
  const EventSnapshot a = snap(10.0);
  CHECK(detect_events(&a, a, kNever, p) == kReasonNone);

  EventSnapshot b = a;
  b.game_state = GameState::set;
  CHECK(detect_events(&a, b, kNever, p) == kReasonGameState);
  b = a;
  b.role = 2;
  CHECK(detect_events(&a, b, kNever, p) == kReasonRoleChange);
  b = a;
  b.fallen = true;
  CHECK(detect_events(&a, b, kNever, p) == kReasonFallen);
  CHECK(detect_events(&b, a, kNever, p) == kReasonRecovered);
  b = a;
  b.penalized = true;
  CHECK(detect_events(&a, b, kNever, p) == kReasonPenalized);
  CHECK(detect_events(&b, a, kNever, p) == kReasonRecovered);
  b = a;
  b.ball_valid = false;
  CHECK(detect_events(&a, b, kNever, p) == kReasonBallLost);
  // Found after being lost long enough (T = 3 s).
  CHECK(detect_events(&b, a, 7.0, p) == kReasonBallFound);
  CHECK(detect_events(&b, a, 7.5, p) == kReasonNone);
  CHECK(detect_events(&b, a, kNever, p) == kReasonNone);
  // Level conditions.
  b = a;
  b.pose_drift = 0.31;
  CHECK(detect_events(&a, b, kNever, p) == kReasonModelDrift);
  b.pose_drift = 0.3;
  CHECK(detect_events(&a, b, kNever, p) == kReasonNone);
  b.pose_drift = std::numeric_limits<double>::quiet_NaN();
  CHECK(detect_events(&a, b, kNever, p) == kReasonNone);
  b = a;
  b.ball_drift = 0.6;
  CHECK(detect_events(&a, b, kNever, p) == kReasonBallMoved);
  b.ball_valid = false;  // no ball of my own: nothing to correct (but the ball is lost)
  CHECK(detect_events(&a, b, kNever, p) == kReasonBallLost);
  b = a;
  b.role_mismatch = true;
  CHECK(detect_events(&a, b, kNever, p) == kReasonRoleChange);
  // First tick: only level conditions.
  b = a;
  b.fallen = true;
  b.pose_drift = 1.0;
  CHECK(detect_events(nullptr, b, kNever, p) == kReasonModelDrift);
}

TEST_CASE("make_snapshot copies the LM fields") {
  LocalModel lm;
  lm.time = 12.5;
  lm.self.fallen = true;
  lm.ball.valid = true;
  const EventSnapshot s = make_snapshot(lm, GameState::ready, 3, 0.2, 0.4, true);
  CHECK(s.time == 12.5);
  CHECK(s.fallen);
  CHECK_FALSE(s.penalized);
  CHECK(s.ball_valid);
  CHECK(s.game_state == GameState::ready);
  CHECK(s.role == 3);
  CHECK(s.pose_drift == 0.2);
  CHECK(s.ball_drift == 0.4);
  CHECK(s.role_mismatch);
}

TEST_CASE("EventPolicy latches reasons and debounces normal ones for 1 s") {
  EventPolicy pol;
  EventDecision d = pol.update(snap(0.0));
  CHECK(d.reasons == kReasonNone);
  CHECK_FALSE(d.send);

  EventSnapshot s = snap(0.1);
  s.role = 2;
  d = pol.update(s);
  CHECK(d.reasons == kReasonRoleChange);
  CHECK(d.send);
  pol.on_sent(0.1);
  CHECK(pol.pending() == kReasonNone);

  s = snap(0.6);
  s.role = 3;  // another change 0.5 s later: latched, not sendable yet
  d = pol.update(s);
  CHECK(d.reasons == kReasonRoleChange);
  CHECK(d.priority == Priority::normal);
  CHECK_FALSE(d.send);
  s.time = 1.0;  // role stays 3: the change is still pending
  d = pol.update(s);
  CHECK(d.reasons == kReasonRoleChange);
  CHECK_FALSE(d.send);
  s.time = 1.1;
  d = pol.update(s);
  CHECK(d.send);
  CHECK(pol.last_sent() == 0.1);
}

TEST_CASE("priority reasons bypass the debounce") {
  EventPolicy pol;
  pol.update(snap(0.0));
  pol.on_sent(0.0);
  EventSnapshot s = snap(0.2);
  s.fallen = true;
  const EventDecision d = pol.update(s);
  CHECK(d.reasons == kReasonFallen);
  CHECK(d.priority == Priority::priority);
  CHECK(d.send);
  // With a priority debounce configured, it holds.
  EventParams p;
  p.priority_min_interval = 0.5;
  EventPolicy slow(p);
  slow.update(snap(0.0));
  slow.on_sent(0.0);
  CHECK_FALSE(slow.update(s).send);
}

TEST_CASE("EventPolicy tracks how long the ball was lost") {
  EventPolicy pol;
  EventSnapshot s = snap(0.0);
  s.ball_valid = false;  // lost from the start
  pol.update(s);
  CHECK(pol.ball_lost_since() == 0.0);
  s.time = 2.0;
  pol.update(s);
  CHECK(pol.ball_lost_since() == 0.0);
  s.time = 2.5;
  s.ball_valid = true;  // found after 2.5 s < T: no event
  CHECK(pol.update(s).reasons == kReasonNone);
  CHECK(pol.ball_lost_since() == kNever);
  s.time = 3.0;
  s.ball_valid = false;
  CHECK(pol.update(s).reasons == kReasonBallLost);
  pol.on_sent(3.0);
  s.time = 6.0;
  s.ball_valid = true;  // found after 3 s: priority
  const EventDecision d = pol.update(s);
  CHECK(d.reasons == kReasonBallFound);
  CHECK(d.priority == Priority::priority);
}

TEST_CASE("EventPolicy rejects bad input") {
  EventPolicy pol;
  pol.update(snap(5.0));
  CHECK_THROWS_AS(pol.update(snap(4.0)), std::invalid_argument);
  CHECK_THROWS_AS(pol.update(snap(std::numeric_limits<double>::quiet_NaN())),
                  std::invalid_argument);
  CHECK_NOTHROW(pol.update(snap(5.0)));
  EventParams p;
  p.min_interval = -1.0;
  CHECK_THROWS_AS(EventPolicy(p), std::invalid_argument);
}

TEST_CASE("FixedRatePolicy::for_budget spreads exactly the budget over the match") {
  // SPL: 1200 packets, 7 robots, 1200 s → T = 7 s; shares 172,172,172,171,171,171,171.
  std::vector<FixedRatePolicy> robots;
  int share_sum = 0;
  for (int i = 0; i < 7; ++i) {
    robots.push_back(FixedRatePolicy::for_budget(1200.0, 7, 1200, i));
    CHECK(robots.back().period() == Approx(7.0));
    CHECK(robots.back().phase() == Approx(i * 1.0));
    share_sum += robots.back().max_sends();
  }
  CHECK(share_sum == 1200);
  CHECK(robots[0].max_sends() == 172);
  CHECK(robots[3].max_sends() == 171);

  int total = 0;
  std::vector<double> last(7, -100.0);
  for (int tick = 0; tick < 12000; ++tick) {  // 0.1 s ticks over 1200 s
    const double now = tick / 10.0;
    for (int i = 0; i < 7; ++i) {
      if (!robots[static_cast<std::size_t>(i)].due(now)) continue;
      if (last[static_cast<std::size_t>(i)] >= 0.0) {
        CHECK(now - last[static_cast<std::size_t>(i)] == Approx(7.0));
      }
      last[static_cast<std::size_t>(i)] = now;
      robots[static_cast<std::size_t>(i)].on_sent(now);
      ++total;
    }
  }
  CHECK(total == 1200);
  for (const FixedRatePolicy& r : robots) CHECK(r.sent() == r.max_sends());
  CHECK(std::isinf(robots[0].next_due()));
}

TEST_CASE("FixedRatePolicy skips missed slots instead of bursting") {
  FixedRatePolicy p(2.0, 0.0, 100);
  CHECK(p.due(0.0));
  p.on_sent(0.0);
  CHECK_FALSE(p.due(1.9));
  CHECK(p.due(9.0));  // late (e.g. was penalised)
  p.on_sent(9.0);
  CHECK(p.next_due() == 10.0);
  CHECK_FALSE(p.due(9.5));
  CHECK_THROWS_AS(FixedRatePolicy(0.0, 0.0, 1), std::invalid_argument);
  CHECK_THROWS_AS(FixedRatePolicy(1.0, -1.0, 1), std::invalid_argument);
  CHECK_THROWS_AS(FixedRatePolicy(1.0, 0.0, -1), std::invalid_argument);
  CHECK_THROWS_AS(FixedRatePolicy::for_budget(1200.0, 7, 1200, 7), std::invalid_argument);
  CHECK_THROWS_AS(FixedRatePolicy::for_budget(1200.0, 0, 1200, 0), std::invalid_argument);
  CHECK_THROWS_AS(FixedRatePolicy::for_budget(-1.0, 7, 1200, 0), std::invalid_argument);
}
