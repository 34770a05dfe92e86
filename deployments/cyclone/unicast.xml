<?xml version="1.0" encoding="UTF-8"?>
<!-- Networks without multicast (many Wi-Fi access points, VPNs): unicast discovery to a
     list of peers. comap processes take the peers from COMAP_DDS_PEERS, any number,
     separated by spaces or commas (COMAP_DDS_PEERS="10.0.0.1 10.0.0.2 robot3"; a host may
     list itself), and the interface from COMAP_DDS_INTERFACE (common/dds/cyclone_config.h).
     This host itself is always a peer, so processes on one host find each other. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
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
