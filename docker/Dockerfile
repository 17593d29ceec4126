# Ornithopter node suite on ROS 2 Jazzy. Build from the repository root:
#   docker build -f docker/Dockerfile -t ornithopter:jazzy .
# (or `docker compose -f docker/compose.yaml build`; docs/docker.md explains every step).
#
# Stages:
#   rust-build  rustup + pinned toolchain; cargo builds the node binaries and the CLI (release)
#               (or, with PREBUILT_BIN_DIR, takes binaries built outside the image)
#   ros-build   builds msgs/ (ornithopter_msgs) and the `ornithopter` ament package
#   runtime     ROS 2 + the install tree; no Rust toolchain, no compiler
#   viewer      runtime + rviz2 (optional target; official ROS images only)
#   suite       the default target: the runtime image
#
# Where ROS 2 comes from (build argument ROS_FROM):
#   apt     (default) the official images ros:jazzy-ros-base-noble / ros:jazzy-ros-core-noble:
#           /opt/ros/jazzy, colcon, ros2 CLI, launch, both RMWs.
#   wheels  any Debian bookworm image (e.g. the local base that tests/docker/make_base.sh
#           makes where no registry can be pulled from; pass it as ROS_BASE_IMAGE and
#           ROS_CORE_IMAGE) plus the ros-jazzy-* wheels of tests/requirements-rclpy.txt:
#           rclpy 7.1.6 on Fast DDS 2.14, the interfaces generated with the wheels' rosidl
#           generators. No ros2 CLI, no launch, no robot_state_publisher (docs/docker.md).
#           WHEELS_DIR (a folder of the build context filled by `pip wheel`) installs
#           the wheels offline; empty = from the package index.
# PREBUILT_BIN_DIR (a folder of the build context) skips rustup and cargo and takes the
# release binaries from there (built on a glibc no newer than the base's).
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
#   wheels       every ros-jazzy-* wheel by version (tests/requirements-rclpy.txt).

ARG ROS_BASE_IMAGE=ros:jazzy-ros-base-noble@sha256:386d06ec6d4188f731bae5678e07b4cb64a4e4d4152090c0bd1f881dcf7706f5
ARG ROS_CORE_IMAGE=ros:jazzy-ros-core-noble@sha256:0fca5eb8d5e2240dcf0c002065c3eb13efe126f4d9382503917ea7ffdce694bc

# ---------------------------------------------------------------------------------------
FROM ${ROS_BASE_IMAGE} AS rust-build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]

ARG RUSTUP_VERSION=1.29.0
ARG RUSTUP_SHA256_X86_64=4acc9acc76d5079515b46346a485974457b5a79893cfb01112423c89aeb5aa10
ARG RUSTUP_SHA256_AARCH64=9732d6c5e2a098d3521fca8145d826ae0aaa067ef2385ead08e6feac88fa5792
ARG RUST_TOOLCHAIN=1.95.0
ARG PREBUILT_BIN_DIR=
ARG WHEELS_DIR=
ENV RUSTUP_HOME=/usr/local/rustup \
    CARGO_HOME=/usr/local/cargo \
    PATH=/usr/local/cargo/bin:${PATH}

WORKDIR /src
# The whole workspace (docker/Dockerfile.dockerignore leaves out target/, .git, .venv).
COPY . .
# ros-base already has curl, ca-certificates and build-essential (cc is cargo's linker).
# Cargo.lock pins every crate (rustdds 0.11.1 for ros2-interfaces-jazzy, see Cargo.toml).
# /staged/wheels: the wheels of WHEELS_DIR for ros-build (empty without).
RUN mkdir -p /staged/wheels \
 && if [ -n "${WHEELS_DIR}" ]; then cp -a "${WHEELS_DIR}"/. /staged/wheels/ ; fi \
 && if [ -n "${PREBUILT_BIN_DIR}" ]; then \
      mkdir -p target/release \
      && cp -a "${PREBUILT_BIN_DIR}"/. target/release/ ; \
    else \
      arch="$(uname -m)" \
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
      && cargo build --release --locked -p ornithopter_ros --bins -p ornithopter ; \
    fi

# ---------------------------------------------------------------------------------------
FROM ${ROS_BASE_IMAGE} AS ros-build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ARG ROS_FROM=apt
ARG WHEELS_DIR=

# wheels: Python 3.11 and the compilers of the generated type support, then a venv
# /opt/ros-wheels with the pinned wheels (offline from WHEELS_DIR, else from the index).
# /opt/ros-wheels stays empty with apt.
# hadolint ignore=DL3008
RUN mkdir -p /opt/ros-wheels \
 && if [ "${ROS_FROM}" = wheels ]; then \
      apt-get update \
      && apt-get install -y --no-install-recommends \
           python3 python3-venv python3-dev cmake make g++ \
      && rm -rf /var/lib/apt/lists/* ; \
    fi
WORKDIR /ws
COPY tests/requirements-rclpy.txt tests/requirements-rclpy.txt
COPY --from=rust-build /staged/wheels/ wheels/
RUN if [ "${ROS_FROM}" = wheels ]; then \
      python3 -m venv /opt/ros-wheels \
      && if [ -n "${WHEELS_DIR}" ]; then \
           /opt/ros-wheels/bin/pip install -q --no-index --find-links /ws/wheels \
             -r tests/requirements-rclpy.txt ; \
         else \
           /opt/ros-wheels/bin/pip install -q -r tests/requirements-rclpy.txt ; \
         fi ; \
    fi \
 && rm -rf /ws/wheels

COPY msgs/ src/ornithopter_msgs/
COPY docker/ament/ornithopter/ src/ornithopter/
COPY config/ config/
# The interface build scripts (only these: a change elsewhere in tests/ keeps this cache).
COPY tests/docker/ tests/docker/
COPY --from=rust-build \
     /src/target/release/motor_node \
     /src/target/release/wing_node \
     /src/target/release/body_node \
     /src/target/release/aggregator_node \
     /src/target/release/sim_clock_node \
     /src/target/release/suite_launcher \
     /src/target/release/ornithopter \
     bin/
# apt: everything ornithopter_msgs needs (rosidl_default_generators, std_msgs,
# builtin_interfaces) is part of ros-base; colcon builds both packages.
# wheels: tests/docker/build_interfaces.sh generates ornithopter_msgs (and tf2_msgs, not
# among the wheels) with the wheels' rosidl generators; cmake installs the ament package.
RUN if [ "${ROS_FROM}" = wheels ]; then \
      tests/docker/build_interfaces.sh /opt/ros-wheels /opt/ornithopter src/ornithopter_msgs \
      && export AMENT_PREFIX_PATH=/opt/ornithopter:/opt/ros-wheels \
      && cmake -S src/ornithopter -B build/ornithopter \
           -DCMAKE_INSTALL_PREFIX=/opt/ornithopter \
           -DPython3_EXECUTABLE=/opt/ros-wheels/bin/python3 \
           -DCMAKE_PREFIX_PATH="/opt/ornithopter;/opt/ros-wheels" \
           -DORNITHOPTER_BIN_DIR=/ws/bin \
           -DORNITHOPTER_CONFIG_DIR=/ws/config \
      && cmake --install build/ornithopter ; \
    else \
      source "/opt/ros/${ROS_DISTRO}/setup.bash" \
      && colcon build \
           --merge-install \
           --install-base /opt/ornithopter \
           --event-handlers console_direct+ \
           --packages-select ornithopter_msgs ornithopter \
           --cmake-args \
             -DCMAKE_BUILD_TYPE=Release \
             -DBUILD_TESTING=OFF \
             -DORNITHOPTER_BIN_DIR=/ws/bin \
             -DORNITHOPTER_CONFIG_DIR=/ws/config ; \
    fi

# ---------------------------------------------------------------------------------------
FROM ${ROS_CORE_IMAGE} AS runtime
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
ARG ROS_FROM=apt

# apt: robot_state_publisher for /robot_description; both RMWs (Fast DDS is Jazzy's
# default); pytest for the rclpy backend of tests/integration (plot labels use an embedded
# font). Versions come with the pinned base image's apt sources; the ROS repository keeps
# only its latest sync, so `pkg=version` pins would break on the next sync (see header).
# wheels: the Python the venv of ros-build runs on (pytest and rclpy are in the venv).
# hadolint ignore=DL3008
RUN apt-get update \
 && if [ "${ROS_FROM}" = wheels ]; then \
      apt-get install -y --no-install-recommends python3 python3-venv procps ; \
    else \
      apt-get install -y --no-install-recommends \
        "ros-${ROS_DISTRO}-robot-state-publisher" \
        "ros-${ROS_DISTRO}-rmw-fastrtps-cpp" \
        "ros-${ROS_DISTRO}-rmw-cyclonedds-cpp" \
        python3-pytest ; \
    fi \
 && rm -rf /var/lib/apt/lists/*

COPY --from=ros-build /opt/ornithopter /opt/ornithopter
COPY --from=ros-build /opt/ros-wheels /opt/ros-wheels
# The integration suite as it sits in the repository (tests/integration reads the .msg
# definitions from msgs/msg and starts the nodes with config/ornithopter.yaml).
COPY config/ /opt/ornithopter/src/config/
COPY msgs/msg/ /opt/ornithopter/src/msgs/msg/
COPY msgs/tests/type_hashes.txt /opt/ornithopter/src/msgs/tests/type_hashes.txt
COPY tests/ /opt/ornithopter/src/tests/
COPY docker/cyclonedds.xml /opt/ornithopter/cyclonedds.xml
COPY docker/entrypoint.sh /opt/ornithopter/entrypoint.sh

RUN ln -s /opt/ornithopter/lib/ornithopter/ornithopter /usr/local/bin/ornithopter \
 && if command -v rustc || command -v cargo || [ -e /usr/local/cargo ]; then \
      echo "runtime image must not carry a Rust toolchain" >&2; exit 1; \
    fi

# ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: `ros2 launch` runs the whole suite in one
# container, so discovery stays on its loopback (nodes and rclpy/ros2 of either RMW read it);
# containers that talk across a network set SUBNET (tests/docker/compose.ci.yaml).
# CYCLONEDDS_URI is read only when RMW_IMPLEMENTATION=rmw_cyclonedds_cpp.
# ROS_DISTRO: set by the official images; the wheels are Jazzy's too.
ENV ORNITHOPTER_BIN_DIR=/opt/ornithopter/lib/ornithopter \
    ROS_DISTRO=jazzy \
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
