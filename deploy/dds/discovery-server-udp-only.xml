<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS discovery server of a UDP-only deployment (the companion of
     profiles-udp-only.xml): UDPv4 on every interface, no shared memory (containers and network
     namespaces do not share /dev/shm).
     fast-discovery-server -i 0 -l 0.0.0.0 -p 11811 -x discovery-server-udp-only.xml
     (-l/-p override the locator below: -l 0.0.0.0 listens on every interface, -l ADDRESS on one;
     -i 0 matches the GUID prefix, server 0 of the ROS_DISCOVERY_SERVER convention, which is what
     ftwire's `dds.discovery_server` expects). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ftwire_ds_udp_only</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ftwire_discovery_server_udp" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <userTransports><transport_id>ftwire_ds_udp_only</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
