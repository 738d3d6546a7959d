<?xml version="1.0" encoding="UTF-8" ?>
<!-- One machine: loopback only, no multicast, peers found by unicast on 127.0.0.1.
     export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml
     DDS Security: append an identity's configuration made by tools/make-security,
       ...loopback.xml,file://DIR/IDENTITY/cyclonedds.xml (docs/DDS.md, "DDS Security"). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
