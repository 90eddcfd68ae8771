<?xml version="1.0" encoding="UTF-8" ?>
<!--
  SilentSwarm: loopback-only Fast DDS profile with shared memory (loopback.xml is the default).

  Shared memory makes the hop cheaper, but with Fast DDS 2.9.1 a participant killed with SIGKILL
  and started again receives nothing (see loopback.xml): use it where no process is restarted
  (benchmarks, the clean-shutdown test). Every participant on this host talks over shared memory
  and over UDP on 127.0.0.1 only:
  the UDP transport is restricted to the loopback interface (interfaceWhiteList), the built-in
  transports are off, and discovery goes to unicast initial peers on 127.0.0.1 (participant ids
  0..maxInitialPeersRange-1 of the domain) instead of the multicast group. Nothing leaves the machine.

  Discovery (and with DDS Security the handshakes, key exchange and crypto tokens) goes over UDP
  only (metatrafficUnicastLocatorList), user data over shared memory: the default of Fast DDS 2.10.2
  and later ("no metatraffic over SHM", eProsima/Fast-DDS#3753), not of 2.9.1. With discovery over
  the default SHM port (512 KB, 512 message slots, overflows dropped silently) a secure mission of
  12 participants loses builtin traffic: endpoints stay unmatched and the mission does not start
  (docs/results/2026-12-18-security.md).

  Use:  FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds/loopback-shm.xml swarm-formation ...
  (Fast DDS 2.9 reads FASTRTPS_DEFAULT_PROFILES_FILE; the services call load_profiles() first.)
  The domain comes from --domain or SWARM_DOMAIN_ID, not from this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_shm</transport_id>
        <type>SHM</type>
        <!-- a round's burst (the 2.9.1 defaults: 512 KB, 512 slots, 1 s health timeout on a busy host) -->
        <segment_size>8388608</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
        <healthy_check_timeout_ms>5000</healthy_check_timeout_ms>
      </transport_descriptor>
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

    <participant profile_name="swarm_loopback_shm" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>swarm_shm</transport_id>
          <transport_id>swarm_loopback_udp</transport_id>
        </userTransports>
        <builtin>
          <!-- discovery over UDP on 127.0.0.1 only (the port comes from the participant id) -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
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
