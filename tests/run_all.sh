#!/usr/bin/env bash
# Runs every test of the suite on a fresh machine: installs what the tests need (Debian
# packages, a Python venv with pinned packages), builds the node binaries, then runs the Rust
# tests and the Python interop suite against real DDS peers (loopback only).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

step() { printf '\n==> %s\n' "$*"; }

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
step "cargo build --release (binaries used by the interop suite)"
cargo build --release --workspace --bins
step "cargo test"
cargo test --workspace --release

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
