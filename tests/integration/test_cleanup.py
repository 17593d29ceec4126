"""A suite outlives no test process: the node processes sit in sessions of their own (so a
test can signal each one's group), which takes them out of the process group a CI job or
`timeout` stops; the parent-death signal of tests/children.py stops them when the test
process dies before its teardown, however it dies."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from .interfaces import REPO

#: The suite's nodes must be gone this long after their test process died, s (each stops
#: within one pass of its loop on SIGTERM).
GONE_S = 10.0

#: Run by a child interpreter: starts a whole suite as the tests do (an hour-long run at
#: real time, so that it is still running when its test process dies), prints the node PIDs,
#: then waits to be killed (no teardown will run).
CHILD = """
import pathlib, sys, time
from tests.integration.suite import Suite
params = {"sim.duration_s": 3600.0, "sim.realtime_factor": 1.0}
s = Suite(domain_id=int(sys.argv[1]), log_dir=pathlib.Path(sys.argv[2]), params=params)
s.start()
print(" ".join(str(p.popen.pid) for p in s.processes.values()), flush=True)
time.sleep(600)
"""


@pytest.fixture(autouse=True)
def _own_processes(external_suite):
    if external_suite:
        pytest.skip("starts node processes of its own on loopback: runs with --suite local")


def _alive(pid: int) -> bool:
    """Running (a zombie awaiting its reaper counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
def test_suite_dies_with_its_test_process(domain_id, tmp_path, sig):
    """A child interpreter starts the seven nodes (tests/integration/suite.py) and is then
    killed with `sig`, which skips every teardown: each node must be gone within GONE_S.
    Without the parent-death signal all seven keep running (they were seen so, left over
    by a CI job stopped mid-module)."""
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(domain_id), str(tmp_path)],
                             stdout=subprocess.PIPE, text=True, cwd=REPO,
                             env={**os.environ, "PYTHONPATH": str(REPO)})
    pids: list[int] = []
    try:
        line = child.stdout.readline() if child.stdout else ""
        pids = [int(p) for p in line.split()]
        assert len(pids) == 7, f"the child did not start the suite: {line!r}"
        assert all(_alive(p) for p in pids)
        child.send_signal(sig)
        child.wait(10)
        deadline = time.monotonic() + GONE_S
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = [p for p in pids if _alive(p)]
        assert not left, f"nodes {left} outlived their test process ({sig.name})"
    finally:
        if child.poll() is None:
            child.kill()
            child.wait(10)
        for p in pids:
            if _alive(p):
                os.killpg(p, signal.SIGKILL)
