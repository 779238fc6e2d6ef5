#pragma once
// One match of our team (tacit agents) against the scripted opponents, in lockstep over
// simulated time. Per tick (dt = 1 / tick_hz):
//   1. the shaped channels are pumped (senders first); every robot, in robot order, receives:
//      its agent's packet path (services/packet_path, the code tacitd runs) takes what reached
//      it, checks and decodes it and hands the events to the agent;
//   2. its PerceptionFrame is built from the true world; agent.tick(now, frame, game state,
//      team packets used so far (the shared ledger, as the GameController reports it)) on a
//      cognition tick (every SimParams::cognition_every()-th tick, the first one included),
//      agent.perceive(...) on the others;
//   3. its behaviour turns role + target + beliefs into a walk / kick command;
//   4. every robot, in robot order, sends: its packet path encodes and publishes the event the
//      agent wants to send on its shaped channel and tells the agent the outcome;
//   5. the roles are recorded (RoleTrace), the optional trace line written;
// then the opponents decide and the world steps. Events published in tick k are received in
// tick k+1 at the earliest (plus the shaper's delay), whatever the robot order.
// Communication: one InprocBus and one ManualClock per match; every robot's inproc channel is
// wrapped in the netem shaper (tacit/netem/shaper.hpp) with one TeamBudgetLedger for the team
// (the GameController's count). Everything is deterministic from MatchConfig::seed.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tacit/core/coordination_mode.hpp"
#include "tacit/core/perception.hpp"
#include "tacit/core/team_agent.hpp"
#include "tacit/core/world_types.hpp"
#include "tacit/packet_path/packet_path.hpp"
#include "tacit/soccer/metrics.hpp"
#include "tacit/soccer/opponents.hpp"
#include "tacit/soccer/shot_outcomes.hpp"
#include "tacit/soccer/sim_params.hpp"
#include "tacit/soccer/snapshot_svg.hpp"
#include "tacit/soccer/world.hpp"
#include "tacit/transport/channel.hpp"

namespace tacit {
struct ShaperProfile;  // tacit/netem/profile.hpp (held by pointer, see MatchConfig)
}

namespace tacit::soccer {

/// The agent's own beliefs the behaviour acts on (and the trace compares with the truth).
struct AgentBelief {
  Pose2 pose;
  bool ball_valid = false;
  Vec2 ball;
  Vec2 ball_velocity;
  /// The robot's own obstacle tracks (its local model: opponents and unknown robots) and the
  /// team as its world model holds it (self included), both valid until the agent's next
  /// tick / perceive; empty for agents without them.
  std::span<const ObstacleBelief> obstacles;
  std::span<const AgentState> team;
};

/// The coordination agent of one robot as the match runner drives it: a TeamAgent behind its
/// packet path (team_agent_adapter.hpp), a daemon elsewhere (the live simulator's remote
/// agents), or a test double.
class MatchAgent {
 public:
  virtual ~MatchAgent() = default;
  /// Step 1: takes and applies the team packets that reached this robot. Default: nothing.
  virtual void receive(double now) { (void)now; }
  /// Step 2 on a cognition tick. The reference stays valid until the next call.
  virtual const AgentOutput& tick(double now, const PerceptionFrame& frame, GameState state,
                                  int team_packets_used) = 0;
  /// Step 2 between two cognition steps (SimParams::cognition_hz below tick_hz): integrate the
  /// perception frame, keep the last role, target and team assignment, send nothing. The
  /// reference stays valid until the next call. Default: a full tick() (agents without a cheaper
  /// path).
  virtual const AgentOutput& perceive(double now, const PerceptionFrame& frame, GameState state,
                                      int team_packets_used) {
    return tick(now, frame, state, team_packets_used);
  }
  /// Step 4: publishes the event the last tick() wants to send. Default: nothing.
  virtual void send(double now) { (void)now; }
  /// Beliefs after the last tick.
  virtual AgentBelief belief() const = 0;
  /// The world as this agent believes it, for snapshot_svg (default: itself and the ball).
  virtual SnapshotScene scene(const FieldDimensions& field) const;
  /// Its packet path's counters, if it has one here (remote agents have theirs elsewhere).
  virtual const PacketPathCounters* packet_counters() const { return nullptr; }
  /// A digest of the shared inputs its auction runs on (the team table), if it has any: robots
  /// with equal digests coordinated on the same inputs (RoleTrace's inputs_agree).
  virtual std::optional<std::uint64_t> inputs_digest() const { return std::nullopt; }
};

/// Creates the agent of one robot. `config` is complete (robot, team, team size, mode, match
/// duration, budget, start pose, the field in its params); `team_channel` is the robot's shaped
/// team channel (it outlives the agent). Throws std::invalid_argument for a config it refuses.
using AgentFactory = std::function<std::unique_ptr<MatchAgent>(
    const AgentConfig& config, std::uint64_t seed, Channel& team_channel)>;

struct MatchConfig {
  SimParams sim;
  CoordinationMode mode = CoordinationMode::event_elvd;
  std::uint64_t seed = 1;
  int team_budget = 1200;  ///< copied into shaper.budget.packets (when the budget is enabled)
  std::uint16_t team = 5;  ///< our team number (SPL team messages: UDP port 10000 + team)
  /// Per-robot radio (tacit/netem/profile.hpp); nullptr: the default profile (clean channel,
  /// SPL limits). Held by pointer so this header does not pull in netem's names.
  std::shared_ptr<const ShaperProfile> shaper;
  /// Run without a packet budget: budget.enabled = false. Modes that send every tick (perfect)
  /// always run without one.
  bool unlimited_budget = false;
  std::string trace_path;        ///< JSON-lines trace file (trace.hpp); empty: none
  int trace_every = 1;           ///< write every n-th tick (>= 1)
  bool keep_role_trace = false;  ///< keep the RoleTrace in MatchResult (tests, tools)
  /// Threads that run the robots' steps 2-3 of a tick (1: the calling thread alone; at most
  /// 7). Results are bit-identical for every value: robot i's step touches only robot i's state.
  int agent_threads = 1;
  /// Throws std::invalid_argument (or ShaperProfileError) naming the first bad field.
  void validate() const;
};

struct MatchResult {
  std::string mode;
  std::uint64_t seed = 0;
  RoleMetrics roles;
  std::uint64_t packets_sent = 0;       ///< counted by the team ledger (GameController)
  std::uint64_t packets_refused = 0;    ///< sends refused (budget, size, queue, discovery hold)
  std::uint64_t packets_delivered = 0;  ///< team events accepted by receivers' packet paths
  std::uint64_t decode_failures = 0;    ///< packets the receivers' packet paths rejected
  std::uint64_t encode_failures = 0;
  int goals_for = 0;
  int goals_against = 0;
  /// Connected kicks that would cross the goal line between the posts (RobotBody::shots), by
  /// our team / by the opponents.
  int shots_for = 0;
  int shots_against = 0;
  /// What became of each shot against (shot_outcomes.hpp).
  ShotOutcomes shots_against_outcomes;
  double sim_seconds = 0.0;
  double playing_seconds = 0.0;
  int falls = 0;      ///< own team
  int penalties = 0;  ///< own team
  int kicks = 0;      ///< own team kick motions
  int kicks_connected = 0;
  double wall_seconds = 0.0;  ///< not deterministic; informative
  std::optional<RoleTrace> trace;
};

/// Read-only view given to a tick observer after step 5 of every tick.
struct TickView {
  const SoccerWorld& world;
  std::span<const std::unique_ptr<MatchAgent>> agents;  ///< index = robot - 1
  std::span<const AgentOutput* const> outputs;          ///< index = robot - 1
  std::span<const OpponentIntent> opponent_intents;
};

/// Called after every tick; returning false ends the match early (the result covers the ticks
/// run so far).
using TickObserver = std::function<bool(const TickView&)>;

/// Runs one match. Throws std::invalid_argument / ShaperProfileError / TransportError on bad
/// configuration, std::runtime_error if the trace file cannot be opened or written, and
/// whatever the agent factory or an agent throws (the simulator itself does not throw once the
/// match runs).
MatchResult run_match(const MatchConfig& config, const AgentFactory& factory,
                      const TickObserver& observer = {});

/// A seed for stream `stream` derived from `seed` (splitmix64 of both): matches of a series use
/// derive_seed(base, match_index), robots derive their own from the match seed.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace tacit::soccer
