"""Discovery follows ROS 2 Jazzy's environment, seen from the peer (rclpy on Fast DDS, or the
Cyclone peer): `ROS_DOMAIN_ID` and `ROS_AUTOMATIC_DISCOVERY_RANGE` decide who finds a node
(nodes/ros/src/transport.rs; docs/ros.md, Discovery), and a misspelt range is refused.

Each test starts lone `body_node` processes renamed `probe_*` (a node without a sim clock
waits for its first grant for the startup timeout, 30 s, and stays in the graph meanwhile).
The peer and the probes stay on loopback (LOCALHOST) or undiscoverable (OFF); the SUBNET
default is exercised between the containers of tests/docker/compose.ci.yaml, where every
node has its own address on the project's private network.
"""

from __future__ import annotations

import os
import subprocess
import time

import pytest

from ..children import die_with_parent
from .suite import PARAMS_FILE, bin_dir, stop_process

#: Longest wait for a probe to appear in the graph, s.
SEEN_S = 30.0
#: How long a probe that must stay unseen is watched after a visible one appeared, s.
UNSEEN_S = 5.0


def _probe(name: str, domain: int, log_dir, **env) -> subprocess.Popen:
    full = {**os.environ, "ROS_DOMAIN_ID": str(domain), "NO_COLOR": "1", **env}
    # (a ROS_DOMAIN_ID in `env` wins: the refusal test passes a bad one)
    args = [str(bin_dir() / "body_node"), "--ros-args", "-r", f"__node:={name}",
            "--params-file", str(PARAMS_FILE)]
    with open(log_dir / f"{name}.log", "wb") as log:
        return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env=full, start_new_session=True,
                                preexec_fn=die_with_parent())


@pytest.fixture(autouse=True)
def _own_processes(external_suite):
    if external_suite:
        pytest.skip("starts node processes of its own on loopback: runs with --suite local")


def test_domain_and_discovery_range_decide_who_is_seen(peer, domain_id, tmp_path):
    """Three probes: `probe_localhost` (LOCALHOST, the peer's domain) is seen within the
    startup time; `probe_off` (OFF, same domain: it neither announces itself nor looks for
    others) and `probe_other_domain` (LOCALHOST, domain id + 50, which no other module of
    the run uses: other RTPS ports, 7400 + 250·d) are still unseen 5 s after that."""
    probes = [
        _probe("probe_localhost", domain_id, tmp_path, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST"),
        _probe("probe_off", domain_id, tmp_path, ROS_AUTOMATIC_DISCOVERY_RANGE="OFF"),
        _probe("probe_other_domain", (domain_id + 50) % 233, tmp_path,
               ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST"),
    ]
    try:
        seen = peer.node_names(timeout=SEEN_S, expect={"/probe_localhost"})
        assert "/probe_localhost" in seen, (seen, _logs(tmp_path))
        time.sleep(UNSEEN_S)
        seen = peer.node_names(timeout=0.0)
        assert "/probe_off" not in seen, seen
        assert "/probe_other_domain" not in seen, seen
        assert all(p.poll() is None for p in probes), _logs(tmp_path)
    finally:
        for p in probes:
            stop_process(p)


@pytest.mark.parametrize("variable, value", [
    ("ROS_AUTOMATIC_DISCOVERY_RANGE", "localhost"),
    ("ROS_DOMAIN_ID", "233"),
])
def test_bad_discovery_environment_is_refused(domain_id, tmp_path, variable, value):
    """A misspelt range (rcl's names are upper case) or a domain id above 232 is a CLI input
    error: exit status 2, the message naming the variable and its value (rcl would only warn
    and fall back; here a typo never silently changes who can reach the node)."""
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_DOMAIN_ID": str(domain_id),
           variable: value}
    p = _probe("probe_bad", domain_id, tmp_path, **env)
    try:
        status = p.wait(timeout=20.0)
    except subprocess.TimeoutExpired:
        stop_process(p)
        raise AssertionError(f"{variable}={value} was accepted: {_logs(tmp_path)}") from None
    log = _logs(tmp_path)
    assert status == 2, log
    assert variable in log and value in log, log


def _logs(log_dir) -> str:
    return "\n".join(f"--- {p.name}:\n{p.read_text(errors='replace')[-1500:]}"
                     for p in sorted(log_dir.glob("*.log")))
