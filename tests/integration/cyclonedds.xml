<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration of the test peers: loopback only, no multicast.
     Discovery is unicast to the well-known ports of participant indices 0..MaxAutoParticipantIndex
     on 127.0.0.1; ParticipantIndex auto gives every Cyclone participant its own index, without
     which RustDDS does not find a Cyclone participant that started before it. -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/master/etc/cyclonedds.xsd">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
