#pragma once
// The daemon's local interface over DDS (docs/topics.md): perception from the robot's own
// framework (or the simulator) on tacit_local_perception, role and status out on
// tacit_local_role / tacit_local_status. Not shaped: only team traffic goes through netem.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tacit/daemon/io.hpp"
#include "tacit/transport/local_channel.hpp"

namespace tacit {

/// Converts one perception sample to Ψ's input. Returns std::nullopt and names the cause in
/// `cause` ("perception.bad_time", ...) when the sample cannot be used at all; items with a
/// value that has no meaning (an unknown obstacle kind) are dropped and counted in `dropped`
/// by cause. Non-finite or off-field values are left to Ψ, which rejects and counts them.
std::optional<PerceptionFrame> to_perception_frame(const local::PerceptionInput& in,
                                                   std::string& cause,
                                                   std::map<std::string, std::uint64_t>& dropped);

/// Composes two odometry steps (`second` measured in the robot frame after `first`).
Odometry compose_odometry(const Odometry& first, const Odometry& second);

/// A perception sample whose match time is more than this far (s) from the match clock (the
/// last sample's time plus the time since it arrived) is rejected (perception.time_jump): one
/// broken or forged sample must not move the robot's clock.
inline constexpr double kMaxPerceptionTimeJump = 2.0;
/// ... unless kAdoptTimeBaseSamples samples in a row, over at least kAdoptTimeBaseSeconds, agree
/// on the new time base (a restarted simulator, a new GameController): then it is adopted and
/// logged (perception.time_base_adopted).
inline constexpr int kAdoptTimeBaseSamples = 10;
inline constexpr double kAdoptTimeBaseSeconds = 1.0;

/// Perception from the local topic (only the samples of `robot`; the channel's robot filter
/// should be set as well, and what it drops is counted here too as perception.other_robot).
class LocalPerceptionSource final : public PerceptionSource {
 public:
  /// `channel` must subscribe kLocalPerception and outlive the source.
  LocalPerceptionSource(LocalChannel& channel, RobotId robot);

  void poll(double steady_seconds) override;
  std::optional<PerceptionFrame> latest(double now) override;
  std::optional<MatchClockReference> clock_reference() const override { return reference_; }
  bool needs_input() const override { return true; }
  std::optional<GameState> game_state() const override { return game_state_; }
  std::optional<int> team_packets_used() const override { return team_packets_used_; }
  std::map<std::string, std::uint64_t> rejects() const override;

  std::uint64_t frames_used() const { return frames_used_; }

 private:
  LocalChannel& channel_;
  RobotId robot_;
  std::vector<local::PerceptionInput> inbox_;
  std::optional<PerceptionFrame> pending_;  ///< merged frames not yet given to the agent
  std::optional<MatchClockReference> reference_;
  std::optional<GameState> game_state_;
  std::optional<int> team_packets_used_;
  std::map<std::string, std::uint64_t> rejects_;
  double last_match_time_ = -1.0;
  std::uint64_t frames_used_ = 0;
  /// A time base the samples jumped to (the first sample of it), and how many agreed since.
  std::optional<MatchClockReference> candidate_;
  int candidate_samples_ = 0;
  /// Whether the sample of match time `t` arriving at `steady` fits the clock; adopts a new time
  /// base when enough samples agree on it (see kAdoptTimeBaseSamples).
  bool fits_clock(double t, double steady);
};

/// Publishes the role after every tick and the status when asked (about once a second), and
/// logs role changes like LogRoleSink.
class LocalOutputSink final : public OutputSink {
 public:
  /// `channel` must publish kLocalRole and kLocalStatus and outlive the sink. `mode` and
  /// `backend` are cut to local::kMaxNameLength characters.
  LocalOutputSink(LocalChannel& channel, std::uint16_t team, std::string mode, std::string backend);
  void publish_role(const RoleReport& report) override;
  void publish_status(const DaemonStatus& status) override;

  /// publish() calls the channel refused, by status name.
  const std::map<std::string, std::uint64_t>& refused() const { return refused_; }

 private:
  void count(TransportStatus s);

  LocalChannel& channel_;
  std::uint16_t team_;
  std::string mode_;
  std::string backend_;
  LogRoleSink log_;
  std::map<std::string, std::uint64_t> refused_;
};

/// The RoleOutput / RobotStatus samples (exposed for tests and tools).
local::RoleOutput to_role_output(const RoleReport& report, const std::string& mode);
local::RobotStatus to_robot_status(const DaemonStatus& status, std::uint16_t team,
                                   const std::string& backend);

}  // namespace tacit
