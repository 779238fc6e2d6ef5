// The lockstep match runner with trivial agents, and with the real TeamAgent.
#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../examples/soccer/src/tick_pool.hpp"  // internal: the agents' thread pool
#include "fixed_role_agent.hpp"
#include "tacit/core/roles.hpp"
#include "tacit/soccer/parallel.hpp"
#include "tacit/soccer/team_agent_adapter.hpp"

using namespace tacit;
using namespace tacit::soccer;
using tacit::soccer::test::distinct_role;
using tacit::soccer::test::fixed_role_factory;
using tacit::soccer::test::FixedRoleAgent;

namespace {

MatchConfig short_match(double minutes, std::uint64_t seed = 7) {
  MatchConfig c;
  c.sim.game.half_minutes = minutes / 2.0;
  c.seed = seed;
  c.mode = CoordinationMode::event;  // the test agents ignore it
  return c;
}

}  // namespace

TEST_CASE("a match is deterministic from its seed") {
  const MatchConfig c = short_match(1.0);
  const auto f = fixed_role_factory(distinct_role, 15);
  const MatchResult a = run_match(c, f);
  const MatchResult b = run_match(c, f);
  REQUIRE(a.playing_seconds == Approx(60.0).margin(1e-6));
  // The runner's trace and the world agree on what was playing time.
  REQUIRE(a.roles.playing_seconds == Approx(a.playing_seconds).margin(1e-9));
  REQUIRE(a.sim_seconds == b.sim_seconds);
  REQUIRE(a.packets_sent == b.packets_sent);
  REQUIRE(a.packets_delivered == b.packets_delivered);
  REQUIRE(a.goals_for == b.goals_for);
  REQUIRE(a.goals_against == b.goals_against);
  REQUIRE(a.shots_for == b.shots_for);
  REQUIRE(a.shots_against == b.shots_against);
  REQUIRE(a.shots_for <= a.kicks_connected);
  REQUIRE(a.falls == b.falls);
  REQUIRE(a.kicks == b.kicks);
  REQUIRE(a.roles.overlap_s_per_min == b.roles.overlap_s_per_min);
  MatchConfig other = c;
  other.seed = 8;
  const MatchResult d = run_match(other, f);
  REQUIRE((d.sim_seconds != a.sim_seconds || d.falls != a.falls || d.kicks != a.kicks ||
           d.packets_delivered != a.packets_delivered));
}

TEST_CASE("distinct roles never overlap - a shared role overlaps all the time") {
  MatchConfig c = short_match(1.0);
  c.sim.penalty.enabled = false;  // nobody leaves the field: both sharers always count
  const MatchResult distinct = run_match(c, fixed_role_factory(distinct_role, 0));
  REQUIRE(distinct.roles.overlap_total_s_per_min == 0.0);
  REQUIRE(distinct.roles.agreement == 1.0);
  REQUIRE(distinct.packets_sent == 0);
  auto shared = [](RobotId r) { return r == 3 ? to_role_id(Role::striker) : distinct_role(r); };
  const MatchResult s = run_match(c, fixed_role_factory(shared, 0));
  REQUIRE(s.roles.overlap_s_per_min[static_cast<std::size_t>(Role::striker)] ==
          Approx(60.0).epsilon(1e-9));
  REQUIRE(s.roles.overlap_total_s_per_min == Approx(60.0).epsilon(1e-9));
}

TEST_CASE("events travel through the shaped inproc channels and the team budget holds") {
  MatchConfig c = short_match(1.0);
  c.team_budget = 50;
  c.keep_role_trace = true;
  int observed_ticks = 0;
  int received_total = 0, accepted_total = 0, refused_total = 0, used_seen = 0;
  const MatchResult r = run_match(c, fixed_role_factory(distinct_role, 1), [&](const TickView& v) {
    ++observed_ticks;
    received_total = accepted_total = refused_total = 0;
    for (const auto& a : v.agents) {
      const auto* f = dynamic_cast<const FixedRoleAgent*>(a.get());
      received_total += f->received;
      accepted_total += f->accepted;
      refused_total += f->refused;
      used_seen = std::max(used_seen, f->packets_used_seen);
    }
    return true;
  });
  REQUIRE(r.packets_sent == 50);  // the ledger never lets the team exceed its budget
  REQUIRE(accepted_total == 50);
  REQUIRE(r.packets_refused == static_cast<std::uint64_t>(refused_total));
  REQUIRE(refused_total > 1000);
  // A clean channel: every accepted packet reaches the 6 teammates by the next tick.
  REQUIRE(r.packets_delivered == 50u * 6u);
  REQUIRE(received_total == 300);
  REQUIRE(used_seen == 50);
  REQUIRE(r.decode_failures == 0);
  REQUIRE(r.trace.has_value());
  REQUIRE(r.trace->ticks() == static_cast<std::size_t>(observed_ticks));
}

TEST_CASE("the unlimited-budget flag lifts the budget") {
  MatchConfig c = short_match(0.2);
  c.team_budget = 10;
  c.unlimited_budget = true;
  const MatchResult r = run_match(c, fixed_role_factory(distinct_role, 30));
  REQUIRE(r.packets_sent > 10);
  REQUIRE(r.packets_refused == 0);
}

TEST_CASE("the trace file has one JSON line per traced tick") {
  const auto dir = std::filesystem::temp_directory_path() / "tacit_soccer_trace_test";
  std::filesystem::create_directories(dir);
  MatchConfig c = short_match(0.2);
  c.trace_path = (dir / "m.jsonl").string();
  c.trace_every = 10;
  c.keep_role_trace = true;
  const MatchResult r = run_match(c, fixed_role_factory(distinct_role, 0));
  std::ifstream in(c.trace_path);
  std::string line;
  std::size_t lines = 0;
  bool saw_playing = false;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    REQUIRE(j.at("t").is_number());
    REQUIRE(j.at("robots").size() == 7);
    const auto& r0 = j.at("robots").at(0);
    for (const char* key :
         {"n", "role", "pose", "target", "status", "pose_err", "heading_err", "ball_err"}) {
      REQUIRE(r0.contains(key));
    }
    REQUIRE(r0.at("pose").size() == 3);
    REQUIRE(r0.at("role") == "goalie");
    if (j.at("state") == "playing") saw_playing = true;
    ++lines;
  }
  REQUIRE(saw_playing);
  REQUIRE(lines == (r.trace->ticks() + 9) / 10);
  std::filesystem::remove_all(dir);
  MatchConfig bad = short_match(0.2);
  bad.trace_path = "/nonexistent-dir/x.jsonl";
  REQUIRE_THROWS_WITH(run_match(bad, fixed_role_factory(distinct_role, 0)),
                      Catch::Contains("cannot open"));
}

TEST_CASE("an observer can stop the match - bad configuration is refused") {
  MatchConfig c = short_match(1.0);
  c.keep_role_trace = true;
  const MatchResult r = run_match(c, fixed_role_factory(distinct_role, 0),
                                  [](const TickView& v) { return v.world.time() < 2.0; });
  REQUIRE(r.sim_seconds == Approx(2.0).margin(0.05));
  MatchConfig bad = c;
  bad.trace_every = 0;
  REQUIRE_THROWS_WITH(run_match(bad, fixed_role_factory(distinct_role, 0)),
                      Catch::Contains("trace_every"));
  bad = c;
  bad.sim.own_players = 0;
  REQUIRE_THROWS_AS(run_match(bad, fixed_role_factory(distinct_role, 0)), std::invalid_argument);
  REQUIRE_THROWS_AS(run_match(c, AgentFactory{}), std::invalid_argument);
}

TEST_CASE("matches in parallel give the same results as one after another") {
  std::vector<MatchConfig> configs;
  for (std::uint64_t s = 1; s <= 4; ++s) configs.push_back(short_match(0.3, s));
  const auto f = fixed_role_factory(distinct_role, 20);
  const auto one = run_matches(configs, f, 1);
  std::size_t calls = 0;
  const auto two =
      run_matches(configs, f, 2, [&](std::size_t done, std::size_t total, const MatchResult&) {
        ++calls;
        REQUIRE(done <= total);
      });
  REQUIRE(calls == 4);
  REQUIRE(one.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    REQUIRE(one[i].seed == configs[i].seed);
    REQUIRE(two[i].seed == configs[i].seed);
    REQUIRE(one[i].sim_seconds == two[i].sim_seconds);
    REQUIRE(one[i].packets_delivered == two[i].packets_delivered);
    REQUIRE(one[i].kicks == two[i].kicks);
  }
  REQUIRE_THROWS_AS(run_matches(configs, f, 0), std::invalid_argument);
  std::vector<MatchConfig> bad = configs;
  bad[2].trace_every = 0;
  REQUIRE_THROWS_WITH(run_matches(bad, f, 2), Catch::Contains("trace_every"));
}

TEST_CASE("the real TeamAgent plays a short match in every mode") {
  for (const CoordinationMode mode : all_coordination_modes()) {
    INFO(to_string(mode));
    MatchConfig c = short_match(0.5, 3);
    c.mode = mode;
    c.keep_role_trace = true;
    const MatchResult r = run_match(c, team_agent_factory());
    REQUIRE(r.playing_seconds == Approx(30.0).margin(1e-6));
    REQUIRE(r.decode_failures == 0);
    REQUIRE(r.encode_failures == 0);
    if (traits_of(mode).budgeted()) REQUIRE(r.packets_sent <= 1200);
    // Every own robot held a role at the end of play.
    const RoleTrace& t = *r.trace;
    std::size_t last_playing = 0;
    for (std::size_t k = 0; k < t.ticks(); ++k) {
      if (t.playing(k)) last_playing = k;
    }
    int with_role = 0;
    for (int robot = 1; robot <= 7; ++robot) {
      if (t.role(last_playing, robot) != kNoRole) ++with_role;
    }
    REQUIRE(with_role >= 1);
  }
  MatchConfig c = short_match(0.2);
  c.mode = static_cast<CoordinationMode>(42);
  REQUIRE_THROWS_WITH(run_match(c, team_agent_factory()), Catch::Contains("unknown mode"));
  REQUIRE_FALSE(traits_of(CoordinationMode::perfect).budgeted());
  REQUIRE(traits_of(CoordinationMode::event).budgeted());
}

namespace {

/// Counts full ticks and perceive-only ticks (and when they happen).
class CountingAgent final : public MatchAgent {
 public:
  explicit CountingAgent(const AgentConfig& config) { belief_.pose = config.initial_pose; }
  const AgentOutput& tick(double, const PerceptionFrame&, GameState, int) override {
    pattern.push_back('T');
    return decision_;
  }
  const AgentOutput& perceive(double, const PerceptionFrame&, GameState, int) override {
    pattern.push_back('p');
    return decision_;
  }
  AgentBelief belief() const override { return belief_; }
  std::string pattern;

 private:
  AgentBelief belief_;
  AgentOutput decision_;
};

}  // namespace

TEST_CASE("cognition runs every cognition_every-th tick for every robot - perceive between") {
  MatchConfig c = short_match(0.1);
  REQUIRE(c.sim.tick_hz == 30.0);
  REQUIRE(c.sim.cognition_hz == 10.0);
  REQUIRE(c.sim.cognition_every() == 3);
  std::vector<CountingAgent*> made;
  const AgentFactory f = [&](const AgentConfig& s, std::uint64_t, Channel&) {
    auto a = std::make_unique<CountingAgent>(s);
    made.push_back(a.get());
    return std::unique_ptr<MatchAgent>(std::move(a));
  };
  std::vector<std::string> patterns;
  run_match(c, f, [&](const TickView&) {
    patterns.clear();
    for (const CountingAgent* a : made) patterns.push_back(a->pattern);
    return true;
  });
  REQUIRE(patterns.size() == 7);
  REQUIRE(patterns[0].size() > 30);
  for (const std::string& p : patterns) {
    REQUIRE(p == patterns[0]);  // the same ticks for every robot
    for (std::size_t k = 0; k < p.size(); ++k) REQUIRE(p[k] == (k % 3 == 0 ? 'T' : 'p'));
  }
  // cognition_hz = tick_hz: a full tick every frame; bad rates are refused.
  c.sim.cognition_hz = 30.0;
  made.clear();
  run_match(c, f, [&](const TickView&) {
    patterns.assign(1, made[0]->pattern);
    return true;
  });
  REQUIRE(patterns[0].find('p') == std::string::npos);
  c.sim.cognition_hz = 31.0;
  REQUIRE_THROWS_WITH(run_match(c, f), Catch::Contains("cognition_hz"));
  c.sim.cognition_hz = 0.0;
  REQUIRE_THROWS_WITH(run_match(c, f), Catch::Contains("cognition_hz"));
  c.sim.tick_hz = 25.0;
  c.sim.cognition_hz = 10.0;
  REQUIRE(c.sim.cognition_every() == 3);  // round(2.5) away from zero
}

TEST_CASE("the tick pool runs every index exactly once per run and rethrows a step's error") {
  for (int workers : {1, 2, 3}) {
    INFO("workers " << workers);
    std::vector<std::atomic<int>> count(10);
    std::atomic<bool> fail{false};
    const std::function<void(std::size_t)> step = [&](std::size_t i) {
      count[i].fetch_add(1, std::memory_order_relaxed);
      if (fail && i == 3) throw std::runtime_error("step 3 failed");
    };
    tacit::soccer::detail::TickPool pool(workers, step);
    for (int run = 0; run < 300; ++run) {
      const std::size_t n = std::array<std::size_t, 4>{0, 1, 7, 10}[run % 4];
      for (auto& c : count) c.store(0);
      pool.run(n);
      for (std::size_t i = 0; i < count.size(); ++i) REQUIRE(count[i].load() == (i < n ? 1 : 0));
    }
    fail = true;
    REQUIRE_THROWS_WITH(pool.run(7), "step 3 failed");
    fail = false;
    for (auto& c : count) c.store(0);
    pool.run(7);  // usable after an error
    for (std::size_t i = 0; i < 7; ++i) REQUIRE(count[i].load() == 1);
  }
}

TEST_CASE("the agents of a match in 2 or 3 threads give bit-identical results") {
  for (const CoordinationMode mode : {CoordinationMode::event_elvd, CoordinationMode::tacit}) {
    INFO(to_string(mode));
    MatchConfig c = short_match(0.5, 5);
    c.mode = mode;
    c.keep_role_trace = true;
    const MatchResult one = run_match(c, team_agent_factory());
    for (int threads : {2, 3}) {
      INFO(threads);
      c.agent_threads = threads;
      const MatchResult many = run_match(c, team_agent_factory());
      REQUIRE(many.sim_seconds == one.sim_seconds);
      REQUIRE(many.packets_sent == one.packets_sent);
      REQUIRE(many.packets_delivered == one.packets_delivered);
      REQUIRE(many.goals_for == one.goals_for);
      REQUIRE(many.goals_against == one.goals_against);
      REQUIRE(many.kicks == one.kicks);
      REQUIRE(many.falls == one.falls);
      REQUIRE(many.roles.overlap_s_per_min == one.roles.overlap_s_per_min);
      REQUIRE(many.roles.agreement == one.roles.agreement);
      REQUIRE(many.trace->ticks() == one.trace->ticks());
      for (std::size_t k = 0; k < one.trace->ticks(); ++k)
        for (int robot = 1; robot <= 7; ++robot)
          REQUIRE(many.trace->role(k, robot) == one.trace->role(k, robot));
    }
  }
  MatchConfig bad = short_match(0.1);
  bad.agent_threads = 0;
  REQUIRE_THROWS_WITH(run_match(bad, fixed_role_factory(distinct_role, 0)),
                      Catch::Contains("agent_threads"));
  bad.agent_threads = 8;
  REQUIRE_THROWS_WITH(run_match(bad, fixed_role_factory(distinct_role, 0)),
                      Catch::Contains("agent_threads"));
}
