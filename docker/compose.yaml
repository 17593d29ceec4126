# Ornithopter node suite on ROS 2 Jazzy (docs/docker.md).
#
#   docker compose -f docker/compose.yaml build
#   docker compose -f docker/compose.yaml up suite              # the whole suite
#   docker compose -f docker/compose.yaml exec suite ros2 node list
#   docker compose -f docker/compose.yaml run --rm tests        # rclpy integration suite
#   docker compose -f docker/compose.yaml --profile viewer up rviz
#
# RMW of the ROS 2 side (rclpy, ros2 CLI, robot_state_publisher, rviz2):
#   RMW_IMPLEMENTATION=rmw_cyclonedds_cpp docker compose -f docker/compose.yaml up suite
# The Rust nodes speak RTPS themselves and interoperate with either.
#
# Networking: the suite's DDS participants use the loopback interface only, so every
# container that talks to them joins the suite container's network namespace
# (network_mode: service:suite) and IPC namespace (Fast DDS's shared-memory transport
# between rclpy, ros2 CLI and rviz2). The tests service starts its own copy of the suite
# inside its own container and namespace, so it never collides with a running `suite`.
name: ornithopter

x-ros-environment: &ros-environment
  ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
  RMW_IMPLEMENTATION: ${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}
  ROS_AUTOMATIC_DISCOVERY_RANGE: LOCALHOST

x-suite-build: &suite-build
  context: ..
  dockerfile: docker/Dockerfile
  target: suite

services:
  suite:
    image: ornithopter:jazzy
    build: *suite-build
    command: ["ros2", "launch", "ornithopter", "ornithopter.launch.py"]
    environment: *ros-environment
    ipc: shareable
    init: true
    stop_signal: SIGINT
    stop_grace_period: 15s

  tests:
    image: ornithopter:jazzy
    build: *suite-build
    profiles: ["test"]
    command: ["pytest", "-q", "tests/integration", "--backend", "rclpy"]
    environment: *ros-environment
    init: true

  rviz:
    image: ornithopter:jazzy-viewer
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: viewer
    profiles: ["viewer"]
    depends_on: [suite]
    network_mode: service:suite
    ipc: service:suite
    environment:
      <<: *ros-environment
      DISPLAY: ${DISPLAY:-:0}
      QT_X11_NO_MITSHM: "1"
    volumes:
      - /tmp/.X11-unix:/tmp/.X11-unix:ro
