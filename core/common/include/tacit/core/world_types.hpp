#pragma once
// Plain data of the paper's world models: LM (local model), TLM_j (teammate models) and the
// distributed world model DWM. Algorithms that build them live in core/world/.
// Time is match time in seconds (double), passed in by the caller; core has no clock.
#include <cstdint>
#include <limits>
#include <vector>

#include "tacit/core/pose2.hpp"
#include "tacit/core/vec2.hpp"

namespace tacit {

using RobotId = int;  ///< player number, 1..N (1 is the goalie in soccer)
using RoleId = int;   ///< tacit::Role value (fixed priority index, roles.hpp); kNoRole = none
inline constexpr RoleId kNoRole = -1;
inline constexpr double kNever = -std::numeric_limits<double>::infinity();

/// Ball belief (position and velocity in field frame).
struct BallBelief {
  bool valid = false;
  Vec2 position;
  Vec2 velocity;
  double position_variance = 1e6;  ///< trace of the position covariance / 2 (m^2)
  double confidence = 0.0;         ///< [0, 1], derived from the covariance and age
  double last_seen = kNever;       ///< time of the last observation that updated it (s)
};

enum class ObstacleKind : std::uint8_t { unknown = 0, opponent = 1, teammate = 2 };

/// One obstacle: an opponent (the paper's asymmetric obstacle) or an unknown robot.
struct ObstacleBelief {
  Vec2 position;
  Vec2 velocity;
  double heading = 0.0;  ///< direction of its area of interest (rad): motion or facing
  double confidence = 0.0;
  ObstacleKind kind = ObstacleKind::opponent;
  int track_id = -1;  ///< local track id; -1 for merged / received obstacles
  double last_seen = kNever;
};

/// What the coordination needs to know about one agent of the team.
struct AgentState {
  RobotId robot = 0;
  Pose2 pose;
  double pose_confidence = 0.0;  ///< [0, 1]
  Vec2 velocity;                 ///< field frame (m/s)
  Vec2 walk_target;              ///< where it walks (its role's target), field frame
  bool active = true;            ///< false while fallen, penalised or not heard for too long
  bool fallen = false;
  bool penalized = false;
  RoleId role = kNoRole;  ///< role it reported or that we computed for it
  double stamp = kNever;  ///< time of the information this state is built from
};

/// LM_t = Psi(LM_{t-1}, I): this robot's own belief.
struct LocalModel {
  double time = 0.0;
  AgentState self;
  BallBelief ball;
  std::vector<ObstacleBelief> obstacles;
};

/// TLM_{j,t} = delta(TLM_{j,t-1}, e): this robot's belief about what teammate j believes.
struct TeammateModel {
  RobotId robot = 0;
  double time = 0.0;           ///< time it has been predicted to
  double last_event = kNever;  ///< stamp of the last event received from j
  double confidence = 0.0;     ///< [0, 1], decays with the age of the last event
  AgentState state;
  BallBelief ball;
  std::vector<ObstacleBelief> obstacles;
};

/// DWM_t = f(TLM_1..TLM_{n-1}, LM_t): the merged world every agent coordinates on.
struct DistributedWorldModel {
  double time = 0.0;
  std::vector<AgentState> team;  ///< all agents including self, sorted by robot id
  BallBelief ball;
  std::vector<ObstacleBelief> obstacles;  ///< merged obstacles (opponents)
};

/// Game state as the referee (GameController) announces it.
enum class GameState : std::uint8_t { initial = 0, ready = 1, set = 2, playing = 3, finished = 4 };

/// Why an event was sent (bit flags; several may hold at once).
enum EventReason : std::uint16_t {
  kReasonNone = 0,
  kReasonPeriodic = 1 << 0,   ///< fixed-rate policy tick
  kReasonBallFound = 1 << 1,  ///< ball seen again after being lost for T
  kReasonBallLost = 1 << 2,
  kReasonGameState = 1 << 3,  ///< whistle / game-state change
  kReasonRoleChange = 1 << 4,
  kReasonFallen = 1 << 5,
  kReasonPenalized = 1 << 6,
  kReasonModelDrift = 1 << 7,  ///< teammates' model of me is off by more than a threshold
  kReasonBallMoved = 1 << 8,   ///< teammates' ball prediction is off by more than a threshold
  kReasonRecovered = 1 << 9,   ///< back from fallen / penalised / restart
  kReasonHello = 1 << 10,      ///< first event after a (re)start: teammates, send me your state
  kReasonAnswer = 1 << 11,     ///< sent because a teammate's hello came after my last event
  kReasonStriker = 1 << 12,    ///< a striker claim or release: the robot at the ball changed
  kReasonRepair = 1 << 13,     ///< a teammate is known to lack records this robot can relay
};

/// A compact obstacle as carried in an event.
struct EventObstacle {
  Vec2 position;
  double heading = 0.0;
  double confidence = 0.0;
};

/// Event numbers are counted modulo this (a record's `counter`, an ack entry).
inline constexpr std::uint8_t kRecordCounterModulo = 15;
/// Ack entry meaning "no record of that robot held".
inline constexpr std::uint8_t kNoRecord = 15;

/// One robot's state as every teammate can hold it identically: the part of an event the
/// consistent-inputs modes coordinate on, at the codec's resolution (docs/codec.md, "record").
/// A receiver takes it from the robot's own event (record_of) or from a teammate's relay of it;
/// both give the same values bit for bit, and the newest stamp per origin wins.
struct SharedRecord {
  RobotId origin = 0;
  std::uint8_t counter = 0;  ///< the origin's event number modulo kRecordCounterModulo
  double stamp = 0.0;        ///< match time of the origin's event (s)
  Pose2 pose;
  Vec2 walk_target;
  RoleId role = kNoRole;
  bool fallen = false;
  bool penalized = false;
  /// The origin's first event since it (re)started: every older record of it is void.
  bool restart = false;
  /// The origin's estimate of the fraction of its teammates' packets it lost lately, [0, 1]:
  /// the team's commit time grows with the worst of these (team_agent.hpp).
  double loss = 0.0;
  bool ball_valid = false;
  Vec2 ball_position;            ///< zero unless ball_valid
  Vec2 ball_velocity;            ///< zero unless ball_valid
  double ball_confidence = 0.0;  ///< zero unless ball_valid
  bool operator==(const SharedRecord&) const = default;
};

/// The content of one team packet: the event a robot broadcasts. Encoded by core/codec into at
/// most 128 bytes; fields have the resolutions documented there.
struct TeamEvent {
  RobotId sender = 0;
  double stamp = 0.0;  ///< match time of the information (s)
  std::uint16_t reasons = kReasonNone;
  GameState game_state = GameState::playing;
  Pose2 pose;
  double pose_confidence = 0.0;
  Vec2 velocity;     ///< own velocity, field frame
  Vec2 walk_target;  ///< target of the role the sender holds
  RoleId role = kNoRole;
  bool fallen = false;
  bool penalized = false;
  /// The sender's first event since it (re)started (its record voids every older one).
  bool restart = false;
  /// The sender's estimate of the fraction of its teammates' packets it lost lately, [0, 1].
  double loss = 0.0;
  bool ball_valid = false;
  Vec2 ball_position;
  Vec2 ball_velocity;
  double ball_confidence = 0.0;
  double ball_age = 0.0;                 ///< seconds since the sender last saw the ball
  std::vector<EventObstacle> obstacles;  ///< as many as fit
  /// This event's number modulo kRecordCounterModulo (the counter of its record).
  std::uint8_t counter = 0;
  /// acks[k]: the counter of robot k+1's record the sender holds, kNoRecord if none (its own
  /// entry: `counter`). Empty: the sender tells nothing. Lets teammates see who lacks what.
  std::vector<std::uint8_t> acks;
  /// Teammates' records the sender holds, relayed so that a receiver that lost their events
  /// can repair its copy (newest stamp per origin wins). Never the sender's own record.
  std::vector<SharedRecord> relays;
};

/// The record a direct event carries: its sender's state at its stamp. Exact when `e` is at the
/// codec's resolution (decoded, or quantize_event's output).
inline SharedRecord record_of(const TeamEvent& e) {
  SharedRecord r;
  r.origin = e.sender;
  r.counter = e.counter;
  r.stamp = e.stamp;
  r.pose = e.pose;
  r.walk_target = e.walk_target;
  r.role = e.role;
  r.fallen = e.fallen;
  r.penalized = e.penalized;
  r.restart = e.restart;
  r.loss = e.loss;
  r.ball_valid = e.ball_valid;
  if (e.ball_valid) {
    r.ball_position = e.ball_position;
    r.ball_velocity = e.ball_velocity;
    r.ball_confidence = e.ball_confidence;
  }
  return r;
}

}  // namespace tacit
