<?xml version="1.0" encoding="UTF-8"?>
<!-- A robot LAN with multicast: SPDP discovery by multicast on the interface Cyclone picks
     (override with COMAP_DDS_INTERFACE, e.g. wlan0), large socket buffers for ~150 KB
     scans, Ethernet-sized fragments. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${COMAP_DDS_INTERFACE:-}" autodetermine="${COMAP_DDS_AUTODETERMINE:-true}"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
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
