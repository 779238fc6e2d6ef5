#pragma once
// Internal to run_match and run_duel: one team of tacit robots in a lockstep match. It owns the
// team's radio (its own InprocBus, ManualClock and TeamBudgetLedger, one shaped channel per
// robot with the team's number and shaper profile), every robot's agent (from the factory),
// perception model, behaviour command and head target, and the team's RoleTrace. The runner
// calls, per tick: receive (step 1), begin_step then step(i) for every robot (steps 2-3, on any
// thread: step i touches only robot i's state), send (step 4), record (step 5).
//
// A team plays on one `side` of the SoccerWorld; its robots perceive, believe and decide in the
// team frame (own goal at -x, SoccerWorld::to_team_frame), and the runner's commands go back to
// the field frame (the kick direction; walks are robot-relative). For the side attacking +x the
// team frame is the field frame and nothing is converted.
//
// Seeds: robot r's channel, agent and perception streams are derive_seed(seed, offset + 100 +
// r), (offset + 200 + r), (offset + 300 + r); run_match's team has offset 0.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "tacit/core/coordination_mode.hpp"
#include "tacit/soccer/match.hpp"
#include "tacit/soccer/metrics.hpp"
#include "tacit/soccer/perception.hpp"
#include "tacit/soccer/world.hpp"

namespace tacit {
class InprocBus;
class ManualClock;
class Transport;
class TeamBudgetLedger;
class ShapedChannel;
}  // namespace tacit

namespace tacit::soccer::detail {

struct TeamSetup {
  Side side = Side::own;
  std::uint16_t team = 5;  ///< SPL team number stamped on its packets
  CoordinationMode mode = CoordinationMode::event_elvd;
  int budget = 1200;
  std::shared_ptr<const ShaperProfile> shaper;  ///< nullptr: the default profile
  bool unlimited_budget = false;
  std::uint64_t stream_offset = 0;  ///< see the file comment
};

/// What the team's packet paths and ledger counted over a match.
struct TeamPackets {
  std::uint64_t sent = 0;       ///< the team ledger (GameController)
  std::uint64_t refused = 0;    ///< sends refused (budget, size, queue, discovery hold, encode)
  std::uint64_t delivered = 0;  ///< events accepted by the receivers' packet paths
  std::uint64_t decode_failures = 0;
  std::uint64_t encode_failures = 0;
  std::size_t max_payload_bytes = 0;  ///< largest payload a robot handed to its channel
};

class TeamRuntime {
 public:
  /// Builds the radio and the robots (robot order: channel, agent, perception). Throws what the
  /// shaper, the transport or the factory throw.
  TeamRuntime(const SoccerWorld& world, const TeamSetup& setup, const AgentFactory& factory,
              std::uint64_t seed);
  ~TeamRuntime();
  TeamRuntime(const TeamRuntime&) = delete;
  TeamRuntime& operator=(const TeamRuntime&) = delete;

  std::size_t size() const { return agents_.size(); }
  Side side() const { return setup_.side; }
  const TeamSetup& setup() const { return setup_; }

  /// Step 1: the clock to `now`, every shaped channel pumped, every packet path receives.
  void receive(double now);
  /// Before steps 2-3 of a tick: the ledger's count and the tick's time, state and cognition.
  void begin_step(double now, GameState state, bool cognition);
  /// Steps 2-3 of robot i (index = number - 1).
  void step(const SoccerWorld& world, std::size_t i);
  /// Step 4: every packet path sends the event its agent wants to send.
  void send(double now);
  /// Step 5: roles, flags, assignments into the RoleTrace (dt of one tick).
  void record(const SoccerWorld& world, GameState state, double dt);

  std::span<const RobotCommand> commands() const { return commands_; }
  std::span<const std::unique_ptr<MatchAgent>> agents() const { return agents_; }
  std::span<const AgentOutput* const> decisions() const { return decisions_; }
  /// Robot i's role in the last record() (kNoRole when it has none).
  RoleId recorded_role(std::size_t i) const { return tick_roles_[i]; }
  /// recorded_role() of every robot, index = robot − 1.
  std::span<const RoleId> recorded_roles() const {
    return std::span<const RoleId>(tick_roles_.data(), size());
  }
  RoleTrace& roles() { return roles_; }
  TeamPackets packets() const;

 private:
  TeamSetup setup_;
  int n_;
  std::unique_ptr<InprocBus> bus_;
  std::unique_ptr<ManualClock> clock_;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<TeamBudgetLedger> ledger_;
  std::vector<std::unique_ptr<ShapedChannel>> channels_;
  std::vector<std::unique_ptr<Channel>> meters_;  ///< in front of the shaped channels
  std::vector<std::unique_ptr<MatchAgent>> agents_;
  std::vector<PerceptionModel> perception_;
  std::vector<RobotCommand> commands_;
  std::vector<const AgentOutput*> decisions_;
  std::vector<std::optional<double>> head_target_;
  std::array<RoleId, kMaxPlayers> tick_roles_{};
  std::array<bool, kMaxPlayers> on_field_{}, active_{};
  std::vector<RoleId> assignments_;
  RoleTrace roles_;
  int used_ = 0;
  bool sent_ = false;  ///< the last send() sent a packet of the team (the ledger's count rose)
  bool cognition_ = true;
  double now_ = 0.0;
  GameState state_ = GameState::ready;
};

}  // namespace tacit::soccer::detail
