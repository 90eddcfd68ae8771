<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS on the loopback interface only, finding SilentSwarm's Fast DDS participants the way
  they find each other (deploy/fastdds/loopback.xml): no multicast, unicast discovery to 127.0.0.1
  for participant indices 0..119 (the same RTPS port mapping). Nothing leaves the machine.

  SPDPInterval: Fast DDS learns of a participant only from its SPDP announcements, and Cyclone's
  default period is 30 s: an observer started before the services (its first announcements go to
  ports nobody has bound yet) stays unknown to them for up to 30 s, and misses a mission that takes
  one second (docs/results/2026-12-22-faults.md). Every 0.5 s, 120 ports, on loopback only.

  Use:  CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml <a Cyclone DDS program>
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <SPDPInterval>500ms</SPDPInterval>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
