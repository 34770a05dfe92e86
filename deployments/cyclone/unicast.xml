<?xml version="1.0" encoding="UTF-8"?>
<!-- Networks without multicast (many Wi-Fi access points, VPNs): unicast discovery to a
     list of peers. Set COMAP_DDS_PEER_1.. COMAP_DDS_PEER_3 to the hosts of the master and
     slaves (a host may list itself); unset ones default to this host. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${COMAP_DDS_INTERFACE:-}" autodetermine="${COMAP_DDS_AUTODETERMINE:-true}" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${COMAP_DDS_PEER_1:-127.0.0.1}"/>
        <Peer address="${COMAP_DDS_PEER_2:-127.0.0.1}"/>
        <Peer address="${COMAP_DDS_PEER_3:-127.0.0.1}"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="8MiB"/>
      <SocketSendBufferSize min="default" max="4MiB"/>
      <Watermarks>
        <WhcHigh>8MiB</WhcHigh>
        <WhcLow>2MiB</WhcLow>
        <WhcHighInit>4MiB</WhcHighInit>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>
