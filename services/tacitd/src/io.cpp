#include "tacit/daemon/io.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "tacit/core/roles.hpp"
#include "tacit/transport/local_types.hpp"

namespace tacit {

StaticPoseSource::StaticPoseSource(Pose2 pose, double confidence)
    : pose_(pose), confidence_(std::clamp(confidence, 0.0, 1.0)) {}

std::optional<PerceptionFrame> StaticPoseSource::latest(double now) {
  PerceptionFrame frame;
  frame.time = now;
  frame.external_pose = ExternalPose{pose_, confidence_};
  return frame;
}

std::string_view to_string(BodyState b) {
  return local::body_name(static_cast<std::uint8_t>(b));
}

std::string_view to_string(GameControllerLink link) {
  return local::game_controller_name(static_cast<std::uint8_t>(link));
}

std::string role_name(RoleId role) {
  const auto r = role_from_id(role);
  return r ? std::string(to_string(*r)) : std::string("none");
}

void LogRoleSink::publish_role(const RoleReport& report) {
  if (last_role_ ? *last_role_ == report.role : report.role == kNoRole) {
    last_role_ = report.role;
    return;
  }
  spdlog::info("t={:.2f} role {} -> {} (target {:.2f}, {:.2f})", report.match_time,
               last_role_ ? role_name(*last_role_) : std::string("none"), role_name(report.role),
               report.target.x, report.target.y);
  last_role_ = report.role;
}

void LogRoleSink::publish_status(const DaemonStatus& s) {
  spdlog::debug("t={:.2f} role {} ({}) budget used {} left {} sent {} received {} peers {}",
                s.match_time, role_name(s.role), to_string(s.body), s.budget_used,
                s.budget_remaining, s.events_sent, s.events_received, s.matched_peers);
}

}  // namespace tacit
