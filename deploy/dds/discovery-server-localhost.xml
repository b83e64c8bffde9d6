<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS discovery server of a loopback-only deployment (the companion of
     profiles-localhost.xml): UDPv4 on 127.0.0.1 only, no shared memory, no multicast.
     fast-discovery-server -i 0 -l 127.0.0.1 -p 11811 -x discovery-server-localhost.xml
     (-l/-p override the locator below; -i 0 matches the GUID prefix, server 0 of the
     ROS_DISCOVERY_SERVER convention, which is what ftwire's `dds.discovery_server` expects).
     Without a profile, fast-discovery-server opens its other sockets on every interface, and a
     participant profile that is not a SERVER profile (e.g. profiles-localhost.xml) would turn it
     into a plain SIMPLE participant that serves nobody. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ftwire_ds_udp_localhost</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ftwire_discovery_server_localhost" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <userTransports><transport_id>ftwire_ds_udp_localhost</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
