<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The wheelchair host of the two-host split without multicast: DDS on the interface holding
  10.250.0.2, discovery by unicast to the other host (10.250.0.3) and to this host's own
  address (for the other participants on this host).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="10.250.0.2" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="10.250.0.3" />
        <Peer address="10.250.0.2" />
      </Peers>
      <LeaseDuration>3s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
