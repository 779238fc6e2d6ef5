#pragma once
// Private to the Fast DDS backend: what its team channels (fastdds_transport.cpp) and its local
// channels (local_fastdds.cpp) share: the participant with its publisher, subscriber and topics,
// the endpoint QoS of a channel, the checked type support that counts samples which do not
// deserialize, and the factory of local channels. Includes Fast DDS headers: only for the
// backend's TUs.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "tacit/transport/channel.hpp"
#include "tacit/transport/local_channel.hpp"

namespace tacit::detail {

/// Participant, publisher, subscriber, registered types and the topics (one per name, shared by
/// the channels). Destroying it deletes every entity. Defined in fastdds_transport.cpp.
class FastParticipant {
 public:
  /// Takes ownership of `participant`; registers the team type. Throws TransportError.
  explicit FastParticipant(eprosima::fastdds::dds::DomainParticipant* participant);
  FastParticipant(const FastParticipant&) = delete;
  FastParticipant& operator=(const FastParticipant&) = delete;
  ~FastParticipant() { destroy(); }

  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

  /// The team topic `name` (type tacit::wire::TeamPacket), created on first use. Throws
  /// TransportError if Fast DDS refuses.
  eprosima::fastdds::dds::Topic* topic(const std::string& name);

  /// The topic `name` of `type`, the type registered and the topic created on first use. Throws
  /// TransportError if Fast DDS refuses (also when `name` exists with another type).
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);

 private:
  void destroy();

  eprosima::fastdds::dds::DomainParticipant* participant_;
  std::string type_name_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// The writer/reader QoS of every tacit channel: reliability from `cq` (reliable: at most 10 ms
/// blocking), keep-last cq.history_depth (one instance), volatile, data sharing only with
/// shared_memory.
template <typename EndpointQos>
void apply_channel_qos(EndpointQos& qos, const ChannelQos& cq, bool shared_memory) {
  namespace dds = eprosima::fastdds::dds;
  if (cq.reliable) {
    qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10'000'000);
  } else {
    qos.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  }
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = static_cast<int32_t>(cq.history_depth);
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = static_cast<int32_t>(cq.history_depth);
  qos.resource_limits().max_samples = static_cast<int32_t>(cq.history_depth);
  qos.resource_limits().allocated_samples =
      std::min<int32_t>(static_cast<int32_t>(cq.history_depth), 32);
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  // Data sharing leaves /dev/shm/fast_datasharing_* files behind (even when only UDP is used).
  if (shared_memory) {
    qos.data_sharing().automatic();
  } else {
    qos.data_sharing().off();
  }
}

/// Reader QoS of every tacit reader: the reader history takes a sample of any size. For a bounded
/// type Fast DDS would otherwise preallocate payloads of the type's maximum size and refuse a
/// larger sample below the DDS layer (ReaderHistory::can_change_be_added_nts: one error line on
/// stdout per sample, no status, no count). With dynamic payloads every sample reaches
/// CheckedType::deserialize(), which refuses and counts it (docs/dds-interop.md, "Samples that do
/// not deserialize"). The reader history stays bounded by the resource limits (history_depth
/// samples).
inline void accept_any_sample_size(eprosima::fastdds::dds::DataReaderQos& qos) {
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

// --- Samples that do not deserialize.
//
// Fast DDS 2.9 deserializes a sample when the application takes it: DataReader::take_next_sample
// on the reader listener's thread calls the registered TopicDataType's deserialize(); if that
// returns false, Fast DDS drops the sample silently and goes on with the next one
// (ReadTakeCommand). The generated deserializers check no IDL bound (a 255-byte payload becomes a
// TeamPacket of 255 bytes) and let fastcdr's exceptions for some malformed input escape (a
// boolean that is neither 0 nor 1). Every tacit type is therefore registered as a CheckedType: it
// catches those exceptions, checks the bounds and, on failure, counts the sample in the
// DeserializeScope open on the calling thread and returns false. A type is registered once per
// participant and shared by every reader of its topics, so the counter to use cannot live in
// the type: the listeners open a DeserializeScope (a thread-local pointer, defined in
// fastdds_transport.cpp and reachable only through these two declarations) around their takes.

/// While alive, deserialization failures on this thread count in `counter` (restores the outer
/// scope's counter, if any, when destroyed).
class DeserializeScope {
 public:
  explicit DeserializeScope(std::atomic<std::uint64_t>& counter);
  ~DeserializeScope();
  DeserializeScope(const DeserializeScope&) = delete;
  DeserializeScope& operator=(const DeserializeScope&) = delete;

 private:
  std::atomic<std::uint64_t>* previous_;
};

/// Counts one failed deserialization in the innermost DeserializeScope of this thread; nothing
/// if there is none (a take outside our listeners).
void count_deserialize_failure();

/// The generated type support `PubSub` of `Wire`, whose deserialize() also refuses what
/// `within_bounds` refuses and never throws fastcdr's exceptions; every refusal is counted.
template <class PubSub, class Wire, bool (*within_bounds)(const Wire&)>
class CheckedType final : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSub::deserialize(payload, data) && within_bounds(*static_cast<const Wire*>(data));
    } catch (const eprosima::fastcdr::exception::Exception&) {
      ok = false;
    }
    if (!ok) count_deserialize_failure();
    return ok;
  }
};

/// Opens a local channel on `participant` (config already validated). Throws TransportError if
/// Fast DDS refuses an entity. Defined in local_fastdds.cpp.
std::unique_ptr<LocalChannel> make_fastdds_local_channel(
    std::shared_ptr<FastParticipant> participant, const LocalChannelConfig& config,
    bool shared_memory);

}  // namespace tacit::detail
