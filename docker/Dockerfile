# Ornithopter node suite on ROS 2 Jazzy. Build from the repository root:
#   docker build -f docker/Dockerfile -t ornithopter:jazzy .
# (or `docker compose -f docker/compose.yaml build`; docs/docker.md explains every step).
#
# Stages:
#   rust-build  rustup + pinned toolchain; cargo builds the node binaries and the CLI (release)
#   ros-build   colcon builds msgs/ (ornithopter_msgs) and the `ornithopter` ament package
#   runtime     ros-core + the install tree; no Rust toolchain, no build-essential
#   viewer      runtime + rviz2 (optional target)
#   suite       the default target: the runtime image
#
# Pins (see docs/docker.md, "What is pinned"):
#   base images  ros:jazzy-ros-base-noble / ros:jazzy-ros-core-noble by index digest, the pair
#                of one official build (ros-base is ros-core plus the build tools and ros_base),
#                so the libraries colcon builds against are the ones the runtime carries;
#                digests as listed by docker-library/repo-info at commit 0ad68ff2 (images of
#                2026-09-09).
#   rustup       1.29.0, sha256 of rustup-init per architecture from static.rust-lang.org.
#   toolchain    Rust 1.95.0 (our machines' rust-toolchain), crates by Cargo.lock (--locked).
#   apt          ROS packages come from the ROS apt repository, which keeps only its latest
#                sync, so they are not version-pinned; the digest fixes everything else.

ARG ROS_BASE_IMAGE=ros:jazzy-ros-base-noble@sha256:386d06ec6d4188f731bae5678e07b4cb64a4e4d4152090c0bd1f881dcf7706f5
ARG ROS_CORE_IMAGE=ros:jazzy-ros-core-noble@sha256:0fca5eb8d5e2240dcf0c002065c3eb13efe126f4d9382503917ea7ffdce694bc

# ---------------------------------------------------------------------------------------
FROM ${ROS_BASE_IMAGE} AS rust-build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]

ARG RUSTUP_VERSION=1.29.0
ARG RUSTUP_SHA256_X86_64=4acc9acc76d5079515b46346a485974457b5a79893cfb01112423c89aeb5aa10
ARG RUSTUP_SHA256_AARCH64=9732d6c5e2a098d3521fca8145d826ae0aaa067ef2385ead08e6feac88fa5792
ARG RUST_TOOLCHAIN=1.95.0
ENV RUSTUP_HOME=/usr/local/rustup \
    CARGO_HOME=/usr/local/cargo \
    PATH=/usr/local/cargo/bin:${PATH}

# ros-base already has curl, ca-certificates and build-essential (cc is cargo's linker).
RUN arch="$(uname -m)" \
 && case "${arch}" in \
      x86_64) sha="${RUSTUP_SHA256_X86_64}" ;; \
      aarch64) sha="${RUSTUP_SHA256_AARCH64}" ;; \
      *) echo "no pinned rustup-init for ${arch}" >&2; exit 1 ;; \
    esac \
 && curl --proto '=https' --tlsv1.2 -sSfL -o /tmp/rustup-init \
      "https://static.rust-lang.org/rustup/archive/${RUSTUP_VERSION}/${arch}-unknown-linux-gnu/rustup-init" \
 && echo "${sha}  /tmp/rustup-init" | sha256sum --check --strict \
 && chmod +x /tmp/rustup-init \
 && /tmp/rustup-init -y --no-modify-path --profile minimal --default-toolchain "${RUST_TOOLCHAIN}" \
 && rm /tmp/rustup-init \
 && rustc --version \
 && cargo --version

WORKDIR /src
# The whole workspace (docker/Dockerfile.dockerignore leaves out target/, .git, .venv).
COPY . .
# Cargo.lock pins every crate (rustdds 0.11.1 for ros2-interfaces-jazzy, see Cargo.toml).
RUN cargo build --release --locked -p ornithopter_ros --bins -p ornithopter

# ---------------------------------------------------------------------------------------
FROM ${ROS_BASE_IMAGE} AS ros-build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]

WORKDIR /ws
COPY msgs/ src/ornithopter_msgs/
COPY docker/ament/ornithopter/ src/ornithopter/
COPY config/ config/
COPY --from=rust-build \
     /src/target/release/motor_node \
     /src/target/release/wing_node \
     /src/target/release/body_node \
     /src/target/release/aggregator_node \
     /src/target/release/sim_clock_node \
     /src/target/release/suite_launcher \
     /src/target/release/ornithopter \
     bin/
# Everything ornithopter_msgs needs (rosidl_default_generators, std_msgs,
# builtin_interfaces) is part of ros-base; no rosdep step is needed.
RUN source "/opt/ros/${ROS_DISTRO}/setup.bash" \
 && colcon build \
      --merge-install \
      --install-base /opt/ornithopter \
      --event-handlers console_direct+ \
      --cmake-args \
        -DCMAKE_BUILD_TYPE=Release \
        -DBUILD_TESTING=OFF \
        -DORNITHOPTER_BIN_DIR=/ws/bin \
        -DORNITHOPTER_CONFIG_DIR=/ws/config

# ---------------------------------------------------------------------------------------
FROM ${ROS_CORE_IMAGE} AS runtime
SHELL ["/bin/bash", "-o", "pipefail", "-c"]

# robot_state_publisher for /robot_description; both RMWs (Fast DDS is Jazzy's default);
# pytest for the rclpy backend of tests/integration (plot labels use an embedded font).
# Versions come with the pinned base image's apt sources; the ROS repository keeps only its
# latest sync, so `pkg=version` pins would break on the next sync (see header).
# hadolint ignore=DL3008
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      "ros-${ROS_DISTRO}-robot-state-publisher" \
      "ros-${ROS_DISTRO}-rmw-fastrtps-cpp" \
      "ros-${ROS_DISTRO}-rmw-cyclonedds-cpp" \
      python3-pytest \
 && rm -rf /var/lib/apt/lists/*

COPY --from=ros-build /opt/ornithopter /opt/ornithopter
# The integration suite as it sits in the repository (tests/integration reads the .msg
# definitions from msgs/msg and starts the nodes with config/ornithopter.yaml).
COPY config/ /opt/ornithopter/src/config/
COPY msgs/msg/ /opt/ornithopter/src/msgs/msg/
COPY tests/ /opt/ornithopter/src/tests/
COPY docker/cyclonedds.xml /opt/ornithopter/cyclonedds.xml
COPY docker/entrypoint.sh /opt/ornithopter/entrypoint.sh

RUN ln -s /opt/ornithopter/lib/ornithopter/ornithopter /usr/local/bin/ornithopter \
 && if command -v rustc || command -v cargo || [ -e /usr/local/cargo ]; then \
      echo "runtime image must not carry a Rust toolchain" >&2; exit 1; \
    fi

# ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: the Rust nodes' DDS participants use loopback
# only, so the rclpy side (either RMW) discovers them on 127.0.0.1 without multicast.
# CYCLONEDDS_URI is read only when RMW_IMPLEMENTATION=rmw_cyclonedds_cpp.
ENV ORNITHOPTER_BIN_DIR=/opt/ornithopter/lib/ornithopter \
    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST \
    CYCLONEDDS_URI=file:///opt/ornithopter/cyclonedds.xml \
    RMW_IMPLEMENTATION=rmw_fastrtps_cpp

WORKDIR /opt/ornithopter/src
ENTRYPOINT ["/bin/bash", "/opt/ornithopter/entrypoint.sh"]
CMD ["ros2", "launch", "ornithopter", "ornithopter.launch.py"]

# ---------------------------------------------------------------------------------------
FROM runtime AS viewer
# hadolint ignore=DL3008
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      "ros-${ROS_DISTRO}-rviz2" \
      "ros-${ROS_DISTRO}-rviz-default-plugins" \
 && rm -rf /var/lib/apt/lists/*
# Sim time: the suite stamps every message (and /tf) with the time of /clock.
CMD ["rviz2", "-d", "/opt/ornithopter/share/ornithopter/config/ornithopter.rviz", \
     "--ros-args", "-p", "use_sim_time:=true"]

# ---------------------------------------------------------------------------------------
# Default target (`docker build` without --target): the suite's runtime image.
FROM runtime AS suite
