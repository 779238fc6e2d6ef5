#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "tacit/core/ball_physics.hpp"
#include "tacit/core/teammate_model.hpp"

using namespace tacit;

namespace {

constexpr double kPi = 3.141592653589793;

TeamEvent event_at(RobotId sender, double stamp, Vec2 pos, double heading, Vec2 target) {
  TeamEvent e;
  e.sender = sender;
  e.stamp = stamp;
  e.pose = {pos, heading};
  e.pose_confidence = 0.9;
  e.walk_target = target;
  e.role = 1;
  return e;
}

}  // namespace

TEST_CASE("delta: walks toward the hint target at max speed and stops there") {
  const TeammateModelParams p;  // 0.25 m/s
  TeammateModel m = make_teammate_model(2);
  CHECK_FALSE(m.state.active);
  CHECK(m.confidence == 0.0);
  const TeamEvent e = event_at(2, 0.0, {0.0, 0.0}, 0.0, {5.0, 5.0});
  TeammateUpdate st{};
  TeammatePrediction hint;
  hint.has_walk_target = true;
  hint.walk_target = {1.0, 0.0};
  m = update_teammate_model(m, &e, 0.0, hint, p, &st);
  CHECK(st == TeammateUpdate::event_applied);
  CHECK(m.state.active);
  CHECK(m.confidence == 1.0);
  CHECK(m.state.pose.position == Vec2{0.0, 0.0});
  m = update_teammate_model(m, nullptr, 2.0, hint, p, &st);
  CHECK(st == TeammateUpdate::predicted);
  CHECK(m.state.pose.position.x == Approx(0.5));
  CHECK(m.state.pose.position.y == Approx(0.0).margin(1e-12));
  CHECK(m.state.velocity.x == Approx(0.25));
  CHECK(m.state.walk_target == Vec2{1.0, 0.0});  // the hint replaced the event's target
  m = update_teammate_model(m, nullptr, 4.0, hint, p);
  CHECK(m.state.pose.position == Vec2{1.0, 0.0});  // arrived exactly at 4 s
  CHECK(m.state.velocity == Vec2{});
  m = update_teammate_model(m, nullptr, 10.0, hint, p);
  CHECK(m.state.pose.position == Vec2{1.0, 0.0});  // and stays
  // Without a hint it keeps walking to its last known target (the hint's, which it stored).
  m = update_teammate_model(m, nullptr, 12.0, {}, p);
  CHECK(m.state.pose.position == Vec2{1.0, 0.0});
  // A fresh model without hints walks to the event's target.
  TeammateModel n = update_teammate_model(make_teammate_model(2), &e, 0.0, {}, p);
  n = update_teammate_model(n, nullptr, 4.0, {}, p);
  CHECK(distance(n.state.pose.position, {0.0, 0.0}) == Approx(1.0));
  CHECK(n.state.pose.position.x == Approx(n.state.pose.position.y));
}

TEST_CASE("delta: turning is rate limited and the prediction does not depend on the step") {
  const TeammateModelParams p;  // 1 rad/s
  const TeamEvent e = event_at(3, 0.0, {0.0, 0.0}, kPi / 2, {1.0, 0.0});
  TeammateModel one = update_teammate_model(make_teammate_model(3), &e, 0.0, {}, p);
  TeammateModel many = one;
  one = update_teammate_model(one, nullptr, 0.5, {}, p);
  CHECK(one.state.pose.heading == Approx(kPi / 2 - 0.5));
  one = update_teammate_model(one, nullptr, 6.0, {}, p);
  CHECK(one.state.pose.heading == Approx(0.0).margin(1e-12));  // turned to the walk direction
  for (int k = 1; k <= 60; ++k) many = update_teammate_model(many, nullptr, 0.1 * k, {}, p);
  CHECK(many.state.pose.position.x == Approx(one.state.pose.position.x).margin(1e-9));
  CHECK(many.state.pose.heading == Approx(one.state.pose.heading).margin(1e-9));
  CHECK(many.confidence == Approx(one.confidence).epsilon(1e-12));
}

TEST_CASE("delta: fallen and penalised teammates do not move and are inactive") {
  const TeammateModelParams p;
  TeamEvent e = event_at(4, 1.0, {2.0, -1.0}, 0.0, {0.0, 0.0});
  e.fallen = true;
  TeammateModel m = update_teammate_model(make_teammate_model(4), &e, 1.0, {}, p);
  TeammatePrediction hint;
  hint.has_walk_target = true;
  hint.walk_target = {-3.0, 0.0};
  m = update_teammate_model(m, nullptr, 6.0, hint, p);
  CHECK(m.state.pose.position == Vec2{2.0, -1.0});
  CHECK(m.state.velocity == Vec2{});
  CHECK_FALSE(m.state.active);
  e.fallen = false;
  e.penalized = true;
  e.stamp = 7.0;
  m = update_teammate_model(m, &e, 7.0, hint, p);
  m = update_teammate_model(m, nullptr, 9.0, hint, p);
  CHECK(m.state.pose.position == Vec2{2.0, -1.0});
  CHECK_FALSE(m.state.active);
}

TEST_CASE("delta: confidences decay as documented / the ball rolls like in Psi") {
  const TeammateModelParams p;
  TeamEvent e = event_at(5, 0.0, {0.0, 0.0}, 0.0, {0.0, 0.0});
  e.ball_valid = true;
  e.ball_position = {1.0, 1.0};
  e.ball_velocity = {0.8, 0.0};
  e.ball_confidence = 0.8;
  e.ball_age = 0.5;
  e.obstacles = {{{2.0, 2.0}, 0.3, 0.6}};
  TeammateModel m = update_teammate_model(make_teammate_model(5), &e, 0.0, {}, p);
  CHECK(m.ball.valid);
  CHECK(m.ball.last_seen == -0.5);
  CHECK(m.ball.confidence == 0.8);
  CHECK(m.ball.position_variance == Approx(0.09 * (1.0 / 0.8 - 1.0)));
  m = update_teammate_model(m, nullptr, 1.0, {}, p);
  const BallMotion bm = roll_ball({1.0, 1.0}, {0.8, 0.0}, 1.0, p.ball_deceleration);
  CHECK(m.ball.position.x == Approx(bm.position.x));
  CHECK(m.ball.velocity.x == Approx(bm.velocity.x));
  m = update_teammate_model(m, nullptr, 10.0, {}, p);
  CHECK(m.confidence == Approx(0.5));  // half-life 10 s
  CHECK(m.ball.velocity == Vec2{});    // stopped after 2 s
  CHECK(m.ball.position.x == Approx(1.0 + 0.8 * 0.8 / (2 * p.ball_deceleration)));
  CHECK(m.ball.confidence == Approx(0.8 * std::exp2(-10.0 / 4.0)));
  CHECK(m.ball.position_variance == Approx(0.09 * 0.25 + 0.02 * 10.0));
  CHECK(m.ball.valid);
  REQUIRE(m.obstacles.size() == 1);
  CHECK(m.obstacles[0].confidence == Approx(0.6 * std::exp2(-10.0 / 3.0)));
  CHECK(m.obstacles[0].position == Vec2{2.0, 2.0});
  m = update_teammate_model(m, nullptr, 20.0, {}, p);
  CHECK(m.confidence == Approx(0.25));
  CHECK_FALSE(m.ball.valid);   // confidence 0.8 * 2^-5 = 0.025 < min_ball_confidence 0.05
  CHECK(m.obstacles.empty());  // 0.6 * 2^(-20/3) = 0.006 < 0.05: dropped
  CHECK(m.state.active);
  m = update_teammate_model(m, nullptr, 30.0, {}, p);
  CHECK(m.state.active);  // exactly the timeout
  TeammateModel silent = update_teammate_model(m, nullptr, 31.0, {}, p);
  CHECK_FALSE(silent.state.active);  // silent for 31 s
  TeammatePrediction seen;
  seen.last_observed = 25.0;  // but this robot saw it 6 s ago
  CHECK(update_teammate_model(m, nullptr, 31.0, seen, p).state.active);
}

TEST_CASE("delta: stale / foreign and invalid events are ignored / future stamps clamp") {
  const TeammateModelParams p;
  const TeamEvent e1 = event_at(6, 5.0, {1.0, 1.0}, 0.0, {1.0, 1.0});
  TeammateModel m = update_teammate_model(make_teammate_model(6), &e1, 5.0, {}, p);
  TeammateUpdate st{};
  const TeamEvent old = event_at(6, 4.0, {-2.0, -2.0}, 0.0, {-2.0, -2.0});
  m = update_teammate_model(m, &old, 6.0, {}, p, &st);
  CHECK(st == TeammateUpdate::event_stale);
  CHECK(m.state.pose.position == Vec2{1.0, 1.0});
  const TeamEvent foreign = event_at(7, 6.0, {-2.0, -2.0}, 0.0, {-2.0, -2.0});
  m = update_teammate_model(m, &foreign, 6.0, {}, p, &st);
  CHECK(st == TeammateUpdate::event_invalid);
  TeamEvent nan_event = event_at(6, 6.0, {NAN, 0.0}, 0.0, {0.0, 0.0});
  m = update_teammate_model(m, &nan_event, 6.0, {}, p, &st);
  CHECK(st == TeammateUpdate::event_invalid);
  TeamEvent bad_conf = event_at(6, 6.0, {0.0, 0.0}, 0.0, {0.0, 0.0});
  bad_conf.ball_confidence = 2.0;
  CHECK_FALSE(is_applicable_event(bad_conf, 6));
  CHECK(m.state.pose.position == Vec2{1.0, 1.0});
  // An event stamped far in the future (a broken clock) is applied as "now".
  const TeamEvent future = event_at(6, 9.0, {3.0, 0.0}, 0.0, {3.0, 0.0});
  m = update_teammate_model(m, &future, 6.5, {}, p, &st);
  CHECK(st == TeammateUpdate::event_applied);
  CHECK(m.time == 6.5);
  CHECK(m.confidence == 1.0);
  CHECK(m.state.pose.position == Vec2{3.0, 0.0});
  CHECK_THROWS_AS(update_teammate_model(m, nullptr, NAN, {}, p), std::invalid_argument);
  TeammateModelParams bad;
  bad.confidence_half_life = 0.0;
  CHECK_THROWS_AS(update_teammate_model(m, nullptr, 7.0, {}, bad), std::invalid_argument);
}

TEST_CASE("delta: receivers whose clocks lag or lead the sender hold the same model") {
  const TeammateModelParams p;
  TeamEvent e = event_at(6, 5.0, {1.0, 1.0}, 0.3, {3.0, -1.0});
  e.ball_valid = true;
  e.ball_position = {0.5, 0.0};
  e.ball_velocity = {1.0, 0.5};
  e.ball_confidence = 0.8;
  // The sender's self as seen (applied at its own now = the stamp), a receiver 20 ms behind and
  // one 30 ms ahead: the prediction starts at the stamp for all three.
  const TeammateModel base = make_teammate_model(6);
  TeammateModel sender = update_teammate_model(base, &e, 5.0, {}, p);
  TeammateModel behind = update_teammate_model(base, &e, 4.98, {}, p);
  TeammateModel ahead = update_teammate_model(base, &e, 5.03, {}, p);
  CHECK(behind.time == 5.0);
  for (double t : {5.1, 5.9, 7.25}) {
    sender = update_teammate_model(sender, nullptr, t, {}, p);
    behind = update_teammate_model(behind, nullptr, t, {}, p);
    ahead = update_teammate_model(ahead, nullptr, t, {}, p);
    CHECK(behind.state.pose.position.x == Approx(sender.state.pose.position.x).margin(1e-12));
    CHECK(behind.state.pose.position.y == Approx(sender.state.pose.position.y).margin(1e-12));
    CHECK(behind.state.pose.heading == Approx(sender.state.pose.heading).margin(1e-12));
    CHECK(ahead.state.pose.position.x == Approx(sender.state.pose.position.x).margin(1e-12));
    CHECK(behind.ball.position.x == Approx(sender.ball.position.x).margin(1e-12));
    CHECK(ahead.ball.position.y == Approx(sender.ball.position.y).margin(1e-12));
    CHECK(behind.confidence == Approx(sender.confidence).epsilon(1e-12));
  }
  TeammateModelParams bad;
  bad.max_stamp_lead = -1.0;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
}

TEST_CASE("self as seen: delta on own sent events / drift against the local model") {
  SelfAsSeen sas(1);
  LocalModel lm;
  lm.time = 0.0;
  lm.self.robot = 1;
  lm.self.pose = {{0.0, 0.0}, 0.0};
  lm.self.role = 3;
  lm.self.walk_target = {2.0, 0.0};
  // Nothing sent yet: infinite pose error.
  ModelDrift d = sas.drift(lm);
  CHECK(std::isinf(d.pose_error));
  CHECK(d.role_mismatch);
  // Send an event with the truth.
  TeamEvent e = event_at(1, 0.0, lm.self.pose.position, 0.0, lm.self.walk_target);
  e.role = 3;
  CHECK(sas.on_sent(e, 0.0) == TeammateUpdate::event_applied);
  d = sas.drift(lm);
  CHECK(d.pose_error == 0.0);
  CHECK_FALSE(d.role_mismatch);
  CHECK(d.ball_error == 0.0);  // both invalid
  // The robot walks to its target as the teammates predict: no drift.
  lm.time = 4.0;
  lm.self.pose.position = {1.0, 0.0};
  d = sas.drift(lm);
  CHECK(d.pose_error == Approx(0.0).margin(1e-12));
  // It actually fell and stayed at 0.5: teammates are wrong by 0.5 m, fallen mismatch.
  lm.time = 8.0;
  lm.self.pose.position = {0.5, 0.0};
  lm.self.fallen = true;
  d = sas.drift(lm);
  CHECK(d.pose_error == Approx(1.5));  // they think it reached (2, 0)
  CHECK(d.fallen_mismatch);
  // It sees the ball that teammates do not know about: infinite ball error.
  lm.ball.valid = true;
  lm.ball.position = {3.0, 0.0};
  d = sas.drift(lm);
  CHECK(d.ball_validity_mismatch);
  CHECK(std::isinf(d.ball_error));
  // Role change not yet told.
  lm.self.role = 0;
  CHECK(sas.drift(lm).role_mismatch);
  CHECK(sas.on_sent(event_at(2, 9.0, {}, 0.0, {}), 9.0) == TeammateUpdate::event_invalid);
  CHECK_THROWS_AS(SelfAsSeen(0), std::invalid_argument);
}
