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
#include <vector>

#include "fastdds_participant.hpp"
#include "local_base.hpp"
#include "local_fields.hpp"
#include "tacit_localPubSubTypes.h"

namespace tacit::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace w = tacit::wire::local;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kBackend = "fastdds";

// --- plain -> wire (the field tables: local_fields.hpp)

#define TACIT_TO_WIRE(f) s.f(p.f);
#define TACIT_FROM_WIRE(f) p.f = s.f();

void to_wire(const local::BallSeen& p, w::BallSeen& s) {
  TACIT_LOCAL_BALL_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::ObstacleSeen& p, w::ObstacleSeen& s) {
  TACIT_LOCAL_OBSTACLE_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::LandmarkSeen& p, w::LandmarkSeen& s) {
  TACIT_LOCAL_LANDMARK_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::TeamMemberRole& p, w::TeamMemberRole& s) {
  TACIT_LOCAL_TEAM_MEMBER_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::TeammateHeard& p, w::TeammateHeard& s) {
  TACIT_LOCAL_TEAMMATE_HEARD_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::CauseCount& p, w::CauseCount& s) {
  s.cause() = p.cause;  // bounds checked: never truncated
  s.count(p.count);
}

template <class Plain, class Wire>
void to_wire(const std::vector<Plain>& from, std::vector<Wire>& to) {
  to.clear();
  for (const Plain& p : from) to_wire(p, to.emplace_back());
}

void to_wire(const local::PerceptionInput& p, w::PerceptionInput& s) {
  TACIT_LOCAL_PERCEPTION_FIELDS(TACIT_TO_WIRE)
  to_wire(p.balls, s.balls());
  to_wire(p.obstacles, s.obstacles());
  to_wire(p.landmarks, s.landmarks());
}

void to_wire(const local::RoleOutput& p, w::RoleOutput& s) {
  TACIT_LOCAL_ROLE_FIELDS(TACIT_TO_WIRE)
  to_wire(p.team, s.team());
  s.mode() = p.mode;  // bounds checked: never truncated
}

void to_wire(const local::RobotStatus& p, w::RobotStatus& s) {
  TACIT_LOCAL_STATUS_FIELDS(TACIT_TO_WIRE)
  to_wire(p.teammates, s.teammates());
  to_wire(p.rejects, s.rejects());
  s.backend() = p.backend;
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

void from_wire(const w::BallSeen& s, local::BallSeen& p) {
  TACIT_LOCAL_BALL_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const w::ObstacleSeen& s, local::ObstacleSeen& p) {
  TACIT_LOCAL_OBSTACLE_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const w::LandmarkSeen& s, local::LandmarkSeen& p) {
  TACIT_LOCAL_LANDMARK_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const w::TeamMemberRole& s, local::TeamMemberRole& p) {
  TACIT_LOCAL_TEAM_MEMBER_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const w::TeammateHeard& s, local::TeammateHeard& p) {
  TACIT_LOCAL_TEAMMATE_HEARD_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const w::CauseCount& s, local::CauseCount& p) {
  p.cause = s.cause().to_string();
  p.count = s.count();
}

template <class Wire, class Plain>
void from_wire(const std::vector<Wire>& from, std::vector<Plain>& to) {
  for (const Wire& s : from) from_wire(s, to.emplace_back());
}

local::PerceptionInput from_wire(const w::PerceptionInput& s) {
  local::PerceptionInput p;
  TACIT_LOCAL_PERCEPTION_FIELDS(TACIT_FROM_WIRE)
  from_wire(s.balls(), p.balls);
  from_wire(s.obstacles(), p.obstacles);
  from_wire(s.landmarks(), p.landmarks);
  return p;
}

local::RoleOutput from_wire(const w::RoleOutput& s) {
  local::RoleOutput p;
  TACIT_LOCAL_ROLE_FIELDS(TACIT_FROM_WIRE)
  from_wire(s.team(), p.team);
  p.mode = s.mode().to_string();
  return p;
}

local::RobotStatus from_wire(const w::RobotStatus& s) {
  local::RobotStatus p;
  TACIT_LOCAL_STATUS_FIELDS(TACIT_FROM_WIRE)
  from_wire(s.teammates(), p.teammates);
  from_wire(s.rejects(), p.rejects);
  p.backend = s.backend().to_string();
  return p;
}

#undef TACIT_TO_WIRE
#undef TACIT_FROM_WIRE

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
