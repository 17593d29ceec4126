"""Helpers of the integration tests: sim-time windows of a message stream, statistics."""

from __future__ import annotations

import contextlib
import math
from typing import Iterator

from .backends.base import Buffer, Message, Peer
from .interfaces import stamp_ns


def wait_until_stamp(buffer: Buffer, t_ns: int, timeout: float, what: str = "") -> Message:
    """The first message stamped at or after `t_ns` (waiting up to `timeout` s)."""
    return buffer.wait_for(lambda m: stamp_ns(m) >= t_ns, timeout=timeout,
                           what=what or f"stamped >= {t_ns} ns")


def window(buffer: Buffer, t0_ns: int, t1_ns: int, timeout: float) -> list[Message]:
    """Every kept message stamped in [t0_ns, t1_ns), in stamp order, once one stamped
    >= t1_ns arrived."""
    wait_until_stamp(buffer, t1_ns, timeout)
    return sorted((m for m in buffer.messages() if t0_ns <= stamp_ns(m) < t1_ns), key=stamp_ns)


def newest(buffer: Buffer, timeout: float) -> Message:
    """The kept message with the latest stamp (waiting for a first one). By stamp, not by
    arrival: replayed history (see `HISTORY_STEPS`) may arrive after live samples."""
    buffer.wait_for(timeout=timeout, what="at all")
    return max(buffer.messages(), key=stamp_ns)


def latest_stamp(buffer: Buffer, timeout: float) -> int:
    """The latest stamp received so far (waiting for a first message)."""
    return stamp_ns(newest(buffer, timeout))


#: History of the suite's lock-step writers (`LOCKSTEP_DEPTH` in crates/protocol/src/params.rs),
#: samples. They are transient-local, and RustDDS sends that history to every new reader,
#: including volatile ones; Fast DDS readers (rclpy's default rmw) deliver it, Cyclone
#: readers do not. So a new subscription may first see up to this many old steps.
HISTORY_STEPS = 1024


def live_stamp(buffer: Buffer, step_ns: int, timeout: float) -> int:
    """A stamp of the current step, not of replayed history: the latest stamp once a message
    stamped more than `HISTORY_STEPS` steps after the earliest one received has arrived
    (history and live samples may arrive in either order)."""
    buffer.wait_for(timeout=timeout, what="at all")
    first = min(stamp_ns(m) for m in buffer.messages())
    wait_until_stamp(buffer, first + (HISTORY_STEPS + 1) * step_ns, timeout)
    return latest_stamp(buffer, timeout)


def mean(values: list[float]) -> float:
    assert values, "mean of no values"
    return math.fsum(values) / len(values)


def norm(v: dict) -> float:
    """Euclidean norm of a geometry_msgs Vector3 dict."""
    return math.sqrt(v["x"] ** 2 + v["y"] ** 2 + v["z"] ** 2)


@contextlib.contextmanager
def subscribed(peer: Peer, topic: str, type_name: str, **qos) -> Iterator[Buffer]:
    """A subscription for the duration of a `with` block (then the peer drops its reader,
    so finished tests cost no more receive work)."""
    buffer = peer.subscribe(topic, type_name, **qos)
    try:
        yield buffer
    finally:
        peer.unsubscribe(buffer)
