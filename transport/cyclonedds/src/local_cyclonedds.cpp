// Cyclone DDS local channels (types of idl/tacit_local.idl, C API). Per topic in
// publish | subscribe: one topic entity, a writer if published, a reader with a data-available
// listener if subscribed; QoS reliable, keep-last history_depth, volatile, XCDR1. The listener
// deep-copies each loaned sample into the plain struct and files it in the LocalInbox; samples
// of this channel's own writer (same participant) are skipped by publication handle. Samples
// Cyclone cannot deserialize for a reader are counted from its log (cyclonedds_log_sink.hpp).
#include <algorithm>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "cyclonedds_domain.hpp"
#include "cyclonedds_log_sink.hpp"
#include "local_base.hpp"
#include "tacit_local.h"

namespace tacit::detail {
namespace {

constexpr const char* kBackend = "cyclonedds";

// --- plain -> wire. The wire sample borrows the vectors of a WireHolder (dds_write serializes
// before it returns), so nothing is allocated by Cyclone and nothing must be freed.

template <std::size_t N>
void copy_string(char (&dst)[N], const std::string& src) {
  // Bounds were checked (size < N); the rest is zeroed so the terminator is there.
  std::memset(dst, 0, N);
  std::memcpy(dst, src.data(), std::min(src.size(), N - 1));
}

template <std::size_t N>
std::string read_string(const char (&src)[N]) {
  return std::string(src, strnlen(src, N));
}

template <class Seq, class T>
void borrow(Seq& seq, std::vector<T>& v) {
  seq._maximum = static_cast<uint32_t>(v.size());
  seq._length = static_cast<uint32_t>(v.size());
  seq._buffer = v.empty() ? nullptr : v.data();
  seq._release = false;
}

struct PerceptionWire {
  tacit_wire_local_PerceptionInput sample{};
  std::vector<tacit_wire_local_BallSeen> balls;
  std::vector<tacit_wire_local_ObstacleSeen> obstacles;
  std::vector<tacit_wire_local_LandmarkSeen> landmarks;

  explicit PerceptionWire(const local::PerceptionInput& p) {
    auto& s = sample;
    s.robot = p.robot;
    s.stamp_ns = p.stamp_ns;
    s.match_time = p.match_time;
    s.odom_dx = p.odom_dx;
    s.odom_dy = p.odom_dy;
    s.odom_dtheta = p.odom_dtheta;
    for (const auto& b : p.balls) balls.push_back({b.x, b.y});
    for (const auto& o : p.obstacles)
      obstacles.push_back({o.x, o.y, o.kind, o.has_facing, o.facing});
    for (const auto& l : p.landmarks) landmarks.push_back({l.id, l.range, l.bearing});
    borrow(s.balls, balls);
    borrow(s.obstacles, obstacles);
    borrow(s.landmarks, landmarks);
    s.has_field_of_view = p.has_field_of_view;
    s.fov_centre = p.fov_centre;
    s.fov_half_angle = p.fov_half_angle;
    s.fov_min_range = p.fov_min_range;
    s.fov_max_range = p.fov_max_range;
    s.has_external_pose = p.has_external_pose;
    s.pose_x = p.pose_x;
    s.pose_y = p.pose_y;
    s.pose_theta = p.pose_theta;
    s.pose_confidence = p.pose_confidence;
    s.fallen = p.fallen;
    s.penalized = p.penalized;
    s.game_state = p.game_state;
    s.team_packets_used = p.team_packets_used;
  }
};

struct RoleWire {
  tacit_wire_local_RoleOutput sample{};
  std::vector<tacit_wire_local_TeamMemberRole> team;

  explicit RoleWire(const local::RoleOutput& r) {
    auto& s = sample;
    s.robot = r.robot;
    s.stamp_ns = r.stamp_ns;
    s.match_time = r.match_time;
    s.role = r.role;
    s.target_x = r.target_x;
    s.target_y = r.target_y;
    for (const auto& m : r.team) team.push_back({m.robot, m.role});
    borrow(s.team, team);
    copy_string(s.mode, r.mode);
  }
};

struct StatusWire {
  tacit_wire_local_RobotStatus sample{};
  std::vector<tacit_wire_local_TeammateHeard> teammates;
  std::vector<tacit_wire_local_CauseCount> rejects;

  explicit StatusWire(const local::RobotStatus& r) {
    auto& s = sample;
    s.robot = r.robot;
    s.team = r.team;
    s.stamp_ns = r.stamp_ns;
    s.match_time = r.match_time;
    s.role = r.role;
    s.body = r.body;
    s.target_x = r.target_x;
    s.target_y = r.target_y;
    s.packets_sent = r.packets_sent;
    s.team_packets_used = r.team_packets_used;
    s.budget_remaining = r.budget_remaining;
    for (const auto& t : r.teammates) teammates.push_back({t.robot, t.age_s});
    borrow(s.teammates, teammates);
    s.assignment_digest = r.assignment_digest;
    s.packets_rejected = r.packets_rejected;
    s.perception_rejected = r.perception_rejected;
    s.events_applied = r.events_applied;
    for (const auto& c : r.rejects) {
      tacit_wire_local_CauseCount w{};
      copy_string(w.cause, c.cause);
      w.count = c.count;
      rejects.push_back(w);
    }
    borrow(s.rejects, rejects);
    copy_string(s.backend, r.backend);
  }
};

// --- wire -> plain

local::PerceptionInput from_wire(const tacit_wire_local_PerceptionInput& s) {
  local::PerceptionInput p;
  p.robot = s.robot;
  p.stamp_ns = s.stamp_ns;
  p.match_time = s.match_time;
  p.odom_dx = s.odom_dx;
  p.odom_dy = s.odom_dy;
  p.odom_dtheta = s.odom_dtheta;
  for (uint32_t i = 0; i < s.balls._length; ++i)
    p.balls.push_back({s.balls._buffer[i].x, s.balls._buffer[i].y});
  for (uint32_t i = 0; i < s.obstacles._length; ++i) {
    const auto& o = s.obstacles._buffer[i];
    p.obstacles.push_back({o.x, o.y, o.kind, o.has_facing, o.facing});
  }
  for (uint32_t i = 0; i < s.landmarks._length; ++i) {
    const auto& l = s.landmarks._buffer[i];
    p.landmarks.push_back({l.id, l.range, l.bearing});
  }
  p.has_field_of_view = s.has_field_of_view;
  p.fov_centre = s.fov_centre;
  p.fov_half_angle = s.fov_half_angle;
  p.fov_min_range = s.fov_min_range;
  p.fov_max_range = s.fov_max_range;
  p.has_external_pose = s.has_external_pose;
  p.pose_x = s.pose_x;
  p.pose_y = s.pose_y;
  p.pose_theta = s.pose_theta;
  p.pose_confidence = s.pose_confidence;
  p.fallen = s.fallen;
  p.penalized = s.penalized;
  p.game_state = s.game_state;
  p.team_packets_used = s.team_packets_used;
  return p;
}

local::RoleOutput from_wire(const tacit_wire_local_RoleOutput& s) {
  local::RoleOutput r;
  r.robot = s.robot;
  r.stamp_ns = s.stamp_ns;
  r.match_time = s.match_time;
  r.role = s.role;
  r.target_x = s.target_x;
  r.target_y = s.target_y;
  for (uint32_t i = 0; i < s.team._length; ++i)
    r.team.push_back({s.team._buffer[i].robot, s.team._buffer[i].role});
  r.mode = read_string(s.mode);
  return r;
}

local::RobotStatus from_wire(const tacit_wire_local_RobotStatus& s) {
  local::RobotStatus r;
  r.robot = s.robot;
  r.team = s.team;
  r.stamp_ns = s.stamp_ns;
  r.match_time = s.match_time;
  r.role = s.role;
  r.body = s.body;
  r.target_x = s.target_x;
  r.target_y = s.target_y;
  r.packets_sent = s.packets_sent;
  r.team_packets_used = s.team_packets_used;
  r.budget_remaining = s.budget_remaining;
  for (uint32_t i = 0; i < s.teammates._length; ++i)
    r.teammates.push_back({s.teammates._buffer[i].robot, s.teammates._buffer[i].age_s});
  r.assignment_digest = s.assignment_digest;
  r.packets_rejected = s.packets_rejected;
  r.perception_rejected = s.perception_rejected;
  r.events_applied = s.events_applied;
  for (uint32_t i = 0; i < s.rejects._length; ++i)
    r.rejects.push_back({read_string(s.rejects._buffer[i].cause), s.rejects._buffer[i].count});
  r.backend = read_string(s.backend);
  return r;
}

class CycloneLocalChannel;

/// The entities of one local topic in one channel; also the listener's argument (its topic and
/// own_writer are set before the reader exists, so the listener reads only constant fields).
struct Endpoint {
  CycloneLocalChannel* channel = nullptr;
  LocalTopic bit = kLocalPerception;
  dds_entity_t topic = 0;
  dds_entity_t writer = 0;
  dds_entity_t reader = 0;
  dds_instance_handle_t own_writer = 0;
  std::optional<CycloneDeserializeWatch> watch;  // while the reader exists (and just around it)
};

class CycloneLocalChannel final : public LocalChannelBase {
 public:
  CycloneLocalChannel(std::shared_ptr<CycloneDomain> domain, const LocalChannelConfig& config)
      : LocalChannelBase(config), domain_(std::move(domain)) {
    try {
      open(perception_, kLocalPerception, kLocalPerceptionTopic,
           &tacit_wire_local_PerceptionInput_desc);
      open(role_, kLocalRole, kLocalRoleTopic, &tacit_wire_local_RoleOutput_desc);
      open(status_, kLocalStatus, kLocalStatusTopic, &tacit_wire_local_RobotStatus_desc);
    } catch (...) {
      delete_entities();
      throw;
    }
  }
  ~CycloneLocalChannel() override { close(); }

  std::string backend_name() const override { return kBackend; }

 protected:
  TransportStatus write(const local::PerceptionInput& s) override {
    const PerceptionWire w(s);
    return status_of(dds_write(perception_.writer, &w.sample));
  }
  TransportStatus write(const local::RoleOutput& s) override {
    const RoleWire w(s);
    return status_of(dds_write(role_.writer, &w.sample));
  }
  TransportStatus write(const local::RobotStatus& s) override {
    const StatusWire w(s);
    return status_of(dds_write(status_.writer, &w.sample));
  }
  void shutdown() override { delete_entities(); }

 private:
  static TransportStatus status_of(dds_return_t rc) {
    return rc == DDS_RETCODE_OK ? TransportStatus::ok : TransportStatus::backend_error;
  }

  void open(Endpoint& e, LocalTopic bit, const char* name, const dds_topic_descriptor_t* desc) {
    const bool pub = (config().publish & bit) != 0;
    const bool sub = (config().subscribe & bit) != 0;
    if (!pub && !sub) return;
    const std::string who = std::string(kBackend) + " local channel '" + name + "': ";
    e.channel = this;
    e.bit = bit;
    e.topic = dds_create_topic(domain_->participant, desc, name, nullptr, nullptr);
    if (e.topic < 0) {
      const dds_entity_t rc = e.topic;
      e.topic = 0;
      throw TransportError(who + "dds_create_topic failed: " + cyclone_rc_text(rc));
    }
    CycloneQos qos;
    ChannelQos cq;
    cq.reliable = true;
    cq.history_depth = config().history_depth;
    set_cyclone_channel_qos(qos.q, cq);
    if (pub) {
      e.writer = dds_create_writer(domain_->participant, e.topic, qos.q, nullptr);
      if (e.writer < 0) {
        const dds_entity_t rc = e.writer;
        e.writer = 0;
        throw TransportError(who + "dds_create_writer failed: " + cyclone_rc_text(rc));
      }
      dds_get_instance_handle(e.writer, &e.own_writer);
    }
    if (sub) {
      e.watch.emplace(domain_->domain_id, name, desc->m_typename, deserialize_failed_counter());
      dds_listener_t* listener = dds_create_listener(&e);
      dds_lset_data_available(listener, &CycloneLocalChannel::on_data_available);
      e.reader = dds_create_reader(domain_->participant, e.topic, qos.q, listener);
      dds_delete_listener(listener);
      if (e.reader < 0) {
        const dds_entity_t rc = e.reader;
        e.reader = 0;
        throw TransportError(who + "dds_create_reader failed: " + cyclone_rc_text(rc));
      }
    }
  }

  void delete_entities() {
    // Readers first: dds_delete waits for a running listener callback to finish.
    for (Endpoint* e : {&perception_, &role_, &status_}) {
      if (e->reader > 0) dds_delete(e->reader);
      if (e->writer > 0) dds_delete(e->writer);
      if (e->topic > 0) dds_delete(e->topic);
      e->reader = e->writer = e->topic = 0;
      e->watch.reset();
    }
  }

  static void on_data_available(dds_entity_t reader, void* arg) {
    const auto* e = static_cast<const Endpoint*>(arg);
    switch (e->bit) {
      case kLocalPerception:
        e->channel->drain<tacit_wire_local_PerceptionInput>(reader, e->own_writer);
        break;
      case kLocalRole:
        e->channel->drain<tacit_wire_local_RoleOutput>(reader, e->own_writer);
        break;
      case kLocalStatus:
        e->channel->drain<tacit_wire_local_RobotStatus>(reader, e->own_writer);
        break;
    }
  }

  /// Runs on a Cyclone receive thread (or the writer's, for local delivery): takes everything
  /// the reader has (loaned samples).
  template <class Wire>
  void drain(dds_entity_t reader, dds_instance_handle_t own_writer) {
    constexpr std::size_t kBatch = 16;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    for (;;) {
      const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        if (own_writer != 0 && infos[i].publication_handle == own_writer) continue;
        inbox().push(from_wire(*static_cast<const Wire*>(samples[i])));
      }
      dds_return_loan(reader, samples, n);
      if (n < static_cast<dds_return_t>(kBatch)) break;
    }
  }

  std::shared_ptr<CycloneDomain> domain_;
  // Written by the constructor and shutdown() only; shutdown() deletes the readers (waiting for
  // a running callback) before anything else.
  Endpoint perception_;
  Endpoint role_;
  Endpoint status_;
};

}  // namespace

std::unique_ptr<LocalChannel> make_cyclonedds_local_channel(std::shared_ptr<CycloneDomain> domain,
                                                            const LocalChannelConfig& config) {
  return std::make_unique<CycloneLocalChannel>(std::move(domain), config);
}

}  // namespace tacit::detail
