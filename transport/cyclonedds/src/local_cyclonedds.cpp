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
#include "local_fields.hpp"
#include "tacit_local.h"

namespace tacit::detail {
namespace {

constexpr const char* kBackend = "cyclonedds";

// --- plain -> wire (the field tables: local_fields.hpp). The wire sample borrows the vectors of a
// WireHolder (dds_write serializes before it returns), so nothing is allocated by Cyclone and
// nothing must be freed.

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

#define TACIT_TO_WIRE(f) s.f = p.f;
#define TACIT_FROM_WIRE(f) p.f = s.f;

void to_wire(const local::BallSeen& p, tacit_wire_local_BallSeen& s) {
  TACIT_LOCAL_BALL_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::ObstacleSeen& p, tacit_wire_local_ObstacleSeen& s) {
  TACIT_LOCAL_OBSTACLE_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::LandmarkSeen& p, tacit_wire_local_LandmarkSeen& s) {
  TACIT_LOCAL_LANDMARK_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::TeamMemberRole& p, tacit_wire_local_TeamMemberRole& s) {
  TACIT_LOCAL_TEAM_MEMBER_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::TeammateHeard& p, tacit_wire_local_TeammateHeard& s) {
  TACIT_LOCAL_TEAMMATE_HEARD_FIELDS(TACIT_TO_WIRE)
}
void to_wire(const local::CauseCount& p, tacit_wire_local_CauseCount& s) {
  copy_string(s.cause, p.cause);
  s.count = p.count;
}

/// Fills `held` from `from` and lends it to the wire sequence `seq`.
template <class Seq, class Plain, class Wire>
void lend(Seq& seq, const std::vector<Plain>& from, std::vector<Wire>& held) {
  held.assign(from.size(), Wire{});
  for (std::size_t i = 0; i < from.size(); ++i) to_wire(from[i], held[i]);
  borrow(seq, held);
}

struct PerceptionWire {
  tacit_wire_local_PerceptionInput sample{};
  std::vector<tacit_wire_local_BallSeen> balls;
  std::vector<tacit_wire_local_ObstacleSeen> obstacles;
  std::vector<tacit_wire_local_LandmarkSeen> landmarks;

  explicit PerceptionWire(const local::PerceptionInput& p) {
    auto& s = sample;
    TACIT_LOCAL_PERCEPTION_FIELDS(TACIT_TO_WIRE)
    lend(s.balls, p.balls, balls);
    lend(s.obstacles, p.obstacles, obstacles);
    lend(s.landmarks, p.landmarks, landmarks);
  }
};

struct RoleWire {
  tacit_wire_local_RoleOutput sample{};
  std::vector<tacit_wire_local_TeamMemberRole> team;

  explicit RoleWire(const local::RoleOutput& p) {
    auto& s = sample;
    TACIT_LOCAL_ROLE_FIELDS(TACIT_TO_WIRE)
    lend(s.team, p.team, team);
    copy_string(s.mode, p.mode);
  }
};

struct StatusWire {
  tacit_wire_local_RobotStatus sample{};
  std::vector<tacit_wire_local_TeammateHeard> teammates;
  std::vector<tacit_wire_local_CauseCount> rejects;

  explicit StatusWire(const local::RobotStatus& p) {
    auto& s = sample;
    TACIT_LOCAL_STATUS_FIELDS(TACIT_TO_WIRE)
    lend(s.teammates, p.teammates, teammates);
    lend(s.rejects, p.rejects, rejects);
    copy_string(s.backend, p.backend);
  }
};

// --- wire -> plain

void from_wire(const tacit_wire_local_BallSeen& s, local::BallSeen& p) {
  TACIT_LOCAL_BALL_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const tacit_wire_local_ObstacleSeen& s, local::ObstacleSeen& p) {
  TACIT_LOCAL_OBSTACLE_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const tacit_wire_local_LandmarkSeen& s, local::LandmarkSeen& p) {
  TACIT_LOCAL_LANDMARK_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const tacit_wire_local_TeamMemberRole& s, local::TeamMemberRole& p) {
  TACIT_LOCAL_TEAM_MEMBER_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const tacit_wire_local_TeammateHeard& s, local::TeammateHeard& p) {
  TACIT_LOCAL_TEAMMATE_HEARD_FIELDS(TACIT_FROM_WIRE)
}
void from_wire(const tacit_wire_local_CauseCount& s, local::CauseCount& p) {
  p.cause = read_string(s.cause);
  p.count = s.count;
}

/// Appends every element of the wire sequence `seq` to `to`.
template <class Seq, class Plain>
void from_wire(const Seq& seq, std::vector<Plain>& to) {
  for (uint32_t i = 0; i < seq._length; ++i) from_wire(seq._buffer[i], to.emplace_back());
}

local::PerceptionInput from_wire(const tacit_wire_local_PerceptionInput& s) {
  local::PerceptionInput p;
  TACIT_LOCAL_PERCEPTION_FIELDS(TACIT_FROM_WIRE)
  from_wire(s.balls, p.balls);
  from_wire(s.obstacles, p.obstacles);
  from_wire(s.landmarks, p.landmarks);
  return p;
}

local::RoleOutput from_wire(const tacit_wire_local_RoleOutput& s) {
  local::RoleOutput p;
  TACIT_LOCAL_ROLE_FIELDS(TACIT_FROM_WIRE)
  from_wire(s.team, p.team);
  p.mode = read_string(s.mode);
  return p;
}

local::RobotStatus from_wire(const tacit_wire_local_RobotStatus& s) {
  local::RobotStatus p;
  TACIT_LOCAL_STATUS_FIELDS(TACIT_FROM_WIRE)
  from_wire(s.teammates, p.teammates);
  from_wire(s.rejects, p.rejects);
  p.backend = read_string(s.backend);
  return p;
}

#undef TACIT_TO_WIRE
#undef TACIT_FROM_WIRE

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
