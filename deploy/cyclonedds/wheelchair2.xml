<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The second wheelchair of the two-robot rig (wheelchair.xml is the first): DDS on the
  interface holding 10.250.0.4 only
  (the netns rig's veth end, deploy/rig/rig.sh, or the container's address on the rig
  network, docker/docker-compose.yml), discovery by multicast on that link.
  Multicast discovery only (the two-robot rig has no unicast variant).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="10.250.0.4" />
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
