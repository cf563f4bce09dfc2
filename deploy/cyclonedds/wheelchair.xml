<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The wheelchair host of the two-host split: DDS on the interface holding 10.250.0.2 only
  (the netns rig's veth end, deploy/rig/rig.sh, or the container's address on the rig
  network, docker/docker-compose.yml), discovery by multicast on that link.
  The variant without multicast is wheelchair-unicast.xml.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="10.250.0.2" />
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
