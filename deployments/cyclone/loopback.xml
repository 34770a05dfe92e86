<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback only: tests and ./comap demo. No multicast (Linux lo has none), unicast
     discovery to the local port range, large-sample tuning for ~150 KB scans. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Loopback's MTU is 64 KiB: fewer, larger datagrams per scan. -->
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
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
