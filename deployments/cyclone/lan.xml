<?xml version="1.0" encoding="UTF-8"?>
<!-- A robot LAN with multicast: SPDP discovery by multicast on the interface Cyclone picks,
     large socket buffers for ~150 KB scans, Ethernet-sized fragments.
     comap processes take COMAP_DDS_INTERFACE (e.g. wlan0) to choose the interface and
     COMAP_DDS_PEERS to add unicast peers (common/dds/cyclone_config.h); this file has no
     <Interfaces> element so that those can be added to it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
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
