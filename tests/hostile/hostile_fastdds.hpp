// Shared by the two translation units of tacit-hostile-fastdds: the participant and endpoint QoS
// (as the daemons' in-code Fast DDS configuration: UDPv4 on 127.0.0.1 only, SPDP to the multicast
// group, no shared memory, no data sharing), and the wide writer (hostile_fastdds_wide.cpp, whose
// generated type has the narrow one's C++ names and is compiled in a namespace of its own).
// Nothing here may name the IDL module: the wide translation unit renames it with a macro.
#pragma once

#include <fastdds/rtps/common/PortParameters.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <cstdint>
#include <memory>

namespace hostile_fastdds {

inline eprosima::fastdds::dds::DomainParticipantQos participant_qos(std::uint32_t domain) {
  namespace rtps = eprosima::fastrtps::rtps;
  eprosima::fastdds::dds::DomainParticipantQos qos;
  qos.name("tacit-hostile");
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;
  qos.transport().user_transports.push_back(udp);
  rtps::Locator_t spdp;
  spdp.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(spdp, "239.255.0.1");
  spdp.port = rtps::PortParameters().getMulticastPort(domain);
  qos.wire_protocol().builtin.initialPeersList.push_back(spdp);
  return qos;
}

template <typename EndpointQos>
void endpoint_qos(EndpointQos& qos, bool reliable, std::int32_t depth) {
  namespace dds = eprosima::fastdds::dds;
  if (reliable) {
    qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10'000'000);
  } else {
    qos.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  }
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = depth;
  qos.resource_limits().allocated_samples = depth < 32 ? depth : 32;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.data_sharing().off();
}

/// A writer of the wide tacit::wire::TeamPacket (sequence<octet, 255> payload) on tacit_team, on a
/// participant of its own (a participant registers one type per name).
class WideWriter {
 public:
  virtual ~WideWriter() = default;
  /// Readers matched; -1 on error.
  virtual int matched() const = 0;
  /// 0 when written, -1 otherwise.
  virtual int write(std::uint16_t team, std::uint16_t sender, std::uint32_t sequence,
                    std::int64_t send_stamp_ns, std::uint8_t flags, const std::uint8_t* payload,
                    std::uint32_t length) = 0;
};

/// nullptr when Fast DDS refuses an entity.
std::unique_ptr<WideWriter> open_wide_writer(std::uint32_t domain);

}  // namespace hostile_fastdds
