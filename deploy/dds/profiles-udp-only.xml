<?xml version="1.0" encoding="UTF-8" ?>
<!-- UDP only (no shared memory): for containers or network namespaces that do not share /dev/shm. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>ftwire_udp_only</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ftwire_participant_udp" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>ftwire_udp_only</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
