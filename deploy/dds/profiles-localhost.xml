<?xml version="1.0" encoding="UTF-8" ?>
<!-- Loopback only: UDPv4 on 127.0.0.1 and nothing else (no shared memory, no other interface,
     no multicast socket), for a host whose ftwire processes and DDS peers must stay on this host,
     e.g. next to ROS 2 nodes started with ROS_LOCALHOST_ONLY=1 (they find ftwire and ftwire finds
     them over 127.0.0.1). Point FASTRTPS_DEFAULT_PROFILES_FILE at this file, or set
     dds.profiles_file in a service's YAML.
     Discovery is unicast: every participant sends its announcements to the well-known unicast
     ports of participant ids 0..maxInitialPeersRange-1 of the domain on 127.0.0.1, so up to that
     many participants per domain on this host (ftwire's services, the CLI, other DDS peers) see
     each other. Multicast discovery is left out on purpose: a socket bound to the multicast
     group also receives the group's datagrams from other interfaces. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ftwire_udp_localhost</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ftwire_participant_localhost" is_default_profile="true">
      <rtps>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports><transport_id>ftwire_udp_localhost</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
