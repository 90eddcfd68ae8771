<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS on the loopback interface only, finding SilentSwarm's Fast DDS participants the way
  they find each other (deploy/fastdds/loopback.xml): no multicast, unicast discovery to 127.0.0.1
  for participant indices 0..119 (the same RTPS port mapping). Nothing leaves the machine.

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
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
