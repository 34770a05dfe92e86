<?xml version="1.0" encoding="UTF-8"?>
<!-- Test only (tests/integration/faults_test.cpp): deployments/cyclone/loopback.xml with 5 % of
     every participant's outgoing datagrams dropped (Internal/Test/XmitLossiness, per mille),
     data and discovery alike. Datagrams of at most 8000 bytes, so a scan of ~120 KB travels as
     ~15 of them (as over a LAN, where the MTU splits it) instead of 2, and a lost one costs a
     repair of one fragment. Participants announce themselves every second instead of every
     30 s: a lost announcement otherwise delays discovery by half a minute, which is what the
     test is not about. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>8000B</MaxMessageSize>
      <FragmentSize>4000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="8MiB"/>
      <SocketSendBufferSize min="default" max="4MiB"/>
      <Watermarks>
        <WhcHigh>8MiB</WhcHigh>
        <WhcLow>2MiB</WhcLow>
        <WhcHighInit>4MiB</WhcHighInit>
      </Watermarks>
      <Test>
        <XmitLossiness>50</XmitLossiness>
      </Test>
    </Internal>
  </Domain>
</CycloneDDS>
