#!/bin/bash
# Command of one node container of tests/docker/compose.ci.yaml: runs node binary BINARY
# (in namespace NS, or none) with the installed parameter file and the overrides in
# $ORNITHOPTER_SUITE_ARGS (the sim clock also with the options in $ORNITHOPTER_CLOCK_ARGS),
# its stdout and stderr into /logs/LOG.stderr (read by the tests
# container, `--suite external`).
#   run_node.sh LOG BINARY [NS]
set -euo pipefail
log=$1 binary=$2 ns=${3:-}
args=()
# shellcheck disable=SC2206  # word splitting wanted: options without spaces
[ "$binary" = sim_clock_node ] && args+=(${ORNITHOPTER_CLOCK_ARGS:-})
args+=(--ros-args)
[ -n "$ns" ] && args+=(-r "__ns:=$ns")
args+=(--params-file /opt/ornithopter/share/ornithopter/config/ornithopter.yaml)
# shellcheck disable=SC2206  # word splitting wanted: `-p key:=value` pairs without spaces
args+=(${ORNITHOPTER_SUITE_ARGS:-})
# A container started again (`docker restart`) keeps its earlier incarnation's log as .prev.
[ -e "/logs/$log.stderr" ] && mv -f "/logs/$log.stderr" "/logs/$log.stderr.prev"
exec "$ORNITHOPTER_BIN_DIR/$binary" "${args[@]}" > "/logs/$log.stderr" 2>&1
