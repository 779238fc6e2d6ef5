#pragma once
// The live simulator's side of the local DDS topics (docs/topics.md): each own robot of the
// simulated match is a tacitd process somewhere. RemoteAgent is the MatchAgent of such a robot:
// tick() publishes the robot's perception on tacit_local_perception and answers with the role,
// target and team view the daemon last published on tacit_local_role (it never sends team
// events itself: the daemons do, over DDS through their shapers).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "tacit/core/local_model.hpp"
#include "tacit/core/rng.hpp"
#include "tacit/soccer/match.hpp"
#include "tacit/transport/local_channel.hpp"

namespace tacit::live {

/// The newest RoleOutput and RobotStatus of every robot, taken from one local channel.
class TeamBoard {
 public:
  /// `channel` must subscribe kLocalRole | kLocalStatus and outlive the board.
  TeamBoard(LocalChannel& channel, int team_size);

  /// Takes what arrived; `steady` = seconds on the caller's monotonic clock.
  void poll(double steady);

  struct Robot {
    std::optional<local::RoleOutput> role;
    double role_received = -1e9;  ///< steady s
    std::uint64_t roles_received = 0;
    std::optional<local::RobotStatus> status;
    std::uint64_t packets_earlier = 0;  ///< packets of earlier incarnations (restarts)
  };
  const Robot& robot(int number) const { return robots_.at(static_cast<std::size_t>(number - 1)); }
  /// A RoleOutput arrived less than `timeout` s ago.
  bool alive(int number, double steady, double timeout) const;
  /// Team packets sent by every robot over all its incarnations, from the status records.
  std::uint64_t team_packets() const;
  int team_size() const { return static_cast<int>(robots_.size()); }
  std::uint64_t foreign_samples() const { return foreign_; }

 private:
  LocalChannel& channel_;
  std::vector<Robot> robots_;
  std::vector<local::RoleOutput> roles_;
  std::vector<local::RobotStatus> statuses_;
  std::uint64_t foreign_ = 0;
};

/// Everything the remote agents of one match share.
struct LiveLink {
  LocalChannel* perception_out = nullptr;  ///< publishes kLocalPerception
  TeamBoard* board = nullptr;
  const std::function<double()>* steady = nullptr;  ///< monotonic seconds
  double role_timeout = 1.0;  ///< s without a RoleOutput: the daemon is gone (no role)
};

/// The PerceptionInput sample of `frame` for `robot`.
local::PerceptionInput to_perception_input(const PerceptionFrame& frame, int robot, GameState state,
                                           int team_packets_used);

/// A factory of RemoteAgents over `link` (which must outlive the agents).
soccer::AgentFactory remote_agent_factory(const LiveLink& link);

}  // namespace tacit::live
