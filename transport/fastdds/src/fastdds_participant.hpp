#pragma once
// Private to the Fast DDS backend: what its team channels (fastdds_transport.cpp) and its local
// channels (local_fastdds.cpp) share: the participant with its publisher, subscriber and topics,
// the endpoint QoS of a channel, and the factory of local channels. Includes Fast DDS headers:
// only for the backend's TUs.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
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

/// Opens a local channel on `participant` (config already validated). Throws TransportError if
/// Fast DDS refuses an entity. Defined in local_fastdds.cpp.
std::unique_ptr<LocalChannel> make_fastdds_local_channel(
    std::shared_ptr<FastParticipant> participant, const LocalChannelConfig& config,
    bool shared_memory);

}  // namespace tacit::detail
