<?xml version="1.0" encoding="UTF-8" ?>
<!--
  SilentSwarm: container network / several hosts. UDP only, no shared memory.

  Shared memory is switched off: between containers or hosts it cannot work, and Fast DDS would
  otherwise try it between participants that look local (same IPC namespace) but are not. UDPv4
  on every interface. Discovery: multicast by default; with ROS_DISCOVERY_SERVER=<ip>:<port> set,
  every participant is a client of that discovery server instead (no multicast needed at all).

  Use:  FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds/network.xml ROS_DISCOVERY_SERVER=10.0.0.2:11811 swarm-drone-sim ...
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_udp</transport_id>
        <type>UDPv4</type>
        <!-- socket buffers as loopback.xml (a round's burst of samples must not overflow them) -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="swarm_udp" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
