#!/usr/bin/env bash
# Runs every test of the suite on a fresh machine: installs what the tests need (Debian
# packages, a Python venv with pinned packages), builds the node binaries, then runs the Rust
# tests and the Python interop suite against real DDS peers (loopback only).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

step_start=$SECONDS
step() {
  printf '\n==> %s   [previous step %ds, total %ds]\n' "$*" $((SECONDS - step_start)) "$SECONDS"
  step_start=$SECONDS
}

# Every DDS participant the tests start discovers over loopback only: nothing multicasts on
# the machine's network interfaces (the host harness uses its own network namespaces).
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
unset ROS_STATIC_PEERS

# 1. Debian packages (Cyclone/Fast DDS peers, fonts for plots, compilers for the C++ peer).
if [ -s tests/apt-packages.txt ]; then
  mapfile -t pkgs < <(grep -v -E '^\s*(#|$)' tests/apt-packages.txt)
  missing=()
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    step "apt-get install ${missing[*]}"
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
fi

# 2. Python venv for the interop suite.
if [ -s tests/requirements.txt ]; then
  step "python venv (.venv) with tests/requirements.txt"
  [ -x .venv/bin/python ] || python3 -m venv .venv
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -r tests/requirements.txt
fi

# 3. Rust and repository checks: format, lints, docs, references; then build and tests.
step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy (workspace lints; warnings are errors)"
cargo clippy --workspace --all-targets -- -D warnings
step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
step "references inside the repository (.ci/check_refs.py)"
python3 .ci/check_refs.py
step "no module cycles (.ci/check_cycles.py)"
python3 .ci/check_cycles.py
step "cargo build --release (binaries used by the interop suite)"
cargo build --release --workspace --bins
step "cargo test"
# Bounded (a build from nothing and the tests take 6 min here): a test whose DDS
# participants live in the test process itself, not in a watched child
# (nodes/ros/tests/common/mod.rs, `in_own_process`), cannot be started afresh when caught in
# RustDDS's setup deadlock (docs/ros.md, "Process hygiene"); it must fail the run, not hold it.
timeout --kill-after=30 2400 cargo test --workspace --release

# 4. Python tests: static checks (launch file, URDF, compose), then the interop suite: the
#    node binaries as separate processes, watched and commanded by a Cyclone DDS peer
#    (Python) and by a Fast DDS peer (C++, built from the ROS types' IDL during the run),
#    loopback only. Every wait in them is bounded; `-ra` lists skips with their reasons.
if [ -d tests/integration ] || [ -d tests/static ]; then
  step "pytest (static checks, Cyclone DDS and Fast DDS interop)"
  export ORNITHOPTER_BIN_DIR="$root/target/release"
  .venv/bin/python -m pytest -q -ra --timeout 300 tests --backend cyclone --ignore tests/hosts
fi

# 5. The suite across hosts (tests/hosts): every node process in its own network namespace
#    on a private bridge, with packet loss and partitions; CSVs compared with the embedded
#    run. Needs root (CI runs as root; skipped otherwise); about 2 minutes, bounded at 10.
if [ -d tests/hosts ]; then
  step "pytest tests/hosts (network namespaces: loss, partitions)"
  export ORNITHOPTER_BIN_DIR="$root/target/release"
  timeout --kill-after=30 600 .venv/bin/python -m pytest -q -ra --timeout 300 tests/hosts
fi

# 6. The same integration suite with the rclpy backend: ROS 2 Jazzy's rclpy 7.1.6 on its
#    default RMW (rmw_fastrtps_cpp, Fast DDS 2.14.5) from the pinned ros-jazzy-* wheels,
#    ornithopter_msgs (and tf2_msgs) generated for it with the wheels' rosidl generators.
#    The venv and the generated interfaces are cached by the hash of their inputs.
cache=${ORNITHOPTER_CACHE:-$HOME/.cache/ornithopter}
if [ -d tests/integration ] && [ -s tests/requirements-rclpy.txt ]; then
  step "rclpy venv and interfaces (tests/requirements-rclpy.txt, tests/docker/build_interfaces.sh)"
  python3 -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))' \
    || { echo "the ros-jazzy-* wheels need Python 3.11; python3 is $(python3 --version)" >&2; exit 1; }
  key=$(cat tests/requirements-rclpy.txt msgs/package.xml msgs/CMakeLists.txt msgs/msg/*.msg \
          tests/docker/build_interfaces.sh tests/docker/wheels_prefix_fixup.cmake \
          tests/docker/tf2_msgs/package.xml tests/docker/tf2_msgs/CMakeLists.txt \
          tests/docker/tf2_msgs/msg/*.msg | sha256sum | cut -c1-16)
  rclpy_env="$cache/rclpy-$key"
  if [ ! -f "$rclpy_env/install/env.sh" ]; then
    rm -rf "$rclpy_env"
    mkdir -p "$cache"
    python3 -m venv "$rclpy_env/venv"
    "$rclpy_env/venv/bin/python" -m pip install -q --upgrade pip
    "$rclpy_env/venv/bin/python" -m pip install -q -r tests/requirements-rclpy.txt
    tests/docker/build_interfaces.sh "$rclpy_env/venv" "$rclpy_env/install.part"
    # The prefix's env.sh names the final path.
    sed -i "s|$rclpy_env/install.part|$rclpy_env/install|g" "$rclpy_env/install.part/env.sh"
    mv "$rclpy_env/install.part" "$rclpy_env/install"
  else
    echo "cached: $rclpy_env"
  fi
  step "pytest tests/integration --backend rclpy (Jazzy rclpy on Fast DDS 2.14, loopback)"
  # One pytest process per module: a module's rclpy peer is then the first Fast DDS
  # participant of its process (after earlier modules' contexts were shut down in the same
  # process, a new Fast DDS participant was seen to miss some of the suite's participants
  # for a whole module on the loaded 2-core machine).
  (
    # shellcheck source=/dev/null
    source "$rclpy_env/install/env.sh"
    export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
    failed=()
    for module in tests/integration/test_*.py; do
      echo "--- $module"
      # A failed module runs once more in a fresh process and domain: Fast DDS was seen to
      # miss some of the suite's discovery data for a whole run (docs/ros.md, ROS graph
      # conventions, known gap; the whole-module silences once blamed on it were the test
      # peer's spin thread, fixed in the rclpy backend); both runs' results are printed.
      for attempt in 1 2; do
        rc=0
        python -m pytest -q -ra --timeout 300 -p no:cacheprovider "$module" --backend rclpy \
          || rc=$?
        # 5: every test skipped at collection (test_wire_types: Cyclone only).
        { [ $rc -eq 0 ] || [ $rc -eq 5 ]; } && break
        [ $attempt -eq 1 ] && echo "--- $module failed (status $rc): once more"
        [ $attempt -eq 2 ] && failed+=("$module")
      done
    done
    if [ ${#failed[@]} -gt 0 ]; then
      echo "rclpy backend: failed in ${failed[*]}" >&2
      exit 1
    fi
  )
fi

# 7. The container: the wheels variant of docker/Dockerfile built on a Debian base made
#    here (debootstrap + docker import: no registry to pull from), every node its own
#    container (tests/docker/compose.ci.yaml), the rclpy suite in a tests container.
#    About 15 min on a fresh machine, about 10 min when the builder's layers are kept and
#    only the binaries changed (docs/docker.md, the CI image). ORNITHOPTER_DOCKER_CI=0 skips it (a machine without
#    Docker Engine).
if [ -x tests/docker/ci.sh ] && [ "${ORNITHOPTER_DOCKER_CI:-1}" != 0 ]; then
  step "docker: local base image, image build, compose suite + rclpy tests container"
  PYTHON="$root/.venv/bin/python" tests/docker/ci.sh "$root/target/release"
elif [ -x tests/docker/ci.sh ]; then
  step "docker: skipped (ORNITHOPTER_DOCKER_CI=0; docs/docker.md)"
fi
step "done"
