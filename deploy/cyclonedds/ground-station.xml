<?xml version="1.0" encoding="UTF-8" ?>
<!-- A ground station on a LAN: pick the interface and list the other hosts (scoring workers,
     operator laptops) as unicast peers; multicast off for Wi-Fi friendliness.
     Set PLAN3D_IFACE and PLAN3D_PEER before use, e.g.
       PLAN3D_IFACE=eth0 PLAN3D_PEER=192.168.1.20 CYCLONEDDS_URI=file://.../ground-station.xml -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="${PLAN3D_IFACE:-eth0}"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer address="${PLAN3D_PEER:-127.0.0.1}"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
