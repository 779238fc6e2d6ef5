#pragma once
// The daemon's two small local interfaces: where perception input comes from, and where the
// chosen role and the status go. Implementations: StaticPoseSource (a robot standing at a fixed
// pose, for tests and for running without a perception process) and LogRoleSink (the log).
#include <cstdint>
#include <optional>
#include <string>

#include "tacit/core/perception.hpp"
#include "tacit/core/pose2.hpp"
#include "tacit/core/world_types.hpp"

namespace tacit {

/// Source of the perception input I of Ψ.
class PerceptionSource {
 public:
  virtual ~PerceptionSource() = default;
  /// The latest frame for match time `now` (s), or std::nullopt when nothing new arrived (the
  /// daemon then ticks with an empty frame stamped `now`). The returned frame's time is `now`.
  virtual std::optional<PerceptionFrame> latest(double now) = 0;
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
};

struct DaemonStatus {
  double match_time = 0.0;
  RoleId role = kNoRole;
  std::uint64_t budget_used = 0;
  std::uint64_t budget_remaining = 0;
  std::uint64_t events_sent = 0;
  std::uint64_t events_received = 0;
  int matched_peers = -1;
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
