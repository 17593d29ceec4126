<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration for rclpy / ros2cli / rviz2 with RMW_IMPLEMENTATION=rmw_cyclonedds_cpp
  inside the ornithopter containers (CYCLONEDDS_URI points here). The suite's Rust nodes use
  only the loopback network, so: loopback interface, no multicast, unicast discovery of the
  participants on 127.0.0.1 by participant index (without ParticipantIndex auto Cyclone does not
  find RustDDS participants that started first). MaxAutoParticipantIndex 32 covers the seven
  suite nodes, robot_state_publisher, rviz2, the ros2 daemon and the tests (Cyclone's default
  of 9 would not).
-->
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
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
