#pragma once
// The Cyclone DDS configuration the cyclonedds backend builds in code from a TransportConfig
// (no vendor headers here). deploy/dds/cyclonedds.xml is the same thing for the defaults, with
// comments, for users and for TransportConfig::vendor_xml.
#include <string>

#include "tacit/transport/transport.hpp"

namespace tacit {

/// Returns the <CycloneDDS> XML passed to dds_create_domain() for `config` (vendor_xml is not
/// consulted): only interface_address; SPDP multicast on it when allow_multicast (participant
/// index "none"), otherwise unicast discovery to that address and the peers with participant
/// indexes 0..31; config.peers as extra unicast peers; shared memory only if shared_memory.
/// Throws TransportError if the config is invalid (domain id > 232, non-IPv4 addresses).
std::string cyclonedds_config_xml(const TransportConfig& config);

}  // namespace tacit
