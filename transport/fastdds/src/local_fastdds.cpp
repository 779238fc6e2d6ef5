// Fast DDS local channels (types of idl/tacit_local.idl, generated C++ in tacit::wire::local).
// Per topic in publish | subscribe: the participant's shared topic, a writer if published, a
// reader with a listener if subscribed; QoS reliable, keep-last history_depth, volatile, data
// sharing only with shared_memory (apply_channel_qos, as the team channels). The listener copies
// each sample into the plain struct and files it in the LocalInbox; samples of this channel's
// own writer are skipped by publication handle. The types are registered as CheckedType (IDL
// sequence bounds; fastdds_participant.hpp): samples that do not deserialize are counted in
// LocalCounters::deserialize_failed. Bounded strings Fast DDS cuts to their bound itself
// (fixed_string), so a longer one is not refused.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <string>

#include "fastdds_participant.hpp"
#include "local_base.hpp"
#include "tacit_localPubSubTypes.h"

namespace tacit::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace w = tacit::wire::local;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kBackend = "fastdds";

// --- plain -> wire

void to_wire(const local::PerceptionInput& p, w::PerceptionInput& s) {
  s.robot(p.robot);
  s.stamp_ns(p.stamp_ns);
  s.match_time(p.match_time);
  s.odom_dx(p.odom_dx);
  s.odom_dy(p.odom_dy);
  s.odom_dtheta(p.odom_dtheta);
  s.balls().clear();
  for (const auto& b : p.balls) {
    w::BallSeen x;
    x.x(b.x);
    x.y(b.y);
    s.balls().push_back(x);
  }
  s.obstacles().clear();
  for (const auto& o : p.obstacles) {
    w::ObstacleSeen x;
    x.x(o.x);
    x.y(o.y);
    x.kind(o.kind);
    x.has_facing(o.has_facing);
    x.facing(o.facing);
    s.obstacles().push_back(x);
  }
  s.landmarks().clear();
  for (const auto& l : p.landmarks) {
    w::LandmarkSeen x;
    x.id(l.id);
    x.range(l.range);
    x.bearing(l.bearing);
    s.landmarks().push_back(x);
  }
  s.has_field_of_view(p.has_field_of_view);
  s.fov_centre(p.fov_centre);
  s.fov_half_angle(p.fov_half_angle);
  s.fov_min_range(p.fov_min_range);
  s.fov_max_range(p.fov_max_range);
  s.has_external_pose(p.has_external_pose);
  s.pose_x(p.pose_x);
  s.pose_y(p.pose_y);
  s.pose_theta(p.pose_theta);
  s.pose_confidence(p.pose_confidence);
  s.fallen(p.fallen);
  s.penalized(p.penalized);
  s.game_state(p.game_state);
  s.team_packets_used(p.team_packets_used);
}

void to_wire(const local::RoleOutput& r, w::RoleOutput& s) {
  s.robot(r.robot);
  s.stamp_ns(r.stamp_ns);
  s.match_time(r.match_time);
  s.role(r.role);
  s.target_x(r.target_x);
  s.target_y(r.target_y);
  s.team().clear();
  for (const auto& m : r.team) {
    w::TeamMemberRole x;
    x.robot(m.robot);
    x.role(m.role);
    s.team().push_back(x);
  }
  s.mode() = r.mode;  // bounds checked: never truncated
}

void to_wire(const local::RobotStatus& r, w::RobotStatus& s) {
  s.robot(r.robot);
  s.team(r.team);
  s.stamp_ns(r.stamp_ns);
  s.match_time(r.match_time);
  s.role(r.role);
  s.body(r.body);
  s.target_x(r.target_x);
  s.target_y(r.target_y);
  s.packets_sent(r.packets_sent);
  s.team_packets_used(r.team_packets_used);
  s.budget_remaining(r.budget_remaining);
  s.teammates().clear();
  for (const auto& t : r.teammates) {
    w::TeammateHeard x;
    x.robot(t.robot);
    x.age_s(t.age_s);
    s.teammates().push_back(x);
  }
  s.assignment_digest(r.assignment_digest);
  s.packets_rejected(r.packets_rejected);
  s.perception_rejected(r.perception_rejected);
  s.events_applied(r.events_applied);
  s.rejects().clear();
  for (const auto& c : r.rejects) {
    w::CauseCount x;
    x.cause() = c.cause;
    x.count(c.count);
    s.rejects().push_back(x);
  }
  s.backend() = r.backend;
}

// --- IDL bounds the generated deserializers do not check (the sequences of local_types.hpp)

bool within_bounds(const w::PerceptionInput& s) {
  return s.balls().size() <= local::kMaxBalls && s.obstacles().size() <= local::kMaxObstacles &&
         s.landmarks().size() <= local::kMaxLandmarks;
}

bool within_bounds(const w::RoleOutput& s) {
  return s.team().size() <= local::kMaxTeamMembers;
}

bool within_bounds(const w::RobotStatus& s) {
  return s.teammates().size() <= local::kMaxTeamMembers && s.rejects().size() <= local::kMaxCauses;
}

template <class PubSub, class Wire>
using Checked = CheckedType<PubSub, Wire, &within_bounds>;

// --- wire -> plain

local::PerceptionInput from_wire(const w::PerceptionInput& s) {
  local::PerceptionInput p;
  p.robot = s.robot();
  p.stamp_ns = s.stamp_ns();
  p.match_time = s.match_time();
  p.odom_dx = s.odom_dx();
  p.odom_dy = s.odom_dy();
  p.odom_dtheta = s.odom_dtheta();
  for (const auto& b : s.balls()) p.balls.push_back({b.x(), b.y()});
  for (const auto& o : s.obstacles())
    p.obstacles.push_back({o.x(), o.y(), o.kind(), o.has_facing(), o.facing()});
  for (const auto& l : s.landmarks()) p.landmarks.push_back({l.id(), l.range(), l.bearing()});
  p.has_field_of_view = s.has_field_of_view();
  p.fov_centre = s.fov_centre();
  p.fov_half_angle = s.fov_half_angle();
  p.fov_min_range = s.fov_min_range();
  p.fov_max_range = s.fov_max_range();
  p.has_external_pose = s.has_external_pose();
  p.pose_x = s.pose_x();
  p.pose_y = s.pose_y();
  p.pose_theta = s.pose_theta();
  p.pose_confidence = s.pose_confidence();
  p.fallen = s.fallen();
  p.penalized = s.penalized();
  p.game_state = s.game_state();
  p.team_packets_used = s.team_packets_used();
  return p;
}

local::RoleOutput from_wire(const w::RoleOutput& s) {
  local::RoleOutput r;
  r.robot = s.robot();
  r.stamp_ns = s.stamp_ns();
  r.match_time = s.match_time();
  r.role = s.role();
  r.target_x = s.target_x();
  r.target_y = s.target_y();
  for (const auto& m : s.team()) r.team.push_back({m.robot(), m.role()});
  r.mode = s.mode().to_string();
  return r;
}

local::RobotStatus from_wire(const w::RobotStatus& s) {
  local::RobotStatus r;
  r.robot = s.robot();
  r.team = s.team();
  r.stamp_ns = s.stamp_ns();
  r.match_time = s.match_time();
  r.role = s.role();
  r.body = s.body();
  r.target_x = s.target_x();
  r.target_y = s.target_y();
  r.packets_sent = s.packets_sent();
  r.team_packets_used = s.team_packets_used();
  r.budget_remaining = s.budget_remaining();
  for (const auto& t : s.teammates()) r.teammates.push_back({t.robot(), t.age_s()});
  r.assignment_digest = s.assignment_digest();
  r.packets_rejected = s.packets_rejected();
  r.perception_rejected = s.perception_rejected();
  r.events_applied = s.events_applied();
  for (const auto& c : s.rejects()) r.rejects.push_back({c.cause().to_string(), c.count()});
  r.backend = s.backend().to_string();
  return r;
}

/// Drains one reader into the inbox. `own_writer` is set before the reader exists.
template <class Wire>
class LocalReaderListener final : public dds::DataReaderListener {
 public:
  LocalReaderListener(LocalInbox& inbox, std::atomic<std::uint64_t>& deserialize_failed)
      : inbox_(inbox), deserialize_failed_(deserialize_failed) {}
  rtps::InstanceHandle_t own_writer;

  void on_data_available(dds::DataReader* reader) override {
    // Samples that do not deserialize are dropped inside take_next_sample, counted here.
    const DeserializeScope scope(deserialize_failed_);
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (own_writer.isDefined() && info.publication_handle == own_writer) continue;
      inbox_.push(from_wire(sample_));
    }
  }

 private:
  LocalInbox& inbox_;
  std::atomic<std::uint64_t>& deserialize_failed_;
  Wire sample_;  // only touched by the listener thread
};

template <class Wire, class PubSub>
struct Endpoint {
  Endpoint(LocalInbox& inbox, std::atomic<std::uint64_t>& deserialize_failed)
      : listener(inbox, deserialize_failed) {}
  dds::DataWriter* writer = nullptr;
  dds::DataReader* reader = nullptr;
  LocalReaderListener<Wire> listener;
  Wire sample;  // the writer's, under the channel's lock
};

class FastLocalChannel final : public LocalChannelBase {
 public:
  FastLocalChannel(std::shared_ptr<FastParticipant> participant, const LocalChannelConfig& config,
                   bool shared_memory)
      : LocalChannelBase(config),
        participant_(std::move(participant)),
        shared_memory_(shared_memory),
        perception_(inbox(), deserialize_failed_counter()),
        role_(inbox(), deserialize_failed_counter()),
        status_(inbox(), deserialize_failed_counter()) {
    try {
      open<Checked<w::PerceptionInputPubSubType, w::PerceptionInput>>(perception_, kLocalPerception,
                                                                      kLocalPerceptionTopic);
      open<Checked<w::RoleOutputPubSubType, w::RoleOutput>>(role_, kLocalRole, kLocalRoleTopic);
      open<Checked<w::RobotStatusPubSubType, w::RobotStatus>>(status_, kLocalStatus,
                                                              kLocalStatusTopic);
    } catch (...) {
      delete_endpoints();
      throw;
    }
  }
  ~FastLocalChannel() override { close(); }

  std::string backend_name() const override { return kBackend; }

 protected:
  TransportStatus write(const local::PerceptionInput& s) override { return send(perception_, s); }
  TransportStatus write(const local::RoleOutput& s) override { return send(role_, s); }
  TransportStatus write(const local::RobotStatus& s) override { return send(status_, s); }
  void shutdown() override { delete_endpoints(); }

 private:
  template <class E, class Plain>
  static TransportStatus send(E& e, const Plain& s) {
    to_wire(s, e.sample);
    return e.writer->write(&e.sample) ? TransportStatus::ok : TransportStatus::backend_error;
  }

  template <class PubSub, class E>
  void open(E& e, LocalTopic bit, const char* name) {
    const bool pub = (config().publish & bit) != 0;
    const bool sub = (config().subscribe & bit) != 0;
    if (!pub && !sub) return;
    const std::string who = std::string(kBackend) + " local channel '" + name + "': ";
    dds::Topic* topic = participant_->topic(name, dds::TypeSupport(new PubSub()));
    ChannelQos cq;
    cq.reliable = true;
    cq.history_depth = config().history_depth;
    if (pub) {
      dds::DataWriterQos wqos;
      apply_channel_qos(wqos, cq, shared_memory_);
      wqos.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
      e.writer = participant_->publisher()->create_datawriter(topic, wqos, nullptr);
      if (e.writer == nullptr) throw TransportError(who + "create_datawriter failed");
      e.listener.own_writer = e.writer->get_instance_handle();
    }
    if (sub) {
      dds::DataReaderQos rqos;
      apply_channel_qos(rqos, cq, shared_memory_);
      accept_any_sample_size(rqos);
      e.reader = participant_->subscriber()->create_datareader(topic, rqos, &e.listener);
      if (e.reader == nullptr) throw TransportError(who + "create_datareader failed");
    }
  }

  void delete_endpoints() {
    // The listeners are members: deleting the readers first guarantees no callback runs after.
    auto del = [this](auto& e) {
      if (e.reader != nullptr) participant_->subscriber()->delete_datareader(e.reader);
      if (e.writer != nullptr) participant_->publisher()->delete_datawriter(e.writer);
      e.reader = nullptr;
      e.writer = nullptr;
    };
    del(perception_);
    del(role_);
    del(status_);
  }

  std::shared_ptr<FastParticipant> participant_;
  const bool shared_memory_;
  Endpoint<w::PerceptionInput, w::PerceptionInputPubSubType> perception_;
  Endpoint<w::RoleOutput, w::RoleOutputPubSubType> role_;
  Endpoint<w::RobotStatus, w::RobotStatusPubSubType> status_;
};

}  // namespace

std::unique_ptr<LocalChannel> make_fastdds_local_channel(
    std::shared_ptr<FastParticipant> participant, const LocalChannelConfig& config,
    bool shared_memory) {
  return std::make_unique<FastLocalChannel>(std::move(participant), config, shared_memory);
}

}  // namespace tacit::detail
