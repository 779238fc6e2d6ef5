#pragma once
// TeamAgent: the whole per-robot pipeline of the paper in one pure object, run every tick by the
// simulator (examples/soccer) and by the daemon (services/tacitd) alike, both through the same
// packet path (services/packet_path):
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
// What the auction runs on depends on the mode's CoordinationInputs (coordination_mode.hpp):
//  - private_models (the paper's modes): the own LM for itself, teammates predicted toward the
//    targets this robot computes for them, its own persistence;
//  - shared_events (perfect): itself as the teammates model it (δ applied to its own sent
//    events), every teammate predicted from its own events alone, persistence from the roles
//    reported in events — robots that heard the same events compute bit-identical DWMs;
//  - shared_records (tacit): the same on the team table (team_table.hpp): every robot's newest
//    record, heard directly or through a teammate's relay, each predicted from its stamp in one
//    closed-form step, so the DWM is a function of the table and the time alone. Own events
//    carry acks (which record of each robot this one holds) and relays (the records teammates
//    are known or likely to lack). V and W do not enter this auction (records carry no
//    obstacles); V places the robot instead (below).
// Its own behaviour (how it walks, the ball it plays) still uses its LM; the event policy keeps
// the shared model within thresholds of the LM. Where it walks: in mode perfect the target of its
// task in the shared DWM; in mode tacit (ModeTraits::local_targets) the target of the same task
// computed on its private DWM (LM merged with the teammate models), moved toward the nearest
// node of V on that private DWM — the role is shared, the place is fresh.
#include <algorithm>
#include <array>
#include <cmath>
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
#include "tacit/core/striker.hpp"
#include "tacit/core/team_table.hpp"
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
  /// Mode tacit: who plays the ball (striker.hpp).
  StrikerParams striker;
  /// Mode tacit: s between two own striker events (claims or releases), >= 0.
  double striker_min_interval = 1.0;
  /// Mode tacit sends whenever its fresh state would change the team's decision (check_outcome);
  /// its drift thresholds (these replace events.pose_drift_threshold / ball_drift_threshold) only
  /// keep the team's picture roughly right, and a record older than max_record_age (s) is
  /// renewed so the robot does not fall inactive in its teammates' models while standing still.
  double records_pose_drift = 1.0;  ///< m
  double records_ball_drift = 1.0;  ///< m
  double max_record_age = 10.0;     ///< s, > 0
  /// Mode tacit: after this long (s, > 0) without any team packet, while a teammate may lack a
  /// record this robot holds, it sends one (kReasonRepair) so the relays reach it; robot k of
  /// the order "oldest own record first" waits k·repair_stagger more (s, >= 0), so one robot
  /// sends and the others hear it. Budget-paced like every normal event.
  double repair_after = 1.0;
  double repair_stagger = 0.1;
  /// Mode tacit: 1 (on) or 0. A teammate whose acks say it lacks an own record, and whose record
  /// reports another role than this robot's assignment gives it, is repaired at once by a
  /// priority send (borrowed from the next paced sends, BudgetManager), instead of waiting for
  /// the own next paced send. A double so that the parameters file can set it.
  double urgent_repair = 1.0;
  /// Mode tacit: 1 (on, default) or 0. A teammate k whose acks say it lacks another teammate
  /// j's newest record, where j holds the striker role or has just left it, names another
  /// striker than the team until the repair. The robots other than j (whose link to k may still
  /// be in the burst that lost the record) and k relay it at once, as a priority send, the
  /// lowest number 0.05 s after k's event, each next one repair_stagger later, each standing down
  /// once any packet newer than k's event is held (it carried the relay). docs/results.md,
  /// "Relaying a lacked striker record", measures it.
  double urgent_relay = 1.0;
  /// Mode tacit: the auction at time t runs on the team table's records committed at t − D
  /// (TeamTable::committed): the relays get D seconds to repair a lost event before any robot
  /// acts on it, at the price of coordinating on news D later. D grows with the channel's loss
  /// L, the mean receive loss the team's records report (SharedRecord::loss; taken from the
  /// records committed at the largest D, so every robot computes the same D):
  ///   D = commit_delay + commit_delay_per_loss · L       (roles)
  ///   D_s = striker_commit_delay + striker_commit_delay_per_loss · L
  ///         + striker_commit_delay_per_loss_squared · L²,  at most D     (who plays the ball)
  /// All >= 0. (2.5 / 0.6 s on a clean radio, about 3.3 / 0.96 s at the SPL's 6 %, 7.3 / 5.4 s
  /// at 40 % loss: docs/coordination.md, "Mode tacit". The squared term keeps D_s short at low
  /// loss, where one packet repairs a loss, and lets it grow fast where repairs need several:
  /// docs/results.md, "On other seeds".)
  double commit_delay = 2.5;
  double commit_delay_per_loss = 12.0;
  /// L (in [0, 1]) until the team has records old enough to report it, i.e. for the first
  /// commit_delay + commit_delay_per_loss seconds of the match: a channel not yet measured is
  /// taken to lose what a venue's radio typically does, not nothing. 1/15: the SPL profile's
  /// 6 % as a record stores it (SharedRecord::loss has steps of 1/15), so that L does not jump
  /// when the records' reports, which start from this value, take over.
  double assumed_loss = 1.0 / 15.0;
  double striker_commit_delay = 0.6;
  double striker_commit_delay_per_loss = 4.0;
  double striker_commit_delay_per_loss_squared = 20.0;
  /// Mode tacit: s (>= 0) after its stamp from which a record that reports its robot fallen or
  /// penalised counts in who plays the ball (TeamTable::committed with out_at), when that is
  /// sooner than D_s; a value >= D_s leaves such records to D_s like any other. A striker that
  /// falls is out for 5-10 s and says so at once (a release); with D_s the ball would have no
  /// striker for D_s after every such fall. 0.15 s, not 0: a common commit time longer than the
  /// radio's delivery (ms) plus a tick, so that every robot that has the record takes the striker
  /// out on the same tick instead of at its own arrival time (docs/results.md, "On other seeds").
  double striker_out_delay = 0.15;
  /// How V finds the ELVD's nodes (ElvdOptions::mode). certified (default): the seeds completed
  /// by the parity certificate; the seeds alone miss 5-25 % of the nodes on dense scenes,
  /// certified about 1 in 1000, at 1.1-1.5x the seeds' cost for up to 20 opponents. traced also
  /// fills the ELVD's edges and polylines (for pictures) at several times the cost
  /// (docs/geometry.md).
  ElvdMode elvd_mode = ElvdMode::certified;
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
  std::uint64_t striker_events = 0;       ///< striker claims and releases raised (mode tacit)
  std::uint64_t urgent_repairs = 0;       ///< priority repairs made (AgentParams::urgent_repair)
  std::uint64_t urgent_relays = 0;        ///< ... of them for AgentParams::urgent_relay
  /// Accepted sends whose reasons held bit k (EventReason 1 << k), per bit.
  std::array<std::uint64_t, 16> sent_by_reason{};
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
  /// state. No effect in the fixed-rate and every-tick modes, nor in mode tacit, where every
  /// event relays what its teammates lack (a round of answers would spend N packets at once).
  void request_team_state() {
    if (exchanges_hellos()) event_policy_.raise(kReasonHello);
  }
  /// Whether this mode exchanges hellos (the paper's event-based modes): request_team_state()
  /// has an effect and a teammate's hello is answered.
  bool exchanges_hellos() const {
    return traits_.send == SendPolicy::events &&
           traits_.inputs != CoordinationInputs::shared_records;
  }

  /// The fraction of teammates' packets this robot lost lately (its packet path's estimate, in
  /// [0, 1]); its events report it (SharedRecord::loss). NaN counts as 0.
  void set_receive_loss(double loss) {
    receive_loss_ = std::isfinite(loss) ? std::clamp(loss, 0.0, 1.0) : 0.0;
  }

  /// After a restart mid-match: the packets this robot had already sent (BudgetManager::resume).
  void resume_own_sends(int own_sent) { budget_.resume(own_sent); }
  /// The GameController's remaining team budget (TeamInfo.messageBudget), heard now: it bounds
  /// every later send until the next report (BudgetManager::set_reported_remaining).
  void set_reported_budget(int remaining) { budget_.set_reported_remaining(remaining); }
  /// The GameController is gone: the budget manager's own rule alone.
  void clear_reported_budget() { budget_.clear_reported_remaining(); }
  const BudgetManager& budget() const { return budget_; }

  const AgentConfig& config() const { return config_; }
  const LocalModel& local_model() const { return estimator_.model(); }
  const DistributedWorldModel& world() const { return dwm_; }
  const TeamAssignment& assignment() const { return assignment_; }
  std::span<const TeammateModel> teammates() const { return teammates_; }
  /// This robot as its teammates model it (the shared modes' input for itself).
  const TeammateModel& self_as_seen() const;
  /// The team table (mode tacit; empty in the other modes).
  const TeamTable& table() const { return table_; }
  /// Mode tacit: TeamTable::digest at the last tick's commit times — of the roles (now − D) and
  /// of the striker decision (now − D_s) — combined: what the auction ran on.
  std::uint64_t shared_inputs_digest() const;
  /// Mode tacit: the channel's loss L of the last tick and the commit delays it gave (s).
  double team_loss() const { return team_loss_; }
  double commit_delay() const;
  /// D_s, at most D (commit_delay()).
  double striker_commit_delay() const;
  /// The models of the teammates the auction ran on in the last tick: the shared ones of mode
  /// tacit (from the table), otherwise teammates().
  std::span<const TeammateModel> auction_teammates() const;
  /// V's output of the last tick (empty for modes without V).
  std::span<const Vec2> nodes() const { return nodes_; }
  std::span<const AsymmetricSite> sites() const { return sites_; }
  const PointVoronoi& point_voronoi_diagram() const { return pvd_; }
  const Elvd& elvd_diagram() const { return elvd_; }
  const AgentCounters& counters() const { return counters_; }
  /// Seconds of play so far (ticks in GameState::playing): the clock the budget and the fixed
  /// rate are paced on (the match time goes on between a goal and the next kick-off).
  double played_seconds() const { return played_; }
  const PerceptionRejects& perception_rejects() const { return estimator_.rejects(); }

 private:
  TeammatePrediction hint_for(RobotId robot) const;
  /// δ for the private models: the events received since the last tick, then prediction.
  void update_teammates(double now);
  /// The shared models of mode tacit, each from its table record predicted to `now` in one step.
  void update_shared_models(double now);
  /// f on the mode's inputs (dwm_); returns this robot's model of itself as teammates see it.
  const TeammateModel& merge_inputs(const LocalModel& lm, double now);
  /// V on `dwm` (sites_, nodes_ and the diagram).
  void update_position_generator(const DistributedWorldModel& dwm);
  /// context, tasks, UEM, W, Φ on dwm_ (keeps the previous assignment if coordinate() throws).
  void coordinate_team(double now);
  /// The striker rule's candidates: the available field players of `models` (teammates) and
  /// `self` (this robot), all timed to `team_ball` (their own ball when it is invalid).
  std::vector<StrikerCandidate> striker_candidates(std::span<const TeammateModel> models,
                                                   const TeammateModel& self,
                                                   const BallBelief& team_ball) const;
  /// The striker rule (striker.hpp) on these models and the ball f merges from them; `favoured`
  /// gets StrikerParams::event_margin.
  std::optional<RobotId> striker_of(const TeammateModel& self,
                                    std::span<const TeammateModel> teammates, double now,
                                    std::optional<RobotId> favoured) const;
  /// Mode tacit: raises kReasonStriker when this robot's fresh state would change who plays the
  /// ball once the team has committed what was sent — a claim, or a release — "send when a
  /// teammate would notice a change", in terms of the team's decision.
  void check_striker_claim(double now, const LocalModel& lm);
  /// Mode tacit: renews a record older than max_record_age, says it is back when its record
  /// holds it fallen or penalised, and raises kReasonRepair after a team silence while a
  /// teammate may lack a record (AgentParams::repair_after).
  void check_repair(double now, const LocalModel& lm);
  /// AgentParams::urgent_relay: whether this robot's turn has come to relay a teammate's
  /// striker record that another teammate is known to lack (the parameter's comment).
  /// `last_packet`: the newest record stamp held (every packet carries its sender's record).
  bool striker_record_lacked(double now, double last_packet) const;
  /// The event to send this tick, if any (policy and budget).
  std::optional<TeamEvent> decide_send(double now, GameState game_state, int team_packets_used,
                                       const LocalModel& lm, const TeammateModel& as_seen);
  /// local_targets: the target of `mine`'s task on the private DWM (see the file comment).
  Vec2 local_target(const LocalModel& lm, const AgentAssignment& mine) const;
  TeamEvent make_event(double now, GameState game_state, std::uint16_t reasons) const;
  /// The slot of teammate `robot` in teammates_ / pending_ / shared_.
  std::size_t slot_of(RobotId robot) const;

  AgentConfig config_;
  ModeTraits traits_;
  /// config_.params.coordination as this mode uses it (ModeTraits::shot_line_jolly).
  CoordinationParams coordination_;
  Rng rng_;
  LocalModelEstimator estimator_;
  std::vector<TeammateModel> teammates_;         ///< robots 1..N except self, ascending
  std::vector<std::vector<TeamEvent>> pending_;  ///< per teammate slot
  SelfAsSeen self_as_seen_;                      ///< private and shared_events modes
  TeamTable table_;                              ///< shared_records: the team table
  std::vector<TeammateModel> shared_;            ///< shared_records: from the table, per slot
  TeammateModel self_shared_;    ///< shared_records: own committed record, predicted to now
  TeammateModel self_latest_;    ///< shared_records: own newest record, predicted (event policy)
  double commit_time_ = kNever;  ///< shared_records: the last tick's now − commit_delay
  double striker_commit_time_ = kNever;  ///< striker_claims: the last tick's now − D_s
  double striker_out_time_ = kNever;     ///< and its now − striker_out_delay (>= the former)
  double last_striker_event_ = kNever;   ///< when this robot last raised kReasonStriker
  /// The role a pending striker event announces (its claim or release), or kNoRole.
  RoleId announced_role_ = kNoRole;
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
  std::uint32_t own_events_ = 0;        ///< events the network took (numbers the records)
  double last_tick_ = kNever;           ///< `now` of the last tick
  double receive_loss_ = 0.0;           ///< set_receive_loss
  bool urgent_repair_ = false;          ///< check_repair: repair at once (urgent_repair)
  bool urgent_relay_ = false;           ///< ... for urgent_relay
  double team_loss_ = 0.0;  ///< shared_records: L of the last tick (AgentParams::commit_delay)
  double played_ = 0.0;     ///< s of playing time so far: the clock the budget is paced on
};

}  // namespace tacit
