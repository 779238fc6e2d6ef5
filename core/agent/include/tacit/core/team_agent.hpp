#pragma once
// TeamAgent: the whole per-robot pipeline of the paper in one pure object, run every tick by the
// simulator (examples/soccer) and by the daemon (services/tacitd) alike:
//
//   LM_t    = Ψ(LM_{t−1}, I)                 LocalModelEstimator::update
//   TLM_j,t = δ(TLM_j,t−1, e)                update_teammate_model (every teammate, every tick)
//   DWM_t   = f(TLM_1..TLM_{n−1}, LM_t)      merge_world_model
//   nodes   = V(DWM_t)                       point_voronoi / elliptical_line_voronoi
//   UEM, W, Φ                                coordinate (context, tasks, filter, UEM, W, Φ)
//   send?   event policy + budget manager    EventPolicy / FixedRatePolicy + BudgetManager
//
// No I/O, no threads, no clock: time is the `now` argument (match seconds), randomness comes from
// the seed. The caller moves bytes: it decodes received packets into on_event(), and encodes and
// publishes AgentOutput::event_to_send, reporting the outcome with on_event_sent().
//
// Consistent inputs (modes tacit and perfect): every robot coordinates on what *all* robots know:
//  - itself as the teammates model it (δ applied to its own sent events: pose, ball, obstacles)
//    instead of its private LM;
//  - every teammate predicted from that teammate's own events alone (toward the walk target it
//    reported), not toward the target this robot computes for it;
//  - persistence from the roles reported in events.
// Robots that heard the same events then compute bit-identical DWMs and the same assignment.
// Its own behaviour (how it walks, the ball it plays) still uses its LM; the event policy keeps
// the shared model within thresholds of the LM. Where it walks: in mode perfect the target of
// its task in the shared DWM; in mode tacit (ModeTraits::local_targets) the target of the same
// task computed on its private DWM (LM merged with the teammate models), moved by the same
// refinement offset toward V's node — the role is shared, the place is fresh.
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "tacit/core/asymmetric_site.hpp"
#include "tacit/core/budget.hpp"
#include "tacit/core/coordinate.hpp"
#include "tacit/core/coordination_mode.hpp"
#include "tacit/core/elvd.hpp"
#include "tacit/core/event_policy.hpp"
#include "tacit/core/local_model.hpp"
#include "tacit/core/point_voronoi.hpp"
#include "tacit/core/rng.hpp"
#include "tacit/core/teammate_model.hpp"
#include "tacit/core/world_merge.hpp"

namespace tacit {

/// Every parameter of one agent (one documented struct; each part documents its own fields).
struct AgentParams {
  LocalModelParams local;           ///< Ψ
  TeammateModelParams teammate;     ///< δ
  MergeParams merge;                ///< f
  CoordinationParams coordination;  ///< context, tasks, UEM, W, filter
  EventParams events;               ///< event policy
  /// Length f (m) of an opponent's area of interest: the second focus of its ELVD site lies this
  /// far along its heading. (An NAO covers about 1 m in 4 s.)
  double area_of_interest = 1.0;
  /// DWM obstacles below this confidence are not sites of V (nor of W).
  double min_site_confidence = 0.2;
  /// Trace ELVD bisectors (for pictures; the nodes do not depend on it).
  bool trace_bisectors = false;
  /// Untraced ELVD: complete the seeds' nodes with the parity certificate (ElvdOptions::
  /// certify_nodes). The seeds alone miss 5-25 % of the nodes on dense scenes; certified, about 1
  /// in 1000, at 1.1-1.5x the seeds' cost for up to 20 opponents (docs/geometry.md).
  bool certify_elvd_nodes = true;
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

struct AgentConfig {
  RobotId robot = 1;  ///< 1..team_size
  std::uint16_t team = 0;
  int team_size = 7;  ///< robots 1..team_size are the team
  CoordinationMode mode = CoordinationMode::event_elvd;
  double match_duration = 1200.0;  ///< s of play the budget must last
  int team_budget = 1200;          ///< packets per team per match
  BudgetSharing budget_sharing = BudgetSharing::per_robot;
  Pose2 initial_pose;  ///< where the robot starts (the particle filter starts around it)
  AgentParams params;
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

struct AgentOutput {
  RoleId role = kNoRole;                   ///< role this robot assigned itself
  Vec2 target;                             ///< where it should go
  std::optional<TeamEvent> event_to_send;  ///< publish it, then call on_event_sent()
  /// The role this robot computed for every team member (ascending robot id).
  std::vector<std::pair<RobotId, RoleId>> team_roles;
};

/// What happened to input, cumulative.
struct AgentCounters {
  std::uint64_t events_received = 0;
  std::uint64_t events_applied = 0;
  std::uint64_t events_stale = 0;    ///< older than one already applied
  std::uint64_t events_invalid = 0;  ///< wrong sender, non-finite values, ...
  std::uint64_t sends_wanted = 0;    ///< ticks where the policy wanted to send
  std::uint64_t sends_held_by_budget = 0;
  std::uint64_t sends_accepted = 0;       ///< on_event_sent(accepted = true)
  std::uint64_t sends_refused = 0;        ///< on_event_sent(accepted = false)
  std::uint64_t coordination_errors = 0;  ///< coordinate() threw (kept the previous assignment)
};

class TeamAgent {
 public:
  /// Throws std::invalid_argument on an invalid config.
  TeamAgent(const AgentConfig& config, std::uint64_t seed);

  /// A decoded event received from a teammate; applied at the next tick (δ). Events from
  /// ourselves or from robots outside 1..team_size are counted invalid and ignored.
  /// Rejoin: an agent of an event-based mode starts with kReasonHello latched (its first event
  /// says "I know nothing of you"); a teammate's hello stamped after this agent's last accepted
  /// send latches kReasonAnswer, so a restarted robot hears everyone's state within one round.
  void on_event(const TeamEvent& event);

  /// One tick at match time `now` (non-decreasing): Ψ, δ, f, V, UEM/W/Φ, event decision.
  /// `team_packets_used` is the team's usage as this robot knows it (shaper or GameController).
  AgentOutput tick(double now, const PerceptionFrame& frame, GameState game_state,
                   int team_packets_used);

  /// Ψ alone, for the frames between two ticks when perception runs faster than coordination
  /// (the simulator's cognition rate, docs/simulator.md): the local model integrates `frame`;
  /// role, target, DWM, assignment and the event policy stay as the last tick left them, and
  /// received events wait for the next tick. Same input checks as tick().
  void perceive(const PerceptionFrame& frame);

  /// Outcome of publishing AgentOutput::event_to_send: accepted = the network took it.
  /// `event` is the event as the teammates decode it — decode_event() of the payload sent, or
  /// quantize_event() — not the one tick() returned: this robot's "self as seen" must be built
  /// from exactly what its teammates hold (the codec rounds positions to millimetres and the stamp
  /// to 10 ms), or near a tie of the utilities the sender alone computes another assignment.
  void on_event_sent(const TeamEvent& event, bool accepted, double now);

  /// The robot may have missed teammates' events (e.g. its radio was silent for seconds): its
  /// next event carries kReasonHello and every teammate that has not sent since answers with its
  /// state. No effect in the fixed-rate and every-tick modes.
  void request_team_state() {
    if (exchanges_hellos()) event_policy_.raise(kReasonHello);
  }
  /// Whether this mode exchanges hellos (event-based modes): request_team_state() has an effect.
  bool exchanges_hellos() const { return !traits_.every_tick && !traits_.fixed_rate; }

  /// After a restart mid-match: the packets this robot had already sent (BudgetManager::resume).
  void resume_own_sends(int own_sent) { budget_.resume(own_sent); }

  const AgentConfig& config() const { return config_; }
  const LocalModel& local_model() const { return estimator_.model(); }
  const DistributedWorldModel& world() const { return dwm_; }
  const TeamAssignment& assignment() const { return assignment_; }
  std::span<const TeammateModel> teammates() const { return teammates_; }
  const TeammateModel& self_as_seen() const { return self_as_seen_.model(); }
  /// V's output of the last tick (empty for modes without V).
  std::span<const Vec2> nodes() const { return nodes_; }
  std::span<const AsymmetricSite> sites() const { return sites_; }
  const PointVoronoi& point_voronoi_diagram() const { return pvd_; }
  const Elvd& elvd_diagram() const { return elvd_; }
  const AgentCounters& counters() const { return counters_; }
  const PerceptionRejects& perception_rejects() const { return estimator_.rejects(); }

 private:
  TeammatePrediction hint_for(RobotId robot) const;
  void update_position_generator(const DistributedWorldModel& dwm);
  /// local_targets: the target of `mine`'s task on the private DWM (see the file comment).
  Vec2 local_target(const LocalModel& lm, const AgentAssignment& mine) const;
  TeamEvent make_event(double now, GameState game_state, std::uint16_t reasons) const;

  AgentConfig config_;
  ModeTraits traits_;
  Rng rng_;
  LocalModelEstimator estimator_;
  std::vector<TeammateModel> teammates_;         ///< robots 1..N except self, ascending
  std::vector<std::vector<TeamEvent>> pending_;  ///< per teammate slot
  SelfAsSeen self_as_seen_;
  DistributedWorldModel dwm_;
  std::vector<AsymmetricSite> sites_;
  std::vector<Vec2> nodes_;
  PointVoronoi pvd_;
  Elvd elvd_;
  TeamAssignment assignment_;
  PersistenceState persistence_;
  EventPolicy event_policy_;
  std::optional<FixedRatePolicy> fixed_rate_;
  BudgetManager budget_;
  AgentCounters counters_;
  RoleId role_ = kNoRole;
  Vec2 target_;
  bool have_assignment_ = false;
  double last_accepted_send_ = kNever;  ///< match time of the last event the network took
};

}  // namespace tacit
