"""Child processes that do not outlive the test process that started them.

Node processes are started in sessions of their own (so that a test can signal each one's
process group), which also takes them out of the group a CI job or `timeout` stops: a test
process killed before its teardown ran would leave them running. The kernel's parent-death
signal (prctl PR_SET_PDEATHSIG, kept across exec) closes that gap, whatever ends the test
process, SIGKILL included (tests/integration/test_cleanup.py).
"""

from __future__ import annotations

import ctypes
import os
import signal
from typing import Callable

_PR_SET_PDEATHSIG = 1


def die_with_parent(sig: int = signal.SIGTERM) -> Callable[[], None]:
    """A `preexec_fn` (run in the child between fork and exec) asking for `sig` when this
    process, the parent, dies. The node binaries stop on SIGTERM within one pass
    (nodes/ros/src/stop_signal.rs). A parent that died before the request took effect is
    caught too: the child is re-parented then and signals itself."""
    parent = os.getpid()

    def request() -> None:
        if ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG) failed")
        if os.getppid() != parent:
            os.kill(os.getpid(), sig)

    return request
