<?xml version="1.0" encoding="UTF-8" ?>
<!--
  SilentSwarm: loopback-only Fast DDS profile (local runs, tests, `swarmctl run`'s default).

  Every participant on this host talks UDP on 127.0.0.1 only: the UDP transport is restricted to
  the loopback interface (interfaceWhiteList), the built-in transports are off, and discovery goes
  to unicast initial peers on 127.0.0.1 (participant ids 0..maxInitialPeersRange-1 of the domain)
  instead of the multicast group. Nothing leaves the machine.

  No shared memory: with Fast DDS 2.9.1 a participant killed with SIGKILL leaves its SHM port to
  the next participant that takes the same participant id (a restarted service does), and the
  writers that still hold the dead port keep writing into it: the restarted service discovers
  everyone and receives nothing (fixed upstream in 2.9.2, eProsima/Fast-DDS PRs 3700, 3712).
  UDP keeps no such state, and leaves nothing in /dev/shm.

  Use:  FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds/loopback.xml swarm-formation ...
  (Fast DDS 2.9 reads FASTRTPS_DEFAULT_PROFILES_FILE; the services call load_profiles() first.)
  The domain comes from --domain or SWARM_DOMAIN_ID, not from this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarm_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- up to 120 participants per domain on one host (the port rule allows no more) -->
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <!-- 4 MB socket buffers (the kernel's rmem_max here; the default is 208 kB): a round of 1000
             drones' measurements arrives in one burst, and with the default the kernel drops
             thousands of datagrams a mission, each repaired a heartbeat (100 ms) later -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarm_loopback" is_default_profile="true">
      <rtps>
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
