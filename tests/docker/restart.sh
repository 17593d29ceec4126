#!/usr/bin/env bash
# The restart scenario of the container suite (tests/docker/ci.sh runs it after the rclpy
# suite, with the same image): every node its own container (tests/docker/compose.ci.yaml)
# plus a recorder container; one second into a paced run, `docker restart` of the
# left wing's container. docker sends SIGTERM: the node stops, keeping its checkpoints in
# the container's file system (nodes/ros/src/stop_signal.rs), the container starts again,
# the node rejoins with a new incarnation and the sim clock rolls every participant back to
# their last common checkpoint (docs/ros.md, "Checkpoints, rollback and restart"). Passes
# when the run completes (every container and the recorder exit 0), the clock logged the
# rollback, and the recorded CSV is byte for byte the embedded run's.
#   tests/docker/restart.sh BIN_DIR WORK_DIR
# Expects ORNITHOPTER_CI_IMAGE and ROS_DOMAIN_ID (set by ci.sh); brings its containers up
# and down itself (compose project ornithopter-restart-<pid>), also on failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin_dir=$1 work=$2
project="ornithopter-restart-$$"
compose=(docker-compose -p "$project" -f tests/docker/compose.ci.yaml --profile restart)
nodes=(left_motor right_motor left_wing right_wing body aggregator sim_clock)

# 3 001 steps of 1 ms at half real time (6 s of stepping), checkpoints every 16 exchange
# steps: long enough that the restart lands mid-run although the start is seen late (each
# look at the clock's log is a `docker exec`, up to a second on a loaded machine; with the
# 3 s run of the hosts harness the restart once landed after the end). A container restart
# takes longer than a process restart (stop, start, discovery on the bridge): the clock
# waits 10 s, not 3, for a silent participant.
sets=(sim.duration_s=3 sim.step_s=0.001 sim.realtime_factor=0.5)
ORNITHOPTER_SUITE_ARGS=$(printf -- '-p %s ' "${sets[@]/=/:=}")
ORNITHOPTER_RECORDER_ARGS=$(printf -- '--set %s ' "${sets[@]}")
ORNITHOPTER_CLOCK_ARGS="--expect /suite_observer --checkpoint-every 16 --stall-timeout 10"
ORNITHOPTER_RUN_ID=$(printf '%08x%08x' "$$" "$(date +%s)")
export ORNITHOPTER_SUITE_ARGS ORNITHOPTER_RECORDER_ARGS ORNITHOPTER_CLOCK_ARGS ORNITHOPTER_RUN_ID

# A command in a throw-away container that sees the log volume.
on_logs() {
  docker run --rm --entrypoint /bin/bash -v "${project}_logs:/logs:ro" "$ORNITHOPTER_CI_IMAGE" \
    -c "$1"
}
# The suite's own last lines of each log (RustDDS's are left out), the restarted node's
# earlier incarnation too (run_node.sh keeps it as .prev).
logs() {
  for f in "${nodes[@]}" left_wing.stderr.prev recorder; do
    [[ $f == *.prev ]] || f="$f.stderr"
    echo "--- $f"
    on_logs "[ ! -e /logs/$f ] || grep -v rustdds /logs/$f | grep -E 'ornithopter|^/|ERROR|WARN' | tail -n 6" \
      2>/dev/null || true
  done
}
cleanup() { "${compose[@]}" down -v --remove-orphans -t 5 >/dev/null 2>&1 || true; }
trap cleanup EXIT
trap 'exit 130' INT TERM

mkdir -p "$work"
"$bin_dir/ornithopter" run --quiet config/ornithopter.yaml \
  $(printf -- '--set %s ' "${sets[@]}") --csv "$work/embedded.csv"

"${compose[@]}" up -d "${nodes[@]}" recorder > "$work/up.log" 2>&1 \
  || { cat "$work/up.log" >&2; exit 1; }
cid() { "${compose[@]}" ps -a -q "$1"; }
clock_log() { docker exec "$(cid sim_clock)" cat /logs/sim_clock.stderr 2>/dev/null || true; }

# Wait for the stepping to start (discovery across the containers), at most 120 s.
for _ in $(seq 1 240); do
  clock_log | grep -q "running from step 0" && break
  sleep 0.5
done
if ! clock_log | grep -q "running from step 0"; then
  echo "restart: the run never started" >&2; logs >&2; exit 1
fi
sleep 1
t0=$SECONDS
docker restart -t 10 "$(cid left_wing)" >/dev/null
echo "    [docker] left_wing restarted (docker restart) in $((SECONDS - t0)) s"
# The scenario holds only if the restart came before the end of the run.
if clock_log | grep -q "finished at step"; then
  echo "restart: the run had finished before the restart took effect (start seen too late)" >&2
  logs >&2; exit 1
fi

rc=0
timeout 120 docker wait "$(cid recorder)" > "$work/recorder.status" || rc=$?
recorder=$(cat "$work/recorder.status" 2>/dev/null || echo none)
failed=()
[ $rc -eq 0 ] && [ "$recorder" = 0 ] || failed+=("recorder exited with ${recorder}")
for s in "${nodes[@]}"; do
  st=$(timeout 30 docker wait "$(cid "$s")" 2>/dev/null || echo "still running")
  [ "$st" = 0 ] || failed+=("$s exited with $st")
done
rolled=$(on_logs 'grep -E "restarted|rolled back" /logs/sim_clock.stderr' || true)
[ -n "$rolled" ] || failed+=("no rollback in the sim clock's log")
on_logs 'cat /logs/dds.csv' > "$work/dds.csv" 2>/dev/null || failed+=("no CSV recorded")
if [ -s "$work/dds.csv" ] && ! cmp -s "$work/embedded.csv" "$work/dds.csv"; then
  failed+=("CSV differs from the embedded run ($(wc -l < "$work/dds.csv") vs $(wc -l < "$work/embedded.csv") lines)")
fi
if [ ${#failed[@]} -gt 0 ]; then
  printf 'restart: %s\n' "${failed[@]}" >&2
  logs >&2
  exit 1
fi
echo "$rolled" | sed -E 's/^.*(ornithopter_ros[^ ]*: )/    [docker] sim_clock: /' | cut -c1-160
echo "    [docker] restart: run completed, CSV identical to the embedded run ($(($(wc -l < "$work/dds.csv") - 1)) rows)"
