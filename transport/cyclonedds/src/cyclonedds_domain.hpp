#pragma once
// Private to the Cyclone DDS backend: what its team channels (cyclonedds_transport.cpp) and its
// local channels (local_cyclonedds.cpp) share: the domain + participant, QoS RAII and the QoS of
// a channel, and the factory of local channels. Includes dds/dds.h: only for the backend's TUs.
#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>

#include "tacit/transport/channel.hpp"
#include "tacit/transport/local_channel.hpp"

namespace tacit::detail {

inline std::string cyclone_rc_text(dds_return_t rc) {
  return std::string(dds_strretcode(rc)) + " (" + std::to_string(rc) + ")";
}

/// The domain and participant; deleting the domain deletes everything in it.
struct CycloneDomain {
  dds_entity_t domain = 0;
  dds_entity_t participant = 0;
  std::uint32_t domain_id = 0;  ///< TransportConfig::domain_id (for CycloneDeserializeWatch)
  CycloneDomain() = default;
  CycloneDomain(const CycloneDomain&) = delete;
  CycloneDomain& operator=(const CycloneDomain&) = delete;
  ~CycloneDomain() {
    if (domain > 0) dds_delete(domain);
  }
};

/// RAII for a dds_qos_t.
struct CycloneQos {
  dds_qos_t* q = dds_create_qos();
  CycloneQos() = default;
  CycloneQos(const CycloneQos&) = delete;
  CycloneQos& operator=(const CycloneQos&) = delete;
  ~CycloneQos() { dds_delete_qos(q); }
};

/// The writer/reader QoS of every tacit channel: reliability from `cq` (reliable: at most 10 ms
/// blocking), keep-last cq.history_depth, volatile, XCDR1 data representation.
inline void set_cyclone_channel_qos(dds_qos_t* q, const ChannelQos& cq) {
  if (cq.reliable) {
    // Keep-last never blocks on a full history; the bound is for the writer-history-cache
    // watermark so publish() "never blocks for long".
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, static_cast<int32_t>(cq.history_depth));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  // XCDR1 on the wire: what Fast DDS 2.9 reads (docs/dds-interop.md).
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);
}

/// Opens a local channel on `domain`'s participant (config already validated). Throws
/// TransportError if Cyclone refuses an entity.
std::unique_ptr<LocalChannel> make_cyclonedds_local_channel(std::shared_ptr<CycloneDomain> domain,
                                                            const LocalChannelConfig& config);

}  // namespace tacit::detail
