#pragma once
// The daemon's two small local interfaces: where perception input comes from, and where the
// chosen role and the status go. Implementations: StaticPoseSource (a robot standing at a fixed
// pose, for tests and for running without a perception process) and LogRoleSink (the log).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tacit/core/perception.hpp"
#include "tacit/core/pose2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

/// The match clock as the perception input tells it: the input stamped `match_time` arrived at
/// `steady_seconds` on this process's monotonic clock. The daemon's match time is then
/// match_time + (steady now − steady_seconds), so all robots fed by one simulator or one
/// GameController share one time base (teammates' event stamps are comparable).
struct MatchClockReference {
  double match_time = 0.0;
  double steady_seconds = 0.0;
};

/// Source of the perception input I of Ψ.
class PerceptionSource {
 public:
  virtual ~PerceptionSource() = default;
  /// Takes what arrived since the last call (`steady_seconds`: the process's monotonic clock).
  virtual void poll(double steady_seconds) { (void)steady_seconds; }
  /// The frame to use for match time `now` (s): everything that arrived since the last call
  /// merged (odometry composed, the newest observations), or std::nullopt when nothing new
  /// arrived (the daemon then ticks with an empty frame stamped `now`).
  virtual std::optional<PerceptionFrame> latest(double now) = 0;
  /// The match clock of the newest input; std::nullopt for sources without one (the daemon then
  /// counts match time from its own start).
  virtual std::optional<MatchClockReference> clock_reference() const { return std::nullopt; }
  /// Whether the daemon must wait for a first input before ticking (a real perception source).
  virtual bool needs_input() const { return false; }
  /// Game state relayed with the input (from the GameController), if any.
  virtual std::optional<GameState> game_state() const { return std::nullopt; }
  /// The team's packet count as the GameController reports it, if known.
  virtual std::optional<int> team_packets_used() const { return std::nullopt; }
  /// Input rejected before it reached Ψ, by cause (e.g. "perception.bad_time").
  virtual std::map<std::string, std::uint64_t> rejects() const { return {}; }
};

/// Feeds empty frames carrying an external pose: a robot standing at `pose`.
class StaticPoseSource final : public PerceptionSource {
 public:
  /// `confidence` in [0, 1] (clamped).
  explicit StaticPoseSource(Pose2 pose, double confidence = 1.0);
  std::optional<PerceptionFrame> latest(double now) override;

 private:
  Pose2 pose_;
  double confidence_;
};

/// What the daemon reports after every tick.
struct RoleReport {
  double match_time = 0.0;
  RobotId robot = 0;
  RoleId role = kNoRole;
  Vec2 target;
  std::vector<std::pair<RobotId, RoleId>> team_roles;  ///< the whole assignment, ascending robot
};

/// A teammate as this daemon hears it.
struct TeammateStatus {
  RobotId robot = 0;
  double age = -1.0;  ///< s since its last decoded event, −1 never heard
};

/// The robot's body as its last perception frame reported it: a fallen or penalised robot
/// holds no role, and the status says why.
enum class BodyState : std::uint8_t { active = 0, fallen = 1, penalized = 2 };

/// "active", "fallen" or "penalized".
std::string_view to_string(BodyState b);

/// The GameController link: off (not configured), waiting (no control data yet), live (its game
/// state, penalties and budget are used) or lost (none within the timeout: the perception
/// input's game state and the daemon's own budget count again). The values are those of the
/// status topic's RobotStatus::game_controller.
enum class GameControllerLink : std::uint8_t { off = 0, waiting = 1, live = 2, lost = 3 };

/// "off", "waiting", "live" or "lost".
std::string_view to_string(GameControllerLink link);

struct DaemonStatus {
  double match_time = 0.0;
  RobotId robot = 0;
  RoleId role = kNoRole;
  BodyState body = BodyState::active;
  Vec2 target;
  std::uint64_t budget_used = 0;       ///< team packets as this robot knows it
  std::uint64_t budget_remaining = 0;  ///< of the team budget
  std::uint64_t events_sent = 0;       ///< by this robot
  std::uint64_t events_received = 0;   ///< decoded teammates' events
  std::uint64_t events_applied = 0;    ///< applied to the teammate models (δ)
  int matched_peers = -1;
  std::vector<TeammateStatus> teammates;  ///< every other robot of the team, ascending
  std::vector<std::pair<RobotId, RoleId>> team_roles;
  std::map<std::string, std::uint64_t> rejects;  ///< rejected input by cause, non-zero only
  bool waiting_for_input = false;  ///< no perception has arrived yet (the agent does not tick)
  GameControllerLink game_controller = GameControllerLink::off;
  /// Our team's messageBudget in the GameController's last packet while the link is live, −1
  /// otherwise.
  int gc_message_budget = -1;
};

/// Sink of the role output and of the status.
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  /// Called after every tick with the role this robot assigned itself.
  virtual void publish_role(const RoleReport& report) = 0;
  /// Called about once a second.
  virtual void publish_status(const DaemonStatus& status) = 0;
};

/// Logs role changes at info level and the status at debug level (spdlog default logger).
class LogRoleSink final : public OutputSink {
 public:
  void publish_role(const RoleReport& report) override;
  void publish_status(const DaemonStatus& status) override;

 private:
  std::optional<RoleId> last_role_;
};

/// "striker", ... or "none" for kNoRole / unknown ids.
std::string role_name(RoleId role);

}  // namespace tacit
