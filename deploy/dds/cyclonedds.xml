<?xml version="1.0" encoding="UTF-8" ?>
<!--
  tacit: Cyclone DDS configuration equivalent to the cyclonedds backend's in-code defaults
  (TransportConfig{}: interface 127.0.0.1, allow_multicast=true, shared_memory=false).
  Use it with TransportConfig::vendor_xml (or `--vendor-xml` of the tools) as a starting point
  for another network: change the NetworkInterface address. The domain id is not in this file:
  the transport passes TransportConfig::domain_id to dds_create_domain ("any" below).
  The backend never reads CYCLONEDDS_URI; this file is read only when named in vendor_xml.
  See docs/dds-interop.md for why each setting is there.
-->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- The one interface DDS may use. Loopback must be marked multicast-capable, otherwise
             Cyclone does not use multicast on it and falls back to unicast discovery with at
             most 10 participants per host. -->
        <NetworkInterface address="127.0.0.1" multicast="true"/>
      </Interfaces>
      <!-- Participant discovery (SPDP) over multicast, user data unicast: the same as Fast DDS's
           default, so that every vendor pair discovers each other on lo. -->
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <!-- With multicast discovery no well-known unicast port is needed: no limit on the
           number of participants per host. -->
      <ParticipantIndex>none</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
    </Discovery>
    <SharedMemory>
      <!-- iceoryx shared memory off: UDP on the interface only. -->
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
