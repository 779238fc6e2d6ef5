#include "local_base.hpp"

#include <string>

#include "tacit/transport/status.hpp"

namespace tacit::detail {

namespace {

constexpr std::uint8_t kAllLocalTopics = kLocalPerception | kLocalRole | kLocalStatus;

TransportStatus string_status(const std::string& s, std::size_t max) {
  if (s.size() > max) return TransportStatus::payload_too_large;
  if (s.find('\0') != std::string::npos) return TransportStatus::invalid_argument;
  return TransportStatus::ok;
}

}  // namespace

void validate_local_config(const LocalChannelConfig& config, const char* backend) {
  const std::string who = std::string(backend) + " local channel: ";
  if ((config.publish & ~kAllLocalTopics) != 0)
    throw TransportError(who + "publish has bits outside the LocalTopic values (" +
                         std::to_string(config.publish) + ")");
  if ((config.subscribe & ~kAllLocalTopics) != 0)
    throw TransportError(who + "subscribe has bits outside the LocalTopic values (" +
                         std::to_string(config.subscribe) + ")");
  if (config.history_depth < 1 || config.history_depth > 10000)
    throw TransportError(who + "history_depth " + std::to_string(config.history_depth) +
                         " out of range (1..10000)");
  if (config.inbox_capacity < 1) throw TransportError(who + "inbox_capacity must be >= 1");
  if (config.perception_robot && (config.subscribe & kLocalPerception) == 0)
    throw TransportError(who + "perception_robot set but kLocalPerception not subscribed");
}

TransportStatus local_bounds_status(const local::PerceptionInput& s) {
  if (s.balls.size() > local::kMaxBalls || s.obstacles.size() > local::kMaxObstacles ||
      s.landmarks.size() > local::kMaxLandmarks)
    return TransportStatus::payload_too_large;
  return TransportStatus::ok;
}

TransportStatus local_bounds_status(const local::RoleOutput& s) {
  if (s.team.size() > local::kMaxTeamMembers) return TransportStatus::payload_too_large;
  return string_status(s.mode, local::kMaxNameLength);
}

TransportStatus local_bounds_status(const local::RobotStatus& s) {
  if (s.teammates.size() > local::kMaxTeamMembers || s.rejects.size() > local::kMaxCauses)
    return TransportStatus::payload_too_large;
  for (const auto& r : s.rejects) {
    const TransportStatus st = string_status(r.cause, local::kMaxCauseLength);
    if (st != TransportStatus::ok) return st;
  }
  return string_status(s.backend, local::kMaxNameLength);
}

}  // namespace tacit::detail
