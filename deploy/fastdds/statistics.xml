<?xml version="1.0" encoding="UTF-8" ?>
<!--
  SilentSwarm: loopback-only Fast DDS profile with the statistics topics on, for eProsima's Fast DDS
  Monitor (or any subscriber of the _fastdds_statistics_* topics): latencies, throughput, RTPS
  packets sent and lost, heartbeats and acknacks, discovery, per participant, writer and reader.
  Otherwise the same as loopback.xml (statistics cost a little CPU: use it when watching).

  Every participant on this host talks UDP on 127.0.0.1 only (no shared memory: see
  loopback.xml for why): the UDP transport is restricted to the loopback interface (interfaceWhiteList), the built-in
  transports are off, and discovery goes to unicast initial peers on 127.0.0.1 (participant ids
  0..maxInitialPeersRange-1 of the domain) instead of the multicast group. Nothing leaves the machine.

  Use:  swarmctl run SCENARIO --profile deploy/fastdds/statistics.xml
        (every process it starts takes the profile; or FASTRTPS_DEFAULT_PROFILES_FILE=... per service)
  (Fast DDS 2.9 reads FASTRTPS_DEFAULT_PROFILES_FILE; the services call load_profiles() first.)
  The domain comes from --domain or SWARM_DOMAIN_ID, not from this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_loopback_udp</transport_id>
        <type>UDPv4</type>
        <!-- socket buffers as loopback.xml (a round's burst of samples must not overflow them) -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- up to 120 participants per domain on one host (the port rule allows no more) -->
        <maxInitialPeersRange>120</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarm_loopback_statistics" is_default_profile="true">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property>
              <name>fastdds.statistics</name>
              <value>HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;RESENT_DATAS_TOPIC;SAMPLE_DATAS_TOPIC;PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC;DISCOVERY_TOPIC;PHYSICAL_DATA_TOPIC</value>
            </property>
          </properties>
        </propertiesPolicy>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_loopback_udp</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
