<?xml version="1.0" encoding="UTF-8" ?>
<!-- A ground station on a LAN: pick the interface and list the other hosts (scoring workers,
     operator laptops) as unicast peers; multicast off for Wi-Fi friendliness.
     Set PLAN3D_IFACE and PLAN3D_PEER before use, e.g.
       PLAN3D_IFACE=eth0 PLAN3D_PEER=192.168.1.20 CYCLONEDDS_URI=file://.../ground-station.xml
     DDS Security: append an identity's configuration made by tools/make-security,
       ...ground-station.xml,file://DIR/IDENTITY/cyclonedds.xml (docs/DDS.md, "DDS Security"). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="${PLAN3D_IFACE:-eth0}"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Datagrams that fit a 1500-byte Ethernet/Wi-Fi MTU: Cyclone's default (14720 B) is split
           into IP fragments, and a lost fragment costs a heartbeat round (100 ms) per large sample.
           Measured across two hosts (veth): plan reply overhead 104 ms -> 14 ms. -->
      <MaxMessageSize>1400B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer address="${PLAN3D_PEER:-127.0.0.1}"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
