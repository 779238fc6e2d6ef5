#include "tacit/transport/cyclonedds_config.hpp"

#include <string>

#include "backends.hpp"

namespace tacit {

std::string cyclonedds_config_xml(const TransportConfig& config) {
  // Addresses are validated (dotted-quad IPv4) before they are put into the XML, so nothing in
  // the string needs escaping.
  detail::validate_dds_config(config, "cyclonedds");
  const bool mc = config.allow_multicast;
  std::string x;
  x += "<CycloneDDS><Domain id=\"any\">";
  x += "<General><Interfaces><NetworkInterface address=\"" + config.interface_address +
       "\" multicast=\"" + (mc ? "true" : "false") + "\"/></Interfaces>";
  // SPDP (participant discovery) over multicast, data unicast: the same as Fast DDS's default.
  x += std::string("<AllowMulticast>") + (mc ? "spdp" : "false") + "</AllowMulticast>";
  x += "</General>";
  x += "<Discovery>";
  // With multicast discovery no well-known unicast port is needed, so the number of
  // participants per host is not limited by the participant index. Without it, the unicast
  // peers are probed on the ports of participant indexes 0..Max.
  x += std::string("<ParticipantIndex>") + (mc ? "none" : "auto") + "</ParticipantIndex>";
  x += "<MaxAutoParticipantIndex>" + std::to_string(detail::kDdsParticipantsPerHost - 1) +
       "</MaxAutoParticipantIndex>";
  if (!mc || !config.peers.empty()) {
    x += "<Peers>";
    if (!mc) x += "<Peer address=\"" + config.interface_address + "\"/>";
    for (const auto& peer : config.peers) x += "<Peer address=\"" + peer + "\"/>";
    x += "</Peers>";
  }
  x += "</Discovery>";
  x += std::string("<SharedMemory><Enable>") + (config.shared_memory ? "true" : "false") +
       "</Enable></SharedMemory>";
  x += "</Domain></CycloneDDS>";
  return x;
}

}  // namespace tacit
