#include <array>
#include <catch2/catch.hpp>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>

#include "tacit/core/codec.hpp"
#include "tacit/core/team_agent.hpp"

using namespace tacit;

namespace {

constexpr int kTeam = 7;

Pose2 start_pose(RobotId r) {
  return {{-4.0 + 0.5 * r, -2.0 + 0.6 * r}, 0.0};
}

/// The true state of the test world: robots walk to the target their agent chose, 0.25 m/s.
struct TestWorld {
  std::vector<Pose2> poses;
  Vec2 ball;
  explicit TestWorld(Vec2 b) : ball(b) {
    for (RobotId r = 1; r <= kTeam; ++r) poses.push_back(start_pose(r));
  }
  /// A frame with the robot's true pose (external localiser) and the ball.
  PerceptionFrame frame_for(std::size_t i, double now) const {
    PerceptionFrame f;
    f.time = now;
    f.external_pose = ExternalPose{poses[i], 1.0};
    f.balls.push_back({poses[i].to_local(ball)});
    return f;
  }
  void walk(std::size_t i, Vec2 target, double dt) {
    const Vec2 d = target - poses[i].position;
    const double step = std::min(d.norm(), 0.25 * dt);
    poses[i].position += d.normalized() * step;
  }
};

std::vector<TeamAgent> make_team(CoordinationMode mode) {
  std::vector<TeamAgent> team;
  for (RobotId r = 1; r <= kTeam; ++r) {
    AgentConfig c;
    c.robot = r;
    c.team_size = kTeam;
    c.mode = mode;
    c.initial_pose = start_pose(r);
    team.emplace_back(c, 1000 + r);
  }
  return team;
}

/// Runs the team in lockstep with lossless, immediate delivery of every event.
struct RunResult {
  std::vector<AgentOutput> last;
  double agreement = 0.0;  ///< fraction of ticks in the second half where all agents agreed
};

/// `through_codec`: every event reaches the teammates, and its sender's on_event_sent(), as the
/// codec delivers it (quantize_event), like in the daemon and the simulator.
RunResult run_world(std::vector<TeamAgent>& team, double seconds, Vec2 ball, bool walk,
                    bool through_codec = false) {
  TestWorld world(ball);
  int agreed = 0, counted = 0;
  const double dt = 1.0 / 30.0;
  std::vector<AgentOutput> out(team.size());
  for (int tick = 0; tick * dt <= seconds; ++tick) {
    const double t = tick * dt;
    std::vector<TeamEvent> sent;
    for (std::size_t i = 0; i < team.size(); ++i) {
      out[i] = team[i].tick(t, world.frame_for(i, t), GameState::playing, 0);
      if (out[i].event_to_send) {
        const TeamEvent e =
            through_codec ? quantize_event(*out[i].event_to_send) : *out[i].event_to_send;
        team[i].on_event_sent(e, true, t);
        sent.push_back(e);
      }
    }
    if (walk)
      for (std::size_t i = 0; i < team.size(); ++i) world.walk(i, out[i].target, dt);
    if (t >= seconds / 2) {
      ++counted;
      bool same = true;
      for (const AgentOutput& o : out) same = same && o.team_roles == out[0].team_roles;
      agreed += same ? 1 : 0;
    }
    for (const TeamEvent& e : sent)
      for (std::size_t i = 0; i < team.size(); ++i)
        if (static_cast<RobotId>(i + 1) != e.sender) team[i].on_event(e);
  }
  return {out, counted ? static_cast<double>(agreed) / counted : 0.0};
}

}  // namespace

TEST_CASE("mode names round-trip and unknown names are refused") {
  for (CoordinationMode m : all_coordination_modes()) CHECK(mode_from_string(to_string(m)) == m);
  CHECK(to_string(CoordinationMode::event_elvd) == "event-elvd");
  CHECK_FALSE(mode_from_string("elvd").has_value());
}

TEST_CASE("agreement of each mode with lossless events", "[.report]") {
  for (CoordinationMode mode : all_coordination_modes()) {
    auto team = make_team(mode);
    const RunResult r = run_world(team, 60.0, {1.0, 0.5}, true);
    std::printf("%-10s agreement %.3f sent(r4) %llu\n", std::string(to_string(mode)).c_str(),
                r.agreement, (unsigned long long)team[3].counters().sends_accepted);
  }
}

TEST_CASE("with consistent inputs (perfect / tacit) the walking team agrees and holds 7 roles") {
  for (CoordinationMode mode : {CoordinationMode::perfect, CoordinationMode::tacit}) {
    INFO("mode " << to_string(mode));
    auto team = make_team(mode);
    const RunResult r = run_world(team, 40.0, {1.0, 0.5}, true);
    CHECK(r.agreement >= 0.95);
    std::set<RoleId> held;
    for (const AgentOutput& o : r.last) held.insert(o.role);
    CHECK(held.size() == static_cast<std::size_t>(kTeam));
    CHECK(r.last[0].role == 0);  // player 1 is the goalie
  }
}

TEST_CASE("tacit: agents that heard the same decoded events merge the same DWM bit for bit") {
  // Each robot stands in its own DWM as its teammates model it: the decoded event (millimetres,
  // 10 ms stamps), weighted by the confidence they give it. Then all 7 compute one assignment on
  // every tick, not only most of them.
  auto team = make_team(CoordinationMode::tacit);
  const RunResult r = run_world(team, 30.0, {1.0, 0.5}, true, true);
  CHECK(r.agreement == 1.0);
  const DistributedWorldModel& w0 = team[0].world();
  for (std::size_t i = 1; i < team.size(); ++i) {
    INFO("robot " << i + 1);
    const DistributedWorldModel& w = team[i].world();
    CHECK(w.ball.valid == w0.ball.valid);
    CHECK(w.ball.position == w0.ball.position);
    CHECK(w.ball.confidence == w0.ball.confidence);
    REQUIRE(w.team.size() == w0.team.size());
    for (std::size_t k = 0; k < w.team.size(); ++k) {
      CHECK(w.team[k].robot == w0.team[k].robot);
      CHECK(w.team[k].pose.position == w0.team[k].pose.position);
      CHECK(w.team[k].active == w0.team[k].active);
    }
    REQUIRE(w.obstacles.size() == w0.obstacles.size());
    for (std::size_t k = 0; k < w.obstacles.size(); ++k)
      CHECK(w.obstacles[k].position == w0.obstacles[k].position);
  }
}

TEST_CASE("tacit places its role on its fresh private DWM / perfect on the shared one") {
  // Robot 1 (the goalie) told the team the ball was at b1, then sees it at b2 and sends nothing
  // more (every send refused). The shared DWM still has b1; in tacit the goalie still walks to
  // the goalie target of b2, in perfect to that of b1. (3.5 s: tacit's auction runs on the
  // records committed AgentParams::commit_delay = 2.5 s ago.)
  const Vec2 b1{1.0, 2.0}, b2{1.0, -2.0};
  std::map<CoordinationMode, Vec2> target;
  for (CoordinationMode mode : {CoordinationMode::tacit, CoordinationMode::perfect}) {
    AgentConfig c;
    c.robot = 1;
    c.team_size = kTeam;
    c.mode = mode;
    c.initial_pose = start_pose(1);
    TeamAgent agent(c, 7);
    TestWorld world(b1);
    AgentOutput out = agent.tick(0.0, world.frame_for(0, 0.0), GameState::playing, 0);
    REQUIRE(out.event_to_send);
    agent.on_event_sent(quantize_event(*out.event_to_send), true, 0.0);
    world.ball = b2;
    for (int k = 1; k <= 105; ++k) {
      const double t = k / 30.0;
      out = agent.tick(t, world.frame_for(0, t), GameState::playing, 0);
      if (out.event_to_send) agent.on_event_sent(*out.event_to_send, false, t);
    }
    INFO("mode " << to_string(mode));
    CHECK(out.role == 0);                                           // goalie
    CHECK(distance(agent.world().ball.position, b1) < 0.05);        // the shared ball: old
    CHECK(distance(agent.local_model().ball.position, b2) < 0.05);  // the private one: fresh
    const TeamAssignment& a = agent.assignment();
    const CoordinationParams& cp = c.params.coordination;
    const Vec2 own_ball = agent.local_model().ball.position;
    const Vec2 expected =
        mode == CoordinationMode::tacit
            ? clamp_to_field(role_target(Role::goalie, own_ball, a.context, cp.field, cp.tasks),
                             cp.field, cp.tasks.field_margin)
            : a.tasks[0].target;
    CHECK(out.target.x == Approx(expected.x).margin(1e-9));
    CHECK(out.target.y == Approx(expected.y).margin(1e-9));
    target[mode] = out.target;
  }
  // The goalie target turns toward the ball: to the side of b2 in tacit, of b1 in perfect.
  CHECK(target[CoordinationMode::tacit].y < 0.0);
  CHECK(target[CoordinationMode::perfect].y > 0.0);
}

TEST_CASE("tacit keeps the shared place when its private DWM has no ball") {
  // Robot 3 told the team the ball was at b1, then loses it (no ball in its frames) and every
  // later send is refused. With a small max_valid_variance its own ball filter gives the ball
  // up within seconds, while the model the team holds of it (δ on the sent event) keeps it for
  // longer. Without a private ball, tacit walks to the shared place of its role.
  const Vec2 b1{1.0, 2.0};
  AgentConfig c;
  c.robot = 3;
  c.team_size = kTeam;
  c.mode = CoordinationMode::tacit;
  c.initial_pose = start_pose(3);
  c.params.local.ball.max_valid_variance = 0.09;
  TeamAgent agent(c, 7);
  TestWorld world(b1);
  AgentOutput out = agent.tick(0.0, world.frame_for(2, 0.0), GameState::playing, 0);
  REQUIRE(out.event_to_send);
  agent.on_event_sent(quantize_event(*out.event_to_send), true, 0.0);
  int checked = 0;
  for (int k = 1; k <= 30 * 10; ++k) {
    const double t = k / 30.0;
    PerceptionFrame f = world.frame_for(2, t);
    if (k > 3) f.balls.clear();
    out = agent.tick(t, f, GameState::playing, 0);
    if (out.event_to_send) agent.on_event_sent(*out.event_to_send, false, t);
    if (agent.local_model().ball.valid || !agent.world().ball.valid) continue;
    const AgentAssignment* mine = agent.assignment().find(3);
    REQUIRE(mine);
    REQUIRE(mine->role);
    CHECK(out.target == mine->target);
    ++checked;
  }
  // The private ball is given up after about 2 s; the shared one lasts the whole 10 s.
  CHECK(checked > 30 * 6);
}

TEST_CASE("the striker is the field player nearest to the ball") {
  // The robots walk to their targets, as their teammates' models predict: after 20 s the one the
  // team made striker stands at the ball and is the nearest field player by far.
  auto team = make_team(CoordinationMode::tacit);
  const Vec2 ball{-0.5, 2.0};
  TestWorld world(ball);
  const double dt = 1.0 / 30.0;
  std::vector<AgentOutput> out(team.size());
  for (int tick = 0; tick * dt <= 20.0; ++tick) {
    const double t = tick * dt;
    std::vector<TeamEvent> sent;
    for (std::size_t i = 0; i < team.size(); ++i) {
      out[i] = team[i].tick(t, world.frame_for(i, t), GameState::playing, 0);
      if (!out[i].event_to_send) continue;
      team[i].on_event_sent(*out[i].event_to_send, true, t);
      sent.push_back(*out[i].event_to_send);
    }
    for (std::size_t i = 0; i < team.size(); ++i) world.walk(i, out[i].target, dt);
    for (const TeamEvent& e : sent)
      for (std::size_t i = 0; i < team.size(); ++i)
        if (static_cast<RobotId>(i + 1) != e.sender) team[i].on_event(e);
  }
  RobotId best = 0;
  double best_d = 1e9;
  for (RobotId r = 2; r <= kTeam; ++r) {
    const double d = distance(world.poses[static_cast<std::size_t>(r - 1)].position, ball);
    if (d < best_d) best_d = d, best = r;
  }
  CHECK(out[static_cast<std::size_t>(best - 1)].role == 1);  // Role::striker
  CHECK(best_d < 0.5);
}

TEST_CASE("in defence tacit's jolly blocks the shot line / the paper's modes keep SPQR's") {
  // The ball in the own half (the defend context): tacit's jolly stands on the ball–goal line
  // defend_jolly_gap in front of defender1; event's jolly is SPQR's forward one, ahead of the ball.
  const Vec2 ball{-3.0, 1.0};
  for (CoordinationMode mode : {CoordinationMode::tacit, CoordinationMode::event}) {
    INFO("mode " << to_string(mode));
    auto team = make_team(mode);
    run_world(team, 5.0, ball, false, true);
    const TeamAssignment& a = team[1].assignment();
    REQUIRE(a.context == Context::defend);
    const auto task = [&](std::string_view name) {
      for (const Task& t : a.tasks)
        if (t.name == name) return t.target;
      FAIL("no task " << name);
      return Vec2{};
    };
    const Vec2 g = AgentConfig{}.params.coordination.field.own_goal();
    const Vec2 jolly = task("jolly"), defender1 = task("defender1");
    if (mode == CoordinationMode::tacit) {
      const TaskParams p;
      // |b − G| = 1.80: d1 = 1.00, dj = min(1.00 + 0.7, max(1.00, 1.80 − 0.4)) = 1.40.
      const Vec2 u = (ball - g).normalized();
      CHECK(distance(jolly, g + u * 1.4028) < 0.02);
      CHECK(distance(jolly, defender1) == Approx(std::min(p.defend_jolly_gap, 0.4)).margin(0.02));
    } else {
      CHECK(jolly.x == Approx(ball.x + 1.5 * 0.4).margin(0.02));
      CHECK(jolly.y == Approx(-1.8));
    }
  }
}

TEST_CASE("event mode sends rarely / fixed rate on schedule / perfect every tick") {
  for (CoordinationMode mode :
       {CoordinationMode::event, CoordinationMode::fixed, CoordinationMode::perfect}) {
    auto team = make_team(mode);
    run_world(team, 60.0, {0.0, 0.0}, true);
    const auto sent = team[3].counters().sends_accepted;
    INFO("mode " << to_string(mode) << " sent " << sent);
    if (mode == CoordinationMode::perfect) CHECK(sent == 1801);
    // Fixed rate: period = 1200 s * 7 / 1200 = 7 s -> 9 sends in 60 s (phase 3 s).
    if (mode == CoordinationMode::fixed) CHECK(sent == 9);
    // Robots walk where teammates predict them: the first event(s), then hardly anything.
    if (mode == CoordinationMode::event) CHECK(sent <= 5);
  }
}

TEST_CASE("events from ourselves or outside the team are counted invalid") {
  auto team = make_team(CoordinationMode::event);
  TeamEvent e;
  e.sender = 1;
  team[0].on_event(e);
  e.sender = 9;
  team[0].on_event(e);
  e.sender = 0;
  team[0].on_event(e);
  CHECK(team[0].counters().events_received == 3);
  CHECK(team[0].counters().events_invalid == 3);
}

TEST_CASE("an invalid config is refused with a reason") {
  AgentConfig c;
  c.robot = 8;
  c.team_size = 7;
  CHECK_THROWS_WITH(TeamAgent(c, 1), Catch::Contains("robot must be in 1..team_size"));
  c.robot = 1;
  c.params.area_of_interest = -1.0;
  CHECK_THROWS_WITH(TeamAgent(c, 1), Catch::Contains("area_of_interest"));
}

namespace {

/// Runs a team for 30 s in which robot 3 restarts at 20 s (a new TeamAgent: everything it knew is
/// gone). Returns the robots that answered its hello, whether its first event was a hello with
/// the restart flag, and when the team agreed again for at least a second (or −1).
struct RestartRun {
  std::set<RobotId> answered;
  bool hello_seen = false;
  double agreed_again_after = -1.0;
};

RestartRun run_restart(CoordinationMode mode) {
  auto team = make_team(mode);
  TestWorld world({1.0, 0.5});
  const double dt = 1.0 / 30.0;
  const double restart_at = 20.0;
  constexpr std::size_t kRestarted = 2;  // robot 3
  RestartRun run;
  double agreed_again_at = -1.0;
  std::vector<AgentOutput> out(team.size());
  for (int tick = 0; tick * dt <= 30.0; ++tick) {
    const double t = tick * dt;
    if (tick == static_cast<int>(restart_at / dt)) {
      AgentConfig c = team[kRestarted].config();
      c.initial_pose = world.poses[kRestarted];
      team[kRestarted] = TeamAgent(c, 4242);  // everything it knew is gone
    }
    std::vector<TeamEvent> sent;
    for (std::size_t i = 0; i < team.size(); ++i) {
      out[i] = team[i].tick(t, world.frame_for(i, t), GameState::playing, 0);
      if (!out[i].event_to_send) continue;
      const TeamEvent& e = *out[i].event_to_send;
      team[i].on_event_sent(e, true, t);
      sent.push_back(e);
      if (t >= restart_at) {
        if (i == kRestarted && (e.reasons & kReasonHello) && e.restart) run.hello_seen = true;
        if (i != kRestarted && (e.reasons & kReasonAnswer)) run.answered.insert(e.sender);
      }
    }
    for (std::size_t i = 0; i < team.size(); ++i) world.walk(i, out[i].target, dt);
    bool same = true;
    for (const AgentOutput& o : out) same = same && o.team_roles == out[0].team_roles;
    if (t > restart_at && same && agreed_again_at < 0) agreed_again_at = t;
    if (!same && agreed_again_at >= 0 && t < agreed_again_at + 1.0) agreed_again_at = -1.0;
    for (const TeamEvent& e : sent)
      for (std::size_t i = 0; i < team.size(); ++i)
        if (static_cast<RobotId>(i + 1) != e.sender) team[i].on_event(e);
  }
  if (agreed_again_at > 0) run.agreed_again_after = agreed_again_at - restart_at;
  return run;
}

}  // namespace

TEST_CASE("event mode: a restarted agent says hello and every teammate answers") {
  const RestartRun run = run_restart(CoordinationMode::event);
  CHECK(run.hello_seen);
  CHECK(run.answered.size() == static_cast<std::size_t>(kTeam - 1));
}

TEST_CASE("tacit: a restarted agent's restart record - no answers - the team agrees again") {
  const RestartRun run = run_restart(CoordinationMode::tacit);
  CHECK(run.hello_seen);        // its first event voids its old records everywhere
  CHECK(run.answered.empty());  // the relays bring it the team's records, no round of answers
  REQUIRE(run.agreed_again_after > 0);
  // Its restart record is used once committed (AgentParams::commit_delay on a lossless radio).
  // The relays bring it only the newest record of each teammate: until that one is committed too
  // (up to the commit delay after it was sent) the others still use an older one it never saw.
  CHECK(run.agreed_again_after <= AgentParams{}.commit_delay + 2.0);
}

TEST_CASE("agents started together send one hello each and no answers") {
  auto team = make_team(CoordinationMode::event);
  std::vector<TeamEvent> sent;
  for (int tick = 0; tick < 30; ++tick) {
    const double t = tick / 30.0;
    std::vector<TeamEvent> now_sent;
    for (std::size_t i = 0; i < team.size(); ++i) {
      PerceptionFrame f;
      f.time = t;
      f.external_pose = ExternalPose{start_pose(static_cast<RobotId>(i + 1)), 1.0};
      const AgentOutput o = team[i].tick(t, f, GameState::playing, 0);
      if (!o.event_to_send) continue;
      team[i].on_event_sent(*o.event_to_send, true, t);
      now_sent.push_back(*o.event_to_send);
    }
    for (const TeamEvent& e : now_sent)
      for (std::size_t i = 0; i < team.size(); ++i)
        if (static_cast<RobotId>(i + 1) != e.sender) team[i].on_event(e);
    sent.insert(sent.end(), now_sent.begin(), now_sent.end());
  }
  int hellos = 0, answers = 0;
  for (const TeamEvent& e : sent) {
    hellos += (e.reasons & kReasonHello) ? 1 : 0;
    answers += (e.reasons & kReasonAnswer) ? 1 : 0;
  }
  CHECK(hellos == kTeam);
  CHECK(answers == 0);
}

TEST_CASE("perceive runs Psi only: role, assignment, counters and events wait for the tick") {
  auto team = make_team(CoordinationMode::event);
  TestWorld world({0.0, 0.0});
  TeamAgent& a = team[3];
  const AgentOutput first = a.tick(0.0, world.frame_for(3, 0.0), GameState::playing, 0);
  REQUIRE(first.role != kNoRole);
  const AgentCounters before = a.counters();
  const TeamAssignment assignment = a.assignment();
  // The robot is moved (external pose) and a teammate's event arrives between two ticks.
  world.poses[3].position += Vec2{0.3, 0.0};
  TeamEvent e;
  e.sender = 1;
  e.stamp = 0.02;
  e.pose = world.poses[0];
  a.on_event(e);
  a.perceive(world.frame_for(3, 1.0 / 30.0));
  CHECK(a.local_model().self.pose.position.x == Approx(world.poses[3].position.x));
  CHECK(a.local_model().time == Approx(1.0 / 30.0));
  CHECK(a.counters().events_applied == before.events_applied);  // waits for the tick
  CHECK(a.counters().sends_wanted == before.sends_wanted);
  CHECK(a.assignment().agents.size() == assignment.agents.size());
  for (std::size_t i = 0; i < assignment.agents.size(); ++i) {
    CHECK(a.assignment().agents[i].role == assignment.agents[i].role);
    CHECK(a.assignment().agents[i].target == assignment.agents[i].target);
  }
  a.tick(2.0 / 30.0, world.frame_for(3, 2.0 / 30.0), GameState::playing, 0);
  CHECK(a.counters().events_applied == before.events_applied + 1);
}

namespace {

/// The next event of scripted robot `r` (of a team of 3) at `t`, standing at `pose`: numbered by
/// `counters` (advanced), its first event (t < 1 s) a restart record.
TeamEvent scripted_event(std::span<std::uint8_t> counters, RobotId r, double t, Pose2 pose) {
  TeamEvent e;
  e.sender = r;
  e.counter = counters[r - 1];
  counters[r - 1] = static_cast<std::uint8_t>((counters[r - 1] + 1) % kRecordCounterModulo);
  e.stamp = t;
  e.game_state = GameState::playing;
  e.pose = pose;
  e.pose_confidence = 1.0;
  e.restart = e.counter == 0 && t < 1.0;
  return e;
}

/// Robot 1 of a team of 3 in mode tacit; robots 2 and 3 are scripted: each sends an event every
/// second from its start pose, acking robot 1's newest record. Half a second after robot 1's
/// first send past t = 8 s, robot 3's event acks the record before it (it lost it) and reports
/// the role robot 1's assignment gives robot 3 (`same_role`) or another one.
struct UrgentRun {
  bool sent_at_once = false;  ///< robot 1 sent within 0.1 s of robot 3's event
  bool repair_reason = false;
  std::uint64_t urgent_repairs = 0;
};

/// Robot 1 of a team of 3 in mode tacit at its start pose.
AgentConfig robot_1_of_3() {
  AgentConfig c;
  c.robot = 1;
  c.team_size = 3;
  c.mode = CoordinationMode::tacit;
  c.initial_pose = start_pose(1);
  return c;
}

UrgentRun run_urgent(bool same_role, double urgent_repair = 1.0) {
  AgentConfig c = robot_1_of_3();
  c.params.urgent_repair = urgent_repair;
  TeamAgent agent(c, 77);
  TestWorld world({0.0, 0.0});
  const double dt = 1.0 / 30.0;
  std::array<std::uint8_t, 3> counters{0, 0, 0};  // robots 2 and 3: their next event number
  std::optional<TeamEvent> own;                   // robot 1's newest record
  std::vector<std::pair<RobotId, RoleId>> roles;
  double lost_at = -1.0;   // stamp of robot 1's record robot 3 lost
  double shown_at = -1.0;  // when robot 3's event showed the lack
  UrgentRun run;
  const auto scripted = [&](RobotId r, double t, bool lacks) {
    TeamEvent e = scripted_event(counters, r, t, start_pose(r));
    const std::uint8_t held = own ? own->counter : kNoRecord;
    const std::uint8_t before =
        static_cast<std::uint8_t>((held + kRecordCounterModulo - 1) % kRecordCounterModulo);
    e.acks = {
        lacks ? before : held,
        static_cast<std::uint8_t>((counters[1] + kRecordCounterModulo - 1) % kRecordCounterModulo),
        static_cast<std::uint8_t>((counters[2] + kRecordCounterModulo - 1) % kRecordCounterModulo)};
    e.role = kNoRole;
    for (const auto& [robot, role] : roles)
      if (robot == r) e.role = role;
    if (lacks && !same_role)
      e.role = e.role == to_role_id(Role::striker) ? to_role_id(Role::defender1)
                                                   : to_role_id(Role::striker);
    agent.on_event(quantize_event(e));
  };
  for (int tick = 0; tick * dt <= 12.0; ++tick) {
    const double t = tick * dt;
    const AgentOutput o = agent.tick(t, world.frame_for(0, t), GameState::playing, 0);
    roles = o.team_roles;
    if (o.event_to_send) {
      const TeamEvent e = quantize_event(*o.event_to_send);
      agent.on_event_sent(e, true, t);
      own = e;
      if (shown_at >= 0 && t - shown_at <= 0.1 + 1e-9) {
        run.sent_at_once = true;
        run.repair_reason = (e.reasons & kReasonRepair) != 0;
      }
      if (lost_at < 0 && t > 8.0) lost_at = t;
    }
    if (tick % 30 == 10) scripted(2, t, false);
    const bool show = lost_at >= 0 && shown_at < 0 && t >= lost_at + 0.5;
    if (show) shown_at = t;
    if (tick % 30 == 20 || show) scripted(3, t, show || (lost_at >= 0 && shown_at >= 0));
  }
  run.urgent_repairs = agent.counters().urgent_repairs;
  return run;
}

}  // namespace

TEST_CASE("tacit: a teammate that lost an own record and plays another role is repaired at once") {
  const UrgentRun other_role = run_urgent(false);
  CHECK(other_role.sent_at_once);  // a priority send in the next ticks, not the next paced one
  CHECK(other_role.repair_reason);
  CHECK(other_role.urgent_repairs >= 1);
  // The same loss with the role robot 1 gives it: the repair waits for the next paced send.
  const UrgentRun same_role = run_urgent(true);
  CHECK_FALSE(same_role.sent_at_once);
  CHECK(same_role.urgent_repairs == 0);
  // Off: never at once.
  const UrgentRun off = run_urgent(false, 0.0);
  CHECK_FALSE(off.sent_at_once);
  CHECK(off.urgent_repairs == 0);
}

namespace {

/// Robot 1 of a team of 3 in mode tacit; robots 2 and 3 are scripted, each sending an event every
/// second from its start pose and acking every record it holds. Robot 2 reports defender1, and at
/// about 8.3 s the striker role (`striker_record`) or defender1 again; robot 3 lost that record:
/// its next event (0.33 s later) acks robot 2's record before it. Robot 1 holds the record.
struct RelayRun {
  bool sent_at_once = false;  ///< robot 1 sent within 0.1 s of robot 3's event ...
  bool relayed = false;       ///< ... relaying robot 2's lost record
  std::uint64_t urgent_relays = 0;
};

RelayRun run_relay(bool striker_record, double urgent_relay) {
  AgentConfig c = robot_1_of_3();
  c.params.urgent_relay = urgent_relay;
  TeamAgent agent(c, 77);
  TestWorld world({0.0, 0.0});
  const double dt = 1.0 / 30.0;
  std::array<std::uint8_t, 3> counters{0, 0, 0};  // robots 2 and 3: their next event number
  std::optional<TeamEvent> own;                   // robot 1's newest record
  const auto last = [&](RobotId r) {
    return static_cast<std::uint8_t>((counters[r - 1] + kRecordCounterModulo - 1) %
                                     kRecordCounterModulo);
  };
  int lost = -1;           // counter of robot 2's record robot 3 lost
  double shown_at = -1.0;  // when robot 3's event showed the lack
  RelayRun run;
  for (int tick = 0; tick * dt <= 10.0; ++tick) {
    const double t = tick * dt;
    const AgentOutput o = agent.tick(t, world.frame_for(0, t), GameState::playing, 0);
    if (o.event_to_send) {
      const TeamEvent e = quantize_event(*o.event_to_send);
      agent.on_event_sent(e, true, t);
      own = e;
      if (shown_at >= 0 && t - shown_at <= 0.1 + 1e-9) {
        run.sent_at_once = true;
        for (const SharedRecord& r : e.relays)
          run.relayed = run.relayed || (r.origin == 2 && r.counter == lost);
      }
    }
    const std::uint8_t held_own = own ? own->counter : kNoRecord;
    if (tick % 30 == 10) {
      TeamEvent e = scripted_event(counters, 2, t, start_pose(2));
      e.role = to_role_id(Role::defender1);
      if (lost < 0 && t > 8.0) {
        lost = e.counter;
        if (striker_record) e.role = to_role_id(Role::striker);
      }
      e.acks = {held_own, e.counter, last(3)};
      agent.on_event(quantize_event(e));
    }
    if (tick % 30 == 20) {
      TeamEvent e = scripted_event(counters, 3, t, start_pose(3));
      const bool lacks = lost >= 0 && shown_at < 0;
      if (lacks) shown_at = t;
      e.role = to_role_id(Role::jolly);
      e.acks = {held_own, lacks ? static_cast<std::uint8_t>(lost - 1) : last(2), e.counter};
      agent.on_event(quantize_event(e));
    }
  }
  run.urgent_relays = agent.counters().urgent_relays;
  return run;
}

}  // namespace

TEST_CASE("tacit urgent_relay: a teammate that lost another's striker record gets it at once") {
  const RelayRun on = run_relay(true, 1.0);
  CHECK(on.sent_at_once);  // robot 1 is the first relayer (neither robot 2 nor robot 3)
  CHECK(on.relayed);
  CHECK(on.urgent_relays >= 1);
  // A record that neither holds nor leaves the striker role waits for the next paced send.
  const RelayRun defender = run_relay(false, 1.0);
  CHECK_FALSE(defender.sent_at_once);
  CHECK(defender.urgent_relays == 0);
  // On by default; off, the same loss waits too.
  CHECK(AgentParams{}.urgent_relay == 1.0);
  const RelayRun off = run_relay(true, 0.0);
  CHECK_FALSE(off.sent_at_once);
  CHECK(off.urgent_relays == 0);
  AgentParams bad;
  bad.urgent_relay = 0.5;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
}

namespace {

/// Robot 2 of a team of 5 in mode tacit; robots 1, 3, 4 and 5 are scripted, each sending an event
/// every second and acking every record it holds. Robot 3 takes the striker role at about 8.2 s;
/// robot 5 lost that record: its next event (0.5 s later) acks robot 3's record before it. The
/// turns after robot 5's event: robot 1 (the lowest number other than 3 and 5) at 0.05 s, robot 2
/// repair_stagger (0.1 s) later. With `robot_1_relays`, robot 1 sends 2 ticks after robot 5's
/// event, as the first relayer does.
struct RelayOrderRun {
  int ticks_to_send = -1;  ///< robot 2's first send after robot 5's event, in ticks
  bool relayed = false;    ///< that send relays robot 3's lost record
  std::uint64_t urgent_relays = 0;
};

RelayOrderRun run_relay_order(bool robot_1_relays) {
  AgentConfig c;
  c.robot = 2;
  c.team_size = 5;
  c.mode = CoordinationMode::tacit;
  c.initial_pose = start_pose(2);
  TeamAgent agent(c, 77);
  TestWorld world({0.0, 0.0});
  const double dt = 1.0 / 30.0;
  std::array<std::uint8_t, 5> counters{0, 0, 0, 0, 0};  // each robot's next event number
  std::optional<TeamEvent> own;                         // robot 2's newest record
  const auto last = [&](RobotId r) {
    return static_cast<std::uint8_t>((counters[r - 1] + kRecordCounterModulo - 1) %
                                     kRecordCounterModulo);
  };
  int lost = -1;      // counter of robot 3's record robot 5 lost
  int shown_at = -1;  // the tick of robot 5's event that showed the lack
  RelayOrderRun run;
  const auto scripted = [&](RobotId r, double t, RoleId role) {
    TeamEvent e = scripted_event(counters, r, t, start_pose(r));
    e.role = role;
    e.acks = {last(1), own ? own->counter : kNoRecord, last(3), last(4), last(5)};
    return e;
  };
  for (int tick = 0; tick * dt <= 10.0; ++tick) {
    const double t = tick * dt;
    const AgentOutput o = agent.tick(t, world.frame_for(1, t), GameState::playing, 0);
    if (o.event_to_send) {
      const TeamEvent e = quantize_event(*o.event_to_send);
      agent.on_event_sent(e, true, t);
      own = e;
      if (shown_at >= 0 && run.ticks_to_send < 0) {
        run.ticks_to_send = tick - shown_at;
        for (const SharedRecord& r : e.relays)
          run.relayed = run.relayed || (r.origin == 3 && r.counter == lost);
      }
    }
    if (tick % 30 == 5) {
      const bool claim = lost < 0 && t > 8.0;
      TeamEvent e = scripted(3, t, to_role_id(claim ? Role::striker : Role::defender1));
      if (claim) lost = e.counter;
      agent.on_event(quantize_event(e));
    }
    if (tick % 30 == 10) agent.on_event(quantize_event(scripted(4, t, to_role_id(Role::jolly))));
    if (tick % 30 == 20) {
      TeamEvent e = scripted(5, t, to_role_id(Role::defender2));
      if (lost >= 0 && shown_at < 0) {
        shown_at = tick;
        e.acks[2] = static_cast<std::uint8_t>(lost - 1);
      }
      agent.on_event(quantize_event(e));
    }
    const bool relay_tick = robot_1_relays && shown_at >= 0 && tick == shown_at + 2;
    if (tick % 30 == 0 || relay_tick)
      agent.on_event(quantize_event(scripted(1, t, to_role_id(Role::goalie))));
  }
  run.urgent_relays = agent.counters().urgent_relays;
  return run;
}

}  // namespace

TEST_CASE("tacit urgent_relay: the lowest number relays first, the next one stagger later") {
  // Robot 1 silent: robot 2's turn is 0.05 + 0.1 s after robot 5's event, the first tick at or
  // after it is the 5th (turns from robot 3 + 1 on would make robot 2 third: 0.25 s, tick 8).
  const RelayOrderRun alone = run_relay_order(false);
  CHECK(alone.ticks_to_send == 5);
  CHECK(alone.relayed);
  CHECK(alone.urgent_relays == 1);
  // Robot 1 sent first (a packet newer than robot 5's event carried the relay): robot 2 stands
  // down, nothing in the turns of the first three relayers (0.25 s, 8 ticks), no urgent relay.
  const RelayOrderRun after_robot_1 = run_relay_order(true);
  CHECK((after_robot_1.ticks_to_send < 0 || after_robot_1.ticks_to_send > 8));
  CHECK(after_robot_1.urgent_relays == 0);
}

TEST_CASE("tacit: until the records report the loss the team assumes assumed_loss") {
  for (double assumed : {0.0, 0.06, 0.2, 0.8}) {
    AgentConfig c;
    c.robot = 1;
    c.team_size = 2;
    c.mode = CoordinationMode::tacit;
    c.params.assumed_loss = assumed;
    TeamAgent agent(c, 7);
    PerceptionFrame f;
    f.time = 0.0;
    f.external_pose = ExternalPose{start_pose(1), 1.0};
    const AgentOutput o = agent.tick(0.0, f, GameState::playing, 0);
    INFO("assumed " << assumed);
    CHECK(agent.team_loss() == assumed);
    const double d = c.params.commit_delay + c.params.commit_delay_per_loss * assumed;
    CHECK(agent.commit_delay() == Approx(d));
    // D_s = 0.6 + 4 L + 20 L², at most D: 0.6, 0.912, 2.2 s, and at 80 % D (12.1 s, not 16.6).
    const double d_s = c.params.striker_commit_delay +
                       c.params.striker_commit_delay_per_loss * assumed +
                       c.params.striker_commit_delay_per_loss_squared * assumed * assumed;
    CHECK(agent.striker_commit_delay() == Approx(std::min(d, d_s)));
    if (assumed == 0.8) CHECK(agent.striker_commit_delay() == Approx(12.1));
    if (assumed == 0.2) CHECK(agent.striker_commit_delay() == Approx(2.2));
    REQUIRE(o.event_to_send);
    CHECK(o.event_to_send->loss == assumed);  // its record reports it until the path measures
  }
  AgentConfig bad;
  bad.params.assumed_loss = 1.01;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
}

namespace {

/// Robot 2 of a team of 3 in mode tacit (robot 1 the goalie, robot 3 a field player) sees the
/// ball 3 m away; robots 1 and 3 are scripted, one event a second each, robot 3 standing at the
/// ball and reporting the striker role. At t = 6 s robot 3's event reports it fallen (the release
/// a striker sends when it falls). Returns how long after that event robot 2 holds the striker
/// role (infinity: not within 4 s), and whether it held it before.
struct FallRun {
  double taken_after = std::numeric_limits<double>::infinity();
  bool striker_before = false;
};

FallRun run_striker_falls(double out_delay) {
  AgentConfig c;
  c.robot = 2;
  c.team_size = 3;
  c.mode = CoordinationMode::tacit;
  c.initial_pose = {{-3.0, 0.0}, 0.0};
  c.params.striker_out_delay = out_delay;
  TeamAgent agent(c, 78);
  TestWorld world({0.0, 0.0});
  world.poses[1] = c.initial_pose;
  const double dt = 1.0 / 30.0;
  std::array<std::uint8_t, 3> counters{0, 0, 0};
  const auto scripted = [&](RobotId r, double t, bool fallen) {
    TeamEvent e =
        scripted_event(counters, r, t, r == 1 ? Pose2{{-4.3, 0.0}, 0.0} : Pose2{{-0.3, 0.0}, 0.0});
    e.role = to_role_id(r == 1 ? Role::goalie : Role::striker);
    e.fallen = fallen;
    e.ball_valid = true;
    e.ball_position = world.ball;
    e.ball_confidence = 1.0;
    agent.on_event(quantize_event(e));
  };
  FallRun run;
  double fell_at = -1.0;
  for (int tick = 0; tick * dt <= 10.0; ++tick) {
    const double t = tick * dt;
    if (tick % 30 == 0) scripted(1, t, false);
    if (tick % 30 == 15) {
      const bool falls = fell_at < 0 && t >= 6.0;
      if (falls) fell_at = t;
      scripted(3, t, fell_at >= 0);
    }
    const AgentOutput o = agent.tick(t, world.frame_for(1, t), GameState::playing, 0);
    if (o.event_to_send) agent.on_event_sent(quantize_event(*o.event_to_send), true, t);
    const bool striker = o.role == to_role_id(Role::striker);
    if (fell_at < 0 && t > 4.0) run.striker_before = run.striker_before || striker;
    if (fell_at >= 0 && striker) {
      run.taken_after = t - fell_at;
      break;
    }
  }
  return run;
}

}  // namespace

TEST_CASE("tacit: a striker that says it fell is replaced after the out delay, not after D_s") {
  const FallRun at_once = run_striker_falls(0.0);
  CHECK_FALSE(at_once.striker_before);
  CHECK(at_once.taken_after <= 1e-9);  // the tick that applies the event
  // The default: the fall counts striker_out_delay after its stamp, on every robot that has the
  // record by then (the first tick at or after it).
  AgentParams defaults;
  const FallRun common = run_striker_falls(defaults.striker_out_delay);
  CHECK_FALSE(common.striker_before);
  CHECK(common.taken_after >= defaults.striker_out_delay - 1e-9);
  CHECK(common.taken_after <= defaults.striker_out_delay + 1.0 / 30.0 + 1e-9);
  // With the fall committed like any record (an out delay >= D_s): D_s later. The team assumes
  // L = 1/15 this early: D_s = 0.6 + 4 L + 20 L² = 0.956 s.
  const double l = defaults.assumed_loss;
  const double d_s = defaults.striker_commit_delay + defaults.striker_commit_delay_per_loss * l +
                     defaults.striker_commit_delay_per_loss_squared * l * l;
  REQUIRE(d_s == Approx(0.6 + 4.0 / 15.0 + 20.0 / 225.0));
  const FallRun later = run_striker_falls(10.0);
  CHECK_FALSE(later.striker_before);
  CHECK(later.taken_after >= d_s - 1e-9);
  CHECK(later.taken_after <= d_s + 1.0 / 30.0 + 1e-9);
  AgentParams bad;
  bad.striker_out_delay = -0.1;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
  bad = AgentParams{};
  bad.striker_commit_delay_per_loss_squared = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
}
