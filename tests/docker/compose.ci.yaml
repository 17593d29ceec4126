# The CI run of the node suite in containers (tests/docker/ci.sh brings it up): every node
# its own container, started as ros2 launch would start it, and a `tests` container that
# runs the rclpy integration suite (Jazzy's rclpy 7.1.6 on Fast DDS 2.14 from the wheels)
# against them with `--suite external`. Image: $ORNITHOPTER_CI_IMAGE, the wheels variant of
# docker/Dockerfile (ROS_FROM=wheels) on the local Debian base.
#
# Network: the project's own bridge network `ci` (nothing else on it); every container has
# its own address there and discovers the others as a Jazzy node does by default,
# ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET: SPDP multicast to 239.255.0.1 with TTL 1, which
# stays on this bridge. (Not `internal: true`: Docker's isolation rules for internal
# networks drop packets whose destination is outside the subnet, multicast included, so
# the containers would never discover each other.) No container sends anywhere else.
# Logs: each node writes /logs/<node>.stderr on the volume `logs` (tests read it).
# Profiles: `test` (the rclpy suite against the running nodes), `restart` (a recorder for
# tests/docker/restart.sh: a node container restarted mid-run, the run rolled back).

x-node: &node
  image: ${ORNITHOPTER_CI_IMAGE:?set ORNITHOPTER_CI_IMAGE}
  networks: [ci]
  init: true
  stop_signal: SIGINT
  stop_grace_period: 15s
  entrypoint: ["/bin/bash", "/opt/ornithopter/entrypoint.sh", "/opt/ornithopter/src/tests/docker/run_node.sh"]
  environment: &env
    ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
    ROS_AUTOMATIC_DISCOVERY_RANGE: SUBNET
    RMW_IMPLEMENTATION: rmw_fastrtps_cpp
    ORNITHOPTER_SUITE_ARGS: ${ORNITHOPTER_SUITE_ARGS:-}
    ORNITHOPTER_CLOCK_ARGS: ${ORNITHOPTER_CLOCK_ARGS:-}
    ORNITHOPTER_RUN_ID: ${ORNITHOPTER_RUN_ID:-}
    NO_COLOR: "1"
    # Our lines at INFO (the tests read them); RustDDS only from WARN (at INFO it logs a line
    # per pending event when a participant shuts down, which buried the nodes' own last lines).
    RUST_LOG: info,rustdds=warn
  volumes:
    - logs:/logs

services:
  left_motor:
    <<: *node
    command: [left_motor, motor_node, /left]
  right_motor:
    <<: *node
    command: [right_motor, motor_node, /right]
  left_wing:
    <<: *node
    command: [left_wing, wing_node, /left]
  right_wing:
    <<: *node
    command: [right_wing, wing_node, /right]
  body:
    <<: *node
    command: [body, body_node]
  aggregator:
    <<: *node
    command: [aggregator, aggregator_node]
  sim_clock:
    <<: *node
    command: [sim_clock, sim_clock_node]
  # The restart scenario (tests/docker/restart.sh): records the run's frames as the
  # embedded run's CSV (`ornithopter run --transport dds-record`, participant
  # /suite_observer) into /logs/dds.csv.
  recorder:
    <<: *node
    profiles: ["restart"]
    entrypoint: ["/bin/bash", "/opt/ornithopter/entrypoint.sh", "/bin/bash", "-c"]
    command:
      - >-
        exec "$$ORNITHOPTER_BIN_DIR/ornithopter" run --quiet --transport dds-record
        /opt/ornithopter/share/ornithopter/config/ornithopter.yaml $$ORNITHOPTER_RECORDER_ARGS
        --csv /logs/dds.csv > /logs/recorder.stderr 2>&1
    environment:
      <<: *env
      ORNITHOPTER_RECORDER_ARGS: ${ORNITHOPTER_RECORDER_ARGS:-}
  tests:
    image: ${ORNITHOPTER_CI_IMAGE}
    profiles: ["test"]
    networks: [ci]
    init: true
    environment:
      <<: *env
      ORNITHOPTER_SUITE: external
      ORNITHOPTER_SUITE_LOGS: /logs
    volumes:
      - logs:/logs:ro
    command: ["python3", "-m", "pytest", "-q", "-ra", "-p", "no:cacheprovider",
              "--timeout", "300", "tests/integration", "--backend", "rclpy",
              "--suite", "external"]

networks:
  ci:
    driver: bridge

volumes:
  logs:
