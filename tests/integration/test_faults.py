"""A node process dies mid-run: the suite reports it by name and ends, nothing hangs.

The lock-step cannot go on without a participant; the lock-step contract (docs/architecture.md) is that `/sim_clock`
names the missing node within its stall timeout (3 s by default) instead of waiting forever,
and that every other node then exits by itself.
"""

from __future__ import annotations

import signal
import time

from . import checks
from .interfaces import stamp_ns

SUITE_PARAMS = {
    "sim.step_s": 0.001,
    "sim.realtime_factor": 1.0,
    "sim.duration_s": 3600.0,
}
#: Stall timeout of the sim clock (its default) plus slack for a loaded machine, s.
REPORT_S = 3.0 + 7.0
#: How long the other nodes may take to exit after the report, s.
EXIT_S = 15.0


def test_killed_node_is_named_and_the_suite_ends(suite, peer):
    """SIGKILL to `/body` after the run is under way (no goodbye on DDS): within the stall
    timeout the sim clock logs an error naming `/body`, the clock stops advancing, and every
    node process exits by itself (no SIGKILL from the test)."""
    with checks.subscribed(peer, "/clock", "rosgraph_msgs/msg/Clock", depth=5000) as clock:
        clock.wait_for(lambda m: stamp_ns(m["clock"]) > 100_000_000, timeout=60.0,
                       what="past 0.1 s")
        suite.processes["/body"].popen.send_signal(signal.SIGKILL)
        killed_at = time.monotonic()
        log = suite.wait_log("/sim_clock",
                             lambda text: "/body" in text and "ERROR" in text, REPORT_S)
        reported_after = time.monotonic() - killed_at
        deadline = time.monotonic() + EXIT_S
        while len(suite.dead()) < len(suite.processes) and time.monotonic() < deadline:
            time.sleep(0.1)
        alive = set(suite.processes) - set(suite.dead())
        assert not alive, f"still running {EXIT_S} s after the report: {sorted(alive)}"
        last = stamp_ns(clock.messages()[-1]["clock"])
        time.sleep(0.5)
        assert stamp_ns(clock.messages()[-1]["clock"]) == last, "clock went on without /body"
    error = [line for line in log.splitlines() if "ERROR" in line and "/body" in line]
    assert error, log[-2000:]
    assert reported_after < REPORT_S
    status = suite.dead()
    assert status["/body"] == -signal.SIGKILL
    assert status["/sim_clock"] != 0, "a lost node is a failed run"
