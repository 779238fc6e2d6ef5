<?xml version="1.0" encoding="UTF-8" ?>
<!--
  tacit: Fast DDS 2.9 participant profile equivalent to the fastdds backend's in-code defaults
  (TransportConfig{}: interface 127.0.0.1, allow_multicast=true, shared_memory=false).
  Use it with TransportConfig::vendor_xml (or `--vendor-xml` of the tools): the backend loads
  the file with load_XML_profiles_file and uses the participant profile named
  "tacit_participant"; a missing file, invalid XML or a missing profile is a TransportError
  (Fast DDS itself would silently fall back to every interface).
  Endpoint QoS (reliability, history, durability, data sharing off) is always set in code from
  ChannelQos, not from this file. The domain id comes from TransportConfig::domain_id.
  See docs/dds-interop.md for why each setting is there.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>tacit_udpv4</transport_id>
      <type>UDPv4</type>
      <!-- The one interface DDS may use. -->
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <!-- Unicast initial peers without a port reach participant ids 0..N-1; the default N=4
           is too few for a team of 7 plus simulator and tools. -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="tacit_participant">
    <rtps>
      <name>tacit</name>
      <!-- Only the UDPv4 transport above: no built-in UDP on every interface, no shared
           memory transport. -->
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>tacit_udpv4</transport_id>
      </userTransports>
      <!-- No initialPeersList: discovery goes to the domain's SPDP multicast group
           (239.255.0.1, port 7400 + 250 * domain), which Cyclone DDS also uses. -->
    </rtps>
  </participant>
</profiles>
