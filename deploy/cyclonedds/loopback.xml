<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS on the loopback interface only: every mrslam process on one host, and every
  test. Cyclone otherwise picks the first non-loopback interface and would send discovery
  traffic to the machine's network. Loopback has no multicast, so discovery is unicast to
  127.0.0.1 with automatic participant indices (ports per participant).
  Use: CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml, or a service's
  `dds_config` option, which the services pass to dds_create_domain.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
      <!-- How long after a process dies its peers drop it (Cyclone's default is 10 s). -->
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
