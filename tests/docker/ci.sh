#!/usr/bin/env bash
# The container part of CI (tests/run_all.sh calls it): builds the wheels variant of
# docker/Dockerfile on the local Debian base and brings up tests/docker/compose.ci.yaml:
# every node its own container, and a tests container running the rclpy integration suite
# (Jazzy's rclpy on Fast DDS 2.14) against them. Then stops the nodes with SIGINT and
# checks that none had to be killed, and runs the restart scenario (tests/docker/restart.sh:
# `docker restart` of a node container mid-run, rolled back, CSV = embedded). Removes every
# container, network, volume and image tag it made, also on failure; keeps the cache (base
# image and its tarball, downloaded wheels, the builder's layers).
#   tests/docker/ci.sh BIN_DIR
# BIN_DIR: the host's release binaries (same glibc as the Debian bookworm base).
# $PYTHON: a Python with pytest (reads test_interop's SUITE_PARAMS), default .venv/bin/python.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin_dir=$1
python=${PYTHON:-.venv/bin/python}
cache=${ORNITHOPTER_CACHE:-$HOME/.cache/ornithopter}
base=ornithopter/debian:bookworm
id="ci$$"
image="ornithopter:$id"
project="ornithopter-$id"
compose=(docker-compose -p "$project" -f tests/docker/compose.ci.yaml)
ctx=$(mktemp -d "${TMPDIR:-/tmp}/ornithopter-ctx.XXXXXX")
export ORNITHOPTER_CI_IMAGE="$image" ROS_DOMAIN_ID=65

t0=$SECONDS
lap() { printf '    [docker] %-52s %4ds\n' "$1" $((SECONDS - t0)); t0=$SECONDS; }

cleanup() {
  "${compose[@]}" --profile test down -v --remove-orphans -t 15 >/dev/null 2>&1 || true
  # --no-prune: the untagged layers stay as the builder's cache for the next run.
  docker rmi --no-prune "$image" >/dev/null 2>&1 || true
  rm -rf "$ctx"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

tests/docker/make_base.sh "$base"
lap "base image"

# Wheels are fetched (sdists built) on the host (the image's build containers do not share its TLS
# setup) and installed offline in the image; pip keeps what it already downloaded.
mkdir -p "$cache/wheels"
python3 -m pip wheel -q -w "$cache/wheels" -r tests/requirements-rclpy.txt
lap "wheels (pip wheel, cached)"

# Build context: the repository's files (tracked or new, not ignored), the binaries and
# the wheels. (The builder here is Docker's classic one, which does not read
# docker/Dockerfile.dockerignore.)
git ls-files -z --cached --others --exclude-standard \
  | while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done \
  | xargs -0 cp --parents -t "$ctx"
mkdir -p "$ctx/target/docker-context/bin" "$ctx/target/docker-context/wheels"
for b in motor_node wing_node body_node aggregator_node sim_clock_node suite_launcher ornithopter; do
  # Without debug symbols: a seventh of the size to send and copy into the image.
  strip -o "$ctx/target/docker-context/bin/$b" "$bin_dir/$b"
done
cp -l "$cache"/wheels/* "$ctx/target/docker-context/wheels/" 2>/dev/null \
  || cp "$cache"/wheels/* "$ctx/target/docker-context/wheels/"
# --target runtime: the classic builder builds every stage before its target, and the
# viewer stage (rviz2) exists only for the official ROS images.
docker build -f docker/Dockerfile --target runtime \
  --build-arg ROS_FROM=wheels \
  --build-arg ROS_BASE_IMAGE="$base" --build-arg ROS_CORE_IMAGE="$base" \
  --build-arg PREBUILT_BIN_DIR=target/docker-context/bin \
  --build-arg WHEELS_DIR=target/docker-context/wheels \
  -t "$image" "$ctx" > "$ctx/build.log" 2>&1 || { tail -60 "$ctx/build.log" >&2; exit 1; }
lap "docker build (ROS_FROM=wheels, prebuilt binaries)"

# The nodes run with test_interop's parameters (the module that runs against them).
ORNITHOPTER_SUITE_ARGS=$("$python" -c '
from tests.integration.test_interop import SUITE_PARAMS
text = lambda v: ("true" if v else "false") if isinstance(v, bool) else str(v)
print(" ".join(f"-p {k}:={text(v)}" for k, v in SUITE_PARAMS.items()))')
export ORNITHOPTER_SUITE_ARGS
nodes=(left_motor right_motor left_wing right_wing body aggregator sim_clock)
"${compose[@]}" up -d "${nodes[@]}"
lap "compose up (7 node containers)"

# A failed run of the tests container runs once more (as the host's rclpy step does per
# module: Fast DDS was seen to miss discovery data for a whole run, and a loaded machine
# can keep the suite off the wall-clock pace), against a suite started afresh: the first
# run's voltage tests leave /left/motor at another voltage and crank phase than
# /right/motor, which the mirror tests of a second run against the same suite would see.
# New containers hold no checkpoints, so they start a new run. Both results are printed.
rc=0
for attempt in 1 2; do
  rc=0
  timeout 1200 "${compose[@]}" run --rm tests || rc=$?
  lap "tests container: pytest tests/integration --backend rclpy --suite external"
  [ $rc -eq 0 ] && break
  if [ $attempt -eq 1 ]; then
    echo "    [docker] tests container failed (status $rc): once more, against a fresh suite"
    "${compose[@]}" up -d --force-recreate "${nodes[@]}"
    lap "compose up --force-recreate (7 node containers)"
  fi
done

"${compose[@]}" stop -t 15 >/dev/null 2>&1
killed=()
for service in "${nodes[@]}"; do
  cid=$("${compose[@]}" ps -q "$service")
  status=$(docker inspect -f '{{.State.ExitCode}}' "$cid")
  echo "    [docker] $service exited with status $status after SIGINT"
  [ "$status" = 137 ] && killed+=("$service")
done
if [ $rc -ne 0 ] || [ ${#killed[@]} -gt 0 ]; then
  [ ${#killed[@]} -gt 0 ] && echo "had to be killed (SIGKILL after 15 s): ${killed[*]}" >&2
  echo "--- node logs (last lines):" >&2
  docker run --rm --entrypoint /bin/bash -v "${project}_logs:/logs:ro" "$image" \
    -c 'for f in /logs/*.stderr; do echo "--- $f"; grep -E "ornithopter|^/" "$f" | tail -n 8; done' >&2 || true
  [ $rc -ne 0 ] && exit $rc
  exit 1
fi
echo "    [docker] every node stopped cleanly on SIGINT"

# A node container restarted mid-run (docker restart): the run rolls back and completes
# with the embedded run's CSV.
tests/docker/restart.sh "$bin_dir" "$ctx/restart"
lap "restart scenario (docker restart of /left/wing's container)"
