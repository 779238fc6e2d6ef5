#pragma once
// The true world of the 2-D SPL soccer simulator: field, ball, two teams of NAO-like robots and
// the referee (game states, goals, ball-out placement, falls and penalties).
//
// One call to step() advances dt = 1 / tick_hz seconds (physics in `substeps` sub-steps).
// Game flow: ready (robots walk to their kick-off spots; after ready_max_s the referee places
// the stragglers) -> set (set_s, nobody moves) -> playing -> ... A goal sends both teams back to
// ready with the kick-off for the team that conceded. Halves last half_minutes of *playing*
// time (the clock stops outside playing), then the next half starts with ready and the other
// team's kick-off; after the last half the state is finished. With game.swap_sides the teams
// change ends at every half time: every robot is carried to the point-mirrored spot (x, y) ->
// (-x, -y), heading + pi, so each team stands where it stood relative to its own goal, and from
// then on the team attacks the other goal (attack_sign). Without it sides never change.
//
// Team frame: the field as a team sees it, its own goal at -x (what its robots' perception and
// agents use). For a team attacking +x it is the field frame; for a team attacking -x it is the
// field frame turned by pi (to_team_frame / from_team_frame).
//
// Simplified rules (docs/simulator.md):
//  - ball over a touch line: placed 1 m back towards the goal of the team that touched it last,
//    0.1 m inside the line; over a goal line outside the posts: goal kick (goal-area corner on the
//    exit side) when the attackers touched it last, corner kick (field corner, 0.1 m inside)
//    otherwise. Play goes on at once (no free-kick pause); goal posts and nets are not modelled;
//  - robots are discs of radius walk.robot_radius that are pushed apart when they overlap, and
//    cannot leave the carpet (field + border);
//  - the ball bounces off robots (restitution ball.robot_restitution), so walking robots dribble.
//  - falls: hazard fall.rate_per_min while walking, plus fall.contact_rate_per_s while touching a
//    robot; down for U(down_min, down_max) s; getting up displaces the pose a little;
//  - penalties (playing only): pushing (walking into a touching opponent) and leaving the field
//    (beyond a line by leave_field_margin) remove the robot for penalty.duration s; it re-enters
//    on the touch line farther from the ball, at its own penalty mark's x, facing the field.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "tacit/core/pose2.hpp"
#include "tacit/core/rng.hpp"
#include "tacit/core/world_types.hpp"
#include "tacit/soccer/sim_params.hpp"

namespace tacit::soccer {

/// Which team: ours (attacking +x in the first half, running tacit) or the other one (attacking
/// -x first: the scripted opponents, or the away team of a duel).
enum class Side : std::uint8_t { own = 0, opponent = 1 };

inline constexpr Side other(Side s) {
  return s == Side::own ? Side::opponent : Side::own;
}

/// Walk request in the robot frame (m/s forward, m/s left, rad/s counter-clockwise). The world
/// clips it to WalkParams.
struct WalkCommand {
  double forward = 0.0;
  double left = 0.0;
  double turn = 0.0;
};

/// What a robot's behaviour asks for in one tick.
struct RobotCommand {
  WalkCommand walk;
  bool kick = false;            ///< start a kick now (honoured only while playing and upright)
  double kick_direction = 0.0;  ///< field-frame direction of the kick (rad)
  /// Requested ball speed of the kick (m/s); 0: KickParams::speed_mean (the scripted
  /// opponents' kick). The world draws N(speed, speed_stddev * speed / speed_mean).
  double kick_speed = 0.0;
};

enum class BodyStatus : std::uint8_t {
  active,     ///< upright and walking
  kicking,    ///< standing while the kick motion runs
  fallen,     ///< on the ground / getting up
  penalized,  ///< removed from the field by the referee
};

const char* to_string(BodyStatus s);

/// The true state of one robot.
struct RobotBody {
  Side side = Side::own;
  int number = 1;  ///< player number 1..n (1 = goalie)
  Pose2 pose;
  Vec2 velocity;           ///< field frame, of the last sub-step (m/s)
  double turn_rate = 0.0;  ///< rad/s of the last sub-step
  /// Walking motion integrated from the executed walk only (no collisions, falls or referee
  /// placements): what the joint encoders / odometry can measure. Its origin is arbitrary.
  Pose2 odometry_pose;
  BodyStatus status = BodyStatus::active;
  double status_until = 0.0;    ///< end time of kicking / fallen / penalized
  double kick_direction = 0.0;  ///< field frame, while kicking
  double kick_speed = 0.0;      ///< requested speed of the running kick (0: speed_mean)
  bool in_contact = false;      ///< touched another robot in the last step
  /// Referee placements so far (re-entry after a penalty, stragglers placed at the end of
  /// ready): the robot knows the pose it is placed at from the rules.
  int placements = 0;
  int falls = 0;
  int penalties = 0;
  int kicks = 0;
  int kicks_connected = 0;
  /// Connected kicks whose ball would cross the goal line the robot attacks between the posts
  /// (straight line, rolling far enough with the ball's deceleration): shots on goal.
  int shots = 0;

  bool on_field() const { return status != BodyStatus::penalized; }
  bool upright() const { return status == BodyStatus::active || status == BodyStatus::kicking; }
};

struct BallState {
  Vec2 position;
  Vec2 velocity;
  Side last_touch = Side::own;
};

enum class WorldEventKind : std::uint8_t {
  goal,          ///< `side` scored
  ball_out,      ///< ball placed back (side = team that touched it last)
  fall,          ///< robot (side, number) fell
  penalty,       ///< robot (side, number) penalised
  kick,          ///< robot (side, number) kicked and hit the ball
  half_end,      ///< a half ended
  state_change,  ///< the game state changed (see SoccerWorld::game_state)
};

struct WorldEvent {
  WorldEventKind kind = WorldEventKind::state_change;
  Side side = Side::own;
  int number = 0;
  double time = 0.0;
};

class SoccerWorld {
 public:
  /// Builds the world in the ready state of the first half, robots on their kick-off spots, the
  /// ball at the centre. Throws std::invalid_argument if params.validate() fails.
  SoccerWorld(const SimParams& params, std::uint64_t seed);

  /// Advances one tick. `own` / `opponent` hold one command per robot, index = number - 1; a
  /// span of the wrong size or a non-finite command throws std::invalid_argument. Commands of
  /// robots that cannot act (fallen, kicking, penalized, or not in ready/playing) are ignored.
  /// The game state read before step() is the state of the whole step: a step that starts in
  /// playing counts as playing time even if a goal ends it; ready -> set -> playing transitions
  /// happen at the end of a step.
  void step(std::span<const RobotCommand> own, std::span<const RobotCommand> opponent);

  const SimParams& params() const { return params_; }
  double time() const { return time_; }  ///< simulated seconds since the start
  GameState game_state() const { return state_; }
  bool playing() const { return state_ == GameState::playing; }
  bool finished() const { return state_ == GameState::finished; }
  int half() const { return half_; }                     ///< 0-based
  double playing_time() const { return playing_time_; }  ///< s of playing, all halves
  /// Side that kicks off (or kicked off) the current play period.
  Side kickoff_side() const { return kickoff_; }
  int score(Side s) const { return score_[static_cast<int>(s)]; }
  /// +1 if side `s` attacks the goal at +x now, -1 if it attacks the goal at -x.
  double attack_sign(Side s) const { return (s == Side::own) != swapped_ ? 1.0 : -1.0; }
  /// Whether the sides have been swapped (odd halves with game.swap_sides).
  bool sides_swapped() const { return swapped_; }
  /// Field frame -> team frame of side `s` (and back: the map is its own inverse).
  Vec2 to_team_frame(Side s, Vec2 p) const { return attack_sign(s) > 0.0 ? p : -p; }
  Pose2 to_team_frame(Side s, const Pose2& p) const;
  double to_team_frame(Side s, double direction) const;

  const BallState& ball() const { return ball_; }
  std::span<const RobotBody> robots(Side s) const { return robots_[static_cast<int>(s)]; }
  /// Precondition: 1 <= number <= team size (throws std::out_of_range otherwise).
  const RobotBody& robot(Side s, int number) const;
  /// Kick-off spot of a robot for the current kick-off (field frame, facing the opponents' half).
  Pose2 kickoff_pose(Side s, int number) const;
  /// Events of the last step (cleared at the start of each step).
  std::span<const WorldEvent> events() const { return events_; }

  // --- set-up hooks for tests and tools (no rules are checked) ---
  void set_ball(Vec2 position, Vec2 velocity);
  void place_robot(Side s, int number, const Pose2& pose);
  /// Skips ready/set: playing from now on (the playing clock continues).
  void start_playing();
  /// Makes robot (s, number) fall now (as if the hazard fired).
  void force_fall(Side s, int number);
  /// Penalises robot (s, number) now.
  void force_penalty(Side s, int number);

 private:
  RobotBody& body(Side s, int number);
  void enter_state(GameState s);
  void start_ready(Side kickoff);
  void update_statuses();
  void start_kick(RobotBody& r, const RobotCommand& c);
  void resolve_kick(RobotBody& r);
  void move_robots(std::span<const RobotCommand> own, std::span<const RobotCommand> opp, double h);
  void collide_robots(double h);
  void move_ball(double h);
  void referee_ball();
  void apply_hazards(double dt);
  void fall(RobotBody& r);
  void penalise(RobotBody& r);
  void unpenalise(RobotBody& r);
  bool everyone_placed() const;
  void place_stragglers();
  void emit(WorldEventKind kind, Side side, int number);
  void swap_ends();
  bool is_shot(const RobotBody& r, Vec2 velocity) const;

  SimParams params_;
  Rng rng_;
  double time_ = 0.0;
  GameState state_ = GameState::ready;
  double state_since_ = 0.0;
  int half_ = 0;
  double playing_time_ = 0.0;
  std::int64_t ticks_ = 0;
  std::int64_t playing_ticks_ = 0;
  std::int64_t half_playing_ticks_ = 0;
  Side kickoff_ = Side::own;
  bool swapped_ = false;
  std::array<int, 2> score_{0, 0};
  BallState ball_;
  std::array<std::vector<RobotBody>, 2> robots_;
  std::vector<WorldEvent> events_;
};

}  // namespace tacit::soccer
