<?xml version="1.0" encoding="UTF-8" ?>
<!-- situated's DDS configuration: everything stays on the loopback interface.
     Used by every service, tool and test unless CYCLONEDDS_URI is set.
     MaxAutoParticipantIndex is well above the number of processes of one run
     (seven services, tools, recorders), since unicast discovery only reaches
     participant indices up to it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
