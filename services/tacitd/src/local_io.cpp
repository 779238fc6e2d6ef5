#include "tacit/daemon/local_io.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

namespace tacit {
namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string cut(std::string s) {
  if (s.size() > local::kMaxNameLength) s.resize(local::kMaxNameLength);
  return s;
}

constexpr std::uint8_t kMaxGameStateValue = static_cast<std::uint8_t>(GameState::finished);
constexpr std::uint8_t kMaxObstacleKind = static_cast<std::uint8_t>(ObstacleKind::teammate);

}  // namespace

Odometry compose_odometry(const Odometry& a, const Odometry& b) {
  const double c = std::cos(a.dtheta), s = std::sin(a.dtheta);
  return {a.dx + c * b.dx - s * b.dy, a.dy + s * b.dx + c * b.dy,
          normalize_angle(a.dtheta + b.dtheta)};
}

std::optional<PerceptionFrame> to_perception_frame(const local::PerceptionInput& in,
                                                   std::string& cause,
                                                   std::map<std::string, std::uint64_t>& dropped) {
  if (!std::isfinite(in.match_time) || in.match_time < 0.0) {
    cause = "perception.bad_time";
    return std::nullopt;
  }
  if (in.game_state > kMaxGameStateValue) {
    cause = "perception.bad_game_state";
    return std::nullopt;
  }
  PerceptionFrame f;
  f.time = in.match_time;
  f.odometry = {in.odom_dx, in.odom_dy, in.odom_dtheta};
  for (const local::BallSeen& b : in.balls) f.balls.push_back({{b.x, b.y}});
  for (const local::ObstacleSeen& o : in.obstacles) {
    if (o.kind > kMaxObstacleKind) {
      ++dropped["perception.bad_obstacle_kind"];
      continue;
    }
    ObstacleObservation obs;
    obs.relative = {o.x, o.y};
    obs.kind = static_cast<ObstacleKind>(o.kind);
    if (o.has_facing) obs.facing = o.facing;
    f.obstacles.push_back(obs);
  }
  for (const local::LandmarkSeen& l : in.landmarks)
    f.landmarks.push_back({l.id, l.range, l.bearing});
  if (in.has_field_of_view) {
    FieldOfView v;
    v.centre = in.fov_centre;
    v.half_angle = in.fov_half_angle;
    v.min_range = in.fov_min_range;
    v.max_range = in.fov_max_range;
    if (std::isfinite(v.centre) && std::isfinite(v.half_angle) && std::isfinite(v.min_range) &&
        std::isfinite(v.max_range) && v.half_angle > 0.0 && v.min_range >= 0.0 &&
        v.max_range > v.min_range)
      f.field_of_view = v;
    else
      ++dropped["perception.bad_field_of_view"];
  }
  if (in.has_external_pose)
    f.external_pose = ExternalPose{{{in.pose_x, in.pose_y}, in.pose_theta}, in.pose_confidence};
  f.fallen = in.fallen;
  f.penalized = in.penalized;
  return f;
}

LocalPerceptionSource::LocalPerceptionSource(LocalChannel& channel, RobotId robot)
    : channel_(channel), robot_(robot) {}

void LocalPerceptionSource::poll(double steady_seconds) {
  inbox_.clear();
  channel_.take(inbox_);
  for (const local::PerceptionInput& in : inbox_) {
    if (in.robot != robot_) {
      ++rejects_["perception.other_robot"];
      continue;
    }
    std::string cause;
    std::optional<PerceptionFrame> f = to_perception_frame(in, cause, rejects_);
    if (!f) {
      ++rejects_[cause];
      spdlog::debug("perception sample rejected: {}", cause);
      continue;
    }
    if (!fits_clock(f->time, steady_seconds)) continue;
    if (f->time < last_match_time_) {
      ++rejects_["perception.time_went_backwards"];
      continue;
    }
    last_match_time_ = f->time;
    reference_ = MatchClockReference{f->time, steady_seconds};
    game_state_ = static_cast<GameState>(in.game_state);
    if (in.team_packets_used >= 0) team_packets_used_ = in.team_packets_used;
    ++frames_used_;
    if (!pending_) {
      pending_ = std::move(f);
      continue;
    }
    // Several frames between two ticks: compose the motion, keep the newest observations.
    const Odometry motion = compose_odometry(pending_->odometry, f->odometry);
    std::optional<ExternalPose> pose =
        f->external_pose ? f->external_pose : pending_->external_pose;
    *pending_ = std::move(*f);
    pending_->odometry = motion;
    pending_->external_pose = pose;
  }
}

bool LocalPerceptionSource::fits_clock(double t, double steady) {
  if (!reference_) return true;  // the first sample sets the clock
  const double expected = reference_->match_time + (steady - reference_->steady_seconds);
  if (std::abs(t - expected) <= kMaxPerceptionTimeJump) {
    candidate_.reset();
    candidate_samples_ = 0;
    return true;
  }
  // A jump: a new time base only once enough samples in a row agree on it.
  const bool same_candidate =
      candidate_ &&
      std::abs(t - (candidate_->match_time + (steady - candidate_->steady_seconds))) <=
          kMaxPerceptionTimeJump;
  if (!same_candidate) {
    candidate_ = MatchClockReference{t, steady};
    candidate_samples_ = 0;
  }
  ++candidate_samples_;
  if (candidate_samples_ >= kAdoptTimeBaseSamples &&
      steady - candidate_->steady_seconds >= kAdoptTimeBaseSeconds) {
    spdlog::warn(
        "perception: adopting a new match time base ({:.2f} s instead of {:.2f} s), {} "
        "samples agreed over {:.1f} s",
        t, expected, candidate_samples_, steady - candidate_->steady_seconds);
    ++rejects_["perception.time_base_adopted"];
    last_match_time_ = -1.0;  // the new base may be behind the old one
    candidate_.reset();
    candidate_samples_ = 0;
    return true;
  }
  ++rejects_["perception.time_jump"];
  return false;
}

std::map<std::string, std::uint64_t> LocalPerceptionSource::rejects() const {
  std::map<std::string, std::uint64_t> r = rejects_;
  // The channel's robot filter drops other robots' samples before they reach poll().
  const LocalCounters c = channel_.counters();
  if (c.perception_other_robot > 0) r["perception.other_robot"] += c.perception_other_robot;
  // Samples the vendor could not deserialize (the daemon's local channel subscribes to
  // perception only): dropped before poll() too.
  if (c.deserialize_failed > 0) r["perception.deserialize_failed"] += c.deserialize_failed;
  return r;
}

std::optional<PerceptionFrame> LocalPerceptionSource::latest(double now) {
  if (!pending_) return std::nullopt;
  std::optional<PerceptionFrame> out = std::move(pending_);
  pending_.reset();
  out->time = now;
  return out;
}

local::RoleOutput to_role_output(const RoleReport& r, const std::string& mode) {
  local::RoleOutput o;
  o.robot = static_cast<std::uint16_t>(r.robot);
  o.stamp_ns = wall_ns();
  o.match_time = r.match_time;
  o.role = static_cast<std::int8_t>(r.role);
  o.target_x = static_cast<float>(r.target.x);
  o.target_y = static_cast<float>(r.target.y);
  for (const auto& [robot, role] : r.team_roles) {
    if (o.team.size() == local::kMaxTeamMembers) break;
    o.team.push_back({static_cast<std::uint16_t>(robot), static_cast<std::int8_t>(role)});
  }
  o.mode = cut(mode);
  return o;
}

local::RobotStatus to_robot_status(const DaemonStatus& s, std::uint16_t team,
                                   const std::string& backend) {
  local::RobotStatus o;
  o.robot = static_cast<std::uint16_t>(s.robot);
  o.team = team;
  o.stamp_ns = wall_ns();
  o.match_time = s.match_time;
  o.role = static_cast<std::int8_t>(s.role);
  o.body = static_cast<std::uint8_t>(s.body);
  o.target_x = static_cast<float>(s.target.x);
  o.target_y = static_cast<float>(s.target.y);
  auto u32 = [](std::uint64_t v) {
    return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, UINT32_MAX));
  };
  o.packets_sent = u32(s.events_sent);
  o.team_packets_used = u32(s.budget_used);
  o.budget_remaining = u32(s.budget_remaining);
  for (const TeammateStatus& t : s.teammates) {
    if (o.teammates.size() == local::kMaxTeamMembers) break;
    o.teammates.push_back({static_cast<std::uint16_t>(t.robot), static_cast<float>(t.age)});
  }
  std::vector<local::TeamMemberRole> team_view;
  for (const auto& [robot, role] : s.team_roles)
    team_view.push_back({static_cast<std::uint16_t>(robot), static_cast<std::int8_t>(role)});
  o.assignment_digest = local::assignment_digest(team_view);
  std::uint64_t packets = 0, perception = 0;
  for (const auto& [cause, n] : s.rejects) {
    (cause.rfind("perception.", 0) == 0 ? perception : packets) += n;
    if (o.rejects.size() < local::kMaxCauses) {
      std::string c = cause;
      if (c.size() > local::kMaxCauseLength) c.resize(local::kMaxCauseLength);
      o.rejects.push_back({c, u32(n)});
    }
  }
  o.packets_rejected = u32(packets);
  o.perception_rejected = u32(perception);
  o.events_applied = u32(s.events_applied);
  o.backend = cut(backend);
  o.game_controller = static_cast<std::uint8_t>(s.game_controller);
  o.gc_message_budget = static_cast<std::int32_t>(s.gc_message_budget);
  return o;
}

LocalOutputSink::LocalOutputSink(LocalChannel& channel, std::uint16_t team, std::string mode,
                                 std::string backend)
    : channel_(channel),
      team_(team),
      mode_(cut(std::move(mode))),
      backend_(cut(std::move(backend))) {}

void LocalOutputSink::count(TransportStatus s) {
  if (s != TransportStatus::ok) ++refused_[to_string(s)];
}

void LocalOutputSink::publish_role(const RoleReport& report) {
  log_.publish_role(report);
  count(channel_.publish(to_role_output(report, mode_)));
}

void LocalOutputSink::publish_status(const DaemonStatus& status) {
  log_.publish_status(status);
  count(channel_.publish(to_robot_status(status, team_, backend_)));
}

}  // namespace tacit
