<?xml version="1.0" encoding="UTF-8" ?>
<!--
  SilentSwarm: discovery-server client. UDP only, no shared memory, no multicast at all.

  Every participant loading this profile is a CLIENT of the Fast DDS discovery server
  `fast-discovery-server -i 0 -p 11811` (server id 0, hence the GUID prefix below) reached at the
  name `discovery-server`, UDP port 11811: the service name in deploy/compose.yaml, resolved by the
  container network's DNS. Elsewhere, put the server's address or host name in <address>, or use
  deploy/fastdds/network.xml with ROS_DISCOVERY_SERVER=<address>:11811 instead (same effect).

  The name is resolved once, when a participant starts: start the server first (compose waits for
  its health check). Participants already matched keep talking while the server is down, and
  re-join a restarted server by themselves (tests/netns/multihost_test.sh).

  Use:  FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds/discovery-client.xml swarm-drone-sim ...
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
    <participant profile_name="swarm_discovery_client" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- 44.53.<server id>.5f.45.50.52.4f.53.49.4d.41: the prefix fast-discovery-server -i 0 takes -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>discovery-server</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
