<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profiles for ftwire. Point FASTRTPS_DEFAULT_PROFILES_FILE at this file (or set
     dds.profiles_file in a service's YAML). QoS of every writer and reader is set in code
     (common/dds/qos.hpp); this file only tunes the transport and the participant. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDP with large socket buffers for 1 kHz sensor streams across hosts. -->
      <transport_descriptor>
        <transport_id>ftwire_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
      <!-- Shared memory between processes on one host (lowest latency for the arm loop). -->
      <transport_descriptor>
        <transport_id>ftwire_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
        <!-- A full port's reader is asked whether it lives, on the sending thread: 1 s by default,
             which froze producers for a second when a consumer was killed. -->
        <healthy_check_timeout_ms>100</healthy_check_timeout_ms>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="ftwire_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>ftwire_shm</transport_id>
          <transport_id>ftwire_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>3</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
